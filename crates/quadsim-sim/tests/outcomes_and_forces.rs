//! Typed outcomes, and each force the simulator applies, checked against its closed form.

#[path = "../../../tests/common/mod.rs"]
mod common;

use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_control::FnController;
use quadsim_core::Outcome;
use quadsim_core::disturbance::ConstantWrench;
use quadsim_core::{Command, ControlInput, NullSink, RotorVec, VehicleState, Wrench};
use quadsim_model::{Drag, VehicleModel};
use quadsim_sim::{BackendKind, Bounds, Simulation, SimulationBuilder};

use common::ErrorAfter;

const BACKENDS: [BackendKind; 2] = [BackendKind::Rapier, BackendKind::Model];

/// A run of `model` from rest at height `z_m`, for `duration_s`, flown by `command` (hovering
/// reference at the start).
fn from_rest(
    model: Arc<VehicleModel>,
    z_m: f64,
    duration_s: f64,
    command: impl FnMut(&ControlInput<'_>) -> Command + Send + 'static,
) -> SimulationBuilder {
    Simulation::builder(model)
        .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, z_m)))
        .duration_s(duration_s)
        .controller(FnController::new("test", command))
}

fn hover_thrust() -> Command {
    Command::ThrustTorque {
        thrust_n: 2.0 * 9.81,
        torque_body: Vector3::zeros(),
    }
}

#[test]
fn a_controller_that_returns_nan_ends_the_run_with_non_finite_and_a_finished_log() {
    for backend in BACKENDS {
        let mut sim = from_rest(common::paper_quad(), 1.0, 5.0, |i: &ControlInput<'_>| {
            if i.measurement.time_s < 1.0 {
                hover_thrust()
            } else {
                Command::ThrustTorque {
                    thrust_n: f64::NAN,
                    torque_body: Vector3::zeros(),
                }
            }
        })
        .backend(backend)
        .build()
        .unwrap();
        let mut sink = ErrorAfter::new(0.0);
        let summary = sim.run(&mut sink).unwrap();
        match summary.outcome {
            Outcome::NonFinite { time_s, what } => {
                assert!((time_s - 1.0).abs() < 1e-9, "{time_s}");
                assert_eq!(what, "controller command");
            }
            other => panic!("{backend}: {other:?}"),
        }
        assert!(sink.finished, "the sink is finished whatever the outcome");
        assert_eq!(
            sink.records, 1000,
            "every step flown is recorded, t = 0 to 0.999 s"
        );
        assert!(sink.last_state.unwrap().is_finite());
    }
}

#[test]
fn leaving_the_bounds_ends_the_run_with_fly_away() {
    for backend in BACKENDS {
        let full = RotorVec::splat(4, 12.0);
        let mut sim = from_rest(common::paper_quad(), 1.0, 20.0, move |_: &_| {
            Command::RotorThrusts(full)
        })
        .backend(backend)
        .bounds(Some(Bounds {
            min_world: Vector3::new(-5.0, -5.0, 0.0),
            max_world: Vector3::new(5.0, 5.0, 5.0),
        }))
        .build()
        .unwrap();
        let summary = sim.run(&mut NullSink).unwrap();
        match summary.outcome {
            Outcome::FlyAway {
                time_s,
                position_world,
            } => {
                // Net acceleration (48 N − m g)/m = 14.19 m/s² (minus a little drag): 4 m in ≈ 0.75 s.
                assert!(time_s > 0.7 && time_s < 0.8, "{backend}: {time_s}");
                assert!(position_world[2] > 5.0);
            }
            other => panic!("{backend}: {other:?}"),
        }
    }
}

#[test]
fn a_constant_disturbance_force_accelerates_the_vehicle_by_force_over_mass() {
    let model = Arc::new(common::model("paper_quad.urdf").with_drag(Drag::none()));
    for backend in BACKENDS {
        let push = ConstantWrench {
            wrench: Wrench {
                force_world: Vector3::new(1.0, -0.5, 0.0),
                torque_body: Vector3::zeros(),
            },
        };
        let mut sim = from_rest(model.clone(), 10.0, 1.0, |_: &_| hover_thrust())
            .backend(backend)
            .disturbance(push)
            .build()
            .unwrap();
        sim.run(&mut NullSink).unwrap();
        let v = sim.state().velocity_world;
        assert!(
            (v.x - 0.5).abs() < 1e-9 && (v.y + 0.25).abs() < 1e-9 && v.z.abs() < 1e-9,
            "{backend}: {v}"
        );
    }
}

#[test]
fn drag_acts_on_airspeed_so_wind_pushes_a_hovering_vehicle_downwind() {
    for backend in BACKENDS {
        let mut sim = from_rest(common::paper_quad(), 10.0, 0.01, |_: &_| hover_thrust())
            .backend(backend)
            .wind_world(Vector3::new(5.0, 0.0, 0.0))
            .build()
            .unwrap();
        sim.run(&mut NullSink).unwrap();
        // k_p = 0.01 1/s: acceleration 0.05 m/s² towards +x at the start.
        let ax = sim.state().velocity_world.x / 0.01;
        assert!((ax - 0.05).abs() < 1e-3, "{backend}: {ax}");
    }
}

#[test]
fn motor_lag_follows_a_first_order_step_response() {
    let model = common::model("paper_quad.urdf");
    let rotors = model
        .rotors()
        .iter()
        .map(|r| quadsim_model::Rotor {
            time_constant_s: 0.05,
            ..r.clone()
        })
        .collect();
    let model = model.with_rotors(rotors).unwrap();
    let step = RotorVec::splat(4, 6.0);
    let mut sim = from_rest(Arc::new(model), 10.0, 0.05, move |_: &_| {
        Command::RotorThrusts(step)
    })
    .rotors_start_at_hover(false)
    .build()
    .unwrap();
    sim.run(&mut NullSink).unwrap();
    // After one time constant: 1 − e⁻¹ of the step.
    let expected = 6.0 * (1.0 - (-1.0f64).exp());
    let got = sim.applied().rotor_thrusts_n[0];
    assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
}

#[test]
fn rotor_commands_outside_the_limits_are_clamped() {
    let wild = RotorVec::from_slice(&[-3.0, 20.0, 5.0, 12.5]);
    let mut sim = from_rest(common::paper_quad(), 10.0, 0.01, move |_: &_| {
        Command::RotorThrusts(wild)
    })
    .backend(BackendKind::Model)
    .build()
    .unwrap();
    let summary = sim.run(&mut NullSink).unwrap();
    assert_eq!(
        sim.applied().rotor_thrusts_n.as_slice(),
        &[0.0, 12.0, 5.0, 12.0]
    );
    assert_eq!(summary.saturated_steps, 10);
}

/// `hover.toml` with `[wind]` amended by `wind` (TOML lines), flown on `backend`: its largest
/// position error after the first 6 s (the start's transient) and its final state.
fn hover_in(wind: &str, backend: BackendKind) -> (f64, VehicleState) {
    let text = std::fs::read_to_string(common::repo().join("worlds/hover.toml"))
        .unwrap()
        .replace(
            "../models/",
            &format!("{}/models/", common::repo().display()),
        )
        .replace("[bounds]", &format!("[wind]\n{wind}\n\n[bounds]"));
    let scenario = quadsim_world::Scenario::parse(&text, std::path::Path::new("hover_wind.toml"))
        .unwrap_or_else(|e| panic!("{wind}: {e}"));
    let mut s = scenario;
    s.set_backend(backend);
    let mut sim = s.simulation().unwrap();
    let mut worst: f64 = 0.0;
    while sim.step() == quadsim_sim::StepStatus::Running {
        if sim.time_s() > 6.0 {
            let e = sim.state().position_world - Vector3::new(0.0, 0.0, 1.0);
            worst = worst.max(e.norm());
        }
    }
    (worst, *sim.state())
}

#[test]
fn dryden_turbulence_shakes_a_hover_by_its_severity_and_its_seed() {
    for backend in BACKENDS {
        let (calm, _) = hover_in("", backend);
        let (light, a) = hover_in("turbulence = \"light\"\nturbulence_seed = 4", backend);
        let (_, again) = hover_in("turbulence = \"light\"\nturbulence_seed = 4", backend);
        let (_, other) = hover_in("turbulence = \"light\"\nturbulence_seed = 5", backend);
        let (severe, _) = hover_in("turbulence = \"severe\"\nturbulence_seed = 4", backend);
        println!(
            "{backend}: worst error after 6 s: calm {calm:.2e}, light {light:.2e}, severe {severe:.2e} m"
        );
        assert!(
            light > 10.0 * calm.max(1e-6),
            "{backend}: {light} against {calm}"
        );
        assert!(
            severe > 2.0 * light,
            "{backend}: severe {severe}, light {light}"
        );
        assert_eq!(a, again, "{backend}: the same seed flies the same");
        assert_ne!(a, other, "{backend}: another seed, other gusts");
    }
    // A level the model does not have is refused with the allowed ones.
    let text = std::fs::read_to_string(common::repo().join("worlds/hover.toml"))
        .unwrap()
        .replace("[bounds]", "[wind]\nturbulence = \"stormy\"\n\n[bounds]");
    let e = quadsim_world::Scenario::parse(&text, std::path::Path::new("stormy.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("stormy") && e.contains("moderate"), "{e}");
}
