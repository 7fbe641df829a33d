use nalgebra::{Matrix3, Vector3};
use quadsim_core::{
    Command, ControlInput, Controller, Measurement, Observer, Telemetry, VehicleParams, euler,
};
use serde::{Deserialize, Serialize};

use crate::DirtyDerivative;
use crate::attitude_reference::{CommonTelemetry, psi_dot, thrust_and_attitude, wrap_angle};
use crate::observer::levant::{Levant3, signed_power};
use crate::observer::{SlidingModeObserver, SmoGains};
use quadsim_core::OutOfRange;

/// Which sliding surface the [`SlidingModeController`] uses, per axis, on an error `e` and its
/// rate `ė`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SmcSurface {
    /// The nonsingular terminal surface `s = e + k |ė|^a sign(ė)` (the spec's §8 default).
    #[default]
    NonsingularTerminal,
    /// As printed in the paper: `s = ė + k |e|^a sign(e)` (it cannot converge in about 2 s).
    Printed,
}

/// Parameters of the [`SlidingModeController`]: the paper's Case 2 gains (spec §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmcParams {
    /// `k_s1`: surface weight, position.
    pub ks1: [f64; 3],
    /// `k_s2`: reaching gain on `|s₁|^{1/3}`, position.
    pub ks2: [f64; 3],
    /// `k_s3`: integral (super-twisting) gain, position.
    pub ks3: [f64; 3],
    /// `k_s4`: surface weight, attitude.
    pub ks4: [f64; 3],
    /// `k_s5`: reaching gain, attitude.
    pub ks5: [f64; 3],
    /// `k_s6`: integral gain, attitude.
    pub ks6: [f64; 3],
    /// The surfaces' exponent `a` (the print reads 3/2).
    pub exponent: f64,
    /// Which surface.
    pub surface: SmcSurface,
    /// The position-level sliding-mode observer.
    pub observer_position: SmoGains,
    /// The attitude-level sliding-mode observer (same structure on `Θ`).
    pub observer_attitude: SmoGains,
    /// Time constant of the dirty derivatives for `ṙ_Θ` and `r̈_Θ`, s.
    pub differentiator_tau_s: f64,
}

impl Default for SmcParams {
    fn default() -> Self {
        Self {
            ks1: [0.45, 0.45, 0.5],
            ks2: [3.0, 3.0, 3.0],
            ks3: [1.0, 1.1, 1.1],
            ks4: [7.0, 7.0, 4.0],
            ks5: [10.0, 10.0, 10.0],
            ks6: [0.3, 0.3, 0.7],
            exponent: 1.5,
            surface: SmcSurface::NonsingularTerminal,
            observer_position: SmoGains::default(),
            observer_attitude: SmoGains::default(),
            differentiator_tau_s: 0.01,
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Outputs {
    error_m: Vector3<f64>,
    s1: Vector3<f64>,
    s2: Vector3<f64>,
    d_hat_p: Vector3<f64>,
    d_hat_a: Vector3<f64>,
    r_theta: Vector3<f64>,
    thrust_n: f64,
    torque_body: Vector3<f64>,
}

/// The paper's Case 2 comparator (ref. \[43\]): a continuous terminal sliding-mode controller with
/// sliding-mode disturbance observers, per axis (spec §6, with the §8 surface):
///
/// ```text
/// s₁ = e_p + k_s1 |e_v|^a sign(e_v)
/// v̄ = v_s − k_s2 |s₁|^{1/3} sign(s₁),   v̇_s = −k_s3 sign(s₁)
/// u_v = v̄ + r̈ − D̂_p                      → u_T and r_Θ as for the funnel controller
/// s₂ = e_Θ + k_s4 |ė_Θ|^a sign(ė_Θ)
/// ω̄ = ω_s − k_s5 |s₂|^{1/3} sign(s₂),   ω̇_s = −k_s6 sign(s₂)
/// u_ω = J Ψ⁻¹ (ω̄ + r̈_Θ − Ψ̇ω − d̂_Θ)
/// ```
/// `D̂_p` comes from the position-level [`SlidingModeObserver`]; `d̂_Θ` (the disturbance of `Θ̈`,
/// `Ψ D_a`) from the same observer structure on `Θ` with known part `Ψ̇ω + Ψ J⁻¹ u_ω`.
/// `ṙ_Θ` and `r̈_Θ` by cascaded dirty derivatives. The integral states use forward Euler.
#[derive(Debug, Clone)]
pub struct SlidingModeController {
    params: SmcParams,
    vehicle: VehicleParams,
    position_smo: SlidingModeObserver,
    attitude_smo: Levant3,
    v_s: Vector3<f64>,
    w_s: Vector3<f64>,
    d_r_theta: DirtyDerivative,
    d_r_theta_dot: DirtyDerivative,
    first_update: bool,
    guard_clamps: u64,
    out: Outputs,
}

impl SmcParams {
    /// Checks every gain against its allowed range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        for (name, gains) in [
            ("ks1", self.ks1),
            ("ks2", self.ks2),
            ("ks3", self.ks3),
            ("ks4", self.ks4),
            ("ks5", self.ks5),
            ("ks6", self.ks6),
            ("observer_position.lambda", self.observer_position.lambda),
            ("observer_attitude.lambda", self.observer_attitude.lambda),
        ] {
            if !gains.iter().all(|g| g.is_finite() && *g > 0.0) {
                return Err(OutOfRange::new(
                    name,
                    format!("{gains:?}"),
                    "finite numbers > 0",
                ));
            }
        }
        if !(self.exponent > 1.0 && self.exponent < 2.0) {
            return Err(OutOfRange::new(
                "exponent",
                self.exponent,
                "(1, 2) (a nonsingular terminal surface)",
            ));
        }
        OutOfRange::positive("differentiator_tau_s", self.differentiator_tau_s)
    }
}

impl Default for SlidingModeController {
    /// The controller with [`SmcParams::default`].
    fn default() -> Self {
        Self::new(SmcParams::default()).expect("the default gains are in range")
    }
}

impl SlidingModeController {
    /// A controller with `params`, refused unless every gain is finite and > 0 and the
    /// exponent is in (1, 2).
    pub fn new(params: SmcParams) -> Result<Self, OutOfRange> {
        params.validate()?;
        Ok(Self {
            params,
            vehicle: VehicleParams::rigid_body(1.0, Matrix3::identity()),
            position_smo: SlidingModeObserver::new(params.observer_position),
            attitude_smo: Levant3::new(params.observer_attitude.lambda),
            v_s: Vector3::zeros(),
            w_s: Vector3::zeros(),
            d_r_theta: DirtyDerivative::new(params.differentiator_tau_s),
            d_r_theta_dot: DirtyDerivative::new(params.differentiator_tau_s),
            first_update: true,
            guard_clamps: 0,
            out: Outputs::default(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SmcParams {
        &self.params
    }

    fn surface(&self, k: f64, e: f64, e_dot: f64) -> f64 {
        match self.params.surface {
            SmcSurface::NonsingularTerminal => e + k * signed_power(e_dot, self.params.exponent),
            SmcSurface::Printed => e_dot + k * signed_power(e, self.params.exponent),
        }
    }
}

impl Controller for SlidingModeController {
    fn name(&self) -> &str {
        "smc"
    }

    /// Never: it flies on the state alone.
    fn reads_ranges(&self) -> bool {
        false
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        self.vehicle = vehicle.clone();
        self.position_smo.reset(vehicle, initial);
        let rpy = initial.state.euler_rpy();
        let rpy_dot = euler::body_rates_to_euler_rates(&rpy) * initial.state.rates_body;
        self.attitude_smo.reset(rpy, rpy_dot);
        self.v_s = Vector3::zeros();
        self.w_s = Vector3::zeros();
        self.d_r_theta.reset();
        self.d_r_theta_dot.reset();
        self.first_update = true;
        self.guard_clamps = 0;
        self.out = Outputs::default();
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let p = self.params;
        let dt = input.dt_s;
        let m = input.measurement;
        let s = &m.state;
        let r = input.reference;
        let mass = self.vehicle.mass_kg;
        let g = self.vehicle.gravity_m_s2;
        let inertia = self.vehicle.inertia_body;
        let inertia_inv = inertia.try_inverse().unwrap_or_else(Matrix3::identity);
        let rpy = s.euler_rpy();
        let psi = euler::body_rates_to_euler_rates(&rpy);
        let rpy_dot = psi * s.rates_body;
        let psi_dot_omega = psi_dot(&rpy, &rpy_dot) * s.rates_body;

        // Observers (the first update has no period behind it).
        let (d_hat_p, d_hat_theta) = if self.first_update {
            (Vector3::zeros(), Vector3::zeros())
        } else {
            let known = psi_dot_omega + psi * (inertia_inv * input.applied.torque_body);
            let mut error = rpy - self.attitude_smo.x_hat;
            error.z = wrap_angle(error.z);
            (
                self.position_smo.update(dt, m, input.applied),
                self.attitude_smo.update(dt, error, known),
            )
        };
        let first = self.first_update;
        self.first_update = false;

        // Position loop.
        let e_p = s.position_world - r.position_world;
        let e_v = s.velocity_world - r.velocity_world;
        let mut v_bar = Vector3::zeros();
        for i in 0..3 {
            let s1 = self.surface(p.ks1[i], e_p[i], e_v[i]);
            if !first {
                self.v_s[i] -= dt * p.ks3[i] * signed_power(s1, 0.0);
            }
            v_bar[i] = self.v_s[i] - p.ks2[i] * signed_power(s1, 1.0 / 3.0);
            self.out.s1[i] = s1;
        }
        let u_v = v_bar + r.acceleration_world - d_hat_p;
        let (thrust_n, r_theta, clamps) = thrust_and_attitude(&u_v, r.yaw_rad, mass, g);
        self.guard_clamps += clamps;
        let r_theta_dot = self.d_r_theta.update(dt, r_theta);
        let r_theta_ddot = self.d_r_theta_dot.update(dt, r_theta_dot);

        // Attitude loop.
        let mut e_theta = rpy - r_theta;
        e_theta.z = wrap_angle(e_theta.z);
        let e_theta_dot = rpy_dot - r_theta_dot;
        let mut w_bar = Vector3::zeros();
        for i in 0..3 {
            let s2 = self.surface(p.ks4[i], e_theta[i], e_theta_dot[i]);
            if !first {
                self.w_s[i] -= dt * p.ks6[i] * signed_power(s2, 0.0);
            }
            w_bar[i] = self.w_s[i] - p.ks5[i] * signed_power(s2, 1.0 / 3.0);
            self.out.s2[i] = s2;
        }
        let psi_inv = euler::euler_rates_to_body_rates(&rpy);
        let torque_body =
            inertia * (psi_inv * (w_bar + r_theta_ddot - psi_dot_omega - d_hat_theta));

        self.out.error_m = e_p;
        self.out.d_hat_p = d_hat_p;
        self.out.d_hat_a = psi_inv * d_hat_theta;
        self.out.r_theta = r_theta;
        self.out.thrust_n = thrust_n;
        self.out.torque_body = torque_body;
        Command::ThrustTorque {
            thrust_n,
            torque_body,
        }
    }

    fn telemetry(&self, out: &mut Telemetry) {
        let o = &self.out;
        CommonTelemetry {
            error_m: o.error_m,
            d_hat_p: o.d_hat_p,
            d_hat_a: o.d_hat_a,
            r_theta: o.r_theta,
            thrust_n: o.thrust_n,
            torque_body: o.torque_body,
        }
        .push(out);
        const S1: [&str; 3] = ["s1_x", "s1_y", "s1_z"];
        const S2: [&str; 3] = ["s2_phi", "s2_theta", "s2_psi"];
        for i in 0..3 {
            out.push(S1[i], o.s1[i]);
            out.push(S2[i], o.s2[i]);
        }
        out.push(
            quadsim_core::telemetry_keys::GUARD_CLAMPS,
            self.guard_clamps as f64,
        );
    }
}
