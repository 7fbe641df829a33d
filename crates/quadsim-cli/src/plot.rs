//! `quadsim plot run.mcap [more.mcap …] [--out DIR]`.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_mcap::McapLog;
use quadsim_plot::FlightSeries;

use crate::Failure;

/// `quadsim plot <log>…`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// MCAP logs: the first is the main flight; all are overlaid in Fig. 5. The `variant-*.mcap`
    /// files beside the first are added automatically.
    #[arg(required = true)]
    logs: Vec<PathBuf>,
    /// Folder for the figures (default: the first log's folder).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Of a swarm's log: the paper's figures of this vehicle (default: the swarm's figures).
    #[arg(long, value_name = "NAME")]
    vehicle: Option<String>,
}

fn series(path: &PathBuf) -> Result<FlightSeries, Failure> {
    let log = McapLog::open(path).map_err(Failure::bad_input)?;
    let name = log
        .metadata
        .get("quadsim")
        .and_then(|m| m.get("world"))
        .cloned()
        .unwrap_or_else(|| path.display().to_string());
    let name = match path.file_stem().and_then(|s| s.to_str()) {
        Some(stem) if stem.starts_with("variant-") => {
            stem.trim_start_matches("variant-").to_string()
        }
        _ => name,
    };
    let series = FlightSeries::from_mcap(&name, &log).map_err(Failure::bad_input)?;
    if series.time_s.len() < 2 {
        // A log cut before its second state (a crash at the start): nothing to draw is bad
        // input, as an unreadable file is.
        return Err(Failure::bad_input(anyhow::anyhow!(
            "{}: nothing to plot: the log holds {} message(s) of {}{}",
            path.display(),
            series.time_s.len(),
            quadsim_mcap::channels::STATE.topic,
            log.unfinished
                .as_ref()
                .map_or(String::new(), |why| format!(" (unfinished: {why})"))
        )));
    }
    Ok(series)
}

/// A swarm's log (`quadsim run` of a `[[vehicles]]` world): its figures, every vehicle's flight
/// read from its channels, its radius from its metadata.
fn plot_swarm(args: &PlotArgs, log: &McapLog) -> Result<(), Failure> {
    let first = &args.logs[0];
    if args.logs.len() > 1 {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "{}: a swarm's log is plotted alone; allowed: one swarm log",
            first.display()
        )));
    }
    let names = log.vehicles();
    if let Some(name) = &args.vehicle {
        if !names.contains(&name.as_str()) {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "{}: --vehicle {name}: no such vehicle; allowed: {}",
                first.display(),
                names.join(", ")
            )));
        }
        let flight = FlightSeries::from_swarm_mcap(log, name).map_err(Failure::bad_input)?;
        let dir = figure_folder(args);
        let files = quadsim_plot::write_figures(&dir, &flight, &[])
            .with_context(|| format!("drawing the figures into {}", dir.display()))?;
        for f in files {
            println!("{}", f.display());
        }
        return Ok(());
    }
    let mut vehicles = Vec::new();
    for name in names {
        let flight = FlightSeries::from_swarm_mcap(log, name).map_err(Failure::bad_input)?;
        let radius_m = log
            .metadata
            .get(&quadsim_mcap::vehicle_metadata_name(name))
            .and_then(|m| m.get("vehicle_radius_m"))
            .and_then(|r| r.parse().ok())
            .unwrap_or(0.0);
        vehicles.push(quadsim_plot::SwarmVehicleSeries { flight, radius_m });
    }
    let dir = figure_folder(args);
    let files = quadsim_plot::write_swarm_figures(&dir, &vehicles, None)
        .with_context(|| format!("drawing the figures into {}", dir.display()))?;
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}

/// Where the figures go: `--out`, else the first log's folder.
fn figure_folder(args: &PlotArgs) -> PathBuf {
    args.out
        .clone()
        .or_else(|| args.logs[0].parent().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("."))
}

pub(crate) fn plot(args: &PlotArgs) -> Result<(), Failure> {
    let first = &args.logs[0];
    let log = McapLog::open(first).map_err(Failure::bad_input)?;
    if !log.vehicles().is_empty() {
        return plot_swarm(args, &log);
    }
    if let Some(name) = &args.vehicle {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "{}: --vehicle {name}: not a swarm's log (it has no vehicles); allowed: without \
             --vehicle",
            first.display()
        )));
    }
    let main = series(first)?;
    let mut paths: Vec<PathBuf> = args.logs[1..].to_vec();
    if let Some(dir) = first.parent()
        && let Ok(entries) = std::fs::read_dir(if dir.as_os_str().is_empty() {
            std::path::Path::new(".")
        } else {
            dir
        })
    {
        let mut siblings: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("variant-") && n.ends_with(".mcap"))
                    && !paths.contains(p)
                    && p != first
            })
            .collect();
        siblings.sort();
        paths.extend(siblings);
    }
    let others = paths.iter().map(series).collect::<Result<Vec<_>, _>>()?;
    let dir = figure_folder(args);
    let files = quadsim_plot::write_figures(&dir, &main, &others)
        .with_context(|| format!("drawing the figures into {}", dir.display()))?;
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
