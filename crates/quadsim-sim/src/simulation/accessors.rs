//! What a [`Simulation`] shows of itself between steps.

use std::sync::Arc;

use quadsim_core::{AppliedInput, FlatOutput, LumpedDisturbance, Telemetry, VehicleState};
use quadsim_model::VehicleModel;

use super::Simulation;
use crate::dynamics::Dynamics;
use crate::{Outcome, RapierBackend, SimulationConfig};

impl Simulation {
    /// The true lumped disturbance now.
    pub fn lumped_disturbance(&self) -> &LumpedDisturbance {
        &self.lumped
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.step_index as f64 * self.dt_s
    }

    /// The true state now.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// The reference now.
    pub fn reference(&self) -> &FlatOutput {
        &self.reference
    }

    /// What the actuators produced over the last step.
    pub fn applied(&self) -> &AppliedInput {
        &self.applied
    }

    /// The vehicle.
    pub fn model(&self) -> &Arc<VehicleModel> {
        &self.model
    }

    /// The run settings.
    pub fn config(&self) -> &SimulationConfig {
        &self.config
    }

    /// The outcome, once the run has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// Contacts recorded so far (with `on_collision = "continue"`).
    pub fn contacts(&self) -> &[crate::Contact] {
        self.surroundings.contacts()
    }

    /// The latest range-finder readings, m.
    pub fn ranges_m(&self) -> &quadsim_core::RangeVec {
        &self.ranges_m
    }

    /// The estimator's latest report (runs with sensors only).
    pub fn estimate(&self) -> Option<&quadsim_core::Estimate> {
        self.sensing.as_ref().map(|s| s.estimate())
    }

    /// The state the estimator gives the controller now (runs with sensors only).
    pub fn estimated_state(&self) -> Option<VehicleState> {
        self.sensing.as_ref().map(|s| s.measured_state())
    }

    /// The controller's name.
    pub fn controller_name(&self) -> &str {
        self.controller.name()
    }

    /// The controller's latest telemetry.
    pub fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    /// The rapier backend, when the run uses it.
    pub fn rapier(&mut self) -> Option<&mut RapierBackend> {
        match &mut self.dynamics {
            Dynamics::Rapier(b) => Some(b),
            Dynamics::Model(_) | Dynamics::Shared(_) => None,
        }
    }
}
