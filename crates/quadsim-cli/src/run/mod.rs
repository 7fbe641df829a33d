//! `quadsim run`: flies a world and its variants, draws the figures, and reports one
//! [`report::RunReport`] as text or JSON (and into `summary.json`).

mod args;
mod flight;
mod live;
mod report;
mod text;

use std::path::{Path, PathBuf};

use anyhow::Context;
use quadsim_world::Scenario;

pub use args::RunArgs;
pub(crate) use flight::paper_metrics;

use crate::Failure;
use flight::{Flight, fly};
use report::RunReport;

pub(crate) fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    let (warnings, certified) = preflight(&scenario)?;
    let options = args.mcap_options()?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(scenario.name(), args.out.as_deref()));
    let variants = scenario.variants().map_err(Failure::bad_input)?;
    let log_path = folder.as_ref().map(|d| d.join("run.mcap"));
    let quiet = args.quiet || args.json;
    crate::interrupt::install();
    let mut live = match (args.live, &log_path) {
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
    let main = flight::fly_with(
        &scenario,
        None,
        log_path.as_deref().map(|p| (p, options)),
        &warnings,
        quiet,
        live.as_mut(),
    );
    if let Some(live) = live {
        live.view.stop();
    }
    let main = main?;
    let interrupted = matches!(
        main.summary.outcome,
        quadsim_sim::Outcome::Interrupted { .. }
    );
    let mut flown_variants = Vec::new();
    if !interrupted {
        for v in variants {
            let path = folder
                .as_ref()
                .map(|d| d.join(format!("variant-{}.mcap", v.name())));
            let flight = fly(&v, path.as_deref().map(|p| (p, options)), &[], quiet)?;
            flown_variants.push((v, flight));
        }
    }
    let mut files: Vec<PathBuf> = log_path.iter().cloned().collect();
    let plot_dir = args.plots.clone().or_else(|| folder.clone());
    if let Some(dir) = plot_dir.filter(|_| !args.no_plots && !main.recording.is_empty()) {
        files.extend(draw(&dir, &scenario, &main, &flown_variants)?);
    }
    let summary_path = folder.as_ref().map(|d| d.join("summary.json"));
    files.extend(summary_path.iter().cloned());
    let report = RunReport::new(&scenario, main, &flown_variants, certified, log_path, files);
    let json = serde_json::to_string_pretty(&report).context("encoding the summary")?;
    if let Some(path) = &summary_path {
        std::fs::write(path, format!("{json}\n"))
            .with_context(|| format!("writing {}", path.display()))?;
    }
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

/// What `quadsim run --json` prints for `scenario` (without figures; the log `run.mcap` in
/// `log_dir` when given), and the main run's recording.
pub(crate) fn report_json(
    scenario: &Scenario,
    log_dir: Option<&Path>,
    controller: Option<Box<dyn quadsim_core::Controller>>,
) -> Result<(String, quadsim_log::Recording), Failure> {
    let (warnings, certified) = preflight(scenario)?;
    let log_path = log_dir.map(|d| d.join("run.mcap"));
    let options = quadsim_mcap::McapOptions::default();
    // The world's variants fly the world's controller: not with a controller of the caller's.
    let variants = match controller {
        None => scenario.variants().map_err(Failure::bad_input)?,
        Some(_) => Vec::new(),
    };
    let main = flight::fly_with(
        scenario,
        controller,
        log_path.as_deref().map(|p| (p, options)),
        &warnings,
        true,
        None,
    )?;
    let mut flown_variants = Vec::new();
    for v in variants {
        let path = log_dir.map(|d| d.join(format!("variant-{}.mcap", v.name())));
        let flight = fly(&v, path.as_deref().map(|p| (p, options)), &[], true)?;
        flown_variants.push((v, flight));
    }
    let files: Vec<PathBuf> = log_path.iter().cloned().collect();
    let recording = main.recording.clone();
    let report = RunReport::new(scenario, main, &flown_variants, certified, log_path, files);
    let json = serde_json::to_string(&report).context("encoding the summary")?;
    Ok((json, recording))
}

/// The world's warnings (printed now, and logged), and whether its obstacles are certified
/// clear of the reference (`None` without obstacles).
fn preflight(scenario: &Scenario) -> Result<(Vec<String>, Option<bool>), Failure> {
    let mut warnings: Vec<String> = scenario.warnings().iter().map(|w| w.to_string()).collect();
    warnings.extend(scenario.controller_warnings());
    let certified = if scenario.obstacles().is_empty() {
        None
    } else {
        let report = scenario.clearance(0.01).map_err(Failure::bad_input)?;
        if !report.certified() {
            warnings.push(format!(
                "{}: warning: {} (flying anyway; see `quadsim check`)",
                scenario.path().display(),
                crate::check::verdict(&report)
            ));
        }
        Some(report.certified())
    };
    for w in &warnings {
        eprintln!("{w}");
    }
    Ok((warnings, certified))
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
