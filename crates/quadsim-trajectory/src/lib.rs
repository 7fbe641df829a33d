//! # quadsim-trajectory
//!
//! Reference trajectories behind [`quadsim_core::Trajectory`]: each gives position, velocity,
//! acceleration and jerk (world frame) and yaw for any time, analytically.
#![warn(missing_docs)]

mod circle;
mod hover;
mod paper_reference;

pub use circle::Circle;
pub use hover::Hover;
pub use paper_reference::PaperReference;
