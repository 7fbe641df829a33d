//! `quadsim sitl ardupilot`: lockstep over ArduPilot's JSON backend, run after run while the
//! firmware restarts.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context;
use quadsim_experiments::RunReport;
use quadsim_sitl::{ArduPilotStack, JsonLink, LinkStats, fly_json};

use super::{ArduPilotArgs, fly_with, live_view, load_world, write_summary};
use crate::Failure;

pub(super) fn ardupilot(args: &ArduPilotArgs) -> Result<(), Failure> {
    let world = load_world(&args.world)?;
    let scenario = &world.0;
    let link = bind(args)?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(scenario.name(), args.out.as_deref()));
    if args.live.live && folder.is_none() {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--live with --no-log: the live view is fed by the log; allowed: --live without --no-log"
        )));
    }
    let live = live_view(&args.live, scenario.name())?;
    let quiet = args.quiet || args.json;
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
        let flight = fly_with(
            &world,
            Box::new(stack),
            log_path.as_deref(),
            live.as_ref(),
            quiet,
        )?;
        let files = log_path.iter().cloned().collect();
        reports.push(RunReport::new(
            scenario,
            &flight,
            &[],
            world.1.certified,
            log_path,
            files,
        ));
        Ok(flight.summary)
    })?;
    if let Some(live) = live {
        live.view.stop();
    }
    let wall_s = started.elapsed().as_secs_f64();
    let stats = *link
        .lock()
        .map_err(|_| anyhow::anyhow!("the link's lock"))?
        .stats();
    let flown_s: f64 = runs.iter().map(|r| r.sim_time_s).sum();
    let summary = serde_json::json!({ "runs": reports, "link": timing(&stats, flown_s, wall_s) });
    let json = write_summary(folder.as_deref(), &summary)?;
    if args.json {
        println!("{json}");
        return Ok(());
    }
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
        real_time(flown_s, wall_s),
    );
    Ok(())
}

/// The link on `--listen`, its silence timeout set, and where to point the firmware printed.
fn bind(args: &ArduPilotArgs) -> Result<Arc<Mutex<JsonLink>>, Failure> {
    if !(args.silence_s.is_finite() && args.silence_s >= 0.001) {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--silence-s {}: allowed: a finite number of seconds >= 0.001",
            args.silence_s
        )));
    }
    let mut link = JsonLink::bind(&args.listen)
        .map_err(|e| Failure::bad_input(anyhow::anyhow!("--listen {}: {e}", args.listen)))?;
    link.set_silence_timeout(Duration::from_secs_f64(args.silence_s))
        .context("setting the socket's timeout")?;
    let address = link.local_addr().context("reading the socket's address")?;
    if !(args.quiet || args.json) {
        eprintln!(
            "listening for ArduPilot's JSON backend on udp://{address}: start the firmware with \
             `--model JSON:{}` (parameters: models/ardupilot/iris.parm)",
            address.ip()
        );
    }
    Ok(Arc::new(Mutex::new(link)))
}

fn real_time(flown_s: f64, wall_s: f64) -> f64 {
    if wall_s > 0.0 { flown_s / wall_s } else { 0.0 }
}

/// The link's counts and timing, for the summary.
fn timing(stats: &LinkStats, flown_s: f64, wall_s: f64) -> serde_json::Value {
    serde_json::json!({
        "frames": stats.lockstep.frames,
        "frames_repeated": stats.lockstep.repeats,
        "frames_lost": stats.lockstep.lost,
        "firmware_restarts": stats.lockstep.resets,
        "datagrams_dropped": stats.dropped,
        "flown_s": flown_s,
        "wall_s": wall_s,
        "real_time_factor": real_time(flown_s, wall_s),
    })
}
