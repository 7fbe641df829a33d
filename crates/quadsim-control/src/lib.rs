//! # quadsim-control
//!
//! Controllers and observers behind the traits of `quadsim-core`. Nothing here compiles rapier:
//! a controller is tested in milliseconds against the model backend or a hand-written input.
#![warn(missing_docs)]

mod fn_controller;
mod geometric;

pub use fn_controller::FnController;
pub use geometric::{GeometricController, GeometricGains};
