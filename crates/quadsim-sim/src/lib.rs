//! # quadsim-sim
//!
//! The only crate that touches rapier. A [`Simulation`] flies one vehicle with one controller along
//! one trajectory, on one of two dynamics backends:
//! - [`BackendKind::Rapier`]: the vehicle is a rapier rigid body (gyroscopic torque, exact rotor
//!   geometry, contacts); rotor thrusts, reaction torques, drag and disturbances are applied as
//!   external forces every physics step.
//! - [`BackendKind::Model`]: the paper's design model (1) integrated with classic RK4, to cross-check
//!   rapier and reproduce the paper exactly.
//!
//! A run ends with a typed [`Outcome`]; a diverging controller is an outcome, not an error.
#![warn(missing_docs)]

// The three parts of the step, each in its folder: the plant's and the stack's public types
// under their part's path (`quadsim_sim::plant::DepthCamera`, `quadsim_sim::stack::FlightStack`),
// what a run is made of and gives back at the root.
mod monitor;
pub mod plant;
pub mod stack;

// What the parts share: the run's configuration and errors, its assembly, fleets, swarms,
// clearance.
mod backend;
mod builder;
mod clearance;
mod config;
mod convert;
mod environment;
mod error;
mod fleet;
mod separation_certificate;
mod simulation;
mod swarm;

pub use backend::BackendKind;
pub use builder::{SimulationBuilder, StackWrapper};
pub use clearance::{ClearanceReport, ObstacleClearance, TubeContact, sweep_clearance};
pub use config::{
    Bounds, DEFAULT_CONTROL_RATE_HZ, DEFAULT_DURATION_S, DEFAULT_PHYSICS_RATE_HZ, MonitorConfig,
    PlantConfig, SimulationConfig, StackConfig, Turbulence,
};
pub use environment::{CollisionPolicy, Contact, Environment, RangeFinder};
pub use error::SimError;
pub use fleet::Fleet;
pub use monitor::run_summary::RunSummary;
pub use separation_certificate::{
    CertifiedVehicle, PairMargin, SeparationReport, sweep_separation,
};
pub use simulation::{Simulation, StepStatus};
pub use swarm::{
    Party, Separation, Swarm, SwarmBuilder, SwarmContact, SwarmContactPolicy, SwarmSummary,
    VehicleSummary,
};

// The parts' types by the short path inside the crate (their public path is their part's).
use plant::{
    DepthCamera, Dryden, DrydenParams, ExternalForces, Lidar, ModelBackend, ObstacleGeometry,
    ObstacleWorld, RapierBackend, RayFrames, RayScene, RaySensor, RotorFault, TurbulenceSeverity,
};
// Used throughout the crate; not re-exported (their one path is their own crate's).
use quadsim_core::{Obstacle, Outcome};
use quadsim_estimation::Estimator;
use stack::{
    DepthImage, EstimationSummary, FlightStack, LidarScan, OnboardStack, RayReadouts, Sensing,
    StackFaults,
};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
