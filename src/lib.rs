//! # quadsim
//!
//! Quadrotor simulation on the rapier physics engine, with flight controllers that plug into the
//! physics step. This facade re-exports the workspace's crates:
//!
//! | module | crate | what | feature |
//! |---|---|---|---|
//! | [`core`] | `quadsim-core` | state, commands, traits (no physics engine) | always |
//! | [`model`] | `quadsim-model` | URDF vehicles, mixer, drag | always |
//! | [`control`] | `quadsim-control` | controllers and observers | always |
//! | [`trajectory`] | `quadsim-trajectory` | references | always |
//! | [`sensors`] | `quadsim-sensors` | IMU, position, barometer, magnetometer | always |
//! | [`estimation`] | `quadsim-estimation` | the `Estimator` trait and the EKF | always |
//! | [`sim`] | `quadsim-sim` | rapier and model backends, the simulation loop and its builder | always |
//! | [`world`] | `quadsim-world` | world files | always |
//! | [`log`] | `quadsim-log` | sinks: in-memory recording | always |
//! | [`metrics`] | `quadsim-metrics` | the paper's Table 3 metrics | always |
//! | [`sitl`] | `quadsim-sitl` | firmware in the loop: frames, ArduPilot's JSON backend (UDP, lockstep) as a flight stack | always |
//! | `mcap` | `quadsim-mcap` | MCAP logs for Foxglove: sink, reader, CSV export | `mcap` (`live`: the WebSocket server) |
//! | `plot` | `quadsim-plot` | the paper's figures as SVG and PNG | `plot` |
//! | `experiments` | `quadsim-experiments` | run reports, sweeps, comparisons, robustness | `experiments` |
//!
//! The default features are the library for physics tests; the command-line tool is the package
//! `quadsim-cli`.
//!
//! [`prelude`] has what a physics test needs, and [`Error`] is the one error type such a test
//! can `?` through.
//!
//! From a URDF to an assertion: the paper's quadrotor, flown by the geometric controller to hover
//! one metre up, and the recording checked.
//!
//! ```
//! use quadsim::prelude::*;
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/models/paper_quad.urdf");
//! let vehicle = quadsim::model::load_urdf(urdf)?.model;
//! let mut sim = Simulation::builder(vehicle)
//!     .controller(GeometricController::default())
//!     .initial_state(VehicleState::at_rest(Vector3::new(0.3, -0.2, 0.7)))
//!     .trajectory(Hover { position_world: Vector3::new(0.0, 0.0, 1.0), yaw_rad: 0.0 })
//!     .duration_s(5.0)
//!     .build()?;
//! let mut recording = Recording::new();
//! let summary = sim.run(&mut recording)?;
//! assert_eq!(summary.outcome, Outcome::Completed);
//! assert!(summary.final_position_error_m < 0.01, "{summary:?}");
//! assert_eq!(recording.len(), 5001); // the initial state and 5 000 steps at 1 kHz
//! # Ok::<(), quadsim::Error>(())
//! ```
#![warn(missing_docs)]

pub use quadsim_control as control;
pub use quadsim_core as core;
pub use quadsim_estimation as estimation;
#[cfg(feature = "experiments")]
pub use quadsim_experiments as experiments;
pub use quadsim_log as log;
#[cfg(feature = "mcap")]
pub use quadsim_mcap as mcap;
pub use quadsim_metrics as metrics;
pub use quadsim_model as model;
#[cfg(feature = "plot")]
pub use quadsim_plot as plot;
/// quadsim on ROS 2 (feature `ros2`): see docs/ros2.md.
#[cfg(feature = "ros2")]
pub use quadsim_ros2 as ros2;
pub use quadsim_sensors as sensors;
pub use quadsim_sim as sim;
pub use quadsim_sitl as sitl;
pub use quadsim_trajectory as trajectory;
pub use quadsim_world as world;

mod error;

pub use error::Error;

/// What a physics test needs, for a glob import: the builder, world files, the controller trait
/// and its inputs and commands, the state, outcomes, sinks, obstacles, fleets, a few references
/// and nalgebra's vector and rotation types.
pub mod prelude {
    pub use crate::Error;
    pub use nalgebra::{Matrix3, UnitQuaternion, Vector3};
    pub use quadsim_control::{FnController, GeometricController, GeometricGains};
    pub use quadsim_core::{
        AppliedInput, Command, ControlInput, Controller, FlatOutput, Measurement, NullSink,
        Obstacle, ObstacleShape, Outcome, Primitive, RotorVec, Telemetry, VehicleParams,
        VehicleState,
    };
    pub use quadsim_log::Recording;
    pub use quadsim_model::VehicleModel;
    pub use quadsim_sim::{
        BackendKind, CollisionPolicy, Fleet, RunSummary, Simulation, SimulationBuilder,
        plant::ObstacleGeometry,
    };
    pub use quadsim_trajectory::{Circle, Hover, Line};
    pub use quadsim_world::Scenario;
}

/// The README's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// The Rust guide's examples (`docs/rust.md`), compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/rust.md")]
struct RustGuideDoctests;

/// The swarm guide's examples (`docs/swarms.md`), compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/swarms.md")]
struct SwarmGuideDoctests;
