//! # quadsim-gym
//!
//! A quadsim world as a reinforcement-learning environment, in Rust: what the Python package's
//! `quadsim.gym.QuadsimEnv` and `QuadsimVectorEnv` run. One [`Env::step`] is one control period
//! of the world; the observation, action and reward are documented on [`ObservationLayout`],
//! [`ActionKind`] and [`RewardWeights`]. A [`VecEnv`] steps many environments in parallel (rayon)
//! with gymnasium 1.x's autoreset (the step after an episode's end resets it).
#![warn(missing_docs)]

mod action;
mod env;
mod error;
mod gym_controller;
mod images;
mod observation;
mod reward;
mod swarm_env;
mod vec_env;

pub use action::{ActionKind, ActionMap};
pub use env::{Env, EnvOptions, StepResult};
pub use error::EnvError;
pub use images::{ImageLayout, ImageSensor};
pub use observation::ObservationLayout;
pub use reward::RewardWeights;
pub use swarm_env::SwarmEnv;
pub use vec_env::VecEnv;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
