//! [`ImuTruth`]: what a firmware's IMU reads, from the truth.

use nalgebra::Vector3;
use quadsim_core::VehicleState;

/// Standard gravity, m/s² (the accelerometer reads `+g` up at rest).
const GRAVITY_M_S2: f64 = 9.80665;

/// The specific force a firmware's accelerometer reads, from the true velocity's change over the
/// last physics step (`dt_s`); at rest, or before the first step, `+g` up. [`Self::observe`]
/// every physics step keeps it current.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuTruth {
    dt_s: f64,
    previous_velocity_world: Option<Vector3<f64>>,
}

impl ImuTruth {
    /// For a physics step of `dt_s`.
    pub fn new(dt_s: f64) -> Self {
        Self {
            dt_s,
            previous_velocity_world: None,
        }
    }

    /// The specific force at `state`, body frame (FLU), m/s².
    pub fn specific_force_body(&self, state: &VehicleState) -> Vector3<f64> {
        let acceleration_world = match self.previous_velocity_world {
            Some(v0) => (state.velocity_world - v0) / self.dt_s,
            None => Vector3::zeros(),
        };
        state
            .attitude
            .inverse_transform_vector(&(acceleration_world + Vector3::new(0.0, 0.0, GRAVITY_M_S2)))
    }

    /// The physics step at `state` is over: its velocity is the next step's start.
    pub fn observe(&mut self, state: &VehicleState) {
        self.previous_velocity_world = Some(state.velocity_world);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn g_up_at_rest_and_the_acceleration_added_in_the_body_frame() {
        let mut imu = ImuTruth::new(0.01);
        let mut state = VehicleState::at_rest(Vector3::zeros());
        assert_eq!(
            imu.specific_force_body(&state),
            Vector3::new(0.0, 0.0, GRAVITY_M_S2)
        );
        imu.observe(&state);
        // 0.02 m/s more eastward in 10 ms: 2 m/s² east; rolled a quarter turn about forward, the
        // body's left (y) is up and its up (z) points west.
        state.velocity_world = Vector3::new(0.02, 0.0, 0.0);
        state.attitude = UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        let f = imu.specific_force_body(&state);
        assert!(
            (f - Vector3::new(2.0, GRAVITY_M_S2, 0.0)).norm() < 1e-9,
            "{f}"
        );
    }
}
