//! Every controller obeys the `Controller` contract: finite commands for a grid of states
//! around the reference, the same command sequence after `reset` as on a fresh run, and a hover
//! from rest that settles. Run over the funnel controller, the sliding-mode controller, the
//! geometric baseline and a closure controller.

mod common;

use nalgebra::Vector3;
use quadsim::control::{
    FnController, FunnelController, FunnelParams, GeometricController, SlidingModeController,
};
use quadsim::core::{
    AppliedInput, Command, ControlInput, Controller, FlatOutput, Measurement, RotorVec,
    VehicleState, euler,
};
use quadsim::prelude::{Hover, NullSink, Outcome, Simulation};

fn controllers() -> Vec<Box<dyn Controller>> {
    vec![
        Box::new(FunnelController::new(FunnelParams::default()).unwrap()),
        Box::new(SlidingModeController::default()),
        Box::new(GeometricController::default()),
        Box::new(FnController::new("closure_pd", |i: &ControlInput<'_>| {
            let s = &i.measurement.state;
            let e = i.reference.position_world - s.position_world;
            let v = i.reference.velocity_world - s.velocity_world;
            Command::ThrustTorque {
                thrust_n: 2.0 * (9.81 + 4.0 * e.z + 3.0 * v.z),
                torque_body: -0.05 * s.rates_body,
            }
        })),
    ]
}

/// States around the reference at (0, 0, 1) m: positions off by up to 0.3 m, velocities up to
/// 1 m/s, tilts up to 0.5 rad, rates up to 2 rad/s.
fn state_grid() -> Vec<VehicleState> {
    let mut out = Vec::new();
    for &dp in &[-0.3, 0.0, 0.3] {
        for &dv in &[-1.0, 0.0, 1.0] {
            for &tilt in &[-0.5, 0.0, 0.5] {
                for &rate in &[-2.0, 0.0, 2.0] {
                    out.push(VehicleState {
                        position_world: Vector3::new(dp, -dp, 1.0 + dp),
                        velocity_world: Vector3::new(dv, 0.5 * dv, -dv),
                        attitude: euler::quaternion_from_rpy(&Vector3::new(tilt, -0.5 * tilt, 0.3)),
                        rates_body: Vector3::new(rate, -rate, 0.5 * rate),
                    });
                }
            }
        }
    }
    out
}

fn hover_applied(mass_kg: f64) -> AppliedInput {
    AppliedInput {
        rotor_thrusts_n: RotorVec::splat(4, mass_kg * 9.81 / 4.0),
        thrust_n: mass_kg * 9.81,
        torque_body: Vector3::zeros(),
    }
}

/// The commands of 50 updates at 1 kHz along the grid's states, from a reset at the first.
fn commands(c: &mut dyn Controller, states: &[VehicleState]) -> Vec<Command> {
    let params = common::paper_quad().params();
    let reference = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0);
    let applied = hover_applied(params.mass_kg);
    c.reset(&params, &Measurement::new(0.0, states[0]));
    (0..50)
        .map(|k| {
            let measurement = Measurement::new(k as f64 * 1e-3, states[k % states.len()]);
            c.update(&ControlInput {
                dt_s: 1e-3,
                measurement: &measurement,
                reference: &reference,
                applied: &applied,
            })
        })
        .collect()
}

#[test]
fn every_controller_commands_finite_values_over_a_grid_of_states() {
    let grid = state_grid();
    for mut c in controllers() {
        for (k, chunk) in grid.chunks(9).enumerate() {
            for (j, command) in commands(c.as_mut(), chunk).iter().enumerate() {
                assert!(
                    command.is_finite(),
                    "{}: chunk {k}, update {j}: {command:?}",
                    c.name()
                );
            }
        }
    }
}

#[test]
fn every_controller_repeats_itself_exactly_after_reset() {
    let grid = state_grid();
    for mut c in controllers() {
        let first = commands(c.as_mut(), &grid[..20]);
        // Something else in between, then a reset to the same start.
        commands(c.as_mut(), &grid[40..]);
        let again = commands(c.as_mut(), &grid[..20]);
        assert_eq!(format!("{first:?}"), format!("{again:?}"), "{}", c.name());
    }
}

#[test]
fn every_controller_hovers_from_rest() {
    let target = Vector3::new(0.0, 0.0, 1.0);
    for c in controllers() {
        let name = c.name().to_string();
        let mut sim = Simulation::builder(common::paper_quad())
            .initial_state(VehicleState::at_rest(Vector3::new(0.2, -0.1, 0.8)))
            .trajectory(Hover {
                position_world: target,
                yaw_rad: 0.0,
            })
            .controller(c)
            .duration_s(10.0)
            .build()
            .unwrap();
        let summary = sim.run(&mut NullSink).unwrap();
        assert_eq!(summary.outcome, Outcome::Completed, "{name}");
        let error = (sim.state().position_world - target).norm();
        println!(
            "{name}: final error {:.2} mm at {:?}, max {:.3} m",
            error * 1e3,
            sim.state().position_world,
            summary.max_position_error_m
        );
        // From 0.3 m off: every controller with position control at least halves the error in
        // 10 s; the funnel controller and the geometric baseline settle within 2 cm. The
        // sliding-mode controller with its default gains is slow horizontally (99 mm after 10 s,
        // 46 mm after 30 s when this test was written). The closure has no horizontal control
        // at all: it must only hold its height.
        match name.as_str() {
            "closure_pd" => {
                assert!((sim.state().position_world.z - 1.0).abs() < 0.01, "{name}")
            }
            "smc" => assert!(error < 0.15, "{name}: {error} m"),
            _ => assert!(error < 0.02, "{name}: {error} m"),
        }
    }
}
