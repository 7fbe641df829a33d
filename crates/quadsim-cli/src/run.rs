//! `quadsim run`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::{Args, ValueEnum};
use quadsim_core::{EventLevel, LogEvent, LogSink, Tee};
use quadsim_log::Recording;
use quadsim_mcap::{LogCompression, McapOptions, McapSink};
use quadsim_metrics::{MetricsDefinition, PaperMetrics};
use quadsim_sim::{BackendKind, StepStatus};
use quadsim_world::Scenario;
use serde::Serialize;

use crate::Failure;
use crate::progress::Progress;

/// MCAP chunk compression, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompressionArg {
    /// No compression.
    None,
    /// LZ4.
    Lz4,
    /// Zstandard.
    Zstd,
}

/// `quadsim run <world>`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The world file.
    world: PathBuf,
    /// Print one JSON object instead of the human summary.
    #[arg(long)]
    json: bool,
    /// Override the world's dynamics backend.
    #[arg(long, value_parser = parse_backend)]
    backend: Option<BackendKind>,
    /// Write the run's files (run.mcap, summary.json, plots) into DIR instead of
    /// runs/<world>-<UTC time>/.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write no files at all.
    #[arg(long)]
    no_log: bool,
    /// Write the paper's figures into DIR (default: the run's folder).
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Draw no figures.
    #[arg(long)]
    no_plots: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Rate of the MCAP data channels, Hz (default: the control rate).
    #[arg(long, value_name = "HZ")]
    data_rate: Option<f64>,
    /// Rate of the MCAP scene channel, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 30.0)]
    scene_rate: f64,
    /// Rate of the MCAP controller-telemetry channel, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 30.0)]
    telemetry_rate: f64,
    /// MCAP chunk compression.
    #[arg(long, value_enum, default_value_t = CompressionArg::Zstd)]
    compression: CompressionArg,
    /// Zstandard worker threads (0: compress on the simulating thread).
    #[arg(long, value_name = "N", default_value_t = 0)]
    log_threads: u32,
}

impl RunArgs {
    fn mcap_options(&self) -> Result<McapOptions, Failure> {
        if let Some(r) = self.data_rate
            && !(r.is_finite() && r > 0.0)
        {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "--data-rate {r}: allowed: a finite number > 0 (Hz)"
            )));
        }
        for (flag, rate) in [
            ("--scene-rate", self.scene_rate),
            ("--telemetry-rate", self.telemetry_rate),
        ] {
            if !(rate.is_finite() && rate > 0.0) {
                return Err(Failure::bad_input(anyhow::anyhow!(
                    "{flag} {rate}: allowed: a finite number > 0 (Hz)"
                )));
            }
        }
        Ok(McapOptions {
            data_rate_hz: self.data_rate,
            scene_rate_hz: self.scene_rate,
            telemetry_rate_hz: self.telemetry_rate,
            compression: match self.compression {
                CompressionArg::None => LogCompression::None,
                CompressionArg::Lz4 => LogCompression::Lz4,
                CompressionArg::Zstd => LogCompression::Zstd,
            },
            compression_threads: self.log_threads,
        })
    }
}

fn parse_backend(s: &str) -> Result<BackendKind, String> {
    s.parse()
}

#[derive(Serialize)]
struct JsonSummary<'a> {
    world: &'a str,
    vehicle: &'a str,
    controller: String,
    backend: BackendKind,
    outcome: &'static str,
    outcome_detail: &'a quadsim_sim::Outcome,
    outcome_message: String,
    sim_time_s: f64,
    steps: u64,
    wall_time_s: f64,
    real_time_factor: f64,
    final_position_error_m: f64,
    max_position_error_m: f64,
    rms_position_error_m: f64,
    saturated_steps: u64,
    final_position_world: [f64; 3],
    metrics: JsonMetrics,
    variants: Vec<JsonVariant>,
    obstacles: usize,
    certified: Option<bool>,
    contacts: &'a [quadsim_sim::Contact],
    log: Option<String>,
}

#[derive(Serialize)]
struct JsonMetrics {
    convergence_time_s: [f64; 3],
    tracking_std_m: [f64; 3],
    tracking_std_no_transient_m: [f64; 3],
    control_effort: quadsim_metrics::ControlEffort,
    funnel_violations: quadsim_metrics::FunnelViolations,
    estimation_rms: std::collections::BTreeMap<String, f64>,
    estimation: Vec<quadsim_metrics::EstimationError>,
}

impl From<&PaperMetrics> for JsonMetrics {
    fn from(m: &PaperMetrics) -> Self {
        Self {
            convergence_time_s: m.convergence_time_s,
            tracking_std_m: m.tracking_std_m,
            tracking_std_no_transient_m: m.tracking_std_no_transient_m,
            control_effort: m.control_effort,
            funnel_violations: m.funnel_violations.clone(),
            estimation_rms: m
                .estimation
                .iter()
                .map(|e| (e.channel.clone(), e.rms))
                .collect(),
            estimation: m.estimation.clone(),
        }
    }
}

/// The paper's metrics of a recorded run of `scenario`, with the documented definitions.
pub(crate) fn paper_metrics(scenario: &Scenario, recording: &Recording) -> PaperMetrics {
    PaperMetrics::compute(
        recording,
        scenario.model().mass_kg(),
        scenario.model().gravity_m_s2,
        scenario.funnels().as_ref(),
        &MetricsDefinition::default(),
    )
}

/// One flown scenario: its summary, metrics, recording and contacts.
struct Flight {
    summary: quadsim_sim::RunSummary,
    metrics: PaperMetrics,
    contacts: Vec<quadsim_sim::Contact>,
    recording: Recording,
}

/// Flies `scenario`, recording in memory and, with `log`, into an MCAP file; hands `warnings` to
/// the log first. The log is finished whatever happens: completion, any outcome, an error, Ctrl-C.
fn fly(
    scenario: &Scenario,
    log: Option<(&Path, McapOptions)>,
    warnings: &[String],
    quiet: bool,
) -> Result<Flight, Failure> {
    let mut sim = scenario.simulation().map_err(Failure::bad_input)?;
    let mut recording = Recording::with_capacity(scenario.config().total_steps() as usize + 1);
    let mcap = match log {
        Some((path, options)) => Some({
            // An output folder that cannot be written is bad input, refused before flying.
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir)
                    .with_context(|| {
                        format!(
                            "--out: cannot create the run folder {}; allowed: a writable folder",
                            dir.display()
                        )
                    })
                    .map_err(Failure::bad_input)?;
            }
            McapSink::create(path, &crate::log_setup::run_info(scenario), options)
                .with_context(|| format!("--out: cannot create {}", path.display()))
                .map_err(Failure::bad_input)?
        }),
        None => None,
    };
    let mut sink = Tee(&mut recording, mcap);
    let started = Instant::now();
    let result = (|| -> Result<(), quadsim_sim::SimError> {
        for w in warnings {
            sink.event(&LogEvent {
                time_s: 0.0,
                level: EventLevel::Warning,
                kind: "warning",
                message: w,
            })?;
        }
        let mut progress = Progress::new(scenario.name(), scenario.config().duration_s, quiet);
        let mut step = 0u64;
        loop {
            if crate::interrupt::requested() {
                sim.interrupt(&mut sink)?;
                break;
            }
            if let StepStatus::Finished(_) = sim.step_recorded(&mut sink)? {
                break;
            }
            step += 1;
            progress.update(step, sim.time_s());
        }
        progress.finish();
        Ok(())
    })();
    let finished = sink.finish();
    if let Err(e) = result {
        // A log that cannot be written (a full disk) stops the run where it failed; the log
        // keeps every complete chunk written before, and `quadsim inspect` reads it back.
        let stopped = format!(
            "running {}: the run stopped at t = {:.3} s",
            scenario.path().display(),
            sim.time_s()
        );
        let context = match log {
            Some((path, _)) if matches!(e, quadsim_sim::SimError::Log(_)) => format!(
                "{stopped}; what was written stays readable (`quadsim inspect {}`)",
                path.display()
            ),
            _ => stopped,
        };
        return Err(anyhow::Error::new(e).context(context).into());
    }
    finished.with_context(|| format!("finishing the log of {}", scenario.path().display()))?;
    let summary = sim.summary(started.elapsed().as_secs_f64());
    let metrics = paper_metrics(scenario, &recording);
    Ok(Flight {
        summary,
        metrics,
        contacts: sim.contacts().to_vec(),
        recording,
    })
}

#[derive(Serialize)]
struct JsonVariant {
    name: String,
    initial_position: [f64; 3],
    outcome: &'static str,
    convergence_time_s: [f64; 3],
    funnel_violations: u64,
    tracking_std_no_transient_m: [f64; 3],
}

fn variant_rows(variants: &[(Scenario, Flight)]) -> Vec<JsonVariant> {
    variants
        .iter()
        .map(|(s, f)| {
            let p = s.config().initial_state.position_world;
            JsonVariant {
                name: s.name().to_string(),
                initial_position: [p.x, p.y, p.z],
                outcome: f.summary.outcome.kind(),
                convergence_time_s: f.metrics.convergence_time_s,
                funnel_violations: f.metrics.funnel_violations.count,
                tracking_std_no_transient_m: f.metrics.tracking_std_no_transient_m,
            }
        })
        .collect()
}

pub(crate) fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    let mut warnings: Vec<String> = scenario.warnings().iter().map(|w| w.to_string()).collect();
    warnings.extend(scenario.controller_warnings());
    let clearance = if scenario.obstacles().is_empty() {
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
    let options = args.mcap_options()?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(scenario.name(), args.out.as_deref()));
    let variants = scenario.variants().map_err(Failure::bad_input)?;
    let log_path = folder.as_ref().map(|d| d.join("run.mcap"));
    let controller = scenario.controller().name().to_string();
    crate::interrupt::install();
    let Flight {
        summary,
        metrics,
        contacts,
        recording,
    } = fly(
        &scenario,
        log_path.as_deref().map(|p| (p, options)),
        &warnings,
        args.quiet || args.json,
    )?;
    let interrupted = matches!(summary.outcome, quadsim_sim::Outcome::Interrupted { .. });
    let mut flown_variants = Vec::new();
    if !interrupted {
        for v in variants {
            let path = folder
                .as_ref()
                .map(|d| d.join(format!("variant-{}.mcap", v.name())));
            let flight = fly(
                &v,
                path.as_deref().map(|p| (p, options)),
                &[],
                args.quiet || args.json,
            )?;
            flown_variants.push((v, flight));
        }
    }
    let funnels = scenario.funnels();
    let rtf = summary.sim_time_s / summary.wall_time_s.max(1e-9);
    let out = JsonSummary {
        world: scenario.name(),
        vehicle: &scenario.model().name,
        controller: controller.clone(),
        backend: scenario.config().backend,
        outcome: summary.outcome.kind(),
        outcome_detail: &summary.outcome,
        outcome_message: summary.outcome.to_string(),
        sim_time_s: summary.sim_time_s,
        steps: summary.steps,
        wall_time_s: summary.wall_time_s,
        real_time_factor: rtf,
        final_position_error_m: summary.final_position_error_m,
        max_position_error_m: summary.max_position_error_m,
        rms_position_error_m: summary.rms_position_error_m,
        saturated_steps: summary.saturated_steps,
        final_position_world: summary.final_position_world,
        metrics: JsonMetrics::from(&metrics),
        variants: variant_rows(&flown_variants),
        obstacles: scenario.obstacles().len(),
        certified: clearance,
        contacts: &contacts,
        log: log_path.as_ref().map(|p| p.display().to_string()),
    };
    let json = serde_json::to_string_pretty(&out).context("encoding the summary")?;
    let mut files: Vec<PathBuf> = log_path.iter().cloned().collect();
    if let Some(dir) = &folder {
        let path = dir.join("summary.json");
        std::fs::write(&path, format!("{json}\n"))
            .with_context(|| format!("writing {}", path.display()))?;
        files.push(path);
    }
    let plot_dir = args.plots.clone().or_else(|| folder.clone());
    if let Some(dir) = plot_dir.filter(|_| !args.no_plots && !recording.is_empty()) {
        let main = quadsim_plot::FlightSeries::from_recording(
            scenario.name(),
            &recording,
            scenario.obstacles(),
        );
        let others: Vec<_> = flown_variants
            .iter()
            .map(|(v, f)| quadsim_plot::FlightSeries::from_recording(v.name(), &f.recording, &[]))
            .collect();
        files.extend(
            quadsim_plot::write_figures(&dir, &main, &others)
                .with_context(|| format!("drawing the figures into {}", dir.display()))?,
        );
    }
    if args.json {
        println!("{json}");
        return interrupted_failure(interrupted, &summary);
    }
    println!(
        "world      {} ({})",
        scenario.name(),
        scenario.path().display()
    );
    println!(
        "vehicle    {} ({:.3} kg, {} rotors, {} actuators)",
        scenario.model().name,
        scenario.model().mass_kg(),
        scenario.model().rotors.len(),
        if scenario.model().has_limited_actuators() {
            "limited"
        } else {
            "ideal"
        }
    );
    println!(
        "controller {controller}   backend {}",
        scenario.config().backend
    );
    println!("outcome    {}", summary.outcome);
    if let Some(certified) = clearance {
        println!(
            "obstacles  {} ({}){}",
            scenario.obstacles().len(),
            if certified {
                "certified collision-free"
            } else {
                "not certified"
            },
            if contacts.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} contacts, first with `{}` at t = {:.3} s",
                    contacts.len(),
                    contacts[0].obstacle,
                    contacts[0].time_s
                )
            }
        );
    }
    println!(
        "flown      {:.3} s in {} steps, {:.3} s wall ({:.0}× real time)",
        summary.sim_time_s, summary.steps, summary.wall_time_s, rtf
    );
    println!(
        "position error: final {:.4} m, max {:.4} m, rms {:.4} m",
        summary.final_position_error_m, summary.max_position_error_m, summary.rms_position_error_m
    );
    if let Some(funnels) = &funnels {
        let v = &metrics.funnel_violations;
        match (v.first_time_s, v.first_axis) {
            (Some(t), Some(axis)) => println!(
                "funnel     VIOLATED: |e_{axis}| reached B_{axis} first at t = {t:.3} s; {} steps at or beyond the boundary (axes {:?})",
                v.count, v.axes
            ),
            _ => println!(
                "funnel     held: |e_i(t)| < B_i(t) on every axis for the whole run (B_∞ = {:.3}/{:.3}/{:.3} m at T = {:.2} s)",
                funnels[0].phi_inf_m(),
                funnels[1].phi_inf_m(),
                funnels[2].phi_inf_m(),
                funnels[0].appointed_time_s()
            ),
        }
    }
    if summary.saturated_steps > 0 {
        println!(
            "rotor limits: the command did not fit during {} steps (desaturated: thrust, then roll/pitch, then yaw)",
            summary.saturated_steps
        );
    }
    let column = scenario
        .is_paper_world()
        .then_some(match scenario.controller_config() {
            quadsim_world::ControllerConfig::Smc(_) => crate::table3::PaperColumn::Csmc,
            _ => crate::table3::PaperColumn::Proposed,
        });
    crate::table3::print(&metrics, column);
    if !flown_variants.is_empty() {
        println!();
        println!(
            "{:<12} {:>24} {:>12} {:>8} {:>8} {:>8} {:>10}",
            "variant",
            "initial position (m)",
            "outcome",
            "t_x (s)",
            "t_y (s)",
            "t_z (s)",
            "violations"
        );
        for row in variant_rows(&flown_variants) {
            let p = row.initial_position;
            let t = row.convergence_time_s;
            println!(
                "{:<12} {:>24} {:>12} {:>8.3} {:>8.3} {:>8.3} {:>10}",
                row.name,
                format!("({:.1}, {:.1}, {:.1})", p[0], p[1], p[2]),
                row.outcome,
                t[0],
                t[1],
                t[2],
                row.funnel_violations
            );
        }
    }
    if !files.is_empty() {
        println!();
        println!("files:");
        for f in &files {
            println!("  {}", f.display());
        }
    }
    interrupted_failure(interrupted, &summary)
}

/// Exit code 130 after an interrupted run (its files are written).
fn interrupted_failure(
    interrupted: bool,
    summary: &quadsim_sim::RunSummary,
) -> Result<(), Failure> {
    if interrupted {
        Err(Failure {
            code: 130,
            error: anyhow::anyhow!("{} (the log and summary are written)", summary.outcome),
        })
    } else {
        Ok(())
    }
}
