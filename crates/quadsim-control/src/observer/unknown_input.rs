use nalgebra::{Matrix3, Vector3};
use quadsim_core::euler::EulerTrig;
use quadsim_core::{AppliedInput, Measurement, Observer, VehicleParams};

use super::known_input::{known_acceleration_along, position_known_acceleration};

use crate::filter::FirstOrderLag;

/// Which part of the dynamics an [`UnknownInputObserver`] watches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObserverLevel {
    /// Translation, eq. (2)–(5): signal `v` (m/s), known input `u_v = Φ(Θ) u_T/m − G_z`;
    /// estimates `D_p` (m/s²).
    Position,
    /// Rotation, eq. (15)–(16): signal `ω` (rad/s, body), known input `J⁻¹ u_ω`;
    /// estimates `D_a` (rad/s²).
    Attitude,
}

/// The unknown input observer of the paper (Zhang, Shao et al. 2022, eq. 2–5 and 15–16):
///
/// ```text
/// τ ẋ_f + x_f = x,      x_f(0) = x(0)   (the paper: 0; the same for a start at rest)
/// τ u̇_f + u_f = u,      u_f(0) = 0
/// D̂ = (x − x_f)/τ − u_f
/// ```
/// where `x` is the measured signal and `u` the known part of its derivative. Theorem 1: the error
/// obeys `D̃̇ = −D̃/τ + Ḋ`, so it decays like `e^{−t/τ}` to a ball of radius about `τ·sup|Ḋ|`.
///
/// **Discretisation** (no forward Euler): with `h = dt/τ`,
/// - the signal, sampled and taken as linear between samples (first-order hold):
///   `x_f ← e^{−h} x_f + (1 − e^{−h}) x_prev + (1 − (1 − e^{−h})/h)(x − x_prev)`;
/// - the known input over the period that just ended, held (zero-order hold):
///   `u_f ← e^{−h} u_f + (1 − e^{−h}) u`.
///
/// What is exact and what is not: both updates are the exact solutions of the filter ODEs for
/// such inputs, so a constant disturbance under a constant input is estimated exactly once the
/// `e^{−t/τ}` transient has passed. The attitude level's known input `J⁻¹ u_ω` is held by the
/// actuators, so it is exact. The position level's `u_v = Φ(Θ) u_T/m − G_z` is not held: the
/// thrust `u_T,k−1` is, but its direction `Φ(Θ)` turns with the vehicle over the period, and the
/// observer knows it only at the period's two ends. It takes the mean of the two,
/// `½(Φ(Θ_k−1) + Φ(Θ_k))` (the trapezoidal rule: second order in the period); pairing the
/// thrust with the end's `Φ(Θ_k)` alone is first order, and at a fast roll-through (Case 1's
/// `t = 9 s`) it errs by ~1 m/s² in `D̂_p`.
#[derive(Debug, Clone)]
pub struct UnknownInputObserver {
    level: ObserverLevel,
    /// Both filters' `τ` and their coefficients.
    lag: FirstOrderLag,
    mass_kg: f64,
    gravity: f64,
    inertia_inv: Matrix3<f64>,
    signal_filtered: Vector3<f64>,
    input_filtered: Vector3<f64>,
    previous_signal: Vector3<f64>,
    /// `Φ(Θ)` at the previous update (position level): the start of the period that ends at the
    /// next.
    previous_thrust_direction_world: Vector3<f64>,
    estimate: Vector3<f64>,
}

impl UnknownInputObserver {
    /// An observer of `level` with filter constant `tau_s` (s, > 0; the paper: 0.02 for position,
    /// 0.01 for attitude).
    pub fn new(level: ObserverLevel, tau_s: f64) -> Self {
        assert!(
            tau_s > 0.0 && tau_s.is_finite(),
            "the UIO filter constant must be > 0, got {tau_s}"
        );
        Self {
            level,
            lag: FirstOrderLag::new(tau_s),
            mass_kg: 1.0,
            gravity: quadsim_core::STANDARD_GRAVITY_M_S2,
            inertia_inv: Matrix3::identity(),
            signal_filtered: Vector3::zeros(),
            input_filtered: Vector3::zeros(),
            previous_signal: Vector3::zeros(),
            previous_thrust_direction_world: Vector3::z(),
            estimate: Vector3::zeros(),
        }
    }

    /// The level it observes.
    pub fn level(&self) -> ObserverLevel {
        self.level
    }

    /// The filter constant, s.
    pub fn tau_s(&self) -> f64 {
        self.lag.tau_s()
    }

    fn signal(&self, m: &Measurement) -> Vector3<f64> {
        match self.level {
            ObserverLevel::Position => m.state.velocity_world,
            ObserverLevel::Attitude => m.state.rates_body,
        }
    }

    /// The known part of the signal's derivative under `applied` at the measured attitude (the
    /// update itself takes the position level's over the period: see the type's doc).
    pub fn known_acceleration(&self, m: &Measurement, applied: &AppliedInput) -> Vector3<f64> {
        match self.level {
            ObserverLevel::Position => {
                position_known_acceleration(m, applied, self.mass_kg, self.gravity)
            }
            ObserverLevel::Attitude => self.inertia_inv * applied.torque_body,
        }
    }

    /// [`Observer::update`] with the measured attitude's sines and cosines already computed
    /// (`attitude` of `measurement.state`'s Euler angles): what a controller that needs them
    /// itself hands over, so that they are computed once per update.
    pub fn update_with_attitude(
        &mut self,
        dt_s: f64,
        measurement: &Measurement,
        applied: &AppliedInput,
        attitude: &EulerTrig,
    ) -> Vector3<f64> {
        let u = match self.level {
            ObserverLevel::Position => {
                self.period_known_acceleration(&attitude.thrust_direction_world(), applied)
            }
            ObserverLevel::Attitude => self.inertia_inv * applied.torque_body,
        };
        self.advance(dt_s, self.signal(measurement), u)
    }

    /// The position level's known input over the period that ends at an attitude whose thrust
    /// direction is `thrust_direction_world`: the applied thrust along the mean of the period's
    /// two end directions (the type's doc says why). Remembers the direction for the next.
    fn period_known_acceleration(
        &mut self,
        thrust_direction_world: &Vector3<f64>,
        applied: &AppliedInput,
    ) -> Vector3<f64> {
        let mean = (self.previous_thrust_direction_world + thrust_direction_world) * 0.5;
        self.previous_thrust_direction_world = *thrust_direction_world;
        known_acceleration_along(&mean, applied, self.mass_kg, self.gravity)
    }

    /// One period of both filters: the signal now `x`, the known input `u` held over the period.
    fn advance(&mut self, dt_s: f64, x: Vector3<f64>, u: Vector3<f64>) -> Vector3<f64> {
        self.signal_filtered =
            self.lag
                .linear_input(self.signal_filtered, self.previous_signal, x, dt_s);
        self.input_filtered = self.lag.held_input(self.input_filtered, u, dt_s);
        self.previous_signal = x;
        self.estimate = (x - self.signal_filtered) / self.lag.tau_s() - self.input_filtered;
        self.estimate
    }
}

impl Observer for UnknownInputObserver {
    fn name(&self) -> &str {
        match self.level {
            ObserverLevel::Position => "uio_position",
            ObserverLevel::Attitude => "uio_attitude",
        }
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        self.mass_kg = vehicle.mass_kg;
        self.gravity = vehicle.gravity_m_s2;
        self.inertia_inv = vehicle
            .inertia_body
            .try_inverse()
            .unwrap_or_else(Matrix3::identity);
        // x_f(0) = x(0) and u_f(0) = 0, so that d̂(0) = 0. The paper writes x_f(0) = 0, which is
        // the same for its start at rest; for a vehicle that starts moving it would inject a
        // spurious estimate x(0)/τ (150 m/s² for 3 m/s and τ = 0.02 s).
        self.signal_filtered = self.signal(initial);
        self.input_filtered = Vector3::zeros();
        self.previous_signal = self.signal(initial);
        self.previous_thrust_direction_world =
            quadsim_core::euler::thrust_direction_world(&initial.state.euler_rpy());
        self.estimate = Vector3::zeros();
    }

    fn update(
        &mut self,
        dt_s: f64,
        measurement: &Measurement,
        applied: &AppliedInput,
    ) -> Vector3<f64> {
        let x = self.signal(measurement);
        let u = match self.level {
            ObserverLevel::Position => self.period_known_acceleration(
                &quadsim_core::euler::thrust_direction_world(&measurement.state.euler_rpy()),
                applied,
            ),
            ObserverLevel::Attitude => self.inertia_inv * applied.torque_body,
        };
        self.advance(dt_s, x, u)
    }

    fn estimate(&self) -> Vector3<f64> {
        self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadsim_core::{RotorVec, VehicleState};

    fn params() -> VehicleParams {
        VehicleParams::rigid_body(2.0, Matrix3::from_diagonal(&Vector3::new(0.16, 0.16, 0.32)))
    }

    /// Integrates `v̇ = u_v + D` exactly for constant `u_T` (level attitude) and returns the
    /// estimate after `t_end`.
    fn estimate_constant(
        level: ObserverLevel,
        tau: f64,
        d: Vector3<f64>,
        t_end: f64,
    ) -> Vector3<f64> {
        let p = params();
        let dt = 1e-3;
        let applied = AppliedInput {
            rotor_thrusts_n: RotorVec::zeros(4),
            thrust_n: 2.0 * 9.81 + 3.0,
            torque_body: Vector3::new(0.02, -0.01, 0.005),
        };
        let mut obs = UnknownInputObserver::new(level, tau);
        let mut state = VehicleState::at_rest(Vector3::zeros());
        let m0 = Measurement::new(0.0, state);
        obs.reset(&p, &m0);
        let known = obs.known_acceleration(&m0, &applied);
        let steps = (t_end / dt).round() as usize;
        for k in 1..=steps {
            match level {
                ObserverLevel::Position => state.velocity_world += (known + d) * dt,
                ObserverLevel::Attitude => state.rates_body += (known + d) * dt,
            }
            obs.update(dt, &Measurement::new(k as f64 * dt, state), &applied);
        }
        obs.estimate()
    }

    #[test]
    fn exact_on_a_constant_disturbance_after_five_tau() {
        let d = Vector3::new(1.5, -2.0, 0.7);
        for (level, tau) in [
            (ObserverLevel::Position, 0.02),
            (ObserverLevel::Attitude, 0.01),
        ] {
            let e = estimate_constant(level, tau, d, 5.0 * tau);
            // The transient e^{-5} of the initial error (|D| at t = 0) is all that is left.
            assert!(
                (e - d).norm() <= (-5.0f64).exp() * d.norm() * 1.01,
                "{level:?}: {e} vs {d}"
            );
            let e = estimate_constant(level, tau, d, 20.0 * tau);
            assert!(
                (e - d).norm() < 1e-8 * d.norm(),
                "{level:?} at 20τ: {e} vs {d}"
            );
        }
    }

    #[test]
    fn a_thrust_turning_with_the_vehicle_is_known_to_second_order() {
        // Rolling at a constant 5 rad/s under a constant thrust, no disturbance: the velocity
        // is integrated exactly (Φ = (0, −sin φ, cos φ) at zero pitch and yaw), so whatever
        // the observer estimates is its own error in the known input over each period. The mean
        // of the period's end directions errs by ~(u_T/m) ω² h²/12 (2e-5 m/s² here); pairing the
        // thrust with the end's direction alone would err by ~(u_T/m) ω h / 2 (0.025 m/s²).
        let p = params();
        let (tau, dt, omega) = (0.02, 1e-3, 5.0);
        let applied = AppliedInput {
            rotor_thrusts_n: RotorVec::zeros(4),
            thrust_n: 20.0,
            torque_body: Vector3::zeros(),
        };
        let accel = applied.thrust_n / p.mass_kg;
        let at = |k: usize, v: Vector3<f64>| {
            let phi = omega * k as f64 * dt;
            let mut state = VehicleState::at_rest(Vector3::zeros());
            state.velocity_world = v;
            state.attitude = nalgebra::UnitQuaternion::from_euler_angles(phi, 0.0, 0.0);
            state.rates_body = Vector3::new(omega, 0.0, 0.0);
            Measurement::new(k as f64 * dt, state)
        };
        let mut obs = UnknownInputObserver::new(ObserverLevel::Position, tau);
        let mut v = Vector3::zeros();
        obs.reset(&p, &at(0, v));
        let mut worst: f64 = 0.0;
        for k in 1..=600 {
            let (phi0, phi1) = (omega * (k - 1) as f64 * dt, omega * k as f64 * dt);
            v.y += accel * (phi1.cos() - phi0.cos()) / omega;
            v.z += accel * (phi1.sin() - phi0.sin()) / omega - p.gravity_m_s2 * dt;
            let e = obs.update(dt, &at(k, v), &applied);
            if k as f64 * dt > 5.0 * tau {
                worst = worst.max(e.norm());
            }
        }
        assert!(
            worst < 1e-4,
            "worst estimate {worst} m/s² with no disturbance"
        );
    }

    #[test]
    fn tracks_a_sinusoid_within_tau_times_its_rate() {
        // D(t) = sin t: the error ball is about τ·sup|Ḋ| = τ.
        let p = params();
        let tau = 0.02;
        let dt = 1e-3;
        let applied = AppliedInput {
            rotor_thrusts_n: RotorVec::zeros(4),
            thrust_n: 2.0 * 9.81,
            torque_body: Vector3::zeros(),
        };
        let mut obs = UnknownInputObserver::new(ObserverLevel::Position, tau);
        let mut state = VehicleState::at_rest(Vector3::zeros());
        obs.reset(&p, &Measurement::new(0.0, state));
        let mut worst: f64 = 0.0;
        for k in 1..=5000 {
            let t = k as f64 * dt;
            // v_x = 1 − cos t, so v̇_x = sin t and u_v = 0 at hover.
            state.velocity_world.x = 1.0 - t.cos();
            let e = obs.update(dt, &Measurement::new(t, state), &applied);
            if t > 1.0 {
                worst = worst.max((e.x - t.sin()).abs());
            }
        }
        assert!(worst < 1.05 * tau, "worst error {worst}");
    }
}
