//! [`Plant`]: the true world of a run — the vehicle's dynamics, its actuators and motors, rotor
//! faults, the air (wind and gusts), the loads on it (disturbances, drag, ground effect) and its
//! surroundings (obstacles, contacts, range readings) — stepped with a command; and the true
//! images of its cameras and lidars ([`DepthCamera`], [`Lidar`] in the one [`RayScene`]).

pub(crate) mod actuators;
mod air;
pub(crate) mod dynamics;
pub(crate) mod forces;
mod loads;
pub(crate) mod model_backend;
pub(crate) mod obstacle;
pub(crate) mod obstacle_world;
pub(crate) mod rapier_backend;
pub(crate) mod ray_cylinder;
pub(crate) mod rotor_fault;
pub(crate) mod surroundings;
pub(crate) mod turbulence;
pub(crate) mod vision;

pub use actuators::Actuators;
pub use forces::ExternalForces;
pub use model_backend::ModelBackend;
pub use obstacle::ObstacleGeometry;
pub use obstacle_world::{ObstacleWorld, Reach};
pub use rapier_backend::RapierBackend;
pub use rotor_fault::RotorFault;
pub use turbulence::{Dryden, DrydenParams, TurbulenceSeverity};
pub use vision::{DepthCamera, Lidar, RayFrames, RayScene, RaySensor, RaySensorKind};

use std::sync::Arc;

use quadsim_core::{
    AppliedInput, Command, LumpedDisturbance, Outcome, RangeVec, RotorVec, VehicleParams,
    VehicleState, Wrench,
};
use quadsim_model::VehicleModel;

use crate::plant::dynamics::{Dynamics, SharedBody, Sharing};
use crate::plant::surroundings::Surroundings;
use crate::{BackendKind, Contact, SimError, SimulationConfig};
use air::Air;
use loads::Loads;

/// The true world of one run. A step, as [`crate::Simulation`] drives it:
/// [`Plant::command`] when the flight stack has a new command, [`Plant::actuate`] (the motors
/// advance, rotor faults and ground effect act), [`Plant::step_physics`], then
/// [`Plant::read_state`] and, for a finite state, [`Plant::settle`] (the air, the loads of the
/// next step, the range readings, the contacts).
///
/// Nothing of it is seen by the controller but through the flight stack: the plant holds the
/// truth (the state, the applied input, the true lumped disturbance, the true ranges).
pub struct Plant {
    model: Arc<VehicleModel>,
    params: VehicleParams,
    dynamics: Dynamics,
    actuators: Actuators,
    rotor_faults: Vec<RotorFault>,
    air: Air,
    loads: Loads,
    surroundings: Surroundings,
    state: VehicleState,
    applied: AppliedInput,
    /// What the rotors make over the current step (ground effect included): the dynamics' input.
    thrusts_n: RotorVec,
    rays: TrueRays,
}

/// What the plant's ray-cast sensors truly see: the range finder's readings of the current state,
/// cast when they are read (a controller slower than the physics, or no range finder reader at
/// all, skips the rays), and the cameras' and lidars' images, each at its own rate. Their noise
/// is the stack's.
struct TrueRays {
    /// Whether `ranges_m` is of the current state.
    fresh: bool,
    /// The readings, m.
    ranges_m: RangeVec,
    /// The depth cameras and lidars (runs with any).
    vision: Option<vision::Vision>,
}

impl Plant {
    /// The plant of `config` for `model` (a body of a fleet's or a swarm's shared rapier world
    /// as `sharing` says), the disturbances `disturbances` acting on it, its loads evaluated for the
    /// first step.
    ///
    /// # Errors
    /// [`SimError`] for an initial attitude the model backend cannot integrate, or a start
    /// inside an obstacle.
    pub(crate) fn new(
        model: Arc<VehicleModel>,
        config: &SimulationConfig,
        disturbances: Vec<Box<dyn quadsim_core::Disturbance>>,
        sharing: Sharing,
    ) -> Result<Self, SimError> {
        let dt_s = 1.0 / config.physics_rate_hz;
        let mut dynamics = dynamics(&model, config, dt_s, sharing)?;
        let state = dynamics.state();
        let surroundings = Surroundings::new(&config.plant, &model, &mut dynamics)?;
        let mut ranges_m = RangeVec::new();
        surroundings.read_ranges(&state, &mut ranges_m);
        let mut actuators = Actuators::new(&model, dt_s);
        if config.plant.rotors_start_at_hover {
            let hover = model.mixer().allocate(
                model.mass_kg() * model.gravity_m_s2,
                &nalgebra::Vector3::zeros(),
            );
            actuators.set_thrusts(&hover.rotor_thrusts_n);
        }
        let gyroscopic = match config.plant.backend {
            BackendKind::Rapier => true,
            BackendKind::Model => config.plant.model_gyroscopic,
        };
        let ground_height_m = if model.ground_effect.is_some() {
            config
                .plant
                .environment
                .obstacles
                .iter()
                .filter(|o| o.shape == quadsim_core::ObstacleShape::Ground)
                .map(|o| o.pose_world.translation.vector.z)
                .reduce(f64::max)
        } else {
            None
        };
        let applied = actuators.applied(&model);
        let vision = vision::Vision::new(
            &config.plant.ray_sensors,
            surroundings.ray_scene(),
            dt_s,
            &state,
        )?;
        let mut plant = Self {
            params: model.params(),
            thrusts_n: RotorVec::zeros(model.rotors().len()),
            model,
            dynamics,
            actuators,
            rotor_faults: config.plant.rotor_faults.clone(),
            air: Air::new(config, dt_s),
            loads: Loads::new(disturbances, gyroscopic, ground_height_m),
            surroundings,
            state,
            applied,
            rays: TrueRays {
                fresh: true,
                ranges_m,
                vision,
            },
        };
        plant.evaluate_loads(0.0);
        Ok(plant)
    }

    /// The vehicle.
    pub fn model(&self) -> &Arc<VehicleModel> {
        &self.model
    }

    /// What a controller designer would know of the vehicle.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// The true state, at the start of the current step.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// The input the rotors apply over the current step (what the motors make, rotor faults
    /// included; ground effect is part of the lumped disturbance instead).
    pub fn applied(&self) -> &AppliedInput {
        &self.applied
    }

    /// The disturbances' wrench acting over the current step.
    pub fn disturbance(&self) -> &Wrench {
        self.loads.disturbance()
    }

    /// The true lumped disturbance over the current step (computed when asked: only logs and
    /// metrics read it).
    pub fn lumped(&self) -> LumpedDisturbance {
        self.loads.lumped(&self.state, &self.model)
    }

    /// Renders the cameras and lidars due at physics step `step` (time `time_s`) from the
    /// current state (once per step).
    pub(crate) fn render_vision(&mut self, step: u64, time_s: f64) {
        if let Some(vision) = &mut self.rays.vision {
            vision.step(step, time_s, &self.state);
        }
    }

    /// The true images and scans of the cameras and lidars due at `step`.
    pub fn frames(&self, step: u64) -> crate::RayFrames<'_> {
        crate::RayFrames::of(self.rays.vision.as_ref(), step)
    }

    /// The cameras and lidars (runs with any).
    pub(crate) fn vision(&self) -> Option<&vision::Vision> {
        self.rays.vision.as_ref()
    }

    /// The range finder's true readings at the current state, m (cast now unless
    /// [`Self::refresh_ranges`] already did).
    pub fn ranges_m(&self) -> RangeVec {
        if self.rays.fresh {
            return self.rays.ranges_m;
        }
        let mut ranges_m = RangeVec::new();
        self.surroundings.read_ranges(&self.state, &mut ranges_m);
        ranges_m
    }

    /// The readings [`Self::refresh_ranges`] cast last: those of the current state right after
    /// it.
    pub(crate) fn refreshed_ranges_m(&self) -> &RangeVec {
        &self.rays.ranges_m
    }

    /// Casts the range finder's rays from the current state, unless they already were.
    pub fn refresh_ranges(&mut self) {
        if !self.rays.fresh {
            self.surroundings
                .read_ranges(&self.state, &mut self.rays.ranges_m);
            self.rays.fresh = true;
        }
    }

    /// Every contact with an obstacle so far.
    pub fn contacts(&self) -> &[Contact] {
        self.surroundings.contacts()
    }

    /// Whether the last command saturated a rotor.
    pub fn saturated(&self) -> bool {
        self.actuators.saturated()
    }

    /// The rapier backend, when the plant has a rapier world of its own.
    pub fn rapier(&mut self) -> Option<&mut RapierBackend> {
        match &mut self.dynamics {
            Dynamics::Rapier(b) => Some(b),
            _ => None,
        }
    }

    /// Hands `command` to the mixer and the motors: it is held until the next.
    pub fn command(&mut self, command: &Command) {
        self.actuators.command(&self.model, command);
    }

    /// The motors advance over the step that starts at `t_s`; rotor faults act, the applied input
    /// is what the rotors then make, and ground effect adds to the thrusts the dynamics get.
    pub fn actuate(&mut self, t_s: f64) {
        let mut thrusts_n: RotorVec = self.actuators.step();
        self.applied = if self.rotor_faults.iter().any(|f| t_s >= f.start_s) {
            for f in &self.rotor_faults {
                if t_s >= f.start_s && f.rotor < thrusts_n.len() {
                    thrusts_n[f.rotor] *= f.efficiency;
                }
            }
            let (thrust_n, torque_body) = self.model.mixer().wrench(&thrusts_n);
            AppliedInput {
                rotor_thrusts_n: thrusts_n,
                thrust_n,
                torque_body,
            }
        } else {
            self.actuators.applied(&self.model)
        };
        self.loads
            .apply_ground_effect(&self.state, &self.model, &mut thrusts_n);
        self.thrusts_n = thrusts_n;
    }

    /// The dynamics advance one physics step under the rotors' thrusts, the disturbances and the
    /// wind (a body of a fleet's world only hands its forces over: the fleet steps the world).
    pub fn step_physics(&mut self) {
        self.dynamics.step(&ExternalForces {
            rotor_thrusts_n: self.thrusts_n,
            disturbance: *self.loads.disturbance(),
            wind_world: self.air.now_world(),
        });
    }

    /// Reads the new state from the dynamics (it may be non-finite: then call nothing else).
    pub fn read_state(&mut self) -> &VehicleState {
        self.state = self.dynamics.state();
        &self.state
    }

    /// After a finite new state at `t_s`: the next gust, the loads over the next step, the
    /// contacts (the range readings are due again: cast when read); `Some` with the collision
    /// outcome when the vehicle hit an obstacle.
    pub fn settle(&mut self, t_s: f64) -> Option<Outcome> {
        self.air.step();
        self.evaluate_loads(t_s);
        self.rays.fresh = false;
        self.surroundings
            .check_contacts(&self.dynamics, &self.state, t_s)
    }

    fn evaluate_loads(&mut self, t_s: f64) {
        let wind = self.air.now_world();
        self.loads.evaluate(t_s, &self.state, &self.params, &wind);
    }

    /// Sees the other vehicles of a swarm (`sighting`) from now on: the range finder, the
    /// cameras and the lidars (the images of `t = 0` are taken again).
    pub(crate) fn see_others(&mut self, sighting: vision::Sighting) {
        if let Some(vision) = &mut self.rays.vision {
            vision.see_others(sighting.clone(), &self.state);
        }
        self.surroundings.see_others(sighting);
        self.rays.fresh = false;
        self.refresh_ranges();
    }

    /// Whether the plant casts any ray (a range finder, a camera, a lidar).
    pub(crate) fn casts_rays(&self) -> bool {
        self.rays.vision.is_some() || !self.rays.ranges_m.is_empty()
    }

    /// The state and forces exchanged with a fleet's world (`None` for a plant of its own).
    pub(crate) fn shared_body(&mut self) -> Option<&mut SharedBody> {
        match &mut self.dynamics {
            Dynamics::Shared(b) => Some(b),
            _ => None,
        }
    }
}

/// The dynamics `config` asks for: rapier (its own world, or a body of a shared one) or the
/// rigid-body model (refused at a pitch of ±90°, where its Euler angles are singular).
fn dynamics(
    model: &VehicleModel,
    config: &SimulationConfig,
    dt_s: f64,
    sharing: Sharing,
) -> Result<Dynamics, SimError> {
    let initial = config.plant.initial_state;
    Ok(match config.plant.backend {
        BackendKind::Rapier if sharing != Sharing::Alone => {
            Dynamics::Shared(Box::new(SharedBody {
                contacts_in_world: sharing == Sharing::Swarm,
                state: initial,
                forces: ExternalForces {
                    rotor_thrusts_n: RotorVec::zeros(model.rotors().len()),
                    disturbance: Wrench::zero(),
                    wind_world: config.plant.wind_world,
                },
            }))
        }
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
                config.plant.model_gyroscopic,
            )))
        }
    })
}
