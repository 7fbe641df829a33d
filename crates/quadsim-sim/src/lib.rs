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

mod actuators;
mod backend;
mod builder;
mod clearance;
mod config;
mod convert;
mod dynamics;
mod environment;
mod error;
mod faults;
mod fleet;
mod flight_stack;
mod forces;
mod model_backend;
mod monitor;
mod obstacle;
mod obstacle_world;
mod onboard_stack;
mod outcome;
mod plant;
mod rapier_backend;
mod ray_cylinder;
mod sensing;
mod simulation;
mod surroundings;
mod turbulence;
mod vision;

pub use actuators::Actuators;
pub use backend::BackendKind;
pub use builder::{SimulationBuilder, StackWrapper};
pub use clearance::{ClearanceReport, ObstacleClearance, TubeContact, sweep_clearance};
pub use config::{Bounds, SimulationConfig, Turbulence};
pub use environment::{CollisionPolicy, Contact, Environment, RangeFinder};
pub use error::SimError;
pub use faults::{Dropout, Faults, RotorFault, SensorNoise};
pub use fleet::Fleet;
pub use flight_stack::{FlightStack, PlantOutput, StackCommand};
pub use forces::ExternalForces;
pub use model_backend::ModelBackend;
pub use obstacle::ObstacleGeometry;
pub use obstacle_world::{ObstacleWorld, Reach};
pub use onboard_stack::OnboardStack;
pub use outcome::RunSummary;
pub use plant::Plant;
// Used throughout the crate; not re-exported (their one path is their own crate's).
use quadsim_core::{Obstacle, Outcome};
use quadsim_estimation::Estimator;
pub use rapier_backend::RapierBackend;
pub use sensing::{EstimationSummary, Sensing};
pub use simulation::{Simulation, StepStatus};
pub use turbulence::{Dryden, DrydenParams, TurbulenceSeverity};
pub use vision::{DepthCamera, Lidar, RayScene, RaySensor, RaySensorKind};
