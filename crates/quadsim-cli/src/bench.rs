//! `quadsim bench <world>…`: throughput — µs per physics step and real-time factor for the bare
//! rapier step of each world, and the closed loop without logging, with the in-memory recording
//! and with the MCAP sink, on both backends.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use nalgebra::Vector3;
use quadsim_core::{LogSink, NullSink, Wrench};
use quadsim_log::Recording;
use quadsim_mcap::{McapOptions, McapSink, RunInfo};
use quadsim_sim::{BackendKind, ExternalForces, RapierBackend, StepStatus};
use quadsim_world::Scenario;
use serde::Serialize;

use crate::Failure;

/// `quadsim bench <world>…`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// World files.
    #[arg(required = true)]
    worlds: Vec<PathBuf>,
    /// Physics steps timed per measurement (at most the run's own).
    #[arg(long, default_value_t = 20_000)]
    steps: u64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Row {
    world: String,
    backend: String,
    what: &'static str,
    steps: u64,
    us_per_step: f64,
    real_time_factor: f64,
}

fn time_run(
    scenario: &Scenario,
    steps: u64,
    sink: &mut dyn LogSink,
) -> Result<(u64, f64), Failure> {
    let mut sim = scenario.simulation().map_err(Failure::bad_input)?;
    let start = Instant::now();
    let mut n = 0;
    while n < steps {
        n += 1;
        if let StepStatus::Finished(_) =
            sim.step_recorded(sink).context("stepping the simulation")?
        {
            break;
        }
    }
    let _ = sink.finish();
    Ok((n, start.elapsed().as_secs_f64()))
}

/// The world's vehicle body alone in a rapier world with the world's obstacles, at the initial
/// state: what the bare and the replayed steps are timed on.
fn bare_rapier(scenario: &Scenario) -> Result<RapierBackend, Failure> {
    let dt = 1.0 / scenario.config().physics_rate_hz;
    let mut backend = RapierBackend::new(scenario.model(), &scenario.config().initial_state, dt);
    backend
        .add_obstacles(scenario.obstacles())
        .map_err(|(o, m)| Failure::bad_input(anyhow::anyhow!("obstacle {o}: {m}")))?;
    Ok(backend)
}

/// Flies `steps` closed-loop steps on rapier into a recording, then times rapier stepping a fresh
/// body with the recorded forces alone. Fails if the replay leaves the recorded path.
fn replay_closed_loop(base: &Scenario, steps: u64) -> Result<(u64, f64), Failure> {
    let mut scenario = base.clone();
    scenario.set_backend(BackendKind::Rapier);
    let mut rec = Recording::with_capacity(steps as usize + 1);
    time_run(&scenario, steps, &mut rec)?;
    // Record k holds the state at the start of step k and the forces of step k.
    let replayed = rec.len().saturating_sub(1);
    let forces: Vec<ExternalForces> = (0..replayed)
        .map(|k| ExternalForces {
            rotor_thrusts_n: rec.rotor_thrusts_n[k],
            disturbance: Wrench {
                force_world: rec.disturbance_force_world[k],
                torque_body: rec.disturbance_torque_body[k],
            },
            wind_world: scenario.config().wind_world,
        })
        .collect();
    let mut replay = bare_rapier(&scenario)?;
    let start = Instant::now();
    for f in &forces {
        replay.step(f);
    }
    let secs = start.elapsed().as_secs_f64();
    let end = replay.state().position_world;
    let recorded = rec.position_world[replayed];
    if end
        .iter()
        .zip(recorded.iter())
        .any(|(a, b)| a.to_bits() != b.to_bits())
    {
        return Err(Failure::from(anyhow::anyhow!(
            "{}: the replayed rapier step left the closed loop's path ({end:?} against {recorded:?})",
            scenario.name()
        )));
    }
    Ok((replayed as u64, secs))
}

pub(crate) fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let mut rows = Vec::new();
    for path in &args.worlds {
        let base = Scenario::load(path).map_err(Failure::bad_input)?;
        let dt = 1.0 / base.config().physics_rate_hz;
        let steps = args.steps.min(base.config().total_steps()).max(1);
        let mut push = |backend: &str, what: &'static str, n: u64, secs: f64| {
            let us = secs * 1e6 / n.max(1) as f64;
            rows.push(Row {
                world: base.name().to_string(),
                backend: backend.to_string(),
                what,
                steps: n,
                us_per_step: us,
                real_time_factor: dt * 1e6 / us,
            });
        };
        // The bare rapier step: the vehicle body held up by a constant force, among the world's
        // obstacles, nothing else.
        let mut bare = bare_rapier(&base)?;
        let hold = Vector3::new(0.0, 0.0, base.model().mass_kg() * base.model().gravity_m_s2);
        let start = Instant::now();
        for _ in 0..steps {
            bare.hold_force_world(&hold);
            bare.step_bare();
        }
        push(
            "rapier",
            "bare rapier step",
            steps,
            start.elapsed().as_secs_f64(),
        );
        // The rapier step along the closed loop's own path: the external forces the closed loop
        // applied, replayed step by step on a fresh body with nothing else (no controller, no
        // observers, no sensing, no contact checks). A moving body costs rapier more than a
        // hovering one (broad phase, pairs near obstacles), so this is the fair "bare" figure for
        // the closed loop's motion; the replay must retrace the recorded path bit for bit.
        let (n, secs) = replay_closed_loop(&base, steps)?;
        push(
            "rapier",
            "rapier step + forces, replaying the closed loop",
            n,
            secs,
        );
        for backend in [BackendKind::Rapier, BackendKind::Model] {
            let mut s = base.clone();
            s.set_backend(backend);
            let name = backend.to_string();
            let (n, secs) = time_run(&s, steps, &mut NullSink)?;
            push(&name, "closed loop, no logging", n, secs);
            let mut rec = Recording::with_capacity(steps as usize + 1);
            let (n, secs) = time_run(&s, steps, &mut rec)?;
            push(&name, "closed loop, in-memory recording", n, secs);
            let file = std::env::temp_dir().join(format!(
                "quadsim-bench-{}-{}.mcap",
                std::process::id(),
                s.name()
            ));
            let info = RunInfo {
                world_name: s.name().to_string(),
                physics_rate_hz: s.config().physics_rate_hz,
                control_rate_hz: s.config().control_rate_hz,
                duration_s: s.config().duration_s,
                has_range_finder: s.config().environment.range_finder.is_some(),
                ..RunInfo::default()
            };
            let mut mcap = McapSink::create(&file, &info, McapOptions::default())
                .with_context(|| format!("creating {}", file.display()))?;
            let (n, secs) = time_run(&s, steps, &mut mcap)?;
            drop(mcap);
            let _ = std::fs::remove_file(&file);
            push(&name, "closed loop, MCAP (control rate, zstd)", n, secs);
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).context("encoding the report")?
        );
        return Ok(());
    }
    println!(
        "{:<18} {:<8} {:<50} {:>8} {:>10} {:>10}",
        "world", "backend", "what", "steps", "µs/step", "× real"
    );
    for r in &rows {
        println!(
            "{:<18} {:<8} {:<50} {:>8} {:>10.3} {:>10.0}",
            r.world, r.backend, r.what, r.steps, r.us_per_step, r.real_time_factor
        );
    }
    Ok(())
}
