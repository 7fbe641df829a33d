//! What the fuzz targets in `fuzz/` exercise, shared with their regression tests
//! (`tests/fuzz_regressions.rs`, which include this file with `#[path]`), so that a crash input
//! kept in `tests/data/fuzz/` replays exactly the code the fuzzer ran. Not part of any published
//! crate: it reads files of this repository (`repo` is its root).
//!
//! Each function takes arbitrary bytes and must return without panicking, whatever they are: a
//! bad input is an `Err` whose message is rendered (formatting is part of the error path), a good
//! one is flown for a few steps.

use std::path::Path;

use quadsim::core::{Measurement, NullSink, RotorVec, VehicleState, Wrench};
use quadsim::model::parse_urdf;
use quadsim::sim::{
    BackendKind, StepStatus, plant::ExternalForces, plant::ModelBackend, plant::RapierBackend,
};
use quadsim::world::Scenario;

/// Where a fuzzed world file pretends to live: `worlds/` of the repository at `repo`, so that its
/// `vehicle.urdf = "../models/…"` and mesh paths resolve as in a real world file.
pub fn fuzz_world_path(repo: &Path) -> std::path::PathBuf {
    repo.join("worlds/fuzzed.toml")
}

/// Steps a fuzzed world or vehicle is flown for once it has been accepted.
const STEPS: usize = 20;

/// Worlds longer than this are validated and flown for [`STEPS`], but not swept by the clearance
/// check, whose cost grows with the duration (10 ms samples): the fuzzer looks for crashes and
/// hangs, not for long valid jobs.
const CLEARANCE_MAX_DURATION_S: f64 = 60.0;

/// Parses and validates `bytes` as a world file, as `quadsim run` and `quadsim check` do: the
/// world, its variants, the clearance check, and a few steps of the simulation on both backends.
pub fn world_file(bytes: &[u8], repo: &Path) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let scenario = match Scenario::parse(text, &fuzz_world_path(repo)) {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let _ = scenario.controller_warnings();
    match scenario.variants() {
        Ok(variants) => {
            for v in variants.iter().take(2) {
                fly(v);
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
    if scenario.config().duration_s <= CLEARANCE_MAX_DURATION_S
        && let Err(e) = scenario.clearance(0.01)
    {
        let _ = e.to_string();
    }
    let mut other = scenario.clone();
    other.set_backend(match scenario.config().plant.backend {
        BackendKind::Rapier => BackendKind::Model,
        BackendKind::Model => BackendKind::Rapier,
    });
    fly(&scenario);
    fly(&other);
}

fn fly(scenario: &Scenario) {
    match scenario.simulation() {
        Ok(mut sim) => {
            for _ in 0..STEPS {
                match sim.step_recorded(&mut NullSink) {
                    Ok(StepStatus::Running) => {}
                    Ok(StepStatus::Finished(outcome)) => {
                        let _ = outcome.to_string();
                        break;
                    }
                    Err(e) => {
                        let _ = e.to_string();
                        break;
                    }
                }
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

/// Parses `bytes` as a URDF vehicle, as a world file's `vehicle.urdf` is loaded, and, when it is
/// accepted, puts the vehicle into rapier and into model (1) and steps both at hover thrust.
pub fn urdf(bytes: &[u8], repo: &Path) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let path = repo.join("models/fuzzed.urdf");
    let loaded = match parse_urdf(text, &path) {
        Ok(l) => l,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    for w in &loaded.warnings {
        let _ = w.to_string();
    }
    let model = &loaded.model;
    let _ = model.params();
    let _ = model.bounding_radius_m();
    let initial = VehicleState::at_rest(nalgebra::Vector3::new(0.0, 0.0, 2.0));
    let mut rapier = RapierBackend::new(model, &initial, 1e-3);
    let mut dynamics = ModelBackend::new(model, &initial, 1e-3, true);
    let forces = ExternalForces {
        rotor_thrusts_n: RotorVec::splat(model.rotors().len(), model.hover_thrust_per_rotor_n()),
        disturbance: Wrench::zero(),
        wind_world: nalgebra::Vector3::zeros(),
    };
    for _ in 0..STEPS {
        rapier.step(&forces);
        dynamics.step(&forces);
    }
    let _ = Measurement::new(0.0, rapier.state());
    let _ = Measurement::new(0.0, dynamics.state());
}
