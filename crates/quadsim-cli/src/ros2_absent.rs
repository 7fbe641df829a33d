//! `quadsim ros2` and `quadsim run --bag` in a tool built without its `ros2` feature: they say
//! how to get them, and exit 2.

use clap::Args;

use crate::Failure;

/// What to build instead.
const REBUILD: &str = "this quadsim was built without ROS 2; allowed here: the commands without \
                       it. Build the tool with its `ros2` feature: `cargo run --release -p \
                       quadsim-cli --features ros2 -- …` (docs/ros2.md)";

/// `quadsim ros2 …` without the feature: whatever follows is taken, then refused.
#[derive(Debug, Args)]
pub struct Ros2Args {
    /// The world and options `quadsim ros2` takes (see docs/ros2.md).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    rest: Vec<String>,
}

pub(crate) fn ros2(_args: &Ros2Args) -> Result<(), Failure> {
    Err(Failure::bad_input(anyhow::anyhow!(
        "quadsim ros2: {REBUILD}"
    )))
}

/// No bag can be made: the type a bag would have, with no value.
pub(crate) enum NoBag {}

impl NoBag {
    pub(crate) fn folder(&self) -> &std::path::Path {
        match *self {}
    }
}

impl quadsim_core::LogSink for NoBag {
    fn record(&mut self, _: &quadsim_core::StepRecord<'_>) -> Result<(), quadsim_core::LogError> {
        match *self {}
    }
    fn finish(&mut self) -> Result<(), quadsim_core::LogError> {
        match *self {}
    }
}

pub(crate) fn create_bag(
    _scenario: &quadsim_world::Scenario,
    _folder: &std::path::Path,
    _rate_hz: f64,
    _namespace: &str,
) -> Result<NoBag, Failure> {
    Err(Failure::bad_input(anyhow::anyhow!("--bag: {REBUILD}")))
}

/// No swarm's bag can be made either.
pub(crate) fn create_swarm_bag(
    _world: &quadsim_world::SwarmWorld,
    _folder: &std::path::Path,
    _rate_hz: f64,
) -> Result<NoBag, Failure> {
    Err(Failure::bad_input(anyhow::anyhow!("--bag: {REBUILD}")))
}

/// The sinks of a bag that cannot be.
pub(crate) fn swarm_bag_sinks(bag: &NoBag) -> Vec<Box<dyn quadsim_core::LogSink + '_>> {
    match *bag {}
}
