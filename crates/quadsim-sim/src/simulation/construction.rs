//! Building a [`Simulation`] from its parts: the plant, the flight stack checked and reset at the
//! start, the monitor.

use std::sync::Arc;

use quadsim_model::VehicleModel;

use super::Simulation;
use crate::monitor::Monitor;
use crate::plant::Plant;
use crate::stack::flight_stack::FlightStack;
use crate::{SimError, SimulationConfig};

/// What a run is made of, as [`crate::SimulationBuilder`] gathers it.
pub(crate) struct Parts {
    pub(crate) model: Arc<VehicleModel>,
    pub(crate) config: SimulationConfig,
    pub(crate) disturbances: Vec<Box<dyn quadsim_core::Disturbance>>,
    /// The flight stack, made once the plant's start is known.
    pub(crate) stack: StackSource,
    /// Wraps the stack once it is made.
    pub(crate) wrapper: Option<crate::StackWrapper>,
    /// A world of its own, or a body of a fleet's or a swarm's.
    pub(crate) sharing: crate::plant::dynamics::Sharing,
}

/// Where the flight stack comes from.
pub(crate) enum StackSource {
    /// quadsim's own, of these parts.
    Onboard {
        controller: Box<dyn quadsim_core::Controller>,
        estimator: Option<Box<dyn crate::Estimator>>,
        trajectory: Box<dyn quadsim_core::Trajectory>,
    },
    /// One the caller made.
    Given(Box<dyn FlightStack>),
}

impl Simulation {
    /// Builds a run (through [`Simulation::builder`]): validates the config, builds the plant,
    /// then the flight stack against the plant's start.
    pub(crate) fn from_parts(parts: Parts) -> Result<Self, SimError> {
        let Parts {
            model,
            config,
            disturbances,
            stack,
            wrapper,
            sharing,
        } = parts;
        config.validate()?;
        let plant = Plant::new(model, &config, disturbances, sharing)?;
        let stack: Box<dyn FlightStack> = match stack {
            StackSource::Onboard {
                controller,
                estimator,
                trajectory,
            } => Box::new(crate::OnboardStack::new(
                &config, controller, estimator, trajectory, &plant,
            )?),
            StackSource::Given(stack) => stack,
        };
        let stack = match wrapper {
            Some(wrap) => wrap(stack),
            None => stack,
        };
        let monitor = Monitor::new(
            config.total_steps(),
            config.monitor.bounds,
            plant.state(),
            stack.reference(),
        );
        Ok(Self {
            dt_s: 1.0 / config.physics_rate_hz,
            step_index: 0,
            config,
            plant,
            stack,
            monitor,
        })
    }
}
