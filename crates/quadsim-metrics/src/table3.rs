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
