//! One update of each controller (`FunnelController` with both UIO updates, the geometric baseline,
//! the sliding-mode controller with both sliding-mode observers) and of each observer (UIO position
//! and attitude, SMO, RBFNN), on inputs of the paper's Case 1. (Whole physics steps: the
//! `physics_step` bench.)

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use quadsim::control::{
    FunnelController, FunnelParams, GeometricController, ObserverLevel, RbfnnObserver, RbfnnParams,
    SlidingModeController, SlidingModeObserver, SmoGains, UnknownInputObserver,
};
use quadsim::core::Observer;
use quadsim::core::{
    AppliedInput, ControlInput, Controller, Measurement, RotorVec, Trajectory, VehicleState, euler,
};
use quadsim::trajectory::PaperReference;

fn controller_update(c: &mut Criterion) {
    let params = quadsim::core::VehicleParams::rigid_body(
        2.0,
        nalgebra::Matrix3::from_diagonal(&Vector3::new(0.16, 0.16, 0.32)),
    );
    let state = VehicleState {
        position_world: Vector3::new(-1.2, 2.1, 1.5),
        velocity_world: Vector3::new(0.8, -1.1, 1.9),
        attitude: euler::quaternion_from_rpy(&Vector3::new(0.2, 0.15, 0.05)),
        rates_body: Vector3::new(0.3, -0.2, 0.1),
    };
    let reference = PaperReference::printed().sample(0.5);
    let applied = AppliedInput {
        rotor_thrusts_n: RotorVec::splat(4, 5.0),
        thrust_n: 20.0,
        torque_body: Vector3::new(0.1, -0.05, 0.01),
    };
    let mut group = c.benchmark_group("controller_update");
    let mut controllers: Vec<Box<dyn Controller>> = vec![
        Box::new(FunnelController::new(FunnelParams::default()).unwrap()),
        Box::new(GeometricController::default()),
        Box::new(SlidingModeController::default()),
    ];
    for controller in &mut controllers {
        let initial = Measurement::new(0.0, state);
        controller.reset(&params, &initial);
        let mut t = 0.0;
        let name = controller.name().to_string();
        group.bench_function(name, |b| {
            b.iter(|| {
                t += 1e-3;
                let m = Measurement::new(t % 2.0, state);
                let input = ControlInput {
                    dt_s: 1e-3,
                    measurement: &m,
                    reference: &reference,
                    applied: &applied,
                };
                black_box(controller.update(black_box(&input)))
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("observer_update");
    let mut observers: Vec<Box<dyn Observer>> = vec![
        Box::new(UnknownInputObserver::new(ObserverLevel::Position, 0.02)),
        Box::new(UnknownInputObserver::new(ObserverLevel::Attitude, 0.01)),
        Box::new(SlidingModeObserver::new(SmoGains::default())),
        Box::new(RbfnnObserver::new(RbfnnParams::default())),
    ];
    for observer in &mut observers {
        observer.reset(&params, &Measurement::new(0.0, state));
        let mut t = 0.0;
        let name = observer.name().to_string();
        group.bench_function(name, |b| {
            b.iter(|| {
                t += 1e-3;
                let m = Measurement::new(t % 2.0, state);
                black_box(observer.update(1e-3, black_box(&m), &applied))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, controller_update);
criterion_main!(benches);
