//! # quadsim-plot
//!
//! The paper's figures from a flight, without any script: Fig. 3 (3D trajectory against the
//! reference, with the obstacles), Fig. 4 (tracking errors inside `±B(t)` and the funnel
//! variables' derivatives), Fig. 5 (errors from several initial states), Fig. 6 (position and
//! attitude against their references), Fig. 7 (true against estimated disturbances) and Fig. 8
//! (control inputs), each as SVG and PNG. The flight comes from an in-memory
//! [`quadsim_log::Recording`] or from an MCAP log ([`FlightSeries`]).
//!
//! PNG text uses DejaVu Sans, embedded (Bitstream Vera licence, `fonts/LICENSE-DejaVu`).
#![warn(missing_docs)]

mod comparison;
mod fig3;
mod paper_figures;
mod plot_error;
mod replay_figure;
mod robustness;
mod series;
mod swarm_figures;
mod toolkit;

pub use comparison::write_comparison_figures;
pub use paper_figures::write_figures;
pub use plot_error::PlotError;
pub use replay_figure::{ReplayWindow, write_replay_figure};
pub use robustness::{RobustnessCurve, write_robustness_figure};
pub use series::{FlightSeries, Outline, OutlineKind, outlines};
pub use swarm_figures::{Closest, SwarmVehicleSeries, smallest_clearance, write_swarm_figures};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
