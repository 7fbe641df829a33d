//! The one way to build a [`Simulation`].

use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_core::{Controller, Disturbance, FlatOutput, Trajectory, VehicleState};
use quadsim_model::VehicleModel;

use crate::plant::dynamics::Sharing;
use crate::simulation::construction::{Parts, StackSource};
use crate::{
    BackendKind, Bounds, CollisionPolicy, Environment, Obstacle, RangeFinder, SimError, Simulation,
    SimulationConfig,
};

/// Builds a [`Simulation`]: start from [`Simulation::builder`], replace what the run needs,
/// then [`SimulationBuilder::build`].
///
/// A controller is the one thing to give (or a whole [`crate::stack::FlightStack`] instead). The rest
/// has defaults: hovering at the initial position (and yaw), from rest at the origin, for 10 s,
/// physics and control at 1 kHz, on rapier, rotors spinning at hover thrust, no obstacles, no
/// wind, no disturbance, no faults, no bounds.
///
/// ```
/// use quadsim_sim::{BackendKind, Simulation};
/// use quadsim_core::{NullSink, VehicleState};
/// use nalgebra::Vector3;
///
/// let mut sim = Simulation::builder(quadsim_model::paper_quadrotor())
///     .controller(quadsim_control::GeometricController::default())
///     .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0)))
///     .duration_s(2.0)
///     .backend(BackendKind::Model)
///     .build()?;
/// let summary = sim.run(&mut NullSink)?;
/// assert!(summary.outcome.is_completed());
/// assert!(summary.max_position_error_m < 1e-3, "{summary:?}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use = "a builder does nothing until `.build()`"]
pub struct SimulationBuilder {
    model: Arc<VehicleModel>,
    config: SimulationConfig,
    controller: Option<Box<dyn Controller>>,
    estimator: Option<Box<dyn crate::Estimator>>,
    trajectory: Option<Box<dyn Trajectory>>,
    disturbances: Vec<Box<dyn Disturbance>>,
    /// A flight stack of the caller's instead of quadsim's own.
    stack: Option<Box<dyn crate::FlightStack>>,
    /// Wraps the flight stack once it is made (a bridge around quadsim's own stack).
    wrapper: Option<StackWrapper>,
    sharing: Sharing,
}

/// What [`SimulationBuilder::wrap_flight_stack`] takes: the stack as made, the stack to fly.
pub type StackWrapper =
    Box<dyn FnOnce(Box<dyn crate::FlightStack>) -> Box<dyn crate::FlightStack> + Send>;

impl std::fmt::Debug for SimulationBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimulationBuilder")
            .field("vehicle", &self.model.name)
            .field("config", &self.config)
            .field("controller", &self.controller.as_ref().map(|c| c.name()))
            .field("trajectory", &self.trajectory.as_ref().map(|t| t.name()))
            .field("disturbances", &self.disturbances.len())
            .field("flight_stack", &self.stack.as_ref().map(|s| s.name()))
            .field("wrapped", &self.wrapper.is_some())
            .field("sharing", &self.sharing)
            .finish()
    }
}

impl Simulation {
    /// A builder for a run of `model` (see [`SimulationBuilder`] for the defaults).
    pub fn builder(model: impl Into<Arc<VehicleModel>>) -> SimulationBuilder {
        SimulationBuilder {
            model: model.into(),
            config: SimulationConfig::default(),
            controller: None,
            estimator: None,
            trajectory: None,
            disturbances: Vec::new(),
            stack: None,
            wrapper: None,
            sharing: Sharing::Alone,
        }
    }
}

impl SimulationBuilder {
    /// The controller (required unless a [`Self::flight_stack`] is given).
    pub fn controller(mut self, controller: impl Into<Box<dyn Controller>>) -> Self {
        self.controller = Some(controller.into());
        self
    }

    /// The reference (default: holding the initial position and yaw).
    pub fn trajectory(mut self, trajectory: impl Into<Box<dyn Trajectory>>) -> Self {
        self.trajectory = Some(trajectory.into());
        self
    }

    /// Adds a disturbance (they add up; default: none).
    pub fn disturbance(mut self, disturbance: impl Into<Box<dyn Disturbance>>) -> Self {
        self.disturbances.push(disturbance.into());
        self
    }

    /// Removes every disturbance added so far (e.g. those of a world file).
    pub fn no_disturbances(mut self) -> Self {
        self.disturbances.clear();
        self
    }

    /// The true state at `t = 0` (default: at rest at the origin).
    pub fn initial_state(mut self, state: VehicleState) -> Self {
        self.config.plant.initial_state = state;
        self
    }

    /// Simulated duration, s (default 10).
    pub fn duration_s(mut self, duration_s: f64) -> Self {
        self.config.duration_s = duration_s;
        self
    }

    /// Physics rate, Hz (default 1000).
    pub fn physics_rate_hz(mut self, rate_hz: f64) -> Self {
        self.config.physics_rate_hz = rate_hz;
        self
    }

    /// Controller rate, Hz; must divide the physics rate (default 1000).
    pub fn control_rate_hz(mut self, rate_hz: f64) -> Self {
        self.config.stack.control_rate_hz = rate_hz;
        self
    }

    /// Dynamics backend (default [`BackendKind::Rapier`]).
    pub fn backend(mut self, backend: BackendKind) -> Self {
        self.config.plant.backend = backend;
        self
    }

    /// Fixed obstacles, replacing any given before (default: none).
    pub fn obstacles(mut self, obstacles: impl IntoIterator<Item = Obstacle>) -> Self {
        Arc::make_mut(&mut self.config.plant.environment).obstacles =
            obstacles.into_iter().collect();
        self
    }

    /// What a contact with an obstacle does (default [`CollisionPolicy::Stop`]).
    pub fn on_collision(mut self, policy: CollisionPolicy) -> Self {
        Arc::make_mut(&mut self.config.plant.environment).on_collision = policy;
        self
    }

    /// A range finder on the vehicle (default: none).
    pub fn range_finder(mut self, range_finder: RangeFinder) -> Self {
        self.config.plant.range_finder = Some(range_finder);
        self
    }

    /// Depth cameras and lidars on the vehicle, replacing any given before (default: none).
    pub fn ray_sensors(mut self, sensors: impl IntoIterator<Item = crate::RaySensor>) -> Self {
        self.config.plant.ray_sensors = sensors.into_iter().collect();
        self
    }

    /// Obstacles and collision policy at once, shared with other runs (what [`Self::obstacles`]
    /// and [`Self::on_collision`] set one by one).
    pub fn environment(mut self, environment: Arc<Environment>) -> Self {
        self.config.plant.environment = environment;
        self
    }

    /// A box the vehicle must stay inside, else the run ends with [`crate::Outcome::FlyAway`]
    /// (default: none).
    pub fn bounds(mut self, bounds: Option<Bounds>) -> Self {
        self.config.monitor.bounds = bounds;
        self
    }

    /// Dryden turbulence on top of the wind (default: none).
    pub fn turbulence(mut self, turbulence: Option<crate::Turbulence>) -> Self {
        self.config.plant.turbulence = turbulence;
        self
    }

    /// Constant wind, world frame, m/s (default: none).
    pub fn wind_world(mut self, wind_world: Vector3<f64>) -> Self {
        self.config.plant.wind_world = wind_world;
        self
    }

    /// Sensors and the estimator the controller flies on (default: none, the controller sees the
    /// true state).
    pub fn sensing(mut self, sensing: Option<crate::Sensing>) -> Self {
        self.config.stack.sensing = sensing;
        self
    }

    /// An estimator of your own in place of the EKF, fed the sensors of [`Self::sensing`]
    /// (which must be set).
    pub fn estimator(mut self, estimator: impl Into<Box<dyn crate::Estimator>>) -> Self {
        self.estimator = Some(estimator.into());
        self
    }

    /// A flight stack of your own (an autopilot in the loop, say) in place of quadsim's
    /// [`crate::stack::OnboardStack`]: it replaces the controller, the trajectory, the estimator and the
    /// sensing of this builder, which are then not used. The plant is the same.
    pub fn flight_stack(self, stack: impl crate::FlightStack + 'static) -> Self {
        self.flight_stack_boxed(Box::new(stack))
    }

    /// [`Self::flight_stack`], boxed already.
    pub fn flight_stack_boxed(mut self, stack: Box<dyn crate::FlightStack>) -> Self {
        self.stack = Some(stack);
        self
    }

    /// Wraps the flight stack this builder makes (quadsim's own, or the one given to
    /// [`Self::flight_stack`]) once it is made and checked against the start: `wrap` gets it and
    /// returns the stack the run flies — a bridge that publishes what the stack sees and steers
    /// it from outside (quadsim-ros2's `Ros2Stack`), say. The monitor and the reference of the
    /// run are then the wrapper's.
    pub fn wrap_flight_stack(
        mut self,
        wrap: impl FnOnce(Box<dyn crate::FlightStack>) -> Box<dyn crate::FlightStack> + Send + 'static,
    ) -> Self {
        self.wrapper = Some(Box::new(wrap));
        self
    }

    /// Every setting at once: the run's clock and its plant's, stack's and monitor's settings
    /// (a world's, say), replacing what was set before.
    pub fn with_config(mut self, config: SimulationConfig) -> Self {
        self.config = config;
        self
    }

    /// Rotors that fail or weaken (default: none): the plant's faults.
    pub fn rotor_faults(mut self, faults: impl IntoIterator<Item = crate::RotorFault>) -> Self {
        self.config.plant.rotor_faults = faults.into_iter().collect();
        self
    }

    /// Measurement noise and dropouts, a controller's NaN (default: none): the flight stack's
    /// faults.
    pub fn stack_faults(mut self, faults: crate::StackFaults) -> Self {
        self.config.stack.faults = faults;
        self
    }

    /// Whether the rotors start at the hover thrust, as on a vehicle already flying (default), or
    /// at 0.
    pub fn rotors_start_at_hover(mut self, at_hover: bool) -> Self {
        self.config.plant.rotors_start_at_hover = at_hover;
        self
    }

    /// Adds the gyroscopic term to the model backend (model (1) omits it; rapier always has it;
    /// default: off).
    pub fn model_gyroscopic(mut self, on: bool) -> Self {
        self.config.plant.model_gyroscopic = on;
        self
    }

    /// Builds the run for a [`crate::Fleet`], whose one rapier world steps many runs together.
    /// Its vehicle's rapier colliders are disabled there (vehicles never touch each other):
    /// obstacles are met through quadsim's own obstacle world, as on the model backend, so a
    /// contact is detected and ends the run, but has no physical response. Hence the run must use
    /// the rapier backend and, among obstacles, [`CollisionPolicy::Stop`].
    pub fn shared(mut self) -> Self {
        self.sharing = Sharing::Fleet;
        self
    }

    /// Builds the run as a vehicle of a [`crate::Swarm`] (its builder's doing).
    pub(crate) fn swarm_member(mut self) -> Self {
        self.sharing = Sharing::Swarm;
        self
    }

    /// The settings so far.
    pub fn config(&self) -> &SimulationConfig {
        &self.config
    }

    /// The vehicle.
    pub fn model(&self) -> &Arc<VehicleModel> {
        &self.model
    }

    /// Validates the settings, resets the controller and returns the ready run.
    pub fn build(self) -> Result<Simulation, SimError> {
        let initial = self.config.plant.initial_state;
        let trajectory = self.trajectory.unwrap_or_else(|| {
            Box::new(FlatOutput::stationary(
                initial.position_world,
                initial.euler_rpy().z,
            ))
        });
        match self.sharing {
            Sharing::Alone => {}
            Sharing::Fleet => self.config.check_shareable()?,
            Sharing::Swarm => self.config.check_swarmable()?,
        }
        if self.estimator.is_some() && self.config.stack.sensing.is_none() {
            return Err(SimError::EstimatorWithoutSensors);
        }
        Simulation::from_parts(Parts {
            model: self.model,
            config: self.config,
            disturbances: self.disturbances,
            stack: match self.stack {
                Some(stack) => StackSource::Given(stack),
                None => StackSource::Onboard {
                    controller: self.controller.ok_or(SimError::NoController)?,
                    estimator: self.estimator,
                    trajectory,
                },
            },
            wrapper: self.wrapper,
            sharing: self.sharing,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_needs_a_controller_or_a_flight_stack() {
        let e = Simulation::builder(quadsim_model::paper_quadrotor())
            .build()
            .unwrap_err();
        assert!(matches!(e, SimError::NoController), "{e}");
        assert!(e.to_string().contains("SimulationBuilder::controller"));
    }
}
