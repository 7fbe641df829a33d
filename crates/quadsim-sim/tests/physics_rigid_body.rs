//! The rapier backend against closed-form rigid-body motion.

#[path = "../../../tests/common/mod.rs"]
mod common;

use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_control::FnController;
use quadsim_core::{Command, RotorVec, VehicleState};
use quadsim_model::{Drag, VehicleModel};
use quadsim_sim::{BackendKind, Simulation, SimulationBuilder};

/// A run on rapier from rest at `start`, rotors starting at 0.
fn builder(model: Arc<VehicleModel>, start: Vector3<f64>, duration_s: f64) -> SimulationBuilder {
    Simulation::builder(model)
        .initial_state(VehicleState::at_rest(start))
        .duration_s(duration_s)
        .backend(BackendKind::Rapier)
        .rotors_start_at_hover(false)
}

#[test]
fn free_fall_for_one_second_matches_g_t_squared_over_two() {
    let model = Arc::new(common::model("paper_quad.urdf").with_drag(Drag::none()));
    let start = Vector3::new(0.0, 0.0, 100.0);
    let off = FnController::new("off", |_: &_| Command::RotorThrusts(RotorVec::zeros(4)));
    let mut sim = builder(model, start, 1.0).controller(off).build().unwrap();
    let summary = sim.run(&mut quadsim_core::NullSink).unwrap();
    assert_eq!(summary.steps, 1000);
    let fallen = start.z - sim.state().position_world.z;
    let expected = 0.5 * 9.81 * 1.0 * 1.0;
    let error = (fallen - expected).abs();
    println!(
        "fell {fallen:.6} m, expected {expected:.6} m, error {:.3} mm",
        error * 1e3
    );
    assert!(error <= 2e-3, "height error {error} m");
    assert!(sim.state().position_world.xy().norm() < 1e-12);
}

#[test]
fn a_constant_body_torque_spins_the_body_up_at_torque_over_inertia() {
    // Ideal actuators give pure torque with zero collective thrust.
    let model = Arc::new(
        common::model("paper_quad.urdf")
            .with_drag(Drag::none())
            .with_ideal_actuators(),
    );
    for (axis, torque) in [(0usize, 0.05), (1, -0.04), (2, 0.02)] {
        let mut torque_body = Vector3::zeros();
        torque_body[axis] = torque;
        let c = FnController::new("torque", move |_: &_| Command::ThrustTorque {
            thrust_n: 0.0,
            torque_body,
        });
        let start = Vector3::new(0.0, 0.0, 100.0);
        let mut sim = builder(model.clone(), start, 1.0)
            .controller(c)
            .build()
            .unwrap();
        sim.run(&mut quadsim_core::NullSink).unwrap();
        let expected = torque / model.inertia_body()[(axis, axis)] * 1.0;
        let got = sim.state().rates_body[axis];
        let relative = (got - expected).abs() / expected.abs();
        println!(
            "axis {axis}: ω = {got:.6} rad/s, τ/J·t = {expected:.6}, relative error {relative:.2e}"
        );
        assert!(relative <= 1e-3, "axis {axis}: {got} vs {expected}");
    }
}
