use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};
use quadsim_core::{RotorVec, STANDARD_GRAVITY_M_S2, VehicleParams};

use crate::{CollisionShape, Drag, MassProperties, Mixer, MixerError, ModelError, Rotor};

/// The compiled, immutable description of a vehicle (MuJoCo's "model"): share it with `Arc`
/// between runs; everything that changes during a run lives in the simulator.
///
/// The body frame is the URDF base link's frame; the centre of mass may sit off its origin.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModel {
    /// Name (the URDF robot name).
    pub name: String,
    /// The file it was loaded from, if any.
    pub source: Option<PathBuf>,
    /// Mass, centre of mass and inertia of the whole vehicle (all links welded together); private
    /// with the rotors, so that the mixer derived from both is never stale.
    mass: MassProperties,
    /// Rotors, in command order.
    rotors: Vec<Rotor>,
    /// Aerodynamic damping.
    pub drag: Drag,
    /// Collision shapes in the body frame.
    pub collision: Vec<CollisionShape>,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// How the rotors' thrust grows near the ground (`None`: it does not).
    pub ground_effect: Option<crate::GroundEffect>,
    /// The push down its wake gives a vehicle below it (`None`: not modelled).
    pub downwash: Option<crate::Downwash>,
    mixer: Mixer,
}

impl VehicleModel {
    /// Assembles a model with limited actuators (each rotor's thrust range and lag).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] when the rotors cannot make independent thrust, roll, pitch and
    /// yaw (see [`Mixer::new`]) or are more than [`quadsim_core::MAX_ROTORS`]. Loaders validate
    /// their inputs first and report why in the file's terms.
    pub fn new(
        name: String,
        mass: MassProperties,
        rotors: Vec<Rotor>,
        drag: Drag,
        collision: Vec<CollisionShape>,
    ) -> Result<Self, ModelError> {
        let mixer = mixer_for(&name, &rotors, &mass, true)?;
        Ok(Self {
            name,
            source: None,
            mass,
            rotors,
            drag,
            collision,
            gravity_m_s2: STANDARD_GRAVITY_M_S2,
            ground_effect: None,
            downwash: None,
            mixer,
        })
    }

    /// The same vehicle with **ideal actuators**: no thrust limits, negative thrust allowed, no
    /// motor lag — the actuators of the paper's model (1).
    pub fn with_ideal_actuators(&self) -> Self {
        let mut m = self.clone();
        for r in &mut m.rotors {
            r.time_constant_s = 0.0;
            r.motor = None;
        }
        m.mixer = Mixer::new(&m.rotors, &m.mass.com_body, false).expect("mixer was valid");
        m
    }

    /// Mass, centre of mass and inertia of the whole vehicle (all links welded together).
    pub fn mass(&self) -> &MassProperties {
        &self.mass
    }

    /// Rotors, in command order.
    pub fn rotors(&self) -> &[Rotor] {
        &self.rotors
    }

    /// The same vehicle with other mass properties (the mixer derived anew: it depends on the
    /// centre of mass).
    ///
    /// # Errors
    /// [`ModelError::Invalid`] when the rotors cannot control the vehicle about the new centre of
    /// mass.
    pub fn with_mass(&self, mass: MassProperties) -> Result<Self, ModelError> {
        let mixer = mixer_for(&self.name, &self.rotors, &mass, self.mixer.is_limited())?;
        Ok(Self {
            mass,
            mixer,
            ..self.clone()
        })
    }

    /// The same vehicle with other rotors (the mixer derived anew).
    ///
    /// # Errors
    /// As [`VehicleModel::new`].
    pub fn with_rotors(&self, rotors: Vec<Rotor>) -> Result<Self, ModelError> {
        let mixer = mixer_for(&self.name, &rotors, &self.mass, self.mixer.is_limited())?;
        Ok(Self {
            rotors,
            mixer,
            ..self.clone()
        })
    }

    /// The same vehicle with another drag model.
    pub fn with_drag(&self, drag: Drag) -> Self {
        Self {
            drag,
            ..self.clone()
        }
    }

    /// True when rotor thrusts are held to their limits.
    pub fn has_limited_actuators(&self) -> bool {
        self.mixer.is_limited()
    }

    /// The mixer.
    pub fn mixer(&self) -> &Mixer {
        &self.mixer
    }

    /// Mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass.mass_kg
    }

    /// Inertia about the centre of mass, body axes, kg·m².
    pub fn inertia_body(&self) -> Matrix3<f64> {
        self.mass.inertia_body
    }

    /// Largest collective thrust, N (infinite for ideal actuators).
    pub fn max_thrust_n(&self) -> f64 {
        if self.mixer.is_limited() {
            self.rotors.iter().map(|r| r.max_thrust_n).sum()
        } else {
            f64::INFINITY
        }
    }

    /// Thrust per rotor at hover with equal thrusts, N.
    pub fn hover_thrust_per_rotor_n(&self) -> f64 {
        self.mass.mass_kg * self.gravity_m_s2 / self.rotors.len() as f64
    }

    /// The lower and upper thrust limits of each rotor, N.
    pub fn rotor_limits_n(&self) -> (RotorVec, RotorVec) {
        let n = self.rotors.len();
        let (mut lo, mut hi) = (RotorVec::zeros(n), RotorVec::zeros(n));
        for (i, r) in self.rotors.iter().enumerate() {
            lo[i] = r.min_thrust_n;
            hi[i] = r.max_thrust_n;
        }
        (lo, hi)
    }

    /// Radius of the smallest sphere about the centre of mass that holds every collision shape and
    /// rotor hub, m.
    pub fn bounding_radius_m(&self) -> f64 {
        let com = self.mass.com_body;
        let shapes = self
            .collision
            .iter()
            .map(|s| (s.pose_body.translation.vector - com).norm() + s.geometry.bounding_radius());
        let rotors = self.rotors.iter().map(|r| (r.position_body - com).norm());
        shapes.chain(rotors).fold(0.0, f64::max)
    }

    /// What a controller designer would know of this vehicle.
    pub fn params(&self) -> VehicleParams {
        VehicleParams {
            mass_kg: self.mass.mass_kg,
            inertia_body: self.mass.inertia_body,
            gravity_m_s2: self.gravity_m_s2,
            max_thrust_n: self.max_thrust_n(),
            linear_drag_per_s: self.drag.linear_per_s,
            angular_drag_per_s: self.drag.angular_per_s,
        }
    }

    /// Position of rotor `i` relative to the centre of mass, body frame, m.
    pub fn rotor_arm_body(&self, i: usize) -> Vector3<f64> {
        self.rotors[i].position_body - self.mass.com_body
    }
}

/// The mixer of `rotors` about `mass`'s centre of mass, or why there is none.
fn mixer_for(
    name: &str,
    rotors: &[Rotor],
    mass: &MassProperties,
    limited: bool,
) -> Result<Mixer, ModelError> {
    let invalid = |reason: String| ModelError::Invalid {
        vehicle: name.to_string(),
        reason,
    };
    Mixer::new(rotors, &mass.com_body, limited).map_err(|e| match e {
        MixerError::Uncontrollable => invalid(format!(
            "the rotors cannot produce independent thrust, roll, pitch and yaw torques ({} is not \
             controllable); allowed: a layout whose allocation matrix has rank 4",
            crate::urdf::weakest_direction_words(rotors, &mass.com_body)
        )),
        other => invalid(other.to_string()),
    })
}
