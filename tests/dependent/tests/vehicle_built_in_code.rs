//! A vehicle assembled in code (no URDF), flown with the builder, its recording asserted on.

use std::f64::consts::FRAC_PI_4;

use quadsim::model::{Drag, MassProperties, Rotor, Spin};
use quadsim::prelude::*;

/// An X quadrotor of 1 kg with 0.15 m arms and rotors of up to 6 N each.
fn x_quad() -> VehicleModel {
    let arm_m = 0.15;
    let rotors = [
        (1.0, Spin::Ccw),
        (3.0, Spin::Cw),
        (5.0, Spin::Ccw),
        (7.0, Spin::Cw),
    ]
    .iter()
    .enumerate()
    .map(|(i, &(k, spin))| {
        let angle = k * FRAC_PI_4;
        Rotor {
            name: format!("rotor{i}"),
            position_body: Vector3::new(arm_m * angle.cos(), arm_m * angle.sin(), 0.0),
            spin,
            torque_per_thrust_m: 0.016,
            min_thrust_n: 0.0,
            max_thrust_n: 6.0,
            time_constant_s: 0.02,
            motor: None,
        }
    })
    .collect();
    let mass = MassProperties {
        mass_kg: 1.0,
        com_body: Vector3::zeros(),
        inertia_body: Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.018)),
    };
    VehicleModel::new("x_quad".into(), mass, rotors, Drag::none(), Vec::new())
        .expect("four rotors make thrust, roll, pitch and yaw")
}

#[test]
fn a_vehicle_built_in_code_follows_a_circle() -> Result<(), quadsim::Error> {
    let centre = Vector3::new(0.0, 0.0, 2.0);
    let mut sim = Simulation::builder(x_quad())
        .controller(GeometricController::default())
        .initial_state(VehicleState::at_rest(centre + Vector3::new(1.0, 0.0, 0.0)))
        .trajectory(Circle {
            centre_world: centre,
            radius_m: 1.0,
            period_s: 8.0,
            yaw_rad: 0.0,
        })
        .duration_s(16.0)
        .control_rate_hz(500.0)
        .build()?;
    let mut rec = Recording::new();
    let summary = sim.run(&mut rec)?;
    assert_eq!(summary.outcome, Outcome::Completed);
    assert_eq!(rec.len(), 16_001);
    // The second lap: on the circle within 5 cm, and it really goes round (x changes sign).
    let second_lap = rec.time_s.iter().position(|t| *t >= 8.0).unwrap();
    let worst_m = rec
        .position_error_world()
        .skip(second_lap)
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    assert!(worst_m < 0.05, "worst error on the second lap {worst_m} m");
    let xs = rec.position_world[second_lap..].iter().map(|p| p.x);
    let (lo, hi) = xs.fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
    assert!(lo < -0.9 && hi > 0.9, "x in [{lo}, {hi}]");
    // Within the rotors' limits at every step.
    assert!(
        rec.rotor_thrusts_n
            .iter()
            .all(|f| f.iter().all(|t| (0.0..=6.0).contains(t)))
    );
    Ok(())
}

#[test]
fn the_builder_refuses_a_control_rate_that_does_not_divide_the_physics_rate() {
    let error = Simulation::builder(x_quad())
        .controller(GeometricController::default())
        .control_rate_hz(300.0)
        .build()
        .unwrap_err();
    let message = quadsim::Error::from(error).to_string();
    assert!(message.contains("control_rate_hz = 300"), "{message}");
}
