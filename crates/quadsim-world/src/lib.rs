//! # quadsim-world
//!
//! World files (TOML, documented in `worlds/README.md`) parsed into raw configuration
//! ([`WorldFile`]), validated once into a [`Scenario`], from which any number of identical
//! [`quadsim_sim::Simulation`]s are built.
#![warn(missing_docs)]

mod error;
mod file;
mod scenario;

pub use error::WorldError;
pub use file::{
    ActuatorsConfig, BoundsConfig, ControllerConfig, DisturbanceConfig, InitialConfig, RunConfig,
    TrajectoryConfig, VariantConfig, VehicleConfig, WindConfig, WorldFile,
};
pub use scenario::Scenario;
