//! # quadsim-core
//!
//! The vocabulary every other quadsim crate speaks: vehicle state, commands, wrenches, flat
//! outputs, and the traits that controllers, observers, disturbances and trajectories implement.
//! It knows nothing of rapier, files or logs, so control code built on it compiles and tests in
//! milliseconds.
//!
//! Conventions (ROS REP 103): the world frame is z-up, the body frame is x-forward, y-left, z-up,
//! attitude is the body-to-world rotation, Euler angles are roll/pitch/yaw in the ZYX order.
//! Names carry their frame and unit: `position_world` (m), `rates_body` (rad/s), `torque_body` (N·m).
#![warn(missing_docs)]

mod command;
mod controller;
pub mod disturbance;
mod estimate;
pub mod euler;
mod flat_output;
mod funnel_check;
mod gravity;
mod log_sink;
mod lumped;
mod measurement;
mod observer;
mod obstacle;
mod out_of_range;
mod outcome;
mod period_steps;
mod pinhole;
mod primitive;
mod ray_frames;
mod rotor_vec;
mod sensor_mount;
mod sensor_record;
mod split_mix;
mod state;
pub mod stream_ids;
mod telemetry;
pub mod telemetry_keys;
mod trajectory;
mod vehicle_params;
mod wrench;

pub use command::{AppliedInput, Command};
pub use controller::{ControlInput, Controller, StartRefused};
pub use disturbance::Disturbance;
pub use estimate::Estimate;
pub use flat_output::FlatOutput;
pub use funnel_check::{FunnelWatch, outside_funnel};
pub use gravity::STANDARD_GRAVITY_M_S2;
pub use log_sink::{EventLevel, LogError, LogEvent, LogSink, NullSink, StepRecord, Tee};
pub use lumped::LumpedDisturbance;
pub use measurement::Measurement;
pub use observer::Observer;
pub use obstacle::{Obstacle, ObstacleShape};
pub use out_of_range::OutOfRange;
pub use outcome::Outcome;
pub use period_steps::{PeriodSteps, delay_steps};
pub use pinhole::PinholeIntrinsics;
pub use primitive::Primitive;
pub use ray_frames::{DepthImageFrame, PointCloudFrame, SensorFrame};
pub use rotor_vec::{FixedVec, MAX_RANGES, MAX_ROTORS, RangeVec, RotorVec};
pub use sensor_mount::{SensorMount, optical_to_link};
pub use sensor_record::SensorRecord;
pub use split_mix::SplitMix64;
pub use state::VehicleState;
pub use telemetry::Telemetry;
pub use trajectory::Trajectory;
pub use vehicle_params::VehicleParams;
pub use wrench::Wrench;

/// Re-export of nalgebra, the linear-algebra library of the public API.
pub use nalgebra;

/// The items most users need, for a glob import.
pub mod prelude {
    pub use crate::{
        AppliedInput, Command, ControlInput, Controller, Disturbance, FlatOutput, LogSink,
        MAX_ROTORS, Measurement, Observer, RotorVec, STANDARD_GRAVITY_M_S2, StepRecord, Telemetry,
        Trajectory, VehicleParams, VehicleState, Wrench,
    };
    pub use nalgebra::{Matrix3, UnitQuaternion, Vector3};
}

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
