//! The funnel controller's command, checked against the paper's control law (23)–(31) evaluated
//! here independently (written out from `docs/paper-spec.md`, with Ψ, Ψ⁻¹ and Ψ̇ by hand), over
//! four control updates of a moving, rotating vehicle: the dirty derivatives α̇₁, ṙ_Θ, α̇₃ are
//! fed the independently computed signals, and D̂_p, D̂_a are the UIOs' estimates the
//! controller reports.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use quadsim_control::{DirtyDerivative, FunnelController, FunnelParams, funnel_variable};
use quadsim_core::telemetry_keys as key;
use quadsim_core::{
    AppliedInput, Command, ControlInput, Controller, FlatOutput, Measurement, RangeVec, Telemetry,
    VehicleParams, VehicleState,
};

const DT_S: f64 = 1e-3;

fn vehicle() -> VehicleParams {
    VehicleParams::rigid_body(2.0, Matrix3::from_diagonal(&Vector3::new(0.04, 0.05, 0.08)))
}

/// Θ̇ = Ψ(Θ) ω.
fn psi(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let (sp, cp) = rpy.x.sin_cos();
    let (st, ct) = rpy.y.sin_cos();
    let tt = st / ct;
    Matrix3::new(1.0, sp * tt, cp * tt, 0.0, cp, -sp, 0.0, sp / ct, cp / ct)
}

/// dΨ/dt along Θ̇, by central differences.
fn psi_dot(rpy: &Vector3<f64>, rpy_dot: &Vector3<f64>) -> Matrix3<f64> {
    let h = 1e-6;
    (psi(&(rpy + rpy_dot * h)) - psi(&(rpy - rpy_dot * h))) / (2.0 * h)
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// The vehicle at update k: off the reference, moving, tilted and turning.
fn state(k: usize) -> VehicleState {
    let t = k as f64 * DT_S;
    VehicleState {
        position_world: Vector3::new(1.0 + 0.5 * t, -0.8 + 0.2 * t, 0.4 - 0.3 * t),
        velocity_world: Vector3::new(0.5, 0.2, -0.3),
        attitude: UnitQuaternion::from_euler_angles(0.1 + t, -0.2 + 0.5 * t, 0.3 - 2.0 * t),
        rates_body: Vector3::new(0.4, -0.3, 0.6),
    }
}

fn reference(k: usize) -> FlatOutput {
    let t = k as f64 * DT_S;
    FlatOutput {
        position_world: Vector3::new(0.2 * t, 0.1, 0.0),
        velocity_world: Vector3::new(0.2, 0.0, 0.0),
        acceleration_world: Vector3::zeros(),
        jerk_world: Vector3::zeros(),
        yaw_rad: 0.5,
        yaw_rate_rad_s: 0.0,
    }
}

/// The funnel of axis `i` of `p`.
fn boundary(p: &FunnelParams, i: usize) -> quadsim_control::FunnelBoundary {
    quadsim_control::FunnelBoundary::new(
        ['x', 'y', 'z'][i],
        p.phi0_m[i],
        p.phi_inf_m[i],
        p.appointed_time_s[i],
        p.epsilon[i],
    )
    .unwrap()
}

/// The law's own differentiators, fed the independently computed signals.
struct Derivatives {
    alpha1: DirtyDerivative,
    r_theta: DirtyDerivative,
    alpha3: DirtyDerivative,
}

/// The command of (23)–(31) at update k.
fn expected(
    p: &FunnelParams,
    k: usize,
    d: &mut Derivatives,
    d_hat_p: Vector3<f64>,
    d_hat_a: Vector3<f64>,
) -> (f64, Vector3<f64>) {
    let v = vehicle();
    let (s, r) = (state(k), reference(k));
    let t = k as f64 * DT_S;
    let e = s.position_world - r.position_world;
    let mut alpha1 = Vector3::zeros();
    for i in 0..3 {
        let funnel = boundary(p, i);
        let (b, b_dot) = (funnel.value(t), funnel.derivative(t));
        let fv = funnel_variable(e[i], b, b_dot, p.clamp_delta);
        // (23): α₁ = −k₁ γ⁻¹ z + ṙ − ζ, with z = e/√(B² − e²), γ = B²/(B² − e²)^{3/2}, ζ = −e Ḃ/B.
        let z = e[i] / (b * b - e[i] * e[i]).sqrt();
        let gamma = b * b / (b * b - e[i] * e[i]).powf(1.5);
        let zeta = -e[i] * b_dot / b;
        assert!((fv.z - z).abs() < 1e-12 && (fv.gamma - gamma).abs() < 1e-9);
        alpha1[i] = -p.k1[i] * z / gamma + r.velocity_world[i] - zeta;
    }
    let alpha1_dot = d.alpha1.update(DT_S, alpha1);
    let eta1 = s.velocity_world - alpha1;
    let alpha2 = -Vector3::from(p.k2).component_mul(&eta1) + alpha1_dot - d_hat_p;
    // The inverse of (25).
    let a = alpha2 + Vector3::new(0.0, 0.0, v.gravity_m_s2);
    let thrust_n = v.mass_kg * a.norm();
    let (sy, cy) = r.yaw_rad.sin_cos();
    let r_theta = Vector3::new(
        ((a.x * sy - a.y * cy) / a.norm()).asin(),
        ((a.x * cy + a.y * sy) / a.z).atan(),
        r.yaw_rad,
    );
    let r_theta_dot = d.r_theta.update(DT_S, r_theta);
    let (roll, pitch, yaw) = s.attitude.euler_angles();
    let rpy = Vector3::new(roll, pitch, yaw);
    let mut e2 = rpy - r_theta;
    e2.z = wrap(e2.z);
    let alpha3 = -Vector3::from(p.k3).component_mul(&e2) + r_theta_dot;
    let rpy_dot = psi(&rpy) * s.rates_body;
    let eta2 = rpy_dot - alpha3;
    let alpha3_dot = d.alpha3.update(DT_S, alpha3);
    let j = v.inertia_body;
    let psi_inv = psi(&rpy).try_inverse().unwrap();
    let torque = j
        * (psi_inv
            * (-Vector3::from(p.k4).component_mul(&eta2) + alpha3_dot
                - psi_dot(&rpy, &rpy_dot) * s.rates_body))
        - j * d_hat_a;
    (thrust_n, torque)
}

fn telemetry3(t: &Telemetry, names: [&str; 3]) -> Vector3<f64> {
    Vector3::new(
        t.get(names[0]).unwrap(),
        t.get(names[1]).unwrap(),
        t.get(names[2]).unwrap(),
    )
}

#[test]
fn the_command_is_the_papers_law_over_several_updates() {
    let p = FunnelParams::default();
    let mut c = FunnelController::new(p).unwrap();
    let first = Measurement::new(0.0, state(0));
    c.reset(&vehicle(), &first);
    let mut d = Derivatives {
        alpha1: DirtyDerivative::new(p.differentiator_tau_s),
        r_theta: DirtyDerivative::new(p.differentiator_tau_s),
        alpha3: DirtyDerivative::new(p.differentiator_tau_s),
    };
    let mut applied = AppliedInput::zero(4);
    applied.thrust_n = 19.6;
    applied.torque_body = Vector3::new(0.01, -0.02, 0.005);
    for k in 0..4 {
        let m = Measurement {
            time_s: k as f64 * DT_S,
            state: state(k),
            ranges_m: RangeVec::zeros(0),
        };
        let r = reference(k);
        let command = c.update(&ControlInput {
            dt_s: DT_S,
            measurement: &m,
            reference: &r,
            applied: &applied,
        });
        let mut t = Telemetry::new();
        c.telemetry(&mut t);
        let d_hat_p = telemetry3(&t, key::POSITION_DISTURBANCE_ESTIMATE);
        let d_hat_a = telemetry3(&t, key::ATTITUDE_DISTURBANCE_ESTIMATE);
        if k == 0 {
            assert_eq!((d_hat_p, d_hat_a), (Vector3::zeros(), Vector3::zeros()));
        } else {
            assert!(d_hat_p.norm() > 0.0 && d_hat_a.norm() > 0.0, "the UIOs run");
        }
        let (thrust_n, torque) = expected(&p, k, &mut d, d_hat_p, d_hat_a);
        let Command::ThrustTorque {
            thrust_n: got_thrust,
            torque_body: got_torque,
        } = command
        else {
            panic!("{command:?}");
        };
        assert!(
            (got_thrust - thrust_n).abs() < 1e-9 * thrust_n.abs().max(1.0),
            "update {k}: thrust {got_thrust} vs {thrust_n}"
        );
        assert!(
            (got_torque - torque).norm() < 1e-6 * torque.norm().max(1.0),
            "update {k}: torque {got_torque:?} vs {torque:?}"
        );
        // The reported error, funnel and ż = γ(ė + ζ) are those of the law.
        let e = state(k).position_world - r.position_world;
        assert_eq!(telemetry3(&t, key::POSITION_ERROR_M), e);
        let e_dot = state(k).velocity_world - r.velocity_world;
        let z_dot = telemetry3(&t, key::FUNNEL_VARIABLE_RATE);
        let bound = telemetry3(&t, key::FUNNEL_BOUND_M);
        for i in 0..3 {
            let funnel = boundary(&p, i);
            let tk = k as f64 * DT_S;
            assert_eq!(bound[i], funnel.value(tk));
            let fv = funnel_variable(e[i], funnel.value(tk), funnel.derivative(tk), p.clamp_delta);
            assert!((z_dot[i] - fv.gamma * (e_dot[i] + fv.zeta)).abs() < 1e-12);
        }
        assert_eq!(t.get(key::FUNNEL_VIOLATION_STEPS), Some(0.0));
    }
}

#[test]
fn a_start_outside_the_funnel_is_refused_and_a_violation_is_counted_with_time_and_axis() {
    let p = FunnelParams::default();
    let mut c = FunnelController::new(p).unwrap();
    let v = vehicle();
    // |e_y(0)| = 7 m ≥ ϕ_0,y = 6 m.
    let outside = Measurement::new(0.0, VehicleState::at_rest(Vector3::new(0.0, 7.0, 0.0)));
    let r = FlatOutput::stationary(Vector3::zeros(), 0.0);
    let refused = c.check_start(&v, &outside, &r).unwrap_err();
    assert!(refused.reason.contains('y'), "{refused}");
    let inside = Measurement::new(0.0, VehicleState::at_rest(Vector3::new(0.0, 5.9, 0.0)));
    assert!(c.check_start(&v, &inside, &r).is_ok());

    // Inside at t = 0, but 1 m off in z at t = 3 s, where B_z = ϕ_∞ = 0.5 m.
    c.reset(&v, &inside);
    let applied = AppliedInput::zero(4);
    let mut update = |t: f64, p: Vector3<f64>| {
        let m = Measurement::new(t, VehicleState::at_rest(p));
        c.update(&ControlInput {
            dt_s: DT_S,
            measurement: &m,
            reference: &r,
            applied: &applied,
        });
    };
    update(0.0, Vector3::new(0.0, 1.0, 0.0));
    update(3.0, Vector3::new(0.0, 0.0, 1.0));
    update(3.001, Vector3::new(0.0, 0.0, 1.0));
    update(3.002, Vector3::new(0.0, 0.0, 0.1));
    assert_eq!(c.violation_steps(), 2);
    let first = c.first_violation().unwrap();
    assert_eq!((first.time_s, first.axis), (3.0, 'z'));
    assert_eq!((first.error_m, first.bound_m), (1.0, 0.5));
    // reset forgets it.
    c.reset(&v, &inside);
    assert_eq!(c.violation_steps(), 0);
    assert!(c.first_violation().is_none());
    assert_eq!(c.name(), "funnel");
}
