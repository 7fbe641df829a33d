//! [`RunReport`]: everything `quadsim run` says about a run, computed once; `--json` prints it,
//! `summary.json` holds it, and the text summary renders it. [`run`] flies a world and its
//! variants into one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use quadsim_core::Controller;
use quadsim_core::Outcome;
use quadsim_mcap::{McapOptions, MessageTee};
use quadsim_metrics::PaperMetrics;
use quadsim_sim::{BackendKind, Contact, RunSummary};
use quadsim_world::{ControllerConfig, Scenario};
use serde::Serialize;

use crate::flight::{Flight, FlightOptions, fly};
use crate::{ExperimentError, Hooks, Preflight};

/// Which column of the paper's Table 3 a run compares with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PaperColumn {
    /// The proposed method (the funnel controller).
    Proposed,
    /// The continuous sliding-mode controller of ref. \[43\].
    Csmc,
}

/// The report of one `quadsim run`.
#[derive(Debug, Clone, Serialize)]
#[non_exhaustive]
pub struct RunReport {
    /// The world's name.
    pub world: String,
    /// The world file, as given.
    pub world_path: String,
    /// The vehicle's name.
    pub vehicle: String,
    /// Its mass, kg.
    pub vehicle_mass_kg: f64,
    /// Its number of rotors.
    pub rotors: usize,
    /// `limited` (rotor thrust limits) or `ideal`.
    pub actuators: &'static str,
    /// The controller's name.
    pub controller: String,
    /// The dynamics backend.
    pub backend: BackendKind,
    /// The outcome's kind (`completed`, `collision`, …).
    pub outcome: &'static str,
    /// The outcome in words.
    pub outcome_message: String,
    /// The simulation's own summary (its fields beside these in the JSON: `outcome_detail`,
    /// `sim_time_s`, `steps`, `wall_time_s`, the position errors, `saturated_steps`,
    /// `final_position_world`, `estimation`).
    #[serde(flatten)]
    pub summary: RunSummary,
    /// Simulated time over wall-clock time.
    pub real_time_factor: f64,
    /// The paper's metrics.
    pub metrics: ReportMetrics,
    /// The column of the paper's Table 3 that the metrics compare with, on a paper world.
    pub paper_column: Option<PaperColumn>,
    /// The funnel of the world's controller, if it has one.
    pub funnel: Option<FunnelReport>,
    /// The world's variants, flown after the main run.
    pub variants: Vec<VariantRow>,
    /// The number of obstacles.
    pub obstacles: usize,
    /// Whether the clearance check certified the reference collision-free (worlds with
    /// obstacles).
    pub certified: Option<bool>,
    /// Every contact with an obstacle.
    pub contacts: Vec<Contact>,
    /// The MCAP log.
    pub log: Option<String>,
    /// Every file the run wrote: the log, the figures, `summary.json`.
    pub files: Vec<String>,
}

/// The paper's metrics, with the observers' RMS errors by channel for quick lookup.
#[derive(Debug, Clone, Serialize)]
pub struct ReportMetrics {
    /// The paper's metrics.
    #[serde(flatten)]
    pub paper: PaperMetrics,
    /// Each observer channel's RMS estimation error.
    pub estimation_rms: BTreeMap<String, f64>,
}

impl From<PaperMetrics> for ReportMetrics {
    fn from(paper: PaperMetrics) -> Self {
        let estimation_rms = paper
            .estimation
            .iter()
            .map(|e| (e.channel.clone(), e.rms))
            .collect();
        Self {
            paper,
            estimation_rms,
        }
    }
}

/// The funnel's steady width and appointed time.
#[derive(Debug, Clone, Serialize)]
pub struct FunnelReport {
    /// `B_∞` per axis, m.
    pub phi_inf_m: [f64; 3],
    /// `T`, s.
    pub appointed_time_s: f64,
}

/// One variant of the world (another initial position), flown after the main run.
#[derive(Debug, Clone, Serialize)]
pub struct VariantRow {
    /// The variant's name.
    pub name: String,
    /// Its initial position, world frame, m.
    pub initial_position: [f64; 3],
    /// Its outcome's kind.
    pub outcome: &'static str,
    /// Convergence time per axis, s.
    pub convergence_time_s: [f64; 3],
    /// Steps with the error outside the funnel.
    pub funnel_violations: u64,
    /// Tracking standard deviation per axis without the t = 9 s transient, m.
    pub tracking_std_no_transient_m: [f64; 3],
}

impl VariantRow {
    fn of(scenario: &Scenario, flight: &Flight) -> Self {
        let p = scenario.config().plant.initial_state.position_world;
        Self {
            name: scenario.name().to_string(),
            initial_position: [p.x, p.y, p.z],
            outcome: flight.summary.outcome.kind(),
            convergence_time_s: flight.metrics.convergence_time_s,
            funnel_violations: flight.metrics.funnel_violations.count,
            tracking_std_no_transient_m: flight.metrics.tracking_std_no_transient_m,
        }
    }
}

impl RunReport {
    /// The report of `flight`, the main run of `scenario`, and of its flown `variants`.
    pub fn new(
        scenario: &Scenario,
        flight: &Flight,
        variants: &[(Scenario, Flight)],
        certified: Option<bool>,
        log: Option<PathBuf>,
        files: Vec<PathBuf>,
    ) -> Self {
        let model = scenario.model();
        let summary = &flight.summary;
        let paper_column =
            scenario
                .is_paper_world()
                .then_some(match scenario.controller_config() {
                    ControllerConfig::Smc(_) => PaperColumn::Csmc,
                    _ => PaperColumn::Proposed,
                });
        let funnel = scenario.funnels().map(|f| FunnelReport {
            phi_inf_m: [f[0].phi_inf_m(), f[1].phi_inf_m(), f[2].phi_inf_m()],
            appointed_time_s: f[0].appointed_time_s(),
        });
        Self {
            world: scenario.name().to_string(),
            world_path: scenario.path().display().to_string(),
            vehicle: model.name.clone(),
            vehicle_mass_kg: model.mass_kg(),
            rotors: model.rotors().len(),
            actuators: if model.has_limited_actuators() {
                "limited"
            } else {
                "ideal"
            },
            controller: flight.controller.clone(),
            backend: scenario.config().plant.backend,
            outcome: summary.outcome.kind(),
            outcome_message: summary.outcome.to_string(),
            real_time_factor: summary.sim_time_s / summary.wall_time_s.max(1e-9),
            summary: summary.clone(),
            metrics: flight.metrics.clone().into(),
            paper_column,
            funnel,
            variants: variants.iter().map(|(s, f)| VariantRow::of(s, f)).collect(),
            obstacles: scenario.obstacles().len(),
            certified,
            contacts: flight.contacts.clone(),
            log: log.map(|p| p.display().to_string()),
            files: files.iter().map(|p| p.display().to_string()).collect(),
        }
    }

    /// Whether the run was stopped before its end (Ctrl-C).
    pub fn interrupted(&self) -> bool {
        matches!(self.summary.outcome, Outcome::Interrupted { .. })
    }
}

/// How [`run`] flies a world.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Write the MCAP logs into this folder: `run.mcap`, `variant-<name>.mcap`.
    pub log_dir: Option<&'a Path>,
    /// The logs' options.
    pub mcap: McapOptions,
    /// This controller flies the main run instead of the world's (the variants are then not
    /// flown: they fly the world's controller).
    pub controller: Option<Box<dyn Controller>>,
    /// A copy of every message of the main run's log (the live view).
    pub tee: Option<Box<dyn MessageTee>>,
    /// One more sink for the main run (a ROS 2 bag: quadsim-ros2's `BagSink`).
    pub sink: Option<&'a mut dyn quadsim_core::LogSink>,
}

/// A world flown with its variants: the report and the flights behind it.
#[derive(Debug)]
pub struct Run {
    /// The report (its `files` lists the logs; a front end adds what it writes besides).
    pub report: RunReport,
    /// The main flight.
    pub main: Flight,
    /// The variants and their flights (none when the main run was stopped).
    pub variants: Vec<(Scenario, Flight)>,
}

/// Flies `scenario` and then its variants (unless the main run was stopped by `hooks`), as
/// `quadsim run` does, into one [`RunReport`]. `preflight` is the world's
/// [`Preflight::check`]; its warnings go into the main log.
///
/// # Errors
/// See [`fly`]; a variant the world refuses is [`ExperimentError::World`].
pub fn run(
    scenario: &Scenario,
    preflight: &Preflight,
    options: RunOptions<'_>,
    hooks: &dyn Hooks,
) -> Result<Run, ExperimentError> {
    let log_path = options.log_dir.map(|d| d.join("run.mcap"));
    // The world's variants fly the world's controller: not with a controller of the caller's.
    let variants = match options.controller {
        None => scenario.variants()?,
        Some(_) => Vec::new(),
    };
    let main = fly(
        scenario,
        FlightOptions {
            controller: options.controller,
            log: log_path.as_deref().map(|p| (p, options.mcap)),
            warnings: &preflight.warnings,
            tee: options.tee,
            flight_stack: None,
            prepare: None,
            sink: options.sink.map(|s| s as &mut dyn quadsim_core::LogSink),
        },
        hooks,
    )?;
    let interrupted = matches!(main.summary.outcome, Outcome::Interrupted { .. });
    let mut flown = Vec::new();
    if !interrupted {
        for v in variants {
            let path = options
                .log_dir
                .map(|d| d.join(format!("variant-{}.mcap", v.name())));
            let flight = fly(
                &v,
                FlightOptions {
                    log: path.as_deref().map(|p| (p, options.mcap)),
                    ..FlightOptions::default()
                },
                &crate::NoHooks,
            )?;
            flown.push((v, flight));
        }
    }
    let files: Vec<PathBuf> = log_path.iter().cloned().collect();
    let report = RunReport::new(
        scenario,
        &main,
        &flown,
        preflight.certified,
        log_path,
        files,
    );
    Ok(Run {
        report,
        main,
        variants: flown,
    })
}
