//! # quadsim-model
//!
//! The compiled description of a vehicle: mass properties, rotors, drag, collision geometry and the
//! mixer that allocates thrust and torque to rotors. A [`VehicleModel`] is immutable and shared
//! (`Arc`) between runs; per-run state lives in the simulator.
//!
//! Models are loaded from URDF with [`load_urdf`]: the standard part through `urdf-rs`, the rotors
//! and aerodynamics from quadsim's `<quadsim>` extension or from gym-pybullet-drones'
//! `<properties>` convention (see `models/README.md`).
#![warn(missing_docs)]

mod builtin;
mod collision;
mod downwash;
mod drag;
mod error;
mod ground_effect;
mod mass_properties;
mod mixer;
mod rotor;
pub mod urdf;
mod vehicle_model;

pub use builtin::{PAPER_QUAD_URDF, paper_quadrotor};
pub use collision::CollisionShape;
pub use downwash::{DOWNWASH_MAX_HORIZONTAL_M, Downwash};
pub use drag::Drag;
pub use error::ModelError;
pub use ground_effect::GroundEffect;
pub use mass_properties::MassProperties;
pub use mixer::{Allocation, Mixer, MixerError};
pub use rotor::{MotorSpeed, Rotor, Spin};
pub use urdf::{LoadedVehicle, ModelWarning, load_urdf, parse_urdf};
pub use vehicle_model::VehicleModel;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
