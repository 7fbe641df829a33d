use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

/// Straight flight at constant velocity: `r(t) = start + v t`, yaw fixed. With the initial state
/// on it (same position and velocity), a perfect tracker needs no acceleration at all, which makes
/// first-contact times analytic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Position at `t = 0`, world frame, m.
    pub start_world: Vector3<f64>,
    /// Velocity, world frame, m/s.
    pub velocity_world: Vector3<f64>,
    /// Yaw, rad.
    pub yaw_rad: f64,
}

impl Trajectory for Line {
    fn name(&self) -> &str {
        "line"
    }

    fn sample(&self, t_s: f64) -> FlatOutput {
        FlatOutput {
            position_world: self.start_world + self.velocity_world * t_s,
            velocity_world: self.velocity_world,
            ..FlatOutput::stationary(Vector3::zeros(), self.yaw_rad)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_at_constant_velocity() {
        let line = Line {
            start_world: Vector3::new(1.0, 2.0, 3.0),
            velocity_world: Vector3::new(3.0, 0.0, -1.0),
            yaw_rad: 0.5,
        };
        let s = line.sample(2.0);
        assert_eq!(s.position_world, Vector3::new(7.0, 2.0, 1.0));
        assert_eq!(s.velocity_world, Vector3::new(3.0, 0.0, -1.0));
        assert_eq!(s.acceleration_world, Vector3::zeros());
        assert_eq!(s.yaw_rad, 0.5);
    }
}
