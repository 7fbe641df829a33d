//! The observation: what a policy sees after each step.

use quadsim_core::{FlatOutput, VehicleState};

/// The layout of an observation (`f64`, in this order):
///
/// | index | what | frame, unit |
/// |---|---|---|
/// | 0–2 | position error `p − p_ref` | world, m |
/// | 3–5 | velocity error `v − v_ref` | world, m/s |
/// | 6–14 | attitude as the rotation matrix body → world, row-major | — |
/// | 15–17 | body rates `ω` | body, rad/s |
/// | 18– | range-finder beams, when the world has a range finder | m |
///
/// It is the true state: the sensor faults of a world (`[[faults]] sensor_noise`) reach the
/// world's controller, not the observation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObservationLayout {
    /// Range-finder beams at the end.
    pub beams: usize,
}

impl ObservationLayout {
    /// Numbers before the beams.
    pub const STATE_LEN: usize = 18;

    /// Numbers in one observation.
    pub fn len(&self) -> usize {
        Self::STATE_LEN + self.beams
    }

    /// Whether the observation is empty (never).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Writes the observation of `state` against `reference` (and `ranges_m`) into `out`.
    pub fn fill(
        &self,
        state: &VehicleState,
        reference: &FlatOutput,
        ranges_m: &[f64],
        out: &mut [f64],
    ) {
        let e_p = state.position_world - reference.position_world;
        let e_v = state.velocity_world - reference.velocity_world;
        out[0..3].copy_from_slice(e_p.as_slice());
        out[3..6].copy_from_slice(e_v.as_slice());
        let r = state.attitude.to_rotation_matrix();
        for row in 0..3 {
            for col in 0..3 {
                out[6 + 3 * row + col] = r[(row, col)];
            }
        }
        out[15..18].copy_from_slice(state.rates_body.as_slice());
        let n = self.beams.min(ranges_m.len());
        out[Self::STATE_LEN..Self::STATE_LEN + n].copy_from_slice(&ranges_m[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn the_layout_is_error_rotation_rates_beams() {
        let layout = ObservationLayout { beams: 2 };
        let mut state = VehicleState::at_rest(Vector3::new(1.0, 2.0, 3.0));
        state.velocity_world = Vector3::new(0.5, 0.0, 0.0);
        state.attitude = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        state.rates_body = Vector3::new(0.1, 0.2, 0.3);
        let reference = FlatOutput::stationary(Vector3::new(1.0, 1.0, 1.0), 0.0);
        let mut out = vec![0.0; layout.len()];
        layout.fill(&state, &reference, &[4.0, 5.0], &mut out);
        assert_eq!(&out[0..6], &[0.0, 1.0, 2.0, 0.5, 0.0, 0.0]);
        // A quarter turn in yaw: body x points along world y (column 0 = (0, 1, 0)).
        assert!((out[6 + 3] - 1.0).abs() < 1e-12 && out[6].abs() < 1e-12);
        assert_eq!(&out[15..], &[0.1, 0.2, 0.3, 4.0, 5.0]);
    }
}
