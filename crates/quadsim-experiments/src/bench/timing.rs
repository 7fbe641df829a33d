//! The timing primitives of [`bench`](super::bench): steps timed with their allocations, a
//! world's closed loop, the bare rapier body, and the closed loop's forces replayed.

use std::time::Instant;

use nalgebra::Vector3;
use quadsim_core::{LogSink, Wrench};
use quadsim_log::Recording;
use quadsim_sim::{BackendKind, StepStatus, plant::ExternalForces, plant::RapierBackend};
use quadsim_world::Scenario;

use crate::ExperimentError;

/// Steps timed, seconds, allocations.
pub(super) type Timed = (u64, f64, Option<u64>);

/// A count of the process's heap allocations so far (`None`: not counted).
pub type AllocationCounter = fn() -> Option<u64>;

pub(super) fn world_error(scenario: &Scenario, e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Argument {
        argument: "world",
        message: format!("{}: {e}", scenario.path().display()),
    }
}

/// Times `steps` physics steps of `f` (which says whether the run goes on), counting
/// allocations with `count`.
pub(super) fn timed(
    count: AllocationCounter,
    mut f: impl FnMut() -> Result<bool, ExperimentError>,
    steps: u64,
) -> Result<Timed, ExperimentError> {
    let allocations = count();
    let start = Instant::now();
    let mut n = 0;
    while n < steps {
        n += 1;
        if !f()? {
            break;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let allocations = allocations
        .zip(count())
        .map(|(before, after)| after.saturating_sub(before + 1));
    Ok((n, secs, allocations))
}

/// The closed loop of `scenario` for `steps` steps into `sink`, its finish included.
pub(super) fn time_run(
    count: AllocationCounter,
    scenario: &Scenario,
    steps: u64,
    sink: &mut dyn LogSink,
) -> Result<Timed, ExperimentError> {
    let mut sim = scenario.simulation().map_err(ExperimentError::from)?;
    let timed = timed(
        count,
        || {
            let status = sim
                .step_recorded(sink)
                .map_err(|source| ExperimentError::Flight {
                    context: format!("{}: stepping the simulation", scenario.name()),
                    source: Box::new(source),
                })?;
            Ok(!matches!(status, StepStatus::Finished(_)))
        },
        steps,
    )?;
    // The sink's finish is part of the run's cost: a log written on a thread of its own may
    // still hold a backlog of the steps timed (up to its batches in flight).
    let finishing = Instant::now();
    let _ = sink.finish();
    let (n, secs, allocations) = timed;
    Ok((n, secs + finishing.elapsed().as_secs_f64(), allocations))
}

/// The world's vehicle body alone in a rapier world with the world's obstacles, at the initial
/// state: what the bare and the replayed steps are timed on.
pub(super) fn bare_rapier(scenario: &Scenario) -> Result<RapierBackend, ExperimentError> {
    let dt = 1.0 / scenario.config().physics_rate_hz;
    let mut backend =
        RapierBackend::new(scenario.model(), &scenario.config().plant.initial_state, dt);
    backend
        .add_obstacles(scenario.obstacles())
        .map_err(|e| world_error(scenario, e))?;
    Ok(backend)
}

/// The closed loop's forces on rapier, step by step, and the state they lead to: flown into a
/// recording, for [`replay_closed_loop`].
pub(super) struct ClosedLoopForces {
    forces: Vec<ExternalForces>,
    end_position_world: Vector3<f64>,
}

pub(super) fn record_closed_loop(
    count: AllocationCounter,
    base: &Scenario,
    steps: u64,
) -> Result<ClosedLoopForces, ExperimentError> {
    let mut scenario = base.clone();
    scenario.set_backend(BackendKind::Rapier);
    // The replay's drag sees the constant wind only: the path replayed is flown without the
    // world's turbulence (a gust changes the path a little, not what a rapier step costs).
    scenario.set_turbulence(None);
    let mut rec = Recording::with_capacity(steps as usize + 1);
    time_run(count, &scenario, steps, &mut rec)?;
    // Record k holds the state at the start of step k and the forces of step k.
    let replayed = rec.len().saturating_sub(1);
    let forces = (0..replayed)
        .map(|k| ExternalForces {
            rotor_thrusts_n: rec.rotor_thrusts_n[k],
            disturbance: Wrench {
                force_world: rec.disturbance_force_world[k],
                torque_body: rec.disturbance_torque_body[k],
            },
            wind_world: scenario.config().plant.wind_world,
        })
        .collect();
    Ok(ClosedLoopForces {
        forces,
        end_position_world: rec.position_world[replayed],
    })
}

/// Times rapier stepping a fresh body with the closed loop's recorded forces alone. Fails if
/// the replay leaves the recorded path.
pub(super) fn replay_closed_loop(
    count: AllocationCounter,
    scenario: &Scenario,
    recorded: &ClosedLoopForces,
) -> Result<Timed, ExperimentError> {
    let mut replay = bare_rapier(scenario)?;
    let mut forces = recorded.forces.iter();
    let timed = timed(
        count,
        || {
            if let Some(f) = forces.next() {
                replay.step(f);
            }
            Ok(true)
        },
        recorded.forces.len() as u64,
    )?;
    let end = replay.state().position_world;
    let expected = recorded.end_position_world;
    if end
        .iter()
        .zip(expected.iter())
        .any(|(a, b)| a.to_bits() != b.to_bits())
    {
        return Err(ExperimentError::Write {
            context: format!(
                "{}: the replayed rapier step left the closed loop's path ({end:?} against \
                 {expected:?})",
                scenario.name()
            ),
            source: "the replay is not bit for bit".into(),
        });
    }
    Ok(timed)
}
