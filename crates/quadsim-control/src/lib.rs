//! # quadsim-control
//!
//! Controllers and observers behind the traits of `quadsim-core`. Nothing here compiles rapier:
//! a controller is tested in milliseconds against the model backend or a hand-written input.
#![warn(missing_docs)]

mod attitude_reference;
mod command_filter;
mod differentiator;
mod filter;
mod fn_controller;
pub mod funnel;
mod funnel_controller;
mod funnel_params;
#[cfg(test)]
mod gain_checks;
mod geometric;
pub mod observer;
mod sliding_mode_controller;

pub use command_filter::CommandFilter;
pub use differentiator::DerivativeKind;
pub use filter::DirtyDerivative;
pub use fn_controller::FnController;
pub use funnel::{FunnelBoundary, FunnelError, FunnelVariable, funnel_variable};
pub use funnel_controller::FunnelController;
pub use funnel_params::{FunnelParams, FunnelViolation, GainCondition};
pub use geometric::{GeometricController, GeometricGains};
pub use observer::{
    ObserverLevel, RBF_NODES, RbfnnObserver, RbfnnParams, SlidingModeObserver, SmoGains,
    UnknownInputObserver, position_known_acceleration,
};
pub use sliding_mode_controller::{SlidingModeController, SmcParams, SmcSurface};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
