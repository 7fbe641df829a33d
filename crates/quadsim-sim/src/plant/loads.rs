//! [`Loads`]: what acts on the vehicle besides its rotors' commanded thrust: the disturbances,
//! drag on the airspeed, the gyroscopic torque, ground effect; and the true lumped disturbance they
//! make together (what the observers estimate).

use nalgebra::Vector3;
use quadsim_core::{Disturbance, LumpedDisturbance, RotorVec, VehicleParams, VehicleState, Wrench};
use quadsim_model::VehicleModel;

/// The disturbances and the truth of the lumped disturbance.
///
/// The disturbances' wrench is physics (it acts on the vehicle every step); the lumped
/// disturbance is only ground truth for logs and metrics, so it is not computed every step but
/// when it is read ([`Loads::lumped`]), from what it was evaluated at: the state and the wind of
/// the last [`Loads::evaluate`] (the plant keeps that state until its next evaluation) and the
/// ground effect's share of the step.
pub(crate) struct Loads {
    disturbances: Vec<Box<dyn Disturbance>>,
    /// The disturbances' wrench acting over the current step.
    disturbance: Wrench,
    /// The wind at the last evaluation (the drag's airspeed in the lumped disturbance).
    wind_world: Vector3<f64>,
    /// The ground effect's share of the lumped disturbance over the current step, when it acts.
    ground_effect: Option<LumpedDisturbance>,
    /// Whether the dynamics include the gyroscopic torque (then it is part of `D_a`).
    gyroscopic: bool,
    /// Height of the world's ground plane, m, when the vehicle has a ground effect and the world
    /// a ground.
    ground_height_m: Option<f64>,
}

impl Loads {
    pub(crate) fn new(
        disturbances: Vec<Box<dyn Disturbance>>,
        gyroscopic: bool,
        ground_height_m: Option<f64>,
    ) -> Self {
        Self {
            disturbances,
            disturbance: Wrench::zero(),
            wind_world: Vector3::zeros(),
            ground_effect: None,
            gyroscopic,
            ground_height_m,
        }
    }

    /// The disturbances' wrench acting over the current step.
    pub(crate) fn disturbance(&self) -> &Wrench {
        &self.disturbance
    }

    /// The true lumped disturbance over the current step, the vehicle at `state` (the state of
    /// the last [`Self::evaluate`]): the disturbances together with drag on the airspeed and,
    /// where the dynamics have it, the gyroscopic torque, and the ground effect's share.
    pub(crate) fn lumped(&self, state: &VehicleState, model: &VehicleModel) -> LumpedDisturbance {
        let s = state;
        let disturbance = &self.disturbance;
        let mass = model.mass_kg();
        let inertia = model.inertia_body();
        let airspeed = s.velocity_world - self.wind_world;
        let force = model.drag.force_world(mass, &s.attitude, &airspeed) + disturbance.force_world;
        let mut torque = model.drag.torque_body(&inertia, &s.rates_body) + disturbance.torque_body;
        if self.gyroscopic {
            torque -= s.rates_body.cross(&(inertia * s.rates_body));
        }
        let mut lumped = LumpedDisturbance {
            acceleration_world: force / mass,
            angular_acceleration_body: inertia.try_inverse().unwrap_or_default() * torque,
        };
        if let Some(extra) = &self.ground_effect {
            lumped.acceleration_world += extra.acceleration_world;
            lumped.angular_acceleration_body += extra.angular_acceleration_body;
        }
        lumped
    }

    /// Evaluates the disturbances at time `t_s` and `state` (they then act over the next step);
    /// `wind_world` is the wind now (for the lumped disturbance's drag, when it is read).
    pub(crate) fn evaluate(
        &mut self,
        t_s: f64,
        state: &VehicleState,
        params: &VehicleParams,
        wind_world: &Vector3<f64>,
    ) {
        let mut disturbance = Wrench::zero();
        for d in &mut self.disturbances {
            disturbance += d.wrench(t_s, state, params);
        }
        self.disturbance = disturbance;
        self.wind_world = *wind_world;
        self.ground_effect = None;
    }

    /// Near the ground each rotor's thrust grows by the vehicle's ground-effect ratio at its
    /// hub's height (only while the vehicle is upright, |roll| and |pitch| < 90°, as
    /// gym-pybullet-drones does). The extra force is part of the true lumped disturbance; the
    /// controller's `applied` input stays what the motors made.
    pub(crate) fn apply_ground_effect(
        &mut self,
        state: &VehicleState,
        model: &VehicleModel,
        rotor_thrusts_n: &mut RotorVec,
    ) {
        let (Some(ground_z), Some(effect)) = (self.ground_height_m, model.ground_effect) else {
            return;
        };
        let s = state;
        let up = s.attitude * Vector3::z();
        if up.z <= 0.0 || s.euler_rpy().xy().abs().max() >= std::f64::consts::FRAC_PI_2 {
            return;
        }
        let com = model.mass().com_body;
        let mut force_body = Vector3::zeros();
        let mut torque_body = Vector3::zeros();
        for (thrust, rotor) in rotor_thrusts_n
            .as_mut_slice()
            .iter_mut()
            .zip(model.rotors())
        {
            let arm = rotor.position_body - com;
            let hub_z = (s.position_world + (s.attitude * arm)).z - ground_z;
            let extra = *thrust * (effect.thrust_ratio(hub_z) - 1.0);
            *thrust += extra;
            let f = Vector3::new(0.0, 0.0, extra);
            force_body += f;
            torque_body += arm.cross(&f);
        }
        let mass = model.mass_kg();
        let inertia_inv = model.inertia_body().try_inverse().unwrap_or_default();
        self.ground_effect = Some(LumpedDisturbance {
            acceleration_world: s.attitude * force_body / mass,
            angular_acceleration_body: inertia_inv * torque_body,
        });
    }
}
