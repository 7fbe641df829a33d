//! rapier and the paper's model (1) with RK4, fed the same open-loop input, end in the same place.

#[path = "../../../tests/common/mod.rs"]
mod common;

use nalgebra::Vector3;
use quadsim_control::FnController;
use quadsim_core::{Command, NullSink, VehicleState};
use quadsim_sim::{BackendKind, Simulation};

/// 5 s of thrust within ±10 % of hover and small torques (rates stay below 0.1 rad/s).
fn input(t: f64) -> Command {
    let hover = 2.0 * 9.81;
    Command::ThrustTorque {
        thrust_n: hover * (1.0 + 0.1 * (2.0 * std::f64::consts::PI * 0.4 * t).sin()),
        torque_body: Vector3::new(
            0.004 * (1.3 * t).sin(),
            -0.003 * (0.9 * t).sin(),
            0.002 * (0.7 * t).cos(),
        ),
    }
}

fn fly(backend: BackendKind, gyroscopic: bool) -> VehicleState {
    let model = common::paper_quad();
    let start = Vector3::new(0.0, 0.0, 5.0);
    let c = FnController::new("open_loop", |i: &quadsim_core::ControlInput<'_>| {
        input(i.measurement.time_s)
    });
    let mut sim = Simulation::builder(model)
        .initial_state(VehicleState::at_rest(start))
        .duration_s(5.0)
        .backend(backend)
        .model_gyroscopic(gyroscopic)
        .controller(c)
        .build()
        .unwrap();
    let summary = sim.run(&mut NullSink).unwrap();
    assert_eq!(summary.outcome.kind(), "completed");
    *sim.state()
}

fn compare(gyroscopic: bool) -> (f64, f64, f64) {
    let a = fly(BackendKind::Rapier, false);
    let b = fly(BackendKind::Model, gyroscopic);
    let dp = (a.position_world - b.position_world).norm();
    let dq = a.attitude.angle_to(&b.attitude);
    let max_rate = a.rates_body.amax();
    (dp, dq, max_rate)
}

/// Model (1) omits the gyroscopic torque `ω × Jω`; rapier integrates it. Even at rates below
/// 0.03 rad/s it moves the paper vehicle (J_z = 2 J_x) by about 3 cm over 5 s, so the cross-check
/// adds the term to the ODE (`model_gyroscopic = true`).
#[test]
fn rapier_and_model_with_gyroscopic_term_agree_over_five_seconds_of_open_loop_input() {
    let (dp, dq, rate) = compare(true);
    println!(
        "model (1) + gyroscopic term vs rapier: |Δp| = {:.3} mm, ΔR = {:.4} mrad (final rates ≤ {rate:.3} rad/s)",
        dp * 1e3,
        dq * 1e3
    );
    assert!(rate < 0.1, "the input must keep rates small, got {rate}");
    assert!(dp <= 5e-3, "position differs by {dp} m");
    assert!(dq <= 1e-3, "attitude differs by {dq} rad");
}

#[test]
fn without_the_gyroscopic_term_the_model_drifts_from_rapier() {
    let (dp_without, dq_without, _) = compare(false);
    let (dp_with, dq_with, _) = compare(true);
    println!(
        "without gyroscopic term: |Δp| = {:.3} mm, ΔR = {:.4} mrad (with: {:.3} mm, {:.4} mrad)",
        dp_without * 1e3,
        dq_without * 1e3,
        dp_with * 1e3,
        dq_with * 1e3
    );
    assert!(dq_without > 10.0 * dq_with && dp_without > 10.0 * dp_with);
}
