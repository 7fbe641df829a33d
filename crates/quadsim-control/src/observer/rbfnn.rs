use nalgebra::{SMatrix, SVector, Vector3};
use quadsim_core::{AppliedInput, Measurement, Observer, VehicleParams};
use serde::{Deserialize, Serialize};

use super::known_input::position_known_acceleration;

/// Nodes of the [`RbfnnObserver`]'s network: a 3 × 3 × 3 grid.
pub const RBF_NODES: usize = 27;

/// Parameters of the [`RbfnnObserver`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RbfnnParams {
    /// The centres `c_j` are the 3 × 3 × 3 grid `{−s, 0, s}³` of velocities, with this `s`, m/s.
    pub centre_spacing_m_s: f64,
    /// Width `b` of every Gaussian, m/s.
    pub width_m_s: f64,
    /// Adaptation gain `Γ`.
    pub gamma: f64,
    /// Leakage `σ` (σ-modification, keeps `Ŵ` bounded), 1/s.
    pub sigma: f64,
    /// Gain `K` of the velocity predictor, 1/s.
    pub predictor_gain: f64,
}

impl Default for RbfnnParams {
    fn default() -> Self {
        Self {
            centre_spacing_m_s: 2.0,
            width_m_s: 2.0,
            gamma: 400.0,
            sigma: 0.001,
            predictor_gain: 40.0,
        }
    }
}

/// An adaptive radial-basis-function network estimator of the position-level lumped disturbance,
/// the paper's Case 3 comparator (ref. \[44\]; its design is not in the extracted text, so this is the
/// standard one the spec's §6 names):
///
/// ```text
/// D̂ = Ŵᵀ h(v),          h_j(v) = exp(−‖v − c_j‖² / (2 b²)),   j = 1 … 27
/// v̂̇ = u_v + D̂ + K η₁,   η₁ = v − v̂
/// Ŵ̇ = Γ (h η₁ᵀ − σ Ŵ)
/// ```
/// with the centres on a 3 × 3 × 3 grid of velocities. Integrated with forward Euler at the
/// controller's period. The network learns the disturbance through the velocity prediction error
/// alone, so it lags a time-varying `D_p` more than the UIO does.
#[derive(Debug, Clone)]
pub struct RbfnnObserver {
    params: RbfnnParams,
    centres: [Vector3<f64>; RBF_NODES],
    weights: SMatrix<f64, RBF_NODES, 3>,
    basis: SVector<f64, RBF_NODES>,
    v_hat: Vector3<f64>,
    d_hat: Vector3<f64>,
    mass_kg: f64,
    gravity: f64,
}

impl RbfnnObserver {
    /// An observer with `params`.
    pub fn new(params: RbfnnParams) -> Self {
        let s = params.centre_spacing_m_s;
        let mut centres = [Vector3::zeros(); RBF_NODES];
        for (j, c) in centres.iter_mut().enumerate() {
            let at = |k: usize| (k as f64 - 1.0) * s;
            *c = Vector3::new(at(j % 3), at(j / 3 % 3), at(j / 9));
        }
        Self {
            params,
            centres,
            weights: SMatrix::zeros(),
            basis: SVector::zeros(),
            v_hat: Vector3::zeros(),
            d_hat: Vector3::zeros(),
            mass_kg: 1.0,
            gravity: quadsim_core::STANDARD_GRAVITY_M_S2,
        }
    }

    /// The centres `c_j`, m/s.
    pub fn centres(&self) -> &[Vector3<f64>; RBF_NODES] {
        &self.centres
    }
}

impl Observer for RbfnnObserver {
    fn name(&self) -> &str {
        "rbfnn_position"
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        self.mass_kg = vehicle.mass_kg;
        self.gravity = vehicle.gravity_m_s2;
        self.weights = SMatrix::zeros();
        self.v_hat = initial.state.velocity_world;
        self.d_hat = Vector3::zeros();
    }

    fn update(
        &mut self,
        dt_s: f64,
        measurement: &Measurement,
        applied: &AppliedInput,
    ) -> Vector3<f64> {
        let p = &self.params;
        let v = measurement.state.velocity_world;
        let u = position_known_acceleration(measurement, applied, self.mass_kg, self.gravity);
        let two_b2 = 2.0 * p.width_m_s * p.width_m_s;
        for (h, c) in self.basis.iter_mut().zip(&self.centres) {
            *h = (-(v - c).norm_squared() / two_b2).exp();
        }
        let eta = v - self.v_hat;
        self.weights += (self.basis * eta.transpose() - self.weights * p.sigma) * (p.gamma * dt_s);
        self.d_hat = self.weights.transpose() * self.basis;
        self.v_hat += (u + self.d_hat + eta * p.predictor_gain) * dt_s;
        self.d_hat
    }

    fn estimate(&self) -> Vector3<f64> {
        self.d_hat
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use quadsim_core::{RotorVec, VehicleState};

    #[test]
    fn learns_a_disturbance_the_thrust_holds_off() {
        // Hover with a thrust that cancels a constant vertical disturbance: v stays 0, u_v = −D,
        // so the estimate must converge to D.
        let params = VehicleParams::rigid_body(2.0, Matrix3::identity());
        let d = 1.5;
        let applied = AppliedInput {
            rotor_thrusts_n: RotorVec::zeros(4),
            thrust_n: 2.0 * (9.81 - d),
            torque_body: Vector3::zeros(),
        };
        let state = VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        let mut obs = RbfnnObserver::new(RbfnnParams::default());
        obs.reset(&params, &Measurement::new(0.0, state));
        let mut e = Vector3::zeros();
        for k in 1..=5000 {
            e = obs.update(1e-3, &Measurement::new(k as f64 * 1e-3, state), &applied);
        }
        assert!((e.z - d).abs() < 0.05 * d, "estimate {e:?}");
        assert!(e.x.abs() < 1e-9 && e.y.abs() < 1e-9);
        assert_eq!(obs.centres().len(), RBF_NODES);
    }
}
