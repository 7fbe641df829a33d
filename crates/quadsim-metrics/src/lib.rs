//! # quadsim-metrics
//!
//! The metrics of the paper's Table 3 and its qualitative claims, computed from a run's
//! [`quadsim_log::Recording`] with explicit definitions ([`MetricsDefinition`]; the paper defines
//! neither the convergence band nor the interval of the standard deviation), and the multi-step
//! prediction errors of a model against a logged flight ([`multistep_errors`]: the protocol of
//! system-identification benchmarks).
#![warn(missing_docs)]

mod multistep;
mod observer_trial;
mod paper_metrics;
pub mod table3;

pub use multistep::{HorizonErrors, MultistepError, MultistepReport, multistep_errors};
pub use observer_trial::{ObserverScore, ObserverTrial};
pub use paper_metrics::{
    ControlEffort, EstimationError, FunnelViolations, MetricsDefinition, PaperMetrics,
};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
