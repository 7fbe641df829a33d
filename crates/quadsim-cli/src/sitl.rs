//! `quadsim sitl ardupilot <world>`: the world's plant flown by ArduPilot's SITL over its JSON
//! backend, in lockstep; one log and one report per run (the firmware's restart starts the world
//! again).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Args, Subcommand};
use quadsim_experiments::{FlightOptions, Preflight, RunReport};
use quadsim_mcap::McapOptions;
use quadsim_sitl::{ArduPilotStack, JsonLink, fly_json};
use quadsim_world::Scenario;

use crate::Failure;
use crate::hooks::CliHooks;
use crate::progress::Progress;

/// `quadsim sitl <firmware> <world>`.
#[derive(Debug, Args)]
pub struct SitlArgs {
    #[command(subcommand)]
    firmware: Firmware,
}

#[derive(Debug, Subcommand)]
enum Firmware {
    /// ArduPilot's SITL (ArduCopter: `arducopter --model JSON:127.0.0.1`, parameters from
    /// models/ardupilot/iris.parm) over its JSON backend, in lockstep: quadsim listens on UDP,
    /// steps the world over each of the firmware's frames and answers with its flight dynamics.
    Ardupilot(ArduPilotArgs),
}

#[derive(Debug, Args)]
struct ArduPilotArgs {
    /// The world file (its vehicle, obstacles, wind and reference; its controller is not used).
    world: PathBuf,
    /// Where to listen for the firmware's servo packets.
    #[arg(long, value_name = "ADDRESS", default_value = "127.0.0.1:9002")]
    listen: String,
    /// Seconds of wall-clock silence after which the run ends (`firmware_silent`).
    #[arg(long, value_name = "S", default_value_t = 15.0)]
    silence_s: f64,
    /// Write the runs' files (run.mcap, run-1.mcap after a restart, …, summary.json) into DIR
    /// instead of runs/<world>-<UTC time>/.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write no files.
    #[arg(long)]
    no_log: bool,
    /// Print JSON instead of the human summary.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

pub(crate) fn sitl(args: &SitlArgs) -> Result<(), Failure> {
    match &args.firmware {
        Firmware::Ardupilot(a) => ardupilot(a),
    }
}

fn ardupilot(args: &ArduPilotArgs) -> Result<(), Failure> {
    if !(args.silence_s.is_finite() && args.silence_s >= 0.001) {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--silence-s {}: allowed: a finite number of seconds >= 0.001",
            args.silence_s
        )));
    }
    let scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    let preflight = Preflight::check(&scenario)?;
    for w in &preflight.warnings {
        eprintln!("{w}");
    }
    let mut link = JsonLink::bind(&args.listen)
        .map_err(|e| Failure::bad_input(anyhow::anyhow!("--listen {}: {e}", args.listen)))?;
    link.set_silence_timeout(Duration::from_secs_f64(args.silence_s))
        .context("setting the socket's timeout")?;
    let address = link.local_addr().context("reading the socket's address")?;
    let link = Arc::new(Mutex::new(link));
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(scenario.name(), args.out.as_deref()));
    let quiet = args.quiet || args.json;
    if !quiet {
        eprintln!(
            "listening for ArduPilot's JSON backend on udp://{address}: start the firmware with \
             `--model JSON:{}` (parameters: models/ardupilot/iris.parm)",
            address.ip()
        );
    }
    let started = Instant::now();
    let mut reports = Vec::new();
    let runs = fly_json(&link, |k, link| -> Result<_, Failure> {
        let stack = ArduPilotStack::for_model(
            link,
            scenario.model(),
            scenario.config().physics_rate_hz,
            scenario.trajectory(),
        );
        let log_path = folder.as_ref().map(|d| match k {
            0 => d.join("run.mcap"),
            k => d.join(format!("run-{k}.mcap")),
        });
        let progress = Progress::new(scenario.name(), scenario.config().duration_s, quiet);
        let hooks = CliHooks::new(progress, None);
        let flight = quadsim_experiments::fly(
            &scenario,
            FlightOptions {
                flight_stack: Some(Box::new(stack)),
                log: log_path.as_deref().map(|p| (p, McapOptions::default())),
                warnings: &preflight.warnings,
                ..FlightOptions::default()
            },
            &hooks,
        );
        hooks.finish();
        let flight = flight?;
        let files = log_path.iter().cloned().collect();
        reports.push(RunReport::new(
            &scenario,
            &flight,
            &[],
            preflight.certified,
            log_path,
            files,
        ));
        Ok(flight.summary)
    })?;
    let wall_s = started.elapsed().as_secs_f64();
    let stats = *link
        .lock()
        .map_err(|_| anyhow::anyhow!("the link's lock"))?
        .stats();
    let flown_s: f64 = runs.iter().map(|r| r.sim_time_s).sum();
    let timing = serde_json::json!({
        "frames": stats.lockstep.frames,
        "frames_repeated": stats.lockstep.repeats,
        "frames_lost": stats.lockstep.lost,
        "firmware_restarts": stats.lockstep.resets,
        "datagrams_dropped": stats.dropped,
        "flown_s": flown_s,
        "wall_s": wall_s,
        "real_time_factor": if wall_s > 0.0 { flown_s / wall_s } else { 0.0 },
    });
    let summary = serde_json::json!({ "runs": reports, "link": timing });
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
        for report in &reports {
            crate::run::print_report(report);
            println!();
        }
        println!(
            "firmware: {} frames ({} repeated, {} lost), {} restarts, {} datagrams dropped; \
             {flown_s:.2} s flown in {wall_s:.2} s (x{:.2} real time)",
            stats.lockstep.frames,
            stats.lockstep.repeats,
            stats.lockstep.lost,
            stats.lockstep.resets,
            stats.dropped,
            if wall_s > 0.0 { flown_s / wall_s } else { 0.0 },
        );
    }
    Ok(())
}
