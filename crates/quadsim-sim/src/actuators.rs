use quadsim_core::{AppliedInput, Command, RotorVec};
use quadsim_model::VehicleModel;

/// The per-run state of the rotors: the commanded thrusts and the thrusts the motors actually make
/// after their first-order lag `τ Ṫ + T = T_cmd` (discretised exactly per physics step).
#[derive(Debug, Clone)]
pub struct Actuators {
    commanded_n: RotorVec,
    actual_n: RotorVec,
    /// `1 − exp(−dt/τ)` per rotor (1 without lag).
    blend: RotorVec,
    saturated: bool,
}

impl Actuators {
    /// Rotors of `model` at rest, stepped every `dt_s`.
    pub fn new(model: &VehicleModel, dt_s: f64) -> Self {
        let n = model.rotors.len();
        let mut blend = RotorVec::zeros(n);
        for (i, r) in model.rotors.iter().enumerate() {
            blend[i] = if r.time_constant_s > 0.0 {
                1.0 - (-dt_s / r.time_constant_s).exp()
            } else {
                1.0
            };
        }
        Self {
            commanded_n: RotorVec::zeros(n),
            actual_n: RotorVec::zeros(n),
            blend,
            saturated: false,
        }
    }

    /// Starts the motors at `thrusts_n` (e.g. hover), commanded and actual alike.
    pub fn set_thrusts(&mut self, thrusts_n: &RotorVec) {
        self.commanded_n = *thrusts_n;
        self.actual_n = *thrusts_n;
    }

    /// Takes a controller command: allocates it (with prioritised desaturation) or clamps per-rotor
    /// thrusts into the limits.
    pub fn command(&mut self, model: &VehicleModel, command: &Command) {
        let mixer = model.mixer();
        match command {
            Command::RotorThrusts(t) => {
                self.commanded_n = mixer.clamp(t);
                self.saturated = self.commanded_n != *t;
            }
            Command::ThrustTorque {
                thrust_n,
                torque_body,
            } => {
                let a = mixer.allocate(*thrust_n, torque_body);
                self.commanded_n = a.rotor_thrusts_n;
                self.saturated = a.saturated();
            }
        }
    }

    /// Advances the motors by one physics step and returns the thrusts they make during it.
    pub fn step(&mut self) -> RotorVec {
        for i in 0..self.actual_n.len() {
            self.actual_n[i] += self.blend[i] * (self.commanded_n[i] - self.actual_n[i]);
        }
        self.actual_n
    }

    /// True when the last command did not fit the rotor limits.
    pub fn saturated(&self) -> bool {
        self.saturated
    }

    /// The thrusts the motors make now, N.
    pub fn actual_n(&self) -> &RotorVec {
        &self.actual_n
    }

    /// The input these thrusts apply: per-rotor, collective, torque about the centre of mass.
    pub fn applied(&self, model: &VehicleModel) -> AppliedInput {
        let (thrust_n, torque_body) = model.mixer().wrench(&self.actual_n);
        AppliedInput {
            rotor_thrusts_n: self.actual_n,
            thrust_n,
            torque_body,
        }
    }
}
