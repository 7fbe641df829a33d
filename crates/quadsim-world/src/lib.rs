//! # quadsim-world
//!
//! World files (TOML, documented in `worlds/README.md`) parsed into raw configuration
//! ([`WorldFile`]), validated once into a [`Scenario`], from which any number of identical
//! [`quadsim_sim::Simulation`]s are built.
#![warn(missing_docs)]

mod building;
mod error;
mod error_mapping;
mod file;
mod fly_away;
mod locate;
mod mesh_file;
mod obstacle_check;
mod obstacle_config;
mod obstacle_layout;
mod obstacle_patterns;
mod scenario;
mod sensors_config;
mod swarm_world;
mod validation;
mod variation;

pub use error::WorldError;
pub use file::{
    ActuatorsConfig, BoundsConfig, ControllerConfig, DisturbanceConfig, FaultConfig, InitialConfig,
    RunConfig, TrajectoryConfig, VariantConfig, VehicleConfig, WindConfig, WorldFile,
};
pub use fly_away::DEFAULT_FLY_AWAY_MARGIN_M;
pub use mesh_file::{MeshData, MeshError, read_mesh};
pub use obstacle_config::{
    BoxConfig, CapsuleConfig, CylinderConfig, DEFAULT_FRICTION, DEFAULT_RESTITUTION, GateConfig,
    GridConfig, GroundConfig, MeshConfig, ObstacleConfig, PrimitiveConfig, RangeFinderConfig,
    ScatterConfig, SphereConfig,
};
pub use obstacle_patterns::MAX_OBSTACLES_PER_ENTRY;
pub use scenario::Scenario;
pub use sensors_config::{
    EstimatorConfig, EstimatorKind, ImuEntry, PositionClass, PositionEntry, SensorConfig,
};
pub use swarm_world::{SwarmConfig, SwarmWorld, VEHICLE_KEYS};
pub use variation::{
    BadVariationRange, UnknownVariation, Variation, VariationRange, sample_values,
};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
