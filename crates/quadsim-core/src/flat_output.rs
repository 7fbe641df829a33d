use nalgebra::Vector3;

/// A reference sample of a differentially flat quadrotor trajectory: position and yaw with their
/// derivatives, all in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatOutput {
    /// Position, m.
    pub position_world: Vector3<f64>,
    /// Velocity, m/s.
    pub velocity_world: Vector3<f64>,
    /// Acceleration, m/s².
    pub acceleration_world: Vector3<f64>,
    /// Jerk, m/s³.
    pub jerk_world: Vector3<f64>,
    /// Yaw, rad.
    pub yaw_rad: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_rad_s: f64,
}

impl FlatOutput {
    /// Standing still at `position_world` with yaw `yaw_rad`.
    pub fn stationary(position_world: Vector3<f64>, yaw_rad: f64) -> Self {
        Self {
            position_world,
            velocity_world: Vector3::zeros(),
            acceleration_world: Vector3::zeros(),
            jerk_world: Vector3::zeros(),
            yaw_rad,
            yaw_rate_rad_s: 0.0,
        }
    }
}
