//! # quadsim-trajectory
//!
//! Reference trajectories behind [`quadsim_core::Trajectory`]: each gives position, velocity,
//! acceleration and jerk (world frame) and yaw for any time, analytically: hover, constant-velocity
//! line, circle, lemniscate, the paper's reference (50), and minimum-jerk splines through waypoints.
#![warn(missing_docs)]

mod circle;
mod hover;
mod lemniscate;
mod line;
mod paper_reference;
mod setpoints;
mod waypoints;

pub use circle::Circle;
pub use hover::Hover;
pub use lemniscate::Lemniscate;
pub use line::Line;
pub use paper_reference::PaperReference;
pub use setpoints::{SetpointError, Setpoints};
pub use waypoints::{Timing, WaypointError, Waypoints};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
