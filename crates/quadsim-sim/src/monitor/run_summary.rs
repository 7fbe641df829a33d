use quadsim_core::Outcome;
use serde::Serialize;

/// What a run did, in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// How it ended (`outcome_detail` in JSON, where a report that extends this summary puts
    /// the outcome's kind as `outcome`).
    #[serde(rename = "outcome_detail")]
    pub outcome: Outcome,
    /// Simulated time flown, s.
    pub sim_time_s: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// `|p − r|` at the end, m.
    pub final_position_error_m: f64,
    /// Largest `|p − r|` over the run, m.
    pub max_position_error_m: f64,
    /// Root mean square of `|p − r|` over the run, m.
    pub rms_position_error_m: f64,
    /// Physics steps during which the command did not fit the rotor limits.
    pub saturated_steps: u64,
    /// Final position, world frame, m.
    pub final_position_world: [f64; 3],
    /// How well the estimator estimated (runs with sensors only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimation: Option<crate::EstimationSummary>,
}
