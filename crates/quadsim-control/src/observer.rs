//! Disturbance observers behind [`quadsim_core::Observer`]: the paper's unknown input observer,
//! and its Case 2/3 comparators, the sliding-mode observer and the RBF-network estimator.

mod known_input;
pub(crate) mod levant;
mod rbfnn;
mod sliding_mode;
mod unknown_input;

pub use known_input::position_known_acceleration;
pub use rbfnn::{RBF_NODES, RbfnnObserver, RbfnnParams};
pub use sliding_mode::{SlidingModeObserver, SmoGains};
pub use unknown_input::{ObserverLevel, UnknownInputObserver};
