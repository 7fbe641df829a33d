//! `quadsim ros2 <world>`: the world flown with a ROS 2 node in its loop (quadsim the clock),
//! one log and one report.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use quadsim_experiments::{FlightOptions, Preflight, RunReport};
use quadsim_mcap::McapOptions;
use quadsim_ros2::{
    BridgeOptions, ClockMode, ExchangeStats, InputLevel, Ros2Attachment, Ros2Options, VehicleFrames,
};
use quadsim_world::Scenario;

use crate::Failure;
use crate::hooks::CliHooks;
use crate::progress::Progress;

mod swarm;

/// `quadsim ros2 <world>`.
#[derive(Debug, Args)]
pub struct Ros2Args {
    /// The world file (its vehicle, obstacles, sensors and, for set-point inputs, its
    /// controller).
    world: PathBuf,
    /// What the node commands: `wrench` (thrust and body torques on cmd_wrench, the node is the
    /// controller), `rotor_speeds` (cmd_rotor_speeds), `pose` (position set-points on cmd_pose,
    /// flown by the world's controller) or `velocity` (cmd_vel).
    #[arg(long, value_name = "LEVEL", default_value = "wrench")]
    input: String,
    /// `lockstep` (each exchange waits for the command stamped with its time), `real_time`, or
    /// `fast` (as fast as possible, the last command held).
    #[arg(long, value_name = "CLOCK", default_value = "lockstep")]
    clock: String,
    /// Exchanges with the node per second of sim time (default: the world's control rate for
    /// wrench and rotor speeds, 50 Hz for set-points); must divide the physics rate.
    #[arg(long, value_name = "HZ")]
    rate_hz: Option<f64>,
    /// In lockstep, the wall-clock seconds without a command after which the run ends
    /// `node_silent` (the first exchange waits at least 60 s for the node to start).
    #[arg(long, value_name = "S", default_value_t = 10.0)]
    timeout_s: f64,
    /// The DDS domain (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long, value_name = "ID")]
    domain_id: Option<u16>,
    /// The vehicle's namespace: its topics are /<namespace>/odom, … (default `quad`; a swarm's
    /// vehicles are each under their own name)
    #[arg(long, value_name = "NS")]
    namespace: Option<String>,
    /// This duration instead of the world's, s.
    #[arg(long, value_name = "S")]
    duration_s: Option<f64>,
    /// Write the run's files (run.mcap, summary.json) into DIR instead of
    /// runs/<world>-<UTC time>/.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write no files.
    #[arg(long)]
    no_log: bool,
    /// Also record the run as a ROS 2 bag of the topics published: `bag/` in the run's folder.
    #[arg(long)]
    bag: bool,
    /// Print JSON instead of the human summary.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

/// The vehicle's namespace: `--namespace`, else `quad`.
fn namespace(args: &Ros2Args) -> &str {
    args.namespace.as_deref().unwrap_or("quad")
}

pub(crate) fn options(args: &Ros2Args) -> Result<Ros2Options, Failure> {
    let input = InputLevel::from_name(&args.input).ok_or_else(|| {
        Failure::bad_input(anyhow::anyhow!(
            "--input {}: allowed: {}",
            args.input,
            InputLevel::ALL.map(InputLevel::name).join(", ")
        ))
    })?;
    if !(args.timeout_s.is_finite() && args.timeout_s >= 0.001) {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--timeout-s {}: allowed: a finite number of seconds >= 0.001",
            args.timeout_s
        )));
    }
    let clock = match args.clock.as_str() {
        "lockstep" => ClockMode::Lockstep {
            timeout: Duration::from_secs_f64(args.timeout_s),
        },
        "real_time" => ClockMode::RealTime,
        "fast" => ClockMode::AsFastAsPossible,
        other => {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "--clock {other}: allowed: lockstep, real_time, fast"
            )));
        }
    };
    Ok(Ros2Options {
        bridge: BridgeOptions {
            domain_id: args.domain_id,
            namespace: namespace(args).to_string(),
            ..BridgeOptions::default()
        },
        input,
        clock,
        rate_hz: args.rate_hz,
        frames: VehicleFrames::default(),
        clock_publisher: quadsim_ros2::ClockPublisher::default(),
    })
}

/// `--duration-s`, checked.
fn duration_s(args: &Ros2Args) -> Result<Option<f64>, Failure> {
    match args.duration_s {
        Some(d) if !(d.is_finite() && d > 0.0) => Err(Failure::bad_input(anyhow::anyhow!(
            "--duration-s {d}: allowed: a finite number of seconds > 0"
        ))),
        d => Ok(d),
    }
}

/// The world of `args`, its duration as `--duration-s` says, and its preflight check (the
/// warnings printed).
fn load_world(args: &Ros2Args) -> Result<(Scenario, Preflight), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(d) = duration_s(args)? {
        scenario.set_duration_s(d);
    }
    let preflight = Preflight::check(&scenario)?;
    for w in &preflight.warnings {
        eprintln!("{w}");
    }
    Ok((scenario, preflight))
}

/// The bag of `--bag` in the run's folder.
fn open_bag(
    args: &Ros2Args,
    scenario: &Scenario,
    folder: Option<&std::path::Path>,
) -> Result<Option<quadsim_ros2::BagSink>, Failure> {
    match (folder, args.bag) {
        (Some(dir), true) => {
            create_bag(scenario, &dir.join("bag"), 100.0, namespace(args)).map(Some)
        }
        (None, true) => Err(Failure::bad_input(anyhow::anyhow!(
            "--bag with --no-log: the bag goes into the run's folder; allowed: --bag without --no-log"
        ))),
        _ => Ok(None),
    }
}

fn announce(args: &Ros2Args, options: &Ros2Options) {
    eprintln!(
        "quadsim on ROS 2 (domain {}): /clock, /tf, /{ns}/odom, /{ns}/pose, /{ns}/imu, \
         /{ns}/rotor_speeds; commands on /{ns}/{} ({}, {})",
        args.domain_id
            .unwrap_or_else(|| quadsim_ros2::domain_id_from_env().unwrap_or(0)),
        options.input.topic(),
        options.input.name(),
        options.clock.name(),
        ns = namespace(args).trim_matches('/'),
    );
}

pub(crate) fn ros2(args: &Ros2Args) -> Result<(), Failure> {
    let options = options(args)?;
    if std::fs::read_to_string(&args.world).is_ok_and(|t| quadsim_world::SwarmWorld::is_swarm(&t)) {
        return swarm::ros2_swarm(args, &options);
    }
    let (scenario, preflight) = load_world(args)?;
    let mut attachment = Ros2Attachment::new(&options, scenario.config(), scenario.model().clone())
        .map_err(|e| Failure::bad_input(anyhow::anyhow!("{}: {e}", args.world.display())))?;
    let stats = attachment.stats();
    let mut sink = attachment.take_sink();
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(scenario.name(), args.out.as_deref()));
    let log_path = folder.as_ref().map(|d| d.join("run.mcap"));
    let mut bag = open_bag(args, &scenario, folder.as_deref())?;
    let quiet = args.quiet || args.json;
    if !quiet {
        announce(args, &options);
    }
    let progress = Progress::new(scenario.name(), scenario.config().duration_s, quiet);
    let hooks = CliHooks::new(progress, None);
    let started = Instant::now();
    let flight = quadsim_experiments::fly(
        &scenario,
        FlightOptions {
            log: log_path.as_deref().map(|p| (p, McapOptions::default())),
            warnings: &preflight.warnings,
            prepare: Some(Box::new(move |b| attachment.apply(b))),
            sink: Some(&mut quadsim_core::Tee(sink.as_mut(), bag.as_mut())),
            ..FlightOptions::default()
        },
        &hooks,
    );
    hooks.finish();
    let flight = flight?;
    let wall_s = started.elapsed().as_secs_f64();
    let mut files: Vec<PathBuf> = log_path.iter().cloned().collect();
    files.extend(bag.as_ref().map(|b| b.folder().to_path_buf()));
    let report = RunReport::new(
        &scenario,
        &flight,
        &[],
        preflight.certified,
        log_path,
        files,
    );
    let exchanges = exchange_report(&stats.snapshot(), flight.summary.sim_time_s, wall_s);
    let summary = serde_json::json!({ "run": report, "ros2": exchanges });
    let json = serde_json::to_string_pretty(&summary).context("encoding the summary")?;
    if let Some(dir) = &folder {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let path = dir.join("summary.json");
        std::fs::write(&path, format!("{json}\n"))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{json}");
    } else {
        print_summary(&report, &exchanges, wall_s);
    }
    Ok(())
}

fn print_summary(report: &RunReport, exchanges: &serde_json::Value, wall_s: f64) {
    crate::run::print_report(report);
    println!();
    print_exchanges("ROS 2", exchanges, wall_s);
}

/// One line of the exchanges with the node(s) named `who`.
pub(crate) fn print_exchanges(who: &str, exchanges: &serde_json::Value, wall_s: f64) {
    println!(
        "{who}: {} exchanges ({} refused, {} stale) in {wall_s:.2} s wall, {:.0} control periods \
         a second; round trip p50 {:.2} ms, p99 {:.2} ms",
        exchanges["exchanges"],
        exchanges["refused"],
        exchanges["stale"],
        exchanges["periods_per_s"].as_f64().unwrap_or(0.0),
        exchanges["round_trip_p50_ms"].as_f64().unwrap_or(f64::NAN),
        exchanges["round_trip_p99_ms"].as_f64().unwrap_or(f64::NAN),
    );
    if let Some(r) = exchanges["last_refusal"].as_str() {
        println!("last refused command: {r}");
    }
}

/// A ROS 2 bag of `scenario`'s run in `folder`, its state topics at `rate_hz`.
pub(crate) fn create_bag(
    scenario: &Scenario,
    folder: &std::path::Path,
    rate_hz: f64,
    namespace: &str,
) -> Result<quadsim_ros2::BagSink, Failure> {
    quadsim_ros2::BagSink::create(
        folder,
        scenario.model().clone(),
        &scenario.config().plant,
        1.0 / scenario.config().physics_rate_hz,
        quadsim_ros2::BagOptions {
            namespace: namespace.to_string(),
            state_rate_hz: rate_hz,
            imu_covariances: scenario.config().stack.sensing.as_ref().map(|s| {
                quadsim_ros2::messages::imu_covariances(s, scenario.config().physics_rate_hz)
            }),
            ..quadsim_ros2::BagOptions::default()
        },
    )
    .map_err(|e| Failure::bad_input(anyhow::anyhow!("--bag: {e}")))
}

/// A ROS 2 bag of a swarm's run in `folder`: every vehicle under its name, the state topics at
/// `rate_hz`.
pub(crate) fn create_swarm_bag(
    world: &quadsim_world::SwarmWorld,
    folder: &std::path::Path,
    rate_hz: f64,
) -> Result<quadsim_ros2::SwarmBag, Failure> {
    let vehicles: Vec<quadsim_ros2::SwarmBagVehicle<'_>> = world
        .vehicles()
        .iter()
        .map(|(name, s)| {
            let config = s.config();
            quadsim_ros2::SwarmBagVehicle {
                name,
                model: s.model().clone(),
                plant: &config.plant,
                dt_s: 1.0 / config.physics_rate_hz,
                imu_covariances: config.stack.sensing.as_ref().map(|sensing| {
                    quadsim_ros2::messages::imu_covariances(sensing, config.physics_rate_hz)
                }),
            }
        })
        .collect();
    quadsim_ros2::SwarmBag::create(folder, &vehicles, rate_hz)
        .map_err(|e| Failure::bad_input(anyhow::anyhow!("--bag: {e}")))
}

/// Each vehicle's sink into `bag`.
pub(crate) fn swarm_bag_sinks(
    bag: &quadsim_ros2::SwarmBag,
) -> Vec<Box<dyn quadsim_core::LogSink + '_>> {
    bag.sinks()
        .into_iter()
        .map(|s| Box::new(s) as Box<dyn quadsim_core::LogSink + '_>)
        .collect()
}

/// The exchanges' counts and timing, for the summary.
pub(crate) fn exchange_report(stats: &ExchangeStats, sim_s: f64, wall_s: f64) -> serde_json::Value {
    let mut rt = stats.round_trips_us.clone();
    rt.sort_unstable();
    let quantile = |q: f64| -> Option<f64> {
        (!rt.is_empty()).then(|| {
            let i = ((rt.len() - 1) as f64 * q).round() as usize;
            f64::from(rt[i]) / 1e3
        })
    };
    serde_json::json!({
        "exchanges": stats.exchanges,
        "refused": stats.refused,
        "stale": stats.stale,
        "last_refusal": stats.last_refusal,
        "round_trip_p50_ms": quantile(0.5),
        "round_trip_p99_ms": quantile(0.99),
        "periods_per_s": if wall_s > 0.0 { stats.exchanges as f64 / wall_s } else { 0.0 },
        "sim_s": sim_s,
        "wall_s": wall_s,
    })
}
