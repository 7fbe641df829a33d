//! Throughput, as `quadsim bench` reports it: µs per physics step, real-time factor and
//! allocations per step for the bare rapier step of each world, rapier replaying the closed
//! loop's forces, and the closed loop without logging, with the in-memory recording and with the
//! MCAP log in each chunk compression, on both backends (a sink's finish is timed with its run:
//! the MCAP writer thread's backlog is part of the log's cost). Every measurement is repeated
//! (interleaved) and the fastest kept; the ratios compare figures of the same run.

mod log_cost;
mod ray_sensors;
mod swarm_cost;
mod timing;

use nalgebra::Vector3;
use quadsim_core::NullSink;
use quadsim_log::Recording;
use quadsim_mcap::LogCompression;
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;
use serde::Serialize;

pub use log_cost::{COMPRESSIONS, LogSize, compression_name};
pub use swarm_cost::{SwarmCost, grid_fleet, grid_swarm, grid_vehicle, swarm_costs};
pub use timing::AllocationCounter;

use timing::{
    ClosedLoopForces, Timed, bare_rapier, record_closed_loop, replay_closed_loop, time_run, timed,
};

use crate::ExperimentError;

/// How [`bench()`] measures.
#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    /// Physics steps timed per measurement (at most the run's own).
    pub steps: u64,
    /// Times each measurement is taken (interleaved); the fastest is reported.
    pub repeat: u64,
    /// The process's allocation count (a counting global allocator's), or `|| None`.
    pub allocations: AllocationCounter,
}

/// One measurement of one world.
#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    /// The world's name.
    pub world: String,
    /// `rapier` or `model`.
    pub backend: String,
    /// What was timed (one of the constants of this module).
    pub what: &'static str,
    /// Steps timed.
    pub steps: u64,
    /// The fastest of the repeats, µs.
    pub us_per_step: f64,
    /// Simulated time over wall time.
    pub real_time_factor: f64,
    /// Heap allocations per step (all of them, rapier's included); `None` when the allocator
    /// does not count.
    pub allocations_per_step: Option<f64>,
}

/// The MCAP log's cost in one compression on one backend.
#[derive(Debug, Clone, Serialize)]
pub struct McapCost {
    /// `rapier` or `model`.
    pub backend: String,
    /// `none`, `lz4` or `zstd`.
    pub compression: &'static str,
    /// The closed loop with the log over the closed loop without it.
    pub over_closed_loop: f64,
    /// The log's µs per physics step beyond the closed loop's.
    pub added_us_per_step: f64,
    /// The file's bytes per second of flight.
    pub file_bytes_per_flight_s: f64,
}

/// The figures of one world that compare measurements of the same run.
#[derive(Debug, Clone, Serialize)]
pub struct WorldRatios {
    /// The world's name.
    pub world: String,
    /// Closed loop on rapier (no logging) over the bare rapier step with its force set.
    pub closed_loop_over_bare_step: f64,
    /// Closed loop on rapier over rapier replaying the closed loop's forces.
    pub closed_loop_over_replay: f64,
    /// What rapier charges for a body whose forces are set (marked modified) every step: bare
    /// step with its force set, minus the same step with the force left untouched, µs.
    pub modified_body_cost_us: f64,
    /// rapier's own allocations per step (the bare step with its force set).
    pub rapier_allocations_per_step: Option<f64>,
    /// quadsim's allocations per step on rapier: the closed loop's beyond rapier's own.
    pub quadsim_allocations_per_step_rapier: Option<f64>,
    /// quadsim's allocations per step on the model backend.
    pub quadsim_allocations_per_step_model: Option<f64>,
    /// The MCAP log (control rate) in each compression on each backend.
    pub mcap: Vec<McapCost>,
    /// The MCAP log's message data per physics step on rapier, bytes (uncompressed, without
    /// record headers and indexes).
    pub mcap_payload_bytes_per_step: f64,
    /// Worlds with sensors: the closed loop with its sensors and EKF over the same closed loop
    /// on the true state, on the model backend.
    pub sensing_over_truth_model: Option<f64>,
    /// The same on rapier.
    pub sensing_over_truth_rapier: Option<f64>,
    /// Worlds with depth cameras or lidars: the closed loop with them over the same closed loop
    /// without them, on rapier (the world's cost of seeing, averaged per physics step).
    pub ray_sensors_over_blind_rapier: Option<f64>,
    /// The same on the model backend.
    pub ray_sensors_over_blind_model: Option<f64>,
    /// One image of the world's first depth camera, µs: the median over the poses of a flight
    /// of the fastest render of each.
    pub depth_image_us: Option<f64>,
    /// One scan of its first lidar, µs, timed the same way.
    pub lidar_scan_us: Option<f64>,
}

/// Every row and ratio of one run of [`bench()`].
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Times each measurement was taken.
    pub repeat: u64,
    /// One per world, backend and measurement.
    pub rows: Vec<BenchRow>,
    /// One per world.
    pub ratios: Vec<WorldRatios>,
    /// Swarms of the first world's vehicle, one per size asked for ([`swarm_costs`]; empty
    /// unless asked).
    pub swarm: Vec<SwarmCost>,
}

/// The bare step with the vehicle's force left as set once.
pub const BARE_UNTOUCHED: &str = "bare rapier step, force left untouched";
/// The bare step with the force set anew every step.
pub const BARE: &str = "bare rapier step";
/// rapier replaying the closed loop's forces.
pub const REPLAY: &str = "rapier step + forces, replaying the closed loop";
/// The closed loop without a log.
pub const CLOSED_LOOP: &str = "closed loop, no logging";
/// A sensor world's closed loop on the true state.
pub const TRUTH: &str = "closed loop on the true state (sensors and EKF off)";
/// The closed loop into a [`Recording`].
pub const RECORDING: &str = "closed loop, in-memory recording";
/// A camera or lidar world without its ray sensors.
pub const BLIND: &str = "closed loop without its cameras and lidars";

/// The row of the MCAP log in `compression`.
pub fn mcap_row(compression: LogCompression) -> &'static str {
    match compression {
        LogCompression::None => "closed loop, MCAP (control rate, none)",
        LogCompression::Lz4 => "closed loop, MCAP (control rate, lz4)",
        LogCompression::Zstd => "closed loop, MCAP (control rate, zstd)",
    }
}

/// One measurement of a world: the backend, what was timed, and its figures.
type Measured = (BackendKind, &'static str, Timed);

/// The MCAP log's sizes of a world, per backend, in the order of [`COMPRESSIONS`].
type LogSizes = Vec<(BackendKind, Vec<LogSize>)>;

/// The bare rapier step: the vehicle body held up by a constant force, among the world's
/// obstacles, nothing else. Once with the force set anew every step, as the closed loop sets its
/// forces (rapier then marks the body modified), once with it left as set.
fn measure_bare(
    count: AllocationCounter,
    base: &Scenario,
    steps: u64,
    out: &mut Vec<Measured>,
) -> Result<(), ExperimentError> {
    let hold = Vector3::new(0.0, 0.0, base.model().mass_kg() * base.model().gravity_m_s2);
    let mut bare = bare_rapier(base)?;
    bare.hold_force_world(&hold);
    let t = timed(
        count,
        || {
            bare.step_bare();
            Ok(true)
        },
        steps,
    )?;
    out.push((BackendKind::Rapier, BARE_UNTOUCHED, t));
    let mut bare = bare_rapier(base)?;
    let t = timed(
        count,
        || {
            bare.hold_force_world(&hold);
            bare.step_bare();
            Ok(true)
        },
        steps,
    )?;
    out.push((BackendKind::Rapier, BARE, t));
    Ok(())
}

/// The closed loop of `base` on `backend`: unlogged, on the true state and blind where the
/// world has sensors or cameras, recorded, and logged in each compression (the log sizes
/// returned per compression).
fn measure_closed_loop(
    count: AllocationCounter,
    base: &Scenario,
    backend: BackendKind,
    steps: u64,
    out: &mut Vec<Measured>,
) -> Result<Vec<LogSize>, ExperimentError> {
    let mut s = base.clone();
    s.set_backend(backend);
    out.push((
        backend,
        CLOSED_LOOP,
        time_run(count, &s, steps, &mut NullSink)?,
    ));
    if s.config().stack.sensing.is_some() {
        let mut truth = s.clone();
        truth.set_sensing(None);
        out.push((
            backend,
            TRUTH,
            time_run(count, &truth, steps, &mut NullSink)?,
        ));
    }
    if !s.config().plant.ray_sensors.is_empty() {
        let mut blind = s.clone();
        blind.remove_ray_sensors();
        out.push((
            backend,
            BLIND,
            time_run(count, &blind, steps, &mut NullSink)?,
        ));
    }
    let mut rec = Recording::with_capacity(steps as usize + 1);
    out.push((backend, RECORDING, time_run(count, &s, steps, &mut rec)?));
    let mut sizes = Vec::new();
    for compression in COMPRESSIONS {
        let (t, size) = log_cost::time_mcap(count, &s, steps, compression)?;
        out.push((backend, mcap_row(compression), t));
        sizes.push(size);
    }
    Ok(sizes)
}

/// Every measurement of one world, once, and the log's sizes per backend and compression.
fn measure_world(
    count: AllocationCounter,
    base: &Scenario,
    steps: u64,
    recorded: &ClosedLoopForces,
) -> Result<(Vec<Measured>, LogSizes), ExperimentError> {
    let mut out = Vec::new();
    measure_bare(count, base, steps, &mut out)?;
    // The rapier step along the closed loop's own path: the external forces the closed loop
    // applied, replayed step by step on a fresh body with nothing else (no controller, no
    // observers, no sensing, no contact checks). A moving body costs rapier more than a
    // hovering one (broad phase, pairs near obstacles), so this is the fair "bare" figure for
    // the closed loop's motion; the replay must retrace the recorded path bit for bit.
    out.push((
        BackendKind::Rapier,
        REPLAY,
        replay_closed_loop(count, base, recorded)?,
    ));
    let mut sizes = Vec::new();
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        sizes.push((
            backend,
            measure_closed_loop(count, base, backend, steps, &mut out)?,
        ));
    }
    Ok((out, sizes))
}

/// The ratios of `world` from its rows.
fn ratios(world: &str, rows: &[BenchRow], sizes: &LogSizes, physics_rate_hz: f64) -> WorldRatios {
    let find = |backend: &str, what: &str| {
        rows.iter()
            .find(|r| r.world == world && r.backend == backend && r.what == what)
    };
    let row = |backend: &str, what: &str| find(backend, what).expect("every measurement is taken");
    let closed = row("rapier", CLOSED_LOOP);
    let bare = row("rapier", BARE);
    let mut mcap = Vec::new();
    for (backend, per_compression) in sizes {
        let name = backend.to_string();
        let unlogged = row(&name, CLOSED_LOOP).us_per_step;
        for (compression, size) in COMPRESSIONS.iter().zip(per_compression) {
            let logged = row(&name, mcap_row(*compression)).us_per_step;
            mcap.push(McapCost {
                backend: name.clone(),
                compression: compression_name(*compression),
                over_closed_loop: logged / unlogged,
                added_us_per_step: logged - unlogged,
                file_bytes_per_flight_s: size.file_bytes_per_step * physics_rate_hz,
            });
        }
    }
    let over = |what: &str, backend: &str| {
        find(backend, what).map(|t| row(backend, CLOSED_LOOP).us_per_step / t.us_per_step)
    };
    WorldRatios {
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
        mcap,
        mcap_payload_bytes_per_step: sizes
            .first()
            .and_then(|(_, s)| s.first())
            .map_or(f64::NAN, |s| s.payload_bytes_per_step),
        sensing_over_truth_model: over(TRUTH, "model"),
        sensing_over_truth_rapier: over(TRUTH, "rapier"),
        ray_sensors_over_blind_rapier: over(BLIND, "rapier"),
        ray_sensors_over_blind_model: over(BLIND, "model"),
        depth_image_us: None,
        lidar_scan_us: None,
    }
}

/// Keeps the fastest of each measurement across the repeats, in `rows` from `first` on.
fn keep_fastest(
    rows: &mut Vec<BenchRow>,
    first: usize,
    world: &str,
    dt_us: f64,
    measured: Vec<Measured>,
) {
    for (i, (backend, what, (n, secs, allocations))) in measured.into_iter().enumerate() {
        let us = secs * 1e6 / n.max(1) as f64;
        let allocations_per_step = allocations.map(|a| a as f64 / n.max(1) as f64);
        match rows.get_mut(first + i) {
            Some(row) if row.us_per_step <= us => {}
            Some(row) => {
                row.us_per_step = us;
                row.real_time_factor = dt_us / us;
            }
            None => rows.push(BenchRow {
                world: world.to_string(),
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

/// Measures every world of `worlds` as [`BenchOptions`] say.
pub fn bench(worlds: &[Scenario], options: &BenchOptions) -> Result<BenchReport, ExperimentError> {
    let count = options.allocations;
    let mut rows: Vec<BenchRow> = Vec::new();
    let mut all_ratios = Vec::new();
    for base in worlds {
        let physics_rate_hz = base.config().physics_rate_hz;
        let steps = options.steps.min(base.config().total_steps()).max(1);
        let recorded = record_closed_loop(count, base, steps)?;
        let first = rows.len();
        let mut sizes = Vec::new();
        for _ in 0..options.repeat {
            let (measured, log_sizes) = measure_world(count, base, steps, &recorded)?;
            sizes = log_sizes;
            keep_fastest(
                &mut rows,
                first,
                base.name(),
                1e6 / physics_rate_hz,
                measured,
            );
        }
        let mut world_ratios = ratios(base.name(), &rows, &sizes, physics_rate_hz);
        (world_ratios.depth_image_us, world_ratios.lidar_scan_us) =
            ray_sensors::time_ray_sensors(base, options.repeat)?;
        all_ratios.push(world_ratios);
    }
    Ok(BenchReport {
        repeat: options.repeat,
        rows,
        ratios: all_ratios,
        swarm: Vec::new(),
    })
}
