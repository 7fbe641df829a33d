//! [`RunReport`]: everything `quadsim run` says about a run, computed once; `--json` prints it,
//! `summary.json` holds it, and the text summary renders it.

use std::collections::BTreeMap;
use std::path::PathBuf;

use quadsim_metrics::PaperMetrics;
use quadsim_sim::{BackendKind, Contact, Outcome};
use quadsim_world::{ControllerConfig, Scenario};
use serde::Serialize;

use super::flight::Flight;
use crate::table3::PaperColumn;

/// The report of one `quadsim run`.
#[derive(Debug, Serialize)]
pub(crate) struct RunReport {
    pub world: String,
    pub world_path: String,
    pub vehicle: String,
    pub vehicle_mass_kg: f64,
    pub rotors: usize,
    /// `limited` (rotor thrust limits) or `ideal`.
    pub actuators: &'static str,
    pub controller: String,
    pub backend: BackendKind,
    pub outcome: &'static str,
    pub outcome_detail: Outcome,
    pub outcome_message: String,
    pub sim_time_s: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    pub real_time_factor: f64,
    pub final_position_error_m: f64,
    pub max_position_error_m: f64,
    pub rms_position_error_m: f64,
    pub saturated_steps: u64,
    pub final_position_world: [f64; 3],
    /// How well the estimator did (worlds with `[[sensors]]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimation: Option<quadsim_sim::EstimationSummary>,
    pub metrics: ReportMetrics,
    /// The column of the paper's Table 3 that the metrics compare with, on a paper world.
    pub paper_column: Option<PaperColumn>,
    /// The funnel of the world's controller, if it has one.
    pub funnel: Option<FunnelReport>,
    pub variants: Vec<VariantRow>,
    pub obstacles: usize,
    /// Whether the clearance check certified the reference collision-free (worlds with
    /// obstacles).
    pub certified: Option<bool>,
    pub contacts: Vec<Contact>,
    /// The MCAP log.
    pub log: Option<String>,
    /// Every file the run wrote: the log, the figures, `summary.json`.
    pub files: Vec<String>,
}

/// The paper's metrics, with the observers' RMS errors by channel for quick lookup.
#[derive(Debug, Serialize)]
pub(crate) struct ReportMetrics {
    #[serde(flatten)]
    pub paper: PaperMetrics,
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
#[derive(Debug, Serialize)]
pub(crate) struct FunnelReport {
    /// `B_∞` per axis, m.
    pub phi_inf_m: [f64; 3],
    /// `T`, s.
    pub appointed_time_s: f64,
}

/// One variant of the world (another initial position), flown after the main run.
#[derive(Debug, Serialize)]
pub(crate) struct VariantRow {
    pub name: String,
    pub initial_position: [f64; 3],
    pub outcome: &'static str,
    pub convergence_time_s: [f64; 3],
    pub funnel_violations: u64,
    pub tracking_std_no_transient_m: [f64; 3],
}

impl VariantRow {
    fn of(scenario: &Scenario, flight: &Flight) -> Self {
        let p = scenario.config().initial_state.position_world;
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
    pub(crate) fn new(
        scenario: &Scenario,
        flight: Flight,
        variants: &[(Scenario, Flight)],
        certified: Option<bool>,
        log: Option<PathBuf>,
        files: Vec<PathBuf>,
    ) -> Self {
        let model = scenario.model();
        let summary = flight.summary;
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
            rotors: model.rotors.len(),
            actuators: if model.has_limited_actuators() {
                "limited"
            } else {
                "ideal"
            },
            controller: flight.controller.clone(),
            backend: scenario.config().backend,
            outcome: summary.outcome.kind(),
            outcome_message: summary.outcome.to_string(),
            outcome_detail: summary.outcome,
            sim_time_s: summary.sim_time_s,
            steps: summary.steps,
            wall_time_s: summary.wall_time_s,
            real_time_factor: summary.sim_time_s / summary.wall_time_s.max(1e-9),
            final_position_error_m: summary.final_position_error_m,
            max_position_error_m: summary.max_position_error_m,
            rms_position_error_m: summary.rms_position_error_m,
            saturated_steps: summary.saturated_steps,
            final_position_world: summary.final_position_world,
            estimation: summary.estimation,
            metrics: flight.metrics.into(),
            paper_column,
            funnel,
            variants: variants.iter().map(|(s, f)| VariantRow::of(s, f)).collect(),
            obstacles: scenario.obstacles().len(),
            certified,
            contacts: flight.contacts,
            log: log.map(|p| p.display().to_string()),
            files: files.iter().map(|p| p.display().to_string()).collect(),
        }
    }

    /// Whether Ctrl-C stopped the run.
    pub(crate) fn interrupted(&self) -> bool {
        matches!(self.outcome_detail, Outcome::Interrupted { .. })
    }
}
