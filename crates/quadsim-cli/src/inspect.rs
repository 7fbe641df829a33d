//! `quadsim inspect run.mcap`.

use std::path::PathBuf;

use clap::Args;
use quadsim_mcap::McapLog;

use crate::Failure;

/// `quadsim inspect <log>`.
#[derive(Debug, Args)]
pub struct InspectArgs {
    /// The MCAP log.
    log: PathBuf,
}

pub(crate) fn inspect(args: &InspectArgs) -> Result<(), Failure> {
    let log = McapLog::open(&args.log).map_err(Failure::bad_input)?;
    println!("log        {}", log.path().display());
    if let Some(why) = &log.unfinished {
        println!("unfinished the log was never finished ({why}); what follows was recovered");
    }
    if let Some(m) = log.metadata.get("quadsim") {
        let get = |k: &str| m.get(k).map_or("?", String::as_str);
        println!(
            "world      {} ({})   backend {}   controller {}   vehicle {}",
            get("world"),
            get("world_path"),
            get("backend"),
            get("controller"),
            get("vehicle")
        );
        println!(
            "rates      physics {} Hz, control {} Hz   seed {}   quadsim {}",
            get("physics_rate_hz"),
            get("control_rate_hz"),
            get("seed"),
            get("quadsim_version")
        );
    }
    println!(
        "duration   {:.3} s of messages ({:.3} to {:.3} s)",
        log.duration_s(),
        log.time_range_ns.0 as f64 * 1e-9,
        log.time_range_ns.1 as f64 * 1e-9
    );
    if let Some(s) = log.metadata.get("quadsim.summary") {
        for (k, v) in s {
            println!("summary    {k} = {v}");
        }
    }
    // A swarm's log: each vehicle's run under its name.
    for name in log.vehicles() {
        let vehicle = quadsim_mcap::vehicle_metadata_name(name);
        if let Some(m) = log.metadata.get(&vehicle) {
            let get = |k: &str| m.get(k).map_or("?", String::as_str);
            println!(
                "vehicle    {name}: controller {}   vehicle {}   frames {name}/base_link   topics /{name}/…",
                get("controller"),
                get("vehicle")
            );
        }
        if let Some(s) = log.metadata.get(&quadsim_mcap::vehicle_summary_name(name)) {
            for (k, v) in s {
                println!("summary    {name}: {k} = {v}");
            }
        }
    }
    println!();
    println!("{:<24} {:<26} {:>10}", "channel", "schema", "messages");
    for c in log.channels.values() {
        println!(
            "{:<24} {:<26} {:>10}",
            c.topic, c.schema_name, c.message_count
        );
    }
    Ok(())
}
