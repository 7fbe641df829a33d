use nalgebra::Vector3;

use crate::{Disturbance, VehicleParams, VehicleState, Wrench};

/// The lumped disturbances of the paper's Table 1, as accelerations (`d_p`, m/s²; `d_a`, rad/s²),
/// applied as the force `m d_p` (world frame) and the torque `J d_a` (body frame):
///
/// ```text
/// d_x = 2 (sin t + sin 1.5t)             d_φ = 0.2 (sin t + sin 0.5t)
/// d_y = 2 (cos t + sin 0.5t − cos 0.8t)  d_θ = 0.2 (cos 0.5t − cos 0.8t)
/// d_z = 2 sin t                          d_ψ = 0.2 sin t · cos 0.5t
/// ```
/// `scale` multiplies all six (1 for the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperSinusoids {
    /// Multiplier on the paper's amplitudes.
    pub scale: f64,
}

impl PaperSinusoids {
    /// The paper's disturbance at its printed amplitude.
    pub fn paper() -> Self {
        Self { scale: 1.0 }
    }

    /// Translational disturbance `d_p(t)`, m/s².
    pub fn acceleration_world(&self, t: f64) -> Vector3<f64> {
        self.scale
            * Vector3::new(
                2.0 * (t.sin() + (1.5 * t).sin()),
                2.0 * (t.cos() + (0.5 * t).sin() - (0.8 * t).cos()),
                2.0 * t.sin(),
            )
    }

    /// Rotational disturbance `d_a(t)`, rad/s², body frame.
    pub fn angular_acceleration_body(&self, t: f64) -> Vector3<f64> {
        self.scale
            * Vector3::new(
                0.2 * (t.sin() + (0.5 * t).sin()),
                0.2 * ((0.5 * t).cos() - (0.8 * t).cos()),
                0.2 * t.sin() * (0.5 * t).cos(),
            )
    }
}

impl Disturbance for PaperSinusoids {
    fn name(&self) -> &str {
        "paper_table1"
    }

    fn wrench(&mut self, t_s: f64, _state: &VehicleState, vehicle: &VehicleParams) -> Wrench {
        Wrench {
            force_world: vehicle.mass_kg * self.acceleration_world(t_s),
            torque_body: vehicle.inertia_body * self.angular_acceleration_body(t_s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn matches_table1_at_a_sample_time() {
        let d = PaperSinusoids::paper();
        let t: f64 = 1.3;
        let a = d.acceleration_world(t);
        assert!((a.x - 2.0 * (t.sin() + (1.5 * t).sin())).abs() < 1e-15);
        assert!((a.z - 2.0 * t.sin()).abs() < 1e-15);
        let mut d2 = d;
        let params =
            VehicleParams::rigid_body(2.0, Matrix3::from_diagonal(&Vector3::new(0.16, 0.16, 0.32)));
        let w = d2.wrench(t, &VehicleState::at_rest(Vector3::zeros()), &params);
        assert!((w.force_world - 2.0 * a).norm() < 1e-14);
        assert!((w.torque_body.z - 0.32 * d.angular_acceleration_body(t).z).abs() < 1e-15);
    }
}
