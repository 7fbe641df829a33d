//! `quadsim bench <world>…`: throughput — µs per physics step, real-time factor and allocations
//! per step for the bare rapier step of each world, rapier replaying the closed loop's forces,
//! and the closed loop without logging, with the in-memory recording and with the MCAP sink, on
//! both backends (a sink's finish is timed with its run: the MCAP writer thread's backlog is part
//! of the log's cost). Every measurement is repeated (interleaved) and the fastest kept; the
//! ratios compare figures of the same run.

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
    /// Times each measurement is taken (interleaved); the fastest is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
    repeat: u64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// One measurement of one world.
#[derive(Serialize)]
struct Row {
    world: String,
    backend: String,
    what: &'static str,
    steps: u64,
    /// The fastest of the repeats, µs.
    us_per_step: f64,
    real_time_factor: f64,
    /// Heap allocations per step (all of them, rapier's included); `null` when the allocator
    /// does not count (a library build of the command).
    allocations_per_step: Option<f64>,
}

/// The figures of one world that compare measurements of the same run.
#[derive(Serialize)]
struct Ratios {
    world: String,
    /// Closed loop on rapier (no logging) over the bare rapier step with its force set.
    closed_loop_over_bare_step: f64,
    /// Closed loop on rapier over rapier replaying the closed loop's forces.
    closed_loop_over_replay: f64,
    /// What rapier charges for a body whose forces are set (marked modified) every step: bare
    /// step with its force set, minus the same step with the force left untouched, µs.
    modified_body_cost_us: f64,
    /// rapier's own allocations per step (the bare step with its force set).
    rapier_allocations_per_step: Option<f64>,
    /// quadsim's allocations per step on rapier: the closed loop's beyond rapier's own.
    quadsim_allocations_per_step_rapier: Option<f64>,
    /// quadsim's allocations per step on the model backend.
    quadsim_allocations_per_step_model: Option<f64>,
    /// Closed loop on rapier with the MCAP log (control rate, zstd) over the closed loop
    /// without logging.
    mcap_log_over_closed_loop: f64,
    /// The same on the model backend.
    mcap_log_over_closed_loop_model: f64,
    /// The MCAP log's message data per physics step on rapier, bytes (uncompressed, without
    /// record headers and indexes).
    mcap_payload_bytes_per_step: f64,
    /// The MCAP file per physics step on rapier, bytes (as written: zstd).
    mcap_file_bytes_per_step: f64,
    /// Worlds with sensors: the closed loop with its sensors and EKF over the same closed loop
    /// on the true state, on the model backend (and on rapier).
    sensing_over_truth_model: Option<f64>,
    /// The same on rapier.
    sensing_over_truth_rapier: Option<f64>,
    /// Worlds with depth cameras or lidars: the closed loop with them over the same closed loop
    /// without them, on rapier (the world's cost of seeing, averaged per physics step).
    ray_sensors_over_blind_rapier: Option<f64>,
    /// The same on the model backend.
    ray_sensors_over_blind_model: Option<f64>,
    /// One image of the world's first depth camera, µs: the fastest of the renders of the poses
    /// of a flight, timed one by one.
    depth_image_us: Option<f64>,
    /// One scan of its first lidar, µs, timed the same way.
    lidar_scan_us: Option<f64>,
}

/// What the MCAP log of a timed run weighed.
#[derive(Debug, Clone, Copy, Default)]
struct LogSize {
    payload_bytes_per_step: f64,
    file_bytes_per_step: f64,
}

#[derive(Serialize)]
struct Report {
    repeat: u64,
    rows: Vec<Row>,
    ratios: Vec<Ratios>,
}

/// Steps timed, seconds, allocations.
type Timed = (u64, f64, Option<u64>);

/// One measurement of a world: the backend, what was timed, and its figures.
type Measured = (BackendKind, &'static str, Timed);

/// Times `steps` physics steps of `f` (which says whether the run goes on), counting
/// allocations.
fn timed(mut f: impl FnMut() -> Result<bool, Failure>, steps: u64) -> Result<Timed, Failure> {
    let allocations = crate::allocations::count();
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
        .zip(crate::allocations::count())
        .map(|(before, after)| after.saturating_sub(before + 1));
    Ok((n, secs, allocations))
}

fn time_run(scenario: &Scenario, steps: u64, sink: &mut dyn LogSink) -> Result<Timed, Failure> {
    let mut sim = scenario.simulation().map_err(Failure::bad_input)?;
    let timed = timed(
        || {
            Ok(!matches!(
                sim.step_recorded(sink).context("stepping the simulation")?,
                StepStatus::Finished(_)
            ))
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
fn bare_rapier(scenario: &Scenario) -> Result<RapierBackend, Failure> {
    let dt = 1.0 / scenario.config().physics_rate_hz;
    let mut backend = RapierBackend::new(scenario.model(), &scenario.config().initial_state, dt);
    backend
        .add_obstacles(scenario.obstacles())
        .map_err(Failure::bad_input)?;
    Ok(backend)
}

/// The closed loop's forces on rapier, step by step, and the state they lead to: flown into a
/// recording, for [`replay_closed_loop`].
struct ClosedLoopForces {
    forces: Vec<ExternalForces>,
    end_position_world: Vector3<f64>,
}

fn record_closed_loop(base: &Scenario, steps: u64) -> Result<ClosedLoopForces, Failure> {
    let mut scenario = base.clone();
    scenario.set_backend(BackendKind::Rapier);
    // The replay's drag sees the constant wind only: the path replayed is flown without the
    // world's turbulence (a gust changes the path a little, not what a rapier step costs).
    scenario.set_turbulence(None);
    let mut rec = Recording::with_capacity(steps as usize + 1);
    time_run(&scenario, steps, &mut rec)?;
    // Record k holds the state at the start of step k and the forces of step k.
    let replayed = rec.len().saturating_sub(1);
    let forces = (0..replayed)
        .map(|k| ExternalForces {
            rotor_thrusts_n: rec.rotor_thrusts_n[k],
            disturbance: Wrench {
                force_world: rec.disturbance_force_world[k],
                torque_body: rec.disturbance_torque_body[k],
            },
            wind_world: scenario.config().wind_world,
        })
        .collect();
    Ok(ClosedLoopForces {
        forces,
        end_position_world: rec.position_world[replayed],
    })
}

/// Times rapier stepping a fresh body with the closed loop's recorded forces alone. Fails if
/// the replay leaves the recorded path.
fn replay_closed_loop(scenario: &Scenario, recorded: &ClosedLoopForces) -> Result<Timed, Failure> {
    let mut replay = bare_rapier(scenario)?;
    let mut forces = recorded.forces.iter();
    let timed = timed(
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
        return Err(Failure::from(anyhow::anyhow!(
            "{}: the replayed rapier step left the closed loop's path ({end:?} against {expected:?})",
            scenario.name()
        )));
    }
    Ok(timed)
}

const BARE_UNTOUCHED: &str = "bare rapier step, force left untouched";
const BARE: &str = "bare rapier step";
const REPLAY: &str = "rapier step + forces, replaying the closed loop";
const CLOSED_LOOP: &str = "closed loop, no logging";
const TRUTH: &str = "closed loop on the true state (sensors and EKF off)";
const RECORDING: &str = "closed loop, in-memory recording";
const MCAP: &str = "closed loop, MCAP (control rate, zstd)";
const BLIND: &str = "closed loop without its cameras and lidars";

/// The closed loop of `s` logged to a temporary MCAP file, and the log's size per step.
fn time_mcap(s: &Scenario, steps: u64) -> Result<(Timed, LogSize), Failure> {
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
        range_directions_body: quadsim_experiments::range_directions(s),
        has_estimator: s.config().sensing.is_some(),
        ..RunInfo::default()
    };
    let mut mcap = McapSink::create(&file, &info, McapOptions::default())
        .with_context(|| format!("creating {}", file.display()))?;
    let t = time_run(s, steps, &mut mcap)?;
    let n = t.0.max(1) as f64;
    let size = LogSize {
        payload_bytes_per_step: mcap.payload_bytes() as f64 / n,
        file_bytes_per_step: std::fs::metadata(&file).map_or(f64::NAN, |m| m.len() as f64) / n,
    };
    drop(mcap);
    let _ = std::fs::remove_file(&file);
    Ok((t, size))
}

/// Every measurement of one world, once: `(backend, what, timed)`.
fn measure_world(
    base: &Scenario,
    steps: u64,
    recorded: &ClosedLoopForces,
) -> Result<(Vec<Measured>, LogSize), Failure> {
    let mut out = Vec::new();
    let mut size = LogSize::default();
    // The bare rapier step: the vehicle body held up by a constant force, among the world's
    // obstacles, nothing else. Once with the force set anew every step, as the closed loop sets
    // its forces (rapier then marks the body modified), once with it left as set.
    let hold = Vector3::new(0.0, 0.0, base.model().mass_kg() * base.model().gravity_m_s2);
    let mut bare = bare_rapier(base)?;
    bare.hold_force_world(&hold);
    let t = timed(
        || {
            bare.step_bare();
            Ok(true)
        },
        steps,
    )?;
    out.push((BackendKind::Rapier, BARE_UNTOUCHED, t));
    let mut bare = bare_rapier(base)?;
    let t = timed(
        || {
            bare.hold_force_world(&hold);
            bare.step_bare();
            Ok(true)
        },
        steps,
    )?;
    out.push((BackendKind::Rapier, BARE, t));
    // The rapier step along the closed loop's own path: the external forces the closed loop
    // applied, replayed step by step on a fresh body with nothing else (no controller, no
    // observers, no sensing, no contact checks). A moving body costs rapier more than a
    // hovering one (broad phase, pairs near obstacles), so this is the fair "bare" figure for
    // the closed loop's motion; the replay must retrace the recorded path bit for bit.
    out.push((
        BackendKind::Rapier,
        REPLAY,
        replay_closed_loop(base, recorded)?,
    ));
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let mut s = base.clone();
        s.set_backend(backend);
        out.push((backend, CLOSED_LOOP, time_run(&s, steps, &mut NullSink)?));
        if s.config().sensing.is_some() {
            let mut truth = s.clone();
            truth.set_sensing(None);
            out.push((backend, TRUTH, time_run(&truth, steps, &mut NullSink)?));
        }
        if !s.config().environment.ray_sensors.is_empty() {
            let mut blind = s.clone();
            blind.remove_ray_sensors();
            out.push((backend, BLIND, time_run(&blind, steps, &mut NullSink)?));
        }
        let mut rec = Recording::with_capacity(steps as usize + 1);
        out.push((backend, RECORDING, time_run(&s, steps, &mut rec)?));
        let (t, log_size) = time_mcap(&s, steps)?;
        if backend == BackendKind::Rapier {
            size = log_size;
        }
        out.push((backend, MCAP, t));
    }
    Ok((out, size))
}

fn ratios(world: &str, rows: &[Row], size: LogSize) -> Ratios {
    let find = |backend: &str, what: &str| {
        rows.iter()
            .find(|r| r.world == world && r.backend == backend && r.what == what)
    };
    let row = |backend: &str, what: &str| find(backend, what).expect("every measurement is taken");
    let closed = row("rapier", CLOSED_LOOP);
    let bare = row("rapier", BARE);
    Ratios {
        world: world.to_string(),
        closed_loop_over_bare_step: closed.us_per_step / bare.us_per_step,
        closed_loop_over_replay: closed.us_per_step / row("rapier", REPLAY).us_per_step,
        modified_body_cost_us: bare.us_per_step - row("rapier", BARE_UNTOUCHED).us_per_step,
        rapier_allocations_per_step: bare.allocations_per_step,
        quadsim_allocations_per_step_rapier: closed
            .allocations_per_step
            .zip(bare.allocations_per_step)
            .map(|(c, b)| c - b),
        quadsim_allocations_per_step_model: row("model", CLOSED_LOOP).allocations_per_step,
        mcap_log_over_closed_loop: row("rapier", MCAP).us_per_step / closed.us_per_step,
        mcap_log_over_closed_loop_model: row("model", MCAP).us_per_step
            / row("model", CLOSED_LOOP).us_per_step,
        mcap_payload_bytes_per_step: size.payload_bytes_per_step,
        mcap_file_bytes_per_step: size.file_bytes_per_step,
        sensing_over_truth_model: find("model", TRUTH)
            .map(|t| row("model", CLOSED_LOOP).us_per_step / t.us_per_step),
        sensing_over_truth_rapier: find("rapier", TRUTH)
            .map(|t| closed.us_per_step / t.us_per_step),
        ray_sensors_over_blind_rapier: find("rapier", BLIND)
            .map(|b| closed.us_per_step / b.us_per_step),
        ray_sensors_over_blind_model: find("model", BLIND)
            .map(|b| row("model", CLOSED_LOOP).us_per_step / b.us_per_step),
        depth_image_us: None,
        lidar_scan_us: None,
    }
}

/// The median time of one render of the world's first depth camera and of its first lidar, µs,
/// over the poses of a flight (one every sensor period, up to 300 of them; each render timed
/// alone, the fastest of `repeat` passes kept per pose): `None` for a sensor the world lacks.
fn time_ray_sensors(base: &Scenario, repeat: u64) -> Result<(Option<f64>, Option<f64>), Failure> {
    use quadsim_sim::{DepthCamera, Lidar, RayScene, RaySensorKind};
    let environment = &base.config().environment;
    if environment.ray_sensors.is_empty() {
        return Ok((None, None));
    }
    let scene = RayScene::new(&environment.obstacles).map_err(Failure::bad_input)?;
    let mut s = base.clone();
    s.set_backend(BackendKind::Model);
    let mut sim = s.simulation().map_err(Failure::bad_input)?;
    let mut states = vec![*sim.state()];
    let mut step = 0u64;
    while sim.step() == StepStatus::Running && states.len() < 300 {
        step += 1;
        if step.is_multiple_of(33) {
            states.push(*sim.state());
        }
    }
    let median = |mut times: Vec<f64>| {
        times.sort_by(f64::total_cmp);
        times[times.len() / 2]
    };
    let time = |render: &mut dyn FnMut(&quadsim_core::VehicleState)| {
        let times: Vec<f64> = states
            .iter()
            .map(|state| {
                (0..repeat.max(1))
                    .map(|_| {
                        let start = Instant::now();
                        render(state);
                        start.elapsed().as_secs_f64() * 1e6
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        median(times)
    };
    let mut depth = None;
    let mut lidar = None;
    for sensor in &environment.ray_sensors {
        match &sensor.kind {
            RaySensorKind::DepthCamera(p) if depth.is_none() => {
                let mut camera = DepthCamera::new(p).map_err(Failure::bad_input)?;
                depth = Some(time(&mut |state| camera.render(&scene, state, 0.0)));
            }
            RaySensorKind::Lidar(p) if lidar.is_none() => {
                let mut scanner = Lidar::new(p).map_err(Failure::bad_input)?;
                lidar = Some(time(&mut |state| scanner.render(&scene, state, 0.0)));
            }
            _ => {}
        }
    }
    Ok((depth, lidar))
}

pub(crate) fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let mut rows: Vec<Row> = Vec::new();
    let mut all_ratios = Vec::new();
    for path in &args.worlds {
        let base = Scenario::load(path).map_err(Failure::bad_input)?;
        let dt_us = 1e6 / base.config().physics_rate_hz;
        let steps = args.steps.min(base.config().total_steps()).max(1);
        let recorded = record_closed_loop(&base, steps)?;
        let first = rows.len();
        let mut size = LogSize::default();
        for _ in 0..args.repeat {
            let (measured, log_size) = measure_world(&base, steps, &recorded)?;
            size = log_size;
            for (i, (backend, what, (n, secs, allocations))) in measured.into_iter().enumerate() {
                let us = secs * 1e6 / n.max(1) as f64;
                let allocations_per_step = allocations.map(|a| a as f64 / n.max(1) as f64);
                match rows.get_mut(first + i) {
                    Some(row) if row.us_per_step <= us => {}
                    Some(row) => {
                        row.us_per_step = us;
                        row.real_time_factor = dt_us / us;
                    }
                    None => rows.push(Row {
                        world: base.name().to_string(),
                        backend: backend.to_string(),
                        what,
                        steps: n,
                        us_per_step: us,
                        real_time_factor: dt_us / us,
                        allocations_per_step,
                    }),
                }
            }
        }
        let mut world_ratios = ratios(base.name(), &rows, size);
        (world_ratios.depth_image_us, world_ratios.lidar_scan_us) =
            time_ray_sensors(&base, args.repeat)?;
        all_ratios.push(world_ratios);
    }
    let report = Report {
        repeat: args.repeat,
        rows,
        ratios: all_ratios,
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).context("encoding the report")?
        );
        return Ok(());
    }
    print_text(&report);
    Ok(())
}

fn print_text(report: &Report) {
    println!("fastest of {} interleaved repeats", report.repeat);
    println!(
        "{:<18} {:<8} {:<50} {:>8} {:>10} {:>8} {:>12}",
        "world", "backend", "what", "steps", "µs/step", "× real", "allocs/step"
    );
    let allocations = |a: Option<f64>| a.map_or("-".to_string(), |a| format!("{a:.4}"));
    for r in &report.rows {
        println!(
            "{:<18} {:<8} {:<50} {:>8} {:>10.3} {:>8.0} {:>12}",
            r.world,
            r.backend,
            r.what,
            r.steps,
            r.us_per_step,
            r.real_time_factor,
            allocations(r.allocations_per_step)
        );
    }
    for r in &report.ratios {
        println!(
            "{}: closed loop on rapier = {:.2}× the bare step, {:.2}× the replay; rapier charges \
             {:.3} µs a step for a body whose forces are set; allocations per step: rapier's own \
             {}, quadsim's {} on rapier and {} on the model backend",
            r.world,
            r.closed_loop_over_bare_step,
            r.closed_loop_over_replay,
            r.modified_body_cost_us,
            allocations(r.rapier_allocations_per_step),
            allocations(r.quadsim_allocations_per_step_rapier),
            allocations(r.quadsim_allocations_per_step_model),
        );
        println!(
            "{}: the MCAP log (control rate, zstd) costs {:.2}× the closed loop on rapier, {:.2}× \
             on the model backend; {:.0} bytes of messages and {:.0} bytes of file per step",
            r.world,
            r.mcap_log_over_closed_loop,
            r.mcap_log_over_closed_loop_model,
            r.mcap_payload_bytes_per_step,
            r.mcap_file_bytes_per_step,
        );
        if let (Some(rapier), Some(model)) = (
            r.ray_sensors_over_blind_rapier,
            r.ray_sensors_over_blind_model,
        ) {
            let each = |what: &str, us: Option<f64>| {
                us.map_or(String::new(), |us| format!("; one {what}: {us:.1} µs"))
            };
            println!(
                "{}: its cameras and lidars cost {rapier:.2}× the closed loop without them on \
                 rapier, {model:.2}× on the model backend{}{}",
                r.world,
                each("depth image", r.depth_image_us),
                each("lidar scan", r.lidar_scan_us),
            );
        }
        if let (Some(model), Some(rapier)) =
            (r.sensing_over_truth_model, r.sensing_over_truth_rapier)
        {
            println!(
                "{}: the sensors and the EKF cost {model:.2}× the closed loop on the true state on \
                 the model backend, {rapier:.2}× on rapier",
                r.world
            );
        }
    }
}
