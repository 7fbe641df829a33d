//! Building a [`Simulation`] from its parts: the dynamics, the surroundings, the actuators at
//! hover, the controller checked and reset at the start.

use std::sync::Arc;

use quadsim_core::{
    Controller, Disturbance, LumpedDisturbance, Measurement, RotorVec, Telemetry, Trajectory,
    Wrench,
};
use quadsim_model::VehicleModel;

use super::{ErrorStats, Simulation};
use crate::dynamics::{Dynamics, SharedBody};
use crate::surroundings::Surroundings;
use crate::{
    Actuators, BackendKind, ExternalForces, ModelBackend, RapierBackend, SimError, SimulationConfig,
};

impl Simulation {
    /// Builds a run (through [`Simulation::builder`]): validates `config`, resets the controller.
    pub(crate) fn from_parts(
        model: Arc<VehicleModel>,
        config: SimulationConfig,
        mut controller: Box<dyn Controller>,
        estimator: Option<Box<dyn crate::Estimator>>,
        trajectory: Box<dyn Trajectory>,
        disturbances: Vec<Box<dyn Disturbance>>,
        shared: bool,
    ) -> Result<Self, SimError> {
        config.validate()?;
        let dt_s = 1.0 / config.physics_rate_hz;
        let mut dynamics = Self::dynamics(&model, &config, dt_s, shared)?;
        let state = dynamics.state();
        let surroundings = Surroundings::new(&config.environment, &model, &mut dynamics)?;
        let faults = crate::faults::FaultState::new(&config.faults);
        let mut ranges_m = quadsim_core::RangeVec::new();
        surroundings.read_ranges(&state, &mut ranges_m);
        let mut actuators = Actuators::new(&model, dt_s);
        if config.rotors_start_at_hover {
            let hover = model.mixer().allocate(
                model.mass_kg() * model.gravity_m_s2,
                &nalgebra::Vector3::zeros(),
            );
            actuators.set_thrusts(&hover.rotor_thrusts_n);
        }
        let params = model.params();
        let sensing = config
            .sensing
            .as_ref()
            .map(|s| crate::sensing::SensingState::new(s, estimator, dt_s, &state))
            .transpose()?;
        let measurement = Measurement {
            time_s: 0.0,
            state: sensing.as_ref().map_or(state, |s| s.measured_state()),
            ranges_m,
        };
        let reference = trajectory.sample(0.0);
        controller.check_start(&params, &measurement, &reference)?;
        controller.reset(&params, &measurement);
        let mut telemetry = Telemetry::new();
        controller.telemetry(&mut telemetry);
        let applied = actuators.applied(&model);
        let mut stats = ErrorStats::default();
        stats.add((state.position_world - reference.position_world).norm());
        let gyroscopic = match config.backend {
            BackendKind::Rapier => true,
            BackendKind::Model => config.model_gyroscopic,
        };
        let mut sim = Self {
            control_divider: config.control_divider()?,
            total_steps: config.total_steps(),
            model,
            params,
            config,
            dynamics,
            actuators,
            controller,
            trajectory,
            disturbances,
            dt_s,
            step_index: 0,
            state,
            reference,
            applied,
            disturbance: Wrench::zero(),
            lumped: LumpedDisturbance::default(),
            gyroscopic,
            telemetry,
            surroundings,
            ranges_m,
            stats,
            saturated_steps: 0,
            outcome: None,
            contacts_reported: 0,
            faults,
            wind_now_world: nalgebra::Vector3::zeros(),
            gusts: None,
            sensing,
            ground_height_m: None,
        };
        if sim.model.ground_effect.is_some() {
            sim.ground_height_m = sim
                .config
                .environment
                .obstacles
                .iter()
                .filter(|o| o.shape == quadsim_core::ObstacleShape::Ground)
                .map(|o| o.pose_world.translation.vector.z)
                .reduce(f64::max);
        }
        sim.wind_now_world = sim.config.wind_world;
        sim.gusts = sim
            .config
            .turbulence
            .map(|t| t.process(&sim.config.wind_world, dt_s));
        if let Some((gusts, to_world)) = sim.gusts.as_mut() {
            sim.wind_now_world = sim.config.wind_world + *to_world * gusts.step();
        }
        sim.evaluate_disturbances();
        Ok(sim)
    }

    /// The dynamics `config` asks for: rapier (its own world, or a body of a shared one) or the
    /// rigid-body model (refused at a pitch of ±90°, where its Euler angles are singular).
    fn dynamics(
        model: &VehicleModel,
        config: &SimulationConfig,
        dt_s: f64,
        shared: bool,
    ) -> Result<Dynamics, SimError> {
        let initial = config.initial_state;
        Ok(match config.backend {
            BackendKind::Rapier if shared => Dynamics::Shared(Box::new(SharedBody {
                state: initial,
                forces: ExternalForces {
                    rotor_thrusts_n: RotorVec::zeros(model.rotors.len()),
                    disturbance: Wrench::zero(),
                    wind_world: config.wind_world,
                },
            })),
            BackendKind::Rapier => {
                Dynamics::Rapier(Box::new(RapierBackend::new(model, &initial, dt_s)))
            }
            BackendKind::Model => {
                if initial.euler_rpy().y.abs() >= std::f64::consts::FRAC_PI_2 - 1e-9 {
                    return Err(SimError::SingularInitialAttitude);
                }
                Dynamics::Model(Box::new(ModelBackend::new(
                    model,
                    &initial,
                    dt_s,
                    config.model_gyroscopic,
                )))
            }
        })
    }
}
