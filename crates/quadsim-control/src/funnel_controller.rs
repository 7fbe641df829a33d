//! The UIO-based appointed-time funnel controller of Zhang, Shao et al. (2022).

use nalgebra::{Matrix3, Vector3};
use quadsim_core::OutOfRange;
use quadsim_core::{
    Command, ControlInput, Controller, FlatOutput, Measurement, Observer, StartRefused, Telemetry,
    VehicleParams, euler,
};

use crate::attitude_reference::{CommonTelemetry, thrust_and_attitude, wrap_angle};
use crate::differentiator::Differentiator;
use crate::funnel::{FunnelBoundary, FunnelError, funnel_variable};
use crate::funnel_params::{FunnelParams, FunnelViolation, GainCondition};
use crate::observer::{ObserverLevel, UnknownInputObserver};

const AXES: [char; 3] = ['x', 'y', 'z'];

/// The unknown-input-observer based appointed-time funnel controller (Zhang, Shao et al., AST 126,
/// 2022), as the spec resolves it:
///
/// ```text
/// e = p − r,  z_i = e_i/√(B_i² − e_i²),  γ_i = B_i²/(B_i² − e_i²)^{3/2},  ζ_i = −e_i Ḃ_i/B_i
/// α_1 = −k_1 γ⁻¹ z + ṙ − ζ                      (23)
/// η_1 = v − α_1                                 (24)
/// α_2 = −k_2 η_1 + α̇_1 − D̂_p                    (27)
/// u_T = m‖α_2 + G_z‖,  r_φ = asin(m(α_x2 s r_ψ − α_y2 c r_ψ)/u_T),  r_θ = atan((α_x2 c r_ψ + α_y2 s r_ψ)/(α_z2 + g))
/// α_3 = −k_3 (Θ − r_Θ) + ṙ_Θ                    (29)
/// η_2 = Ψ(Θ) ω − α_3                            (30)
/// u_ω = J Ψ⁻¹(−k_4 η_2 + α̇_3 − Ψ̇ ω) − J D̂_a      (31)
/// ```
/// `D̂_p`, `D̂_a` come from two [`UnknownInputObserver`]s fed with the measured state and the input
/// actually applied. `α̇_1`, `ṙ_Θ`, `α̇_3` come from [`crate::DirtyDerivative`]s with constant
/// `differentiator_tau_s` (the paper's worlds), or, with `derivative = "command_filter"`, from
/// second-order [`crate::CommandFilter`]s, whose derivative rolls measurement noise off above
/// their bandwidth instead of amplifying it by a flat `1/τ`; `Ψ̇` is exact, from `Θ` and
/// `Θ̇ = Ψω`. The yaw error is wrapped to `(−π, π]`.
///
/// Where `|e_i| ≥ B_i` the funnel is violated: the error is clamped to `(1 − δ)B_i` so that
/// nothing becomes NaN, the violation is counted and the first one kept with its time and axis.
/// The `asin` argument is clamped to `[−1, 1]` and `α_z2 + g` kept ≥ 0.1 g; both are counted.
#[derive(Debug, Clone)]
pub struct FunnelController {
    params: FunnelParams,
    funnels: [FunnelBoundary; 3],
    position_uio: UnknownInputObserver,
    attitude_uio: UnknownInputObserver,
    d_alpha1: Differentiator,
    d_r_theta: Differentiator,
    d_alpha3: Differentiator,
    vehicle: VehicleParams,
    first_update: bool,
    violation_steps: u64,
    first_violation: Option<FunnelViolation>,
    guard_clamps: u64,
    out: Outputs,
}

/// What the last update computed, for telemetry.
#[derive(Debug, Clone, Copy, Default)]
struct Outputs {
    bound_m: [f64; 3],
    error_m: [f64; 3],
    z: [f64; 3],
    z_dot: [f64; 3],
    d_hat_p: Vector3<f64>,
    d_hat_a: Vector3<f64>,
    thrust_n: f64,
    torque_body: Vector3<f64>,
    r_theta: Vector3<f64>,
}

impl FunnelController {
    /// Validates the parameters and builds the controller.
    pub fn new(params: FunnelParams) -> Result<Self, FunnelError> {
        let funnels = params.boundaries()?;
        let positive = |field: &str, value: f64| {
            OutOfRange::positive(field, value).map_err(FunnelError::OutOfRange)
        };
        for (name, gains) in [
            ("k1", params.k1),
            ("k2", params.k2),
            ("k3", params.k3),
            ("k4", params.k4),
        ] {
            for (i, g) in gains.iter().enumerate() {
                positive(&format!("{name}[{i}]"), *g)?;
            }
        }
        positive("tau_position_s", params.tau_position_s)?;
        positive("tau_attitude_s", params.tau_attitude_s)?;
        positive("differentiator_tau_s", params.differentiator_tau_s)?;
        positive("command_filter_hz", params.command_filter_hz)?;
        positive("command_filter_damping", params.command_filter_damping)?;
        let differentiator = || {
            Differentiator::new(
                params.derivative,
                params.differentiator_tau_s,
                params.command_filter_hz,
                params.command_filter_damping,
            )
        };
        let delta = params.clamp_delta;
        OutOfRange::check(
            "clamp_delta",
            delta,
            delta > 0.0 && delta < 1.0,
            "0 < clamp_delta < 1",
        )
        .map_err(FunnelError::OutOfRange)?;
        Ok(Self {
            params,
            funnels,
            position_uio: UnknownInputObserver::new(ObserverLevel::Position, params.tau_position_s),
            attitude_uio: UnknownInputObserver::new(ObserverLevel::Attitude, params.tau_attitude_s),
            d_alpha1: differentiator(),
            d_r_theta: differentiator(),
            d_alpha3: differentiator(),
            vehicle: VehicleParams::rigid_body(1.0, Matrix3::identity()),
            first_update: true,
            violation_steps: 0,
            first_violation: None,
            guard_clamps: 0,
            out: Outputs::default(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &FunnelParams {
        &self.params
    }

    /// The funnel of axis `i` (0 = x, 1 = y, 2 = z).
    pub fn funnel(&self, i: usize) -> &FunnelBoundary {
        &self.funnels[i]
    }

    /// Control updates during which at least one axis was at or beyond its boundary.
    pub fn violation_steps(&self) -> u64 {
        self.violation_steps
    }

    /// The first violation, if any.
    pub fn first_violation(&self) -> Option<&FunnelViolation> {
        self.first_violation.as_ref()
    }

    /// Updates at which the `asin` or thrust-direction guard had to clamp.
    pub fn guard_clamps(&self) -> u64 {
        self.guard_clamps
    }

    /// The gain conditions (33), evaluated at the tightest point the paper's proof allows to know
    /// in advance: `γ` at its smallest value `1/ϕ_∞` (at `e = 0` after the appointed time) and the
    /// Young's-inequality constant `δ → 0`. They are sufficient, not necessary: a failed one is a
    /// warning, never a refusal.
    pub fn gain_conditions(&self) -> Vec<GainCondition> {
        let min = |a: [f64; 3]| a.iter().copied().fold(f64::INFINITY, f64::min);
        let gamma_max = self
            .params
            .phi_inf_m
            .iter()
            .map(|phi| 1.0 / phi)
            .fold(0.0, f64::max);
        vec![
            GainCondition {
                name: "kappa_p",
                expression: "λmin(k1) − λmax(γ)/2",
                value: min(self.params.k1) - gamma_max / 2.0,
            },
            GainCondition {
                name: "kappa_v",
                expression: "λmin(k2) − λmax(γ)/2 − λmax(δ)/2 − 1/2",
                value: min(self.params.k2) - gamma_max / 2.0 - 0.5,
            },
            GainCondition {
                name: "kappa_e",
                expression: "λmin(k3) − λmax(δ)/2 − 1/2",
                value: min(self.params.k3) - 0.5,
            },
            GainCondition {
                name: "kappa_omega",
                expression: "λmin(k4) − 1",
                value: min(self.params.k4) - 1.0,
            },
        ]
    }
}

impl FunnelController {
    /// The UIOs' estimates `(D̂_p, D̂_a)` (`trig` of the measured Euler angles): zero at the
    /// first update (no period behind it) and when the observers are off.
    fn observe(
        &mut self,
        input: &ControlInput<'_>,
        trig: &euler::EulerTrig,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let m = input.measurement;
        let (d_hat_p, d_hat_a) = if self.first_update {
            (Vector3::zeros(), Vector3::zeros())
        } else {
            (
                self.position_uio
                    .update_with_attitude(input.dt_s, m, input.applied, trig),
                self.attitude_uio
                    .update_with_attitude(input.dt_s, m, input.applied, trig),
            )
        };
        self.first_update = false;
        if self.params.use_observers {
            (d_hat_p, d_hat_a)
        } else {
            (Vector3::zeros(), Vector3::zeros())
        }
    }

    /// The funnel's virtual velocity `α₁` per axis, counting the funnel's violations.
    fn virtual_velocity(&mut self, input: &ControlInput<'_>) -> Vector3<f64> {
        let p = &self.params;
        let s = &input.measurement.state;
        let r = input.reference;
        let t = input.measurement.time_s;
        let e = s.position_world - r.position_world;
        let e_dot = s.velocity_world - r.velocity_world;
        let mut alpha1 = Vector3::zeros();
        let mut violated = false;
        for i in 0..3 {
            let b = self.funnels[i].value(t);
            let b_dot = self.funnels[i].derivative(t);
            let fv = funnel_variable(e[i], b, b_dot, p.clamp_delta);
            if quadsim_core::outside_funnel(e[i], b) {
                violated = true;
                if self.first_violation.is_none() {
                    self.first_violation = Some(FunnelViolation {
                        time_s: t,
                        axis: AXES[i],
                        error_m: e[i].abs(),
                        bound_m: b,
                    });
                }
            }
            alpha1[i] = -p.k1[i] * fv.z / fv.gamma + r.velocity_world[i] - fv.zeta;
            self.out.bound_m[i] = b;
            self.out.error_m[i] = e[i];
            self.out.z[i] = fv.z;
            self.out.z_dot[i] = fv.gamma * (e_dot[i] + fv.zeta);
        }
        if violated {
            self.violation_steps += 1;
        }
        alpha1
    }

    /// The attitude loop: the body torque tracking the attitude reference `r_Θ`, with the
    /// attitude UIO's estimate `D̂_a` compensated (`rpy` the measured Euler angles, `trig` their
    /// sines and cosines).
    fn attitude_torque(
        &mut self,
        dt: f64,
        s: &quadsim_core::VehicleState,
        (rpy, trig): (&Vector3<f64>, &euler::EulerTrig),
        r_theta: Vector3<f64>,
        d_hat_a: Vector3<f64>,
    ) -> Vector3<f64> {
        let p = &self.params;
        let inertia = self.vehicle.inertia_body;
        let r_theta_dot = self.d_r_theta.update(dt, r_theta);
        let mut e2 = rpy - r_theta;
        e2.z = wrap_angle(e2.z);
        let k3 = Vector3::from(p.k3);
        let alpha3 = -k3.component_mul(&e2) + r_theta_dot;
        let psi = trig.body_rates_to_euler_rates();
        let rpy_dot = psi * s.rates_body;
        let eta2 = rpy_dot - alpha3;
        let alpha3_dot = self.d_alpha3.update(dt, alpha3);
        let k4 = Vector3::from(p.k4);
        let psi_inv = trig.euler_rates_to_body_rates();
        inertia
            * (psi_inv
                * (-k4.component_mul(&eta2) + alpha3_dot
                    - trig.body_rates_to_euler_rates_dot(&rpy_dot) * s.rates_body))
            - inertia * d_hat_a
    }
}

impl Controller for FunnelController {
    fn name(&self) -> &str {
        "funnel"
    }

    /// Never: it flies on the state alone.
    fn reads_ranges(&self) -> bool {
        false
    }

    fn check_start(
        &self,
        _vehicle: &VehicleParams,
        initial: &Measurement,
        reference: &FlatOutput,
    ) -> Result<(), StartRefused> {
        let e = initial.state.position_world - reference.position_world;
        for i in 0..3 {
            self.funnels[i]
                .check_initial_error(AXES[i], e[i])
                .map_err(|err| StartRefused {
                    controller: "funnel".into(),
                    reason: err.to_string(),
                })?;
        }
        Ok(())
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        self.vehicle = vehicle.clone();
        self.position_uio.reset(vehicle, initial);
        self.attitude_uio.reset(vehicle, initial);
        self.d_alpha1.reset();
        self.d_r_theta.reset();
        self.d_alpha3.reset();
        self.first_update = true;
        self.violation_steps = 0;
        self.first_violation = None;
        self.guard_clamps = 0;
        self.out = Outputs::default();
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let dt = input.dt_s;
        let s = &input.measurement.state;
        let r = input.reference;
        // The measured attitude as Euler angles (the attitude error) and their sines and cosines
        // (read off the rotation matrix, no trigonometric call), once, for the position UIO's
        // Φ(Θ) and the attitude loop's Ψ, Ψ⁻¹ and Ψ̇.
        let rotation = s.attitude.to_rotation_matrix();
        let rpy = euler::rpy_from_rotation(&rotation);
        let trig = euler::EulerTrig::from_rotation(&rotation);
        let (d_hat_p, d_hat_a) = self.observe(input, &trig);

        // Position loop: the funnel's virtual velocity α₁, then the acceleration α₂ (26).
        let alpha1 = self.virtual_velocity(input);
        let alpha1_dot = self.d_alpha1.update(dt, alpha1);
        let eta1 = s.velocity_world - alpha1;
        let k2 = Vector3::from(self.params.k2);
        let alpha2 = -k2.component_mul(&eta1) + alpha1_dot - d_hat_p;

        // Thrust and attitude references (inverse of (25)).
        let (thrust_n, r_theta, clamps) = thrust_and_attitude(
            &alpha2,
            r.yaw_rad,
            self.vehicle.mass_kg,
            self.vehicle.gravity_m_s2,
        );
        self.guard_clamps += clamps;
        let torque_body = self.attitude_torque(dt, s, (&rpy, &trig), r_theta, d_hat_a);

        self.out.d_hat_p = d_hat_p;
        self.out.d_hat_a = d_hat_a;
        self.out.thrust_n = thrust_n;
        self.out.torque_body = torque_body;
        self.out.r_theta = r_theta;
        Command::ThrustTorque {
            thrust_n,
            torque_body,
        }
    }

    fn telemetry(&self, out: &mut Telemetry) {
        let o = &self.out;
        use quadsim_core::telemetry_keys as key;
        for i in 0..3 {
            out.push(key::FUNNEL_BOUND_M[i], o.bound_m[i]);
            out.push(key::FUNNEL_VARIABLE[i], o.z[i]);
            out.push(key::FUNNEL_VARIABLE_RATE[i], o.z_dot[i]);
        }
        CommonTelemetry {
            error_m: o.error_m.into(),
            d_hat_p: o.d_hat_p,
            d_hat_a: o.d_hat_a,
            r_theta: o.r_theta,
            thrust_n: o.thrust_n,
            torque_body: o.torque_body,
        }
        .push(out);
        out.push(key::FUNNEL_VIOLATION_STEPS, self.violation_steps as f64);
        out.push(key::GUARD_CLAMPS, self.guard_clamps as f64);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psi_dot_matches_finite_differences() {
        let rpy = Vector3::new(0.4, 0.3, 0.2);
        let rate = Vector3::new(0.5, -0.7, 0.3);
        let h = 1e-6;
        let fd = (euler::body_rates_to_euler_rates(&(rpy + rate * h))
            - euler::body_rates_to_euler_rates(&(rpy - rate * h)))
            / (2.0 * h);
        let exact = euler::EulerTrig::new(&rpy).body_rates_to_euler_rates_dot(&rate);
        assert!((fd - exact).norm() < 1e-8);
    }

    #[test]
    fn yaw_errors_wrap() {
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.1) + 0.1).abs() < 1e-15);
    }

    #[test]
    fn refuses_a_start_outside_the_funnel_naming_the_axis() {
        let c = FunnelController::new(FunnelParams {
            phi0_m: [0.5, 0.6, 0.4],
            phi_inf_m: [0.05, 0.05, 0.05],
            ..FunnelParams::default()
        })
        .unwrap();
        let m = Measurement::new(
            0.0,
            quadsim_core::VehicleState::at_rest(Vector3::new(-2.0, 0.1, 0.1)),
        );
        let r = FlatOutput::stationary(Vector3::zeros(), 0.0);
        let err = c
            .check_start(&VehicleParams::rigid_body(2.0, Matrix3::identity()), &m, &r)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("funnel x") && err.contains("|e(0)| = 2"),
            "{err}"
        );
    }

    #[test]
    fn paper_gains_satisfy_the_conditions_at_the_final_funnel_width() {
        let c = FunnelController::new(FunnelParams::default()).unwrap();
        for cond in c.gain_conditions() {
            assert!(cond.holds(), "{cond:?}");
        }
    }
}
