use nalgebra::Vector3;
use quadsim_core::{AppliedInput, Measurement, Observer, VehicleParams};
use serde::{Deserialize, Serialize};

use super::known_input::position_known_acceleration;
use super::levant::Levant3;

/// Gains of the [`SlidingModeObserver`]: Levant's differentiator gains from `λ` per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmoGains {
    /// `λ` per axis x, y, z (the paper: 11, 10, 8), 1/s³-scaled Lipschitz bound of `Ḋ_p`.
    pub lambda: [f64; 3],
}

impl Default for SmoGains {
    fn default() -> Self {
        Self {
            lambda: [11.0, 10.0, 8.0],
        }
    }
}

/// The sliding-mode observer (51)–(52) of the paper's Case 2 (ref. \[43\]), position level, per axis
/// on the position error `p̃ = p − p̂` (spec §6):
///
/// ```text
/// p̂̇ = v̂ + k₁ |p̃|^{2/3} sign(p̃)
/// v̂̇ = u_v + D̂_p + k₂ |p̃|^{1/3} sign(p̃)
/// D̂̇_p = k₃ sign(p̃)
/// k₁ = 3 λ^{1/3},  k₂ = 1.5 λ^{1/2},  k₃ = 1.1 λ
/// ```
/// Integrated with forward Euler at the controller's period (as a sampled implementation would
/// be): the `sign` term makes the estimate chatter at that period, which is the paper's point.
/// Starts from `p̂ = p(0)`, `v̂ = v(0)`, `D̂ = 0`.
#[derive(Debug, Clone)]
pub struct SlidingModeObserver {
    core: Levant3,
    mass_kg: f64,
    gravity: f64,
}

impl SlidingModeObserver {
    /// An observer with `gains`.
    pub fn new(gains: SmoGains) -> Self {
        Self {
            core: Levant3::new(gains.lambda),
            mass_kg: 1.0,
            gravity: quadsim_core::STANDARD_GRAVITY_M_S2,
        }
    }
}

impl Observer for SlidingModeObserver {
    fn name(&self) -> &str {
        "smo_position"
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        self.mass_kg = vehicle.mass_kg;
        self.gravity = vehicle.gravity_m_s2;
        self.core
            .reset(initial.state.position_world, initial.state.velocity_world);
    }

    fn update(
        &mut self,
        dt_s: f64,
        measurement: &Measurement,
        applied: &AppliedInput,
    ) -> Vector3<f64> {
        let u = position_known_acceleration(measurement, applied, self.mass_kg, self.gravity);
        let error = measurement.state.position_world - self.core.x_hat;
        self.core.update(dt_s, error, u)
    }

    fn estimate(&self) -> Vector3<f64> {
        self.core.d_hat
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use quadsim_core::{RotorVec, VehicleState};

    #[test]
    fn estimates_a_constant_disturbance_to_within_its_chattering() {
        let params = VehicleParams::rigid_body(2.0, Matrix3::identity());
        let d = Vector3::new(0.6, -0.4, 1.1);
        let applied = AppliedInput {
            rotor_thrusts_n: RotorVec::zeros(4),
            thrust_n: 2.0 * 9.81,
            torque_body: Vector3::zeros(),
        };
        let mut obs = SlidingModeObserver::new(SmoGains::default());
        let mut state = VehicleState::at_rest(Vector3::zeros());
        obs.reset(&params, &Measurement::new(0.0, state));
        let dt = 1e-3;
        let mut estimates = Vec::new();
        for k in 1..=8000 {
            // Level, hover thrust: v̇ = D exactly.
            state.position_world += state.velocity_world * dt + d * (dt * dt / 2.0);
            state.velocity_world += d * dt;
            let e = obs.update(dt, &Measurement::new(k as f64 * dt, state), &applied);
            if k > 6000 {
                estimates.push(e);
            }
        }
        let mean = estimates.iter().sum::<Vector3<f64>>() / estimates.len() as f64;
        assert!((mean - d).norm() < 0.02, "mean estimate {mean:?} vs {d:?}");
    }
}
