use quadsim_core::{AppliedInput, Command, RotorVec};
use quadsim_model::{MotorSpeed, VehicleModel};

/// `1 − exp(−dt/τ)`: the share of the gap a first-order lag of `τ` closes in `dt` (1 for τ = 0).
fn blend(dt_s: f64, tau_s: f64) -> f64 {
    if tau_s > 0.0 {
        1.0 - (-dt_s / tau_s).exp()
    } else {
        1.0
    }
}

/// A rotor-speed motor's state: its model, its speed and its two blends (spinning up, down).
#[derive(Debug, Clone, Copy)]
struct SpeedState {
    model: MotorSpeed,
    omega_rad_s: f64,
    blend_up: f64,
    blend_down: f64,
}

/// The per-run state of the rotors: the commanded thrusts and the thrusts the motors actually make,
/// after their first-order lag `τ Ṫ + T = T_cmd`, or, for a rotor with a [`MotorSpeed`] model,
/// from its speed `ω` lagging its command `√(T_cmd/k_f)` with a time constant spinning up and
/// another spinning down (`T = k_f ω²`). Both are discretised exactly per physics step.
#[derive(Debug, Clone)]
pub struct Actuators {
    commanded_n: RotorVec,
    actual_n: RotorVec,
    /// `1 − exp(−dt/τ)` per rotor (1 without lag).
    blend: RotorVec,
    /// The speed-modelled motors, by rotor.
    speeds: [Option<SpeedState>; quadsim_core::MAX_ROTORS],
    saturated: bool,
}

impl Actuators {
    /// Rotors of `model` at rest, stepped every `dt_s`.
    pub fn new(model: &VehicleModel, dt_s: f64) -> Self {
        let n = model.rotors().len();
        let mut blend_n = RotorVec::zeros(n);
        let mut speeds = [None; quadsim_core::MAX_ROTORS];
        for (i, r) in model.rotors().iter().enumerate() {
            blend_n[i] = blend(dt_s, r.time_constant_s);
            speeds[i] = r.motor.map(|m| SpeedState {
                model: m,
                omega_rad_s: 0.0,
                blend_up: blend(dt_s, m.time_constant_up_s),
                blend_down: blend(dt_s, m.time_constant_down_s),
            });
        }
        Self {
            commanded_n: RotorVec::zeros(n),
            actual_n: RotorVec::zeros(n),
            blend: blend_n,
            speeds,
            saturated: false,
        }
    }

    /// Starts the motors at `thrusts_n` (e.g. hover), commanded and actual alike.
    pub fn set_thrusts(&mut self, thrusts_n: &RotorVec) {
        self.commanded_n = *thrusts_n;
        self.actual_n = *thrusts_n;
        for (i, s) in self.speeds.iter_mut().enumerate().take(thrusts_n.len()) {
            if let Some(s) = s {
                s.omega_rad_s = s.model.speed_for(thrusts_n[i]).min(s.model.max_speed_rad_s);
                self.actual_n[i] = s.model.thrust_n(s.omega_rad_s);
            }
        }
    }

    /// The rotor speeds now, rad/s (`None` for a rotor without a speed model).
    pub fn speed_rad_s(&self, rotor: usize) -> Option<f64> {
        self.speeds
            .get(rotor)
            .copied()
            .flatten()
            .map(|s| s.omega_rad_s)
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
            match self.speeds[i].as_mut() {
                None => {
                    self.actual_n[i] += self.blend[i] * (self.commanded_n[i] - self.actual_n[i]);
                }
                Some(s) => {
                    let target = s
                        .model
                        .speed_for(self.commanded_n[i])
                        .min(s.model.max_speed_rad_s);
                    let k = if target > s.omega_rad_s {
                        s.blend_up
                    } else {
                        s.blend_down
                    };
                    s.omega_rad_s += k * (target - s.omega_rad_s);
                    self.actual_n[i] = s.model.thrust_n(s.omega_rad_s);
                }
            }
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

#[cfg(test)]
mod tests {
    use quadsim_model::{MotorSpeed, Rotor, paper_quadrotor};

    use super::*;

    /// The paper's vehicle with rotor-speed motors: `k_f` such that 12 N is 1000 rad/s, spinning
    /// up in 30 ms and down in 60 ms.
    fn speed_motors() -> VehicleModel {
        let model = paper_quadrotor();
        let motor = MotorSpeed {
            thrust_constant: 12.0 / 1000.0f64.powi(2),
            time_constant_up_s: 0.03,
            time_constant_down_s: 0.06,
            max_speed_rad_s: 1000.0,
        };
        let rotors = model
            .rotors()
            .iter()
            .map(|r| Rotor {
                motor: Some(motor),
                ..r.clone()
            })
            .collect();
        model.with_rotors(rotors).unwrap()
    }

    /// The time the speed takes to cover 1 − 1/e of a step from `from_n` to `to_n` of thrust.
    fn time_constant_of_step(from_n: f64, to_n: f64) -> f64 {
        let model = speed_motors();
        let dt = 1e-4;
        let mut a = Actuators::new(&model, dt);
        a.set_thrusts(&RotorVec::from_slice(&[from_n; 4]));
        let motor = model.rotors()[0].motor.unwrap();
        let (w0, w1) = (motor.speed_for(from_n), motor.speed_for(to_n));
        a.command(
            &model,
            &Command::RotorThrusts(RotorVec::from_slice(&[to_n; 4])),
        );
        let mut t = 0.0;
        loop {
            let before = a.speed_rad_s(0).unwrap();
            a.step();
            t += dt;
            let after = a.speed_rad_s(0).unwrap();
            let mark = w0 + (w1 - w0) * (1.0 - (-1.0f64).exp());
            if (after - mark) * (w1 - w0) >= 0.0 {
                // Interpolate the crossing inside the step.
                return t - dt * (after - mark) / (after - before);
            }
            assert!(t < 1.0, "the motor never got there");
        }
    }

    #[test]
    fn motor_steps_have_their_time_constants_up_and_down() {
        let up = time_constant_of_step(2.0, 10.0);
        let down = time_constant_of_step(10.0, 2.0);
        assert!((up / 0.03 - 1.0).abs() < 0.05, "spin-up τ = {up} s");
        assert!((down / 0.06 - 1.0).abs() < 0.05, "spin-down τ = {down} s");
    }

    #[test]
    fn a_speed_motor_makes_k_f_omega_squared_within_its_speed_limit() {
        let model = speed_motors();
        let mut a = Actuators::new(&model, 1e-3);
        a.set_thrusts(&RotorVec::from_slice(&[3.0; 4]));
        assert!((a.speed_rad_s(0).unwrap() - 500.0).abs() < 1e-9);
        assert!((a.actual_n()[0] - 3.0).abs() < 1e-12);
        // Asked for more than 12 N, it settles at its largest speed's thrust.
        a.command(
            &model,
            &Command::RotorThrusts(RotorVec::from_slice(&[50.0; 4])),
        );
        for _ in 0..2000 {
            a.step();
        }
        assert!(a.speed_rad_s(0).unwrap() <= 1000.0);
        assert!((a.actual_n()[0] - 12.0).abs() < 1e-6, "{}", a.actual_n()[0]);
        // The thrust-level rotors are untouched: no speed.
        let plain = Actuators::new(&paper_quadrotor(), 1e-3);
        assert_eq!(plain.speed_rad_s(0), None);
    }
}
