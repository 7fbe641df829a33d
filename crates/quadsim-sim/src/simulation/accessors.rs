//! What a [`Simulation`] shows of itself between steps.

use std::sync::Arc;

use quadsim_core::{AppliedInput, FlatOutput, Telemetry, VehicleState};
use quadsim_model::VehicleModel;

use super::Simulation;
use crate::plant::Plant;
use crate::stack::flight_stack::FlightStack;
use crate::{Outcome, RapierBackend, SimulationConfig};

impl Simulation {
    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.step_index as f64 * self.dt_s
    }

    /// The depth camera called `name`, as the plant renders it (its latest true image:
    /// [`crate::plant::DepthCamera::exact_depth_m`]).
    pub fn camera(&self, name: &str) -> Option<&crate::DepthCamera> {
        self.plant.vision()?.camera(name)
    }

    /// The lidar called `name`, as the plant renders it (its latest true scan:
    /// [`crate::plant::Lidar::ranges_m`]).
    pub fn lidar(&self, name: &str) -> Option<&crate::Lidar> {
        self.plant.vision()?.lidar(name)
    }

    /// The latest image of the depth camera called `name` as the flight stack's sensors read it,
    /// noise included (`None` for another name, or a stack that reads no cameras).
    pub fn depth_image(&self, name: &str) -> Option<&crate::DepthImage> {
        let i = self.plant.vision()?.index_of(name)?;
        self.stack.ray_readouts()?.image(i)
    }

    /// The latest scan of the lidar called `name` as the flight stack's sensors read it, noise
    /// included (`None` for another name, or a stack that reads no lidars).
    pub fn lidar_scan(&self, name: &str) -> Option<&crate::LidarScan> {
        let i = self.plant.vision()?.index_of(name)?;
        self.stack.ray_readouts()?.scan(i)
    }

    /// The names of the run's depth cameras and lidars, in the environment's order.
    pub fn ray_sensor_names(&self) -> Vec<&str> {
        self.plant
            .vision()
            .map_or_else(Vec::new, |v| v.names().collect())
    }

    /// The true world: the dynamics, actuators, loads and surroundings.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The flight stack: what the controller sees and does.
    pub fn flight_stack(&self) -> &dyn FlightStack {
        self.stack.as_ref()
    }

    /// The true state now.
    pub fn state(&self) -> &VehicleState {
        self.plant.state()
    }

    /// The reference now.
    pub fn reference(&self) -> &FlatOutput {
        self.stack.reference()
    }

    /// What the actuators produced over the last step.
    pub fn applied(&self) -> &AppliedInput {
        self.plant.applied()
    }

    /// The vehicle.
    pub fn model(&self) -> &Arc<VehicleModel> {
        self.plant.model()
    }

    /// The run settings.
    pub fn config(&self) -> &SimulationConfig {
        &self.config
    }

    /// The outcome, once the run has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.monitor.outcome()
    }

    /// Contacts recorded so far (with `on_collision = "continue"`).
    pub fn contacts(&self) -> &[crate::Contact] {
        self.plant.contacts()
    }

    /// The latest range-finder readings (the truth; the controller sees them through its
    /// sensors' noise), m.
    pub fn ranges_m(&self) -> quadsim_core::RangeVec {
        self.plant.ranges_m()
    }

    /// The estimator's latest report (runs with sensors only).
    pub fn estimate(&self) -> Option<&quadsim_core::Estimate> {
        self.stack.estimate()
    }

    /// The state the estimator gives the controller now (runs with sensors only).
    pub fn estimated_state(&self) -> Option<VehicleState> {
        self.stack.estimated_state()
    }

    /// The controller's name.
    pub fn controller_name(&self) -> &str {
        self.stack.name()
    }

    /// The controller's latest telemetry (filled when first asked after each control update).
    pub fn telemetry(&mut self) -> &Telemetry {
        self.stack.refresh_telemetry();
        self.stack.telemetry()
    }

    /// The rapier backend, when the run uses it.
    pub fn rapier(&mut self) -> Option<&mut RapierBackend> {
        self.plant.rapier()
    }
}
