//! One sample of a sweep drawn and flown (alone, or with others in a shared rapier world) into
//! its [`SampleResult`].

use quadsim_core::LogSink;
use quadsim_log::Recording;
use quadsim_sim::RunSummary;
use quadsim_world::{Scenario, VariationRange, WorldError};

use crate::ExperimentError;

/// One sample's result: its draws and what the run did; one row of the sweep's CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleResult {
    /// The sample's index in the sweep.
    pub index: u64,
    /// Its drawn values, one per varied key.
    pub values: Vec<f64>,
    /// The outcome's kind, or why the world refused the draw (`refused: …`).
    pub outcome: String,
    /// Whether the run ended in a collision.
    pub collision: bool,
    /// Steps with the error outside the funnel.
    pub funnel_violation_steps: u64,
    /// The metrics named by [`METRIC_NAMES`].
    pub metrics: [f64; 8],
    /// The largest position error, m.
    pub max_error_m: f64,
}

/// The columns of [`SampleResult::metrics`].
pub const METRIC_NAMES: [&str; 8] = [
    "t_conv_x_s",
    "t_conv_y_s",
    "t_conv_z_s",
    "std_x_m",
    "std_y_m",
    "std_z_m",
    "q_phi",
    "q_theta",
];

impl SampleResult {
    /// Whether the run completed with the funnel held.
    pub fn succeeded(&self) -> bool {
        self.outcome == "completed" && self.funnel_violation_steps == 0
    }
}

/// A draw the world refuses (a start outside the funnel, say): a failed sample.
fn refused(index: u64, values: Vec<f64>, e: &WorldError) -> SampleResult {
    SampleResult {
        index,
        values,
        outcome: format!("refused: {e}"),
        collision: false,
        funnel_violation_steps: 0,
        metrics: [f64::NAN; 8],
        max_error_m: f64::NAN,
    }
}

fn flown(
    index: u64,
    values: Vec<f64>,
    s: &Scenario,
    summary: &RunSummary,
    rec: &Recording,
) -> SampleResult {
    let m = crate::paper_metrics(s, rec);
    SampleResult {
        index,
        values,
        outcome: summary.outcome.kind().to_string(),
        collision: matches!(summary.outcome, quadsim_core::Outcome::Collision { .. }),
        funnel_violation_steps: m.funnel_violations.count,
        metrics: [
            m.convergence_time_s[0],
            m.convergence_time_s[1],
            m.convergence_time_s[2],
            m.tracking_std_m[0],
            m.tracking_std_m[1],
            m.tracking_std_m[2],
            m.control_effort.q_phi,
            m.control_effort.q_theta,
        ],
        max_error_m: summary.max_position_error_m,
    }
}

/// Sample `index` of the sweep of `base` over `vary` with `seed`, drawn and flown.
pub(super) fn run_sample(
    base: &Scenario,
    vary: &[VariationRange],
    seed: u64,
    index: u64,
) -> Result<SampleResult, ExperimentError> {
    let (values, s) = base.sample(vary, seed, index);
    let s = match s {
        Ok(s) => s,
        Err(e) => return Ok(refused(index, values, &e)),
    };
    let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
    let summary = match s.simulation() {
        Ok(mut sim) => sim.run(&mut rec).map_err(|e| ExperimentError::Flight {
            context: format!("sample {index}"),
            source: Box::new(e),
        })?,
        Err(e) => return Ok(refused(index, values, &e)),
    };
    Ok(flown(index, values, &s, &summary, &rec))
}

/// Samples `indices` flown together in one rapier world ([`quadsim_sim::Fleet`]); the same rows
/// as [`run_sample`] gives one by one (each vehicle flies bit for bit as alone).
pub(super) fn run_fleet(
    base: &Scenario,
    vary: &[VariationRange],
    seed: u64,
    indices: &[u64],
) -> Result<Vec<SampleResult>, ExperimentError> {
    let mut results: Vec<Option<SampleResult>> = Vec::with_capacity(indices.len());
    let mut members = Vec::new();
    let mut runs = Vec::new();
    for &index in indices {
        let (values, s) = base.sample(vary, seed, index);
        let s = match s {
            Ok(s) => s,
            Err(e) => {
                results.push(Some(refused(index, values, &e)));
                continue;
            }
        };
        match s.located(s.builder().shared().build()) {
            Ok(sim) => {
                runs.push(sim);
                members.push((results.len(), index, values, s));
                results.push(None);
            }
            Err(e) => results.push(Some(refused(index, values, &e))),
        }
    }
    let mut recordings: Vec<Recording> = members
        .iter()
        .map(|(.., s)| Recording::with_capacity(s.config().total_steps() as usize + 1))
        .collect();
    let mut fleet = quadsim_sim::Fleet::new(runs).map_err(|e| ExperimentError::Flight {
        context: "--fleet".into(),
        source: Box::new(e),
    })?;
    let mut sinks: Vec<&mut dyn LogSink> = recordings
        .iter_mut()
        .map(|r| r as &mut dyn LogSink)
        .collect();
    let summaries = fleet
        .run_recorded(&mut sinks)
        .map_err(|e| ExperimentError::Flight {
            context: format!("samples {indices:?}"),
            source: Box::new(e),
        })?;
    for (((slot, index, values, s), summary), rec) in
        members.into_iter().zip(&summaries).zip(&recordings)
    {
        results[slot] = Some(flown(index, values, &s, summary, rec));
    }
    Ok(results.into_iter().flatten().collect())
}
