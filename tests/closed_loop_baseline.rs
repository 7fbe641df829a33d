//! The geometric baseline closes the loop on both backends and on every shipped vehicle.

mod common;

use std::sync::Arc;

use nalgebra::Vector3;
use quadsim::control::GeometricController;
use quadsim::core::{VehicleState, euler};
use quadsim::model::VehicleModel;
use quadsim::sim::{BackendKind, Simulation};
use quadsim::trajectory::{Hover, PaperReference};

use common::ErrorAfter;

fn hover_from_rest(model: Arc<VehicleModel>, backend: BackendKind) -> (ErrorAfter, String) {
    let target = Vector3::new(0.0, 0.0, 1.0);
    let mut sim = Simulation::builder(model)
        .initial_state(VehicleState::at_rest(Vector3::new(0.3, -0.2, 0.7)))
        .duration_s(10.0)
        .backend(backend)
        .controller(GeometricController::default())
        .trajectory(Hover {
            position_world: target,
            yaw_rad: 0.0,
        })
        .build()
        .unwrap();
    let mut sink = ErrorAfter::new(5.0);
    let summary = sim.run(&mut sink).unwrap();
    (sink, summary.outcome.kind().to_string())
}

#[test]
fn hovers_at_one_metre_within_a_centimetre_after_five_seconds_on_both_backends() {
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let (sink, outcome) = hover_from_rest(common::paper_quad(), backend);
        println!(
            "{backend}: max error after 5 s = {:.2e} m",
            sink.max_error_m
        );
        assert_eq!(outcome, "completed");
        assert!(sink.finished);
        assert_eq!(sink.records, 10_001, "initial state + 10 000 steps");
        assert!(
            sink.max_error_m <= 0.01,
            "{backend}: {} m",
            sink.max_error_m
        );
    }
}

#[test]
fn gym_pybullet_drones_vehicles_hover_within_a_centimetre_on_rapier() {
    for file in ["cf2x.urdf", "cf2p.urdf", "racer.urdf"] {
        let model = Arc::new(common::model(&format!("gym-pybullet-drones/{file}")));
        let (sink, outcome) = hover_from_rest(model, BackendKind::Rapier);
        println!("{file}: max error after 5 s = {:.2e} m", sink.max_error_m);
        assert_eq!(outcome, "completed", "{file}");
        assert!(sink.max_error_m <= 0.01, "{file}: {} m", sink.max_error_m);
    }
}

fn paper_reference(backend: BackendKind, ideal: bool) -> f64 {
    let model = common::model("paper_quad.urdf");
    let model = Arc::new(if ideal {
        model.with_ideal_actuators()
    } else {
        model
    });
    let initial = VehicleState {
        position_world: Vector3::new(-2.0, 3.0, 1.0),
        velocity_world: Vector3::zeros(),
        attitude: euler::quaternion_from_rpy(&Vector3::new(0.4, 0.3, 0.2)),
        rates_body: Vector3::zeros(),
    };
    let mut sim = Simulation::builder(model)
        .initial_state(initial)
        .duration_s(40.0)
        .backend(backend)
        .controller(GeometricController::default())
        .trajectory(PaperReference::printed())
        .build()
        .unwrap();
    let mut sink = ErrorAfter::new(12.0);
    let summary = sim.run(&mut sink).unwrap();
    assert_eq!(summary.outcome.kind(), "completed");
    sink.max_error_m
}

#[test]
fn follows_the_papers_reference_within_ten_centimetres_after_twelve_seconds() {
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        for ideal in [true, false] {
            let e = paper_reference(backend, ideal);
            let actuators = if ideal { "ideal" } else { "limited" };
            println!("{backend}, {actuators} actuators: max error after 12 s = {e:.4} m");
            assert!(e <= 0.1, "{backend} {actuators}: {e} m");
        }
    }
}
