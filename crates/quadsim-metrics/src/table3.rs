//! The published figures of the paper's Table 3 (proposed method and the continuous sliding-mode
//! controller of its ref. \[43\]).

/// Convergence time, s, of `e_x, e_y, e_z`: the proposed method.
pub const PROPOSED_CONVERGENCE_TIME_S: [f64; 3] = [1.701, 1.675, 1.412];
/// Tracking accuracy (standard deviation of the error), m: the proposed method.
pub const PROPOSED_TRACKING_STD_M: [f64; 3] = [0.0098, 0.0314, 0.0370];
/// `Q_φ, Q_θ, Q_ψ`: the proposed method.
pub const PROPOSED_CONTROL_EFFORT: [f64; 3] = [28.01, 31.09, 101.4];
/// Convergence time, s: CSMC \[43\].
pub const CSMC_CONVERGENCE_TIME_S: [f64; 3] = [2.402, 1.754, 2.191];
/// Tracking accuracy, m: CSMC \[43\].
pub const CSMC_TRACKING_STD_M: [f64; 3] = [0.0170, 0.0384, 0.0513];
/// `Q_φ, Q_θ, Q_ψ`: CSMC \[43\].
pub const CSMC_CONTROL_EFFORT: [f64; 3] = [813.2, 816.3, 101.7];

use crate::PaperMetrics;

/// One row of Table 3 as quadsim lays it out, for every table that prints it (a run's summary, a
/// comparison of controllers).
#[derive(Debug, Clone, Copy)]
pub struct Table3Row {
    /// The metric, on the first row of its group (empty on the rows after).
    pub metric: &'static str,
    /// The axis or the component (`e_x`, `Q_phi`, …).
    pub axis: &'static str,
    /// The value, read off the metrics.
    pub value: fn(&PaperMetrics) -> f64,
    /// The paper's figures, proposed method and CSMC \[43\] (`None`: the paper has none).
    pub paper: Option<[f64; 2]>,
    /// Decimals to print (the paper's own: 3 for times, 4 for the std, 2 for the efforts).
    pub digits: usize,
}

/// Convergence time.
const CONVERGENCE: &str = "convergence time (s)";
/// Tracking accuracy.
const STD: &str = "tracking std (m)";
/// Tracking accuracy without the reference's velocity step.
const STD_NO_STEP: &str = "tracking std w/o [8.9, 12] s (m)";
/// Control effort.
const EFFORT: &str = "control effort ∫|u| dt";

/// The paper's figures of metric `proposed`/`csmc` at `i`.
const fn paper(proposed: [f64; 3], csmc: [f64; 3], i: usize) -> Option<[f64; 2]> {
    Some([proposed[i], csmc[i]])
}

/// Table 3, row by row: the paper's metrics and quadsim's additions (the std without the
/// velocity step, `Q_T`, the funnel's violations).
pub const ROWS: [Table3Row; 14] = [
    Table3Row {
        metric: CONVERGENCE,
        axis: "e_x",
        value: |m| m.convergence_time_s[0],
        paper: paper(PROPOSED_CONVERGENCE_TIME_S, CSMC_CONVERGENCE_TIME_S, 0),
        digits: 3,
    },
    Table3Row {
        metric: "",
        axis: "e_y",
        value: |m| m.convergence_time_s[1],
        paper: paper(PROPOSED_CONVERGENCE_TIME_S, CSMC_CONVERGENCE_TIME_S, 1),
        digits: 3,
    },
    Table3Row {
        metric: "",
        axis: "e_z",
        value: |m| m.convergence_time_s[2],
        paper: paper(PROPOSED_CONVERGENCE_TIME_S, CSMC_CONVERGENCE_TIME_S, 2),
        digits: 3,
    },
    Table3Row {
        metric: STD,
        axis: "e_x",
        value: |m| m.tracking_std_m[0],
        paper: paper(PROPOSED_TRACKING_STD_M, CSMC_TRACKING_STD_M, 0),
        digits: 4,
    },
    Table3Row {
        metric: "",
        axis: "e_y",
        value: |m| m.tracking_std_m[1],
        paper: paper(PROPOSED_TRACKING_STD_M, CSMC_TRACKING_STD_M, 1),
        digits: 4,
    },
    Table3Row {
        metric: "",
        axis: "e_z",
        value: |m| m.tracking_std_m[2],
        paper: paper(PROPOSED_TRACKING_STD_M, CSMC_TRACKING_STD_M, 2),
        digits: 4,
    },
    Table3Row {
        metric: STD_NO_STEP,
        axis: "e_x",
        value: |m| m.tracking_std_no_transient_m[0],
        paper: None,
        digits: 4,
    },
    Table3Row {
        metric: "",
        axis: "e_y",
        value: |m| m.tracking_std_no_transient_m[1],
        paper: None,
        digits: 4,
    },
    Table3Row {
        metric: "",
        axis: "e_z",
        value: |m| m.tracking_std_no_transient_m[2],
        paper: None,
        digits: 4,
    },
    Table3Row {
        metric: EFFORT,
        axis: "Q_phi",
        value: |m| m.control_effort.q_phi,
        paper: paper(PROPOSED_CONTROL_EFFORT, CSMC_CONTROL_EFFORT, 0),
        digits: 2,
    },
    Table3Row {
        metric: "",
        axis: "Q_theta",
        value: |m| m.control_effort.q_theta,
        paper: paper(PROPOSED_CONTROL_EFFORT, CSMC_CONTROL_EFFORT, 1),
        digits: 2,
    },
    Table3Row {
        metric: "",
        axis: "Q_psi",
        value: |m| m.control_effort.q_psi,
        paper: paper(PROPOSED_CONTROL_EFFORT, CSMC_CONTROL_EFFORT, 2),
        digits: 2,
    },
    Table3Row {
        metric: "",
        axis: "Q_T",
        value: |m| m.control_effort.q_thrust,
        paper: None,
        digits: 2,
    },
    Table3Row {
        metric: "funnel violations (steps)",
        axis: "",
        value: |m| m.funnel_violations.count as f64,
        paper: None,
        digits: 0,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Every published figure is in the layout once, at its metric and axis.
    #[test]
    fn the_layout_carries_every_published_figure() {
        let published: Vec<[f64; 2]> = ROWS.iter().filter_map(|r| r.paper).collect();
        assert_eq!(published.len(), 9);
        assert_eq!(published[0], [1.701, 2.402]);
        assert_eq!(published[5], [0.0370, 0.0513]);
        assert_eq!(published[8], [101.4, 101.7]);
        assert_eq!(ROWS.iter().filter(|r| !r.metric.is_empty()).count(), 5);
    }
}
