//! `quadsim run`: flies a world and its variants ([`quadsim_experiments::run`]), draws the
//! figures, and reports the run as text or JSON (and into `summary.json`); a swarm world
//! (`[[vehicles]]`) is flown by [`quadsim_experiments::fly_swarm`].

mod args;
mod live;
pub(crate) mod swarm;
mod text;

use std::path::{Path, PathBuf};

use anyhow::Context;
use quadsim_experiments::{Flight, Preflight, RunOptions};
use quadsim_world::Scenario;

pub use args::RunArgs;
pub(crate) use live::{LiveRun, Pace, Speed};

use crate::Failure;
use crate::hooks::CliHooks;
use crate::progress::Progress;

pub(crate) fn run(args: &RunArgs) -> Result<(), Failure> {
    if std::fs::read_to_string(&args.world).is_ok_and(|t| quadsim_world::SwarmWorld::is_swarm(&t)) {
        return swarm::run(args);
    }
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    let preflight = Preflight::check(&scenario)?;
    for w in &preflight.warnings {
        eprintln!("{w}");
    }
    let mcap = args.mcap_options()?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(scenario.name(), args.out.as_deref()));
    let quiet = args.quiet || args.json;
    let live = match (args.live, &folder) {
        (false, _) => None,
        (true, None) => {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "--live with --no-log: the live view is fed by the log; allowed: --live without --no-log"
            )));
        }
        (true, Some(_)) => Some(live::LiveRun::start(
            args.port,
            args.speed,
            scenario.name(),
        )?),
    };
    let mut bag = open_bag(args, &scenario, folder.as_deref())?;
    let progress = Progress::new(scenario.name(), scenario.config().duration_s, quiet);
    let hooks = CliHooks::new(progress, live.as_ref().map(|l| &l.pace));
    let options = RunOptions {
        log_dir: folder.as_deref(),
        mcap,
        controller: None,
        tee: live.as_ref().map(|l| l.view.tee()),
        sink: bag.as_mut().map(|b| b as &mut dyn quadsim_core::LogSink),
    };
    let flown = quadsim_experiments::run(&scenario, &preflight, options, &hooks);
    hooks.finish();
    if let Some(live) = live {
        live.view.stop();
    }
    let flown = flown?;
    let mut report = flown.report;
    if let Some(bag) = &bag {
        report.files.push(bag.folder().display().to_string());
    }
    let plot_dir = args.plots.clone().or_else(|| folder.clone());
    if let Some(dir) = plot_dir.filter(|_| !args.no_plots && !flown.main.recording.is_empty()) {
        let figures = draw(&dir, &scenario, &flown.main, &flown.variants)?;
        report
            .files
            .extend(figures.iter().map(|p| p.display().to_string()));
    }
    let json = write_summary(folder.as_deref(), &mut report, &scenario)?;
    if args.json {
        println!("{json}");
    } else {
        text::print(&report);
    }
    if report.interrupted() {
        return Err(Failure {
            code: 130,
            error: anyhow::anyhow!(
                "{} (the log and summary are written)",
                report.outcome_message
            ),
        });
    }
    Ok(())
}

/// The report as JSON, written as `summary.json` into `folder` (when the run has one) beside
/// `config.toml`: the run's configuration as it was flown, every default written out (what
/// `toml::from_str::<quadsim::sim::SimulationConfig>` reads back, to fly it again from Rust).
fn write_summary(
    folder: Option<&std::path::Path>,
    report: &mut quadsim_experiments::RunReport,
    scenario: &Scenario,
) -> Result<String, Failure> {
    let Some(dir) = folder else {
        return Ok(serde_json::to_string_pretty(report).context("encoding the summary")?);
    };
    let (summary, config) = (dir.join("summary.json"), dir.join("config.toml"));
    report.files.extend(
        [&config, &summary]
            .into_iter()
            .map(|p| p.display().to_string()),
    );
    let text = toml::to_string(scenario.config()).context("encoding the configuration")?;
    std::fs::write(&config, text).with_context(|| format!("writing {}", config.display()))?;
    let json = serde_json::to_string_pretty(report).context("encoding the summary")?;
    std::fs::write(&summary, format!("{json}\n"))
        .with_context(|| format!("writing {}", summary.display()))?;
    Ok(json)
}

/// A ROS 2 bag (none can be made in a tool built without the `ros2` feature).
#[cfg(feature = "ros2")]
pub(crate) type Bag = quadsim_ros2::BagSink;
/// A ROS 2 bag (none can be made in a tool built without the `ros2` feature).
#[cfg(not(feature = "ros2"))]
pub(crate) type Bag = crate::ros2::NoBag;
/// A swarm's ROS 2 bag (none without the `ros2` feature).
#[cfg(feature = "ros2")]
pub(crate) type SwarmBag = quadsim_ros2::SwarmBag;
/// A swarm's ROS 2 bag (none without the `ros2` feature).
#[cfg(not(feature = "ros2"))]
pub(crate) type SwarmBag = crate::ros2::NoBag;

/// The run's ROS 2 bag (`--bag`): `bag/` in the run's folder.
pub(crate) fn open_bag(
    args: &RunArgs,
    scenario: &quadsim_world::Scenario,
    folder: Option<&std::path::Path>,
) -> Result<Option<Bag>, Failure> {
    match bag_folder(args, folder)? {
        Some(bag) => crate::ros2::create_bag(scenario, &bag, args.bag_rate, "quad").map(Some),
        None => Ok(None),
    }
}

/// Where `--bag` goes (`bag/` in the run's folder; none without `--bag`), its rate checked.
pub(crate) fn bag_folder(
    args: &RunArgs,
    folder: Option<&std::path::Path>,
) -> Result<Option<std::path::PathBuf>, Failure> {
    if !args.bag {
        return Ok(None);
    }
    let Some(folder) = folder else {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--bag with --no-log: the bag goes into the run's folder; allowed: --bag without --no-log"
        )));
    };
    if !(args.bag_rate.is_finite() && args.bag_rate > 0.0) {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--bag-rate {}: allowed: a finite number > 0 (Hz)",
            args.bag_rate
        )));
    }
    Ok(Some(folder.join("bag")))
}

/// A run's report as `quadsim run` prints it.
pub(crate) fn print_report(report: &quadsim_experiments::RunReport) {
    text::print(report);
}

/// The paper's figures of the main run, with the variants beside it, into `dir`.
fn draw(
    dir: &Path,
    scenario: &Scenario,
    main: &Flight,
    variants: &[(Scenario, Flight)],
) -> Result<Vec<PathBuf>, Failure> {
    let series = quadsim_plot::FlightSeries::from_recording(
        scenario.name(),
        &main.recording,
        scenario.obstacles(),
    );
    let others: Vec<_> = variants
        .iter()
        .map(|(v, f)| quadsim_plot::FlightSeries::from_recording(v.name(), &f.recording, &[]))
        .collect();
    let files = quadsim_plot::write_figures(dir, &series, &others)
        .with_context(|| format!("drawing the figures into {}", dir.display()))?;
    Ok(files)
}
