//! Actions: numbers in [−1, 1] mapped to the vehicle's rotor thrusts, to a collective thrust and
//! body torques, or to a bounded residual on the world's own controller's command.

use nalgebra::Vector3;
use quadsim_core::{Command, RotorVec};
use quadsim_model::VehicleModel;

use crate::EnvError;

/// What an action is. Every component is clipped to [−1, 1] and mapped to the vehicle's limits
/// (a vehicle with ideal actuators uses twice its hover thrust per rotor as its "limit"); thrusts
/// map piecewise linearly so that 0 is the hover thrust: −1 the least, 0 hover, +1 the most.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActionKind {
    /// One number per rotor: −1 is the rotor's least thrust, 0 its share of the hover thrust,
    /// +1 its most.
    RotorThrusts,
    /// Four numbers: collective thrust (−1: the least, 0: hover, +1: the most the rotors make) and the body
    /// torques about x, y, z (±1: the most the rotor layout makes about that axis).
    ThrustTorque,
    /// Four numbers, added to the world's own controller's command in thrust–torque form,
    /// scaled by `residual_scale` of the ranges of [`ActionKind::ThrustTorque`] (so ±1 is a
    /// bounded correction): a policy learns on top of a certified controller.
    Residual,
}

impl ActionKind {
    /// `rotor_thrusts`, `thrust_torque` or `residual`.
    pub fn name(self) -> &'static str {
        match self {
            Self::RotorThrusts => "rotor_thrusts",
            Self::ThrustTorque => "thrust_torque",
            Self::Residual => "residual",
        }
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Result<Self, EnvError> {
        match name {
            "rotor_thrusts" => Ok(Self::RotorThrusts),
            "thrust_torque" => Ok(Self::ThrustTorque),
            "residual" => Ok(Self::Residual),
            other => Err(EnvError::Option(quadsim_core::OutOfRange::new(
                "action",
                format!("{other:?}"),
                "\"rotor_thrusts\", \"thrust_torque\" or \"residual\"",
            ))),
        }
    }
}

/// The vehicle's ranges that actions are mapped onto.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionMap {
    kind: ActionKind,
    rotor_lo_n: RotorVec,
    rotor_hi_n: RotorVec,
    hover_per_rotor_n: f64,
    min_thrust_n: f64,
    max_thrust_n: f64,
    max_torque_body: Vector3<f64>,
    residual_scale: f64,
}

impl ActionMap {
    /// The map of `kind` for `model`; `residual_scale` only matters for a residual action.
    pub fn new(kind: ActionKind, model: &VehicleModel, residual_scale: f64) -> Self {
        let n = model.rotors().len();
        let (mut lo, mut hi) = model.rotor_limits_n();
        if !model.has_limited_actuators() {
            let hover = model.hover_thrust_per_rotor_n();
            lo = RotorVec::zeros(n);
            hi = RotorVec::zeros(n);
            for i in 0..n {
                hi[i] = 2.0 * hover;
            }
        }
        let mut max_torque_body = Vector3::zeros();
        for i in 0..n {
            let half_span = (hi[i] - lo[i]) / 2.0;
            let arm = model.rotor_arm_body(i);
            max_torque_body.x += arm.y.abs() * half_span;
            max_torque_body.y += arm.x.abs() * half_span;
            max_torque_body.z += model.rotors()[i].torque_per_thrust_m.abs() * half_span;
        }
        let max_thrust_n = (0..n).map(|i| hi[i]).sum();
        let min_thrust_n = (0..n).map(|i| lo[i]).sum();
        Self {
            kind,
            rotor_lo_n: lo,
            rotor_hi_n: hi,
            hover_per_rotor_n: model.hover_thrust_per_rotor_n(),
            min_thrust_n,
            max_thrust_n,
            max_torque_body,
            residual_scale,
        }
    }

    /// The action kind.
    pub fn kind(&self) -> ActionKind {
        self.kind
    }

    /// Numbers in one action.
    pub fn len(&self) -> usize {
        match self.kind {
            ActionKind::RotorThrusts => self.rotor_lo_n.len(),
            ActionKind::ThrustTorque | ActionKind::Residual => 4,
        }
    }

    /// Whether an action has no numbers (never: a vehicle has rotors).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks an action's length.
    pub fn check(&self, action: &[f64]) -> Result<(), EnvError> {
        if action.len() == self.len() {
            Ok(())
        } else {
            Err(EnvError::ActionLength {
                got: action.len(),
                expected: self.len(),
                kind: self.kind.name(),
            })
        }
    }

    /// The command of an action (a residual: of the correction alone, in thrust–torque form).
    pub fn command(&self, action: &[f64]) -> Command {
        let a = |i: usize| {
            let x = action[i];
            // NaN passes through (the run then ends non-finite); the rest is clipped.
            if x.is_nan() { x } else { x.clamp(-1.0, 1.0) }
        };
        match self.kind {
            ActionKind::RotorThrusts => {
                let n = self.rotor_lo_n.len();
                let mut t = RotorVec::zeros(n);
                for i in 0..n {
                    let (lo, hi) = (self.rotor_lo_n[i], self.rotor_hi_n[i]);
                    t[i] = around_hover(a(i), lo, self.hover_per_rotor_n.clamp(lo, hi), hi);
                }
                Command::RotorThrusts(t)
            }
            ActionKind::ThrustTorque => Command::ThrustTorque {
                thrust_n: around_hover(
                    a(0),
                    self.min_thrust_n,
                    (self.hover_per_rotor_n * self.rotor_lo_n.len() as f64)
                        .clamp(self.min_thrust_n, self.max_thrust_n),
                    self.max_thrust_n,
                ),
                torque_body: Vector3::new(a(1), a(2), a(3)).component_mul(&self.max_torque_body),
            },
            ActionKind::Residual => {
                let s = self.residual_scale;
                Command::ThrustTorque {
                    thrust_n: s * a(0) * self.max_thrust_n / 2.0,
                    torque_body: s * Vector3::new(a(1), a(2), a(3))
                        .component_mul(&self.max_torque_body),
                }
            }
        }
    }

    /// The largest collective thrust an action asks, N.
    pub fn max_thrust_n(&self) -> f64 {
        self.max_thrust_n
    }

    /// The largest torque about each body axis an action asks, N·m.
    pub fn max_torque_body(&self) -> Vector3<f64> {
        self.max_torque_body
    }
}

/// `a` in [−1, 1] onto [lo, hi] with 0 at `hover`.
fn around_hover(a: f64, lo: f64, hover: f64, hi: f64) -> f64 {
    if a < 0.0 {
        hover + a * (hover - lo)
    } else {
        hover + a * (hi - hover)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_map_onto_the_vehicles_ranges() {
        let model = quadsim_model::paper_quadrotor();
        let hover = model.hover_thrust_per_rotor_n();
        let (lo, hi) = model.rotor_limits_n();
        let rotors = ActionMap::new(ActionKind::RotorThrusts, &model, 0.25);
        assert_eq!(rotors.len(), 4);
        let Command::RotorThrusts(t) = rotors.command(&[-1.0, 0.0, 1.0, 7.0]) else {
            panic!()
        };
        assert_eq!(t.as_slice(), &[lo[0], hover, hi[2], hi[3]]);
        let Command::RotorThrusts(t) = rotors.command(&[-0.5, 0.5, 0.0, 0.0]) else {
            panic!()
        };
        assert_eq!(t[0], (lo[0] + hover) / 2.0);
        assert_eq!(t[1], (hi[1] + hover) / 2.0);
        let tt = ActionMap::new(ActionKind::ThrustTorque, &model, 0.25);
        let Command::ThrustTorque {
            thrust_n,
            torque_body,
        } = tt.command(&[0.0, 1.0, -0.5, 0.0])
        else {
            panic!()
        };
        assert!(
            (thrust_n - 4.0 * hover).abs() < 1e-12,
            "0 is the hover thrust"
        );
        assert_eq!(torque_body.x, tt.max_torque_body().x);
        assert_eq!(torque_body.y, -0.5 * tt.max_torque_body().y);
        assert!(tt.max_torque_body().iter().all(|x| *x > 0.0));
        let residual = ActionMap::new(ActionKind::Residual, &model, 0.25);
        let Command::ThrustTorque { thrust_n, .. } = residual.command(&[1.0, 0.0, 0.0, 0.0]) else {
            panic!()
        };
        assert!((thrust_n - 0.25 * tt.max_thrust_n() / 2.0).abs() < 1e-12);
        assert!(matches!(
            residual.check(&[0.0; 3]),
            Err(EnvError::ActionLength {
                got: 3,
                expected: 4,
                ..
            })
        ));
    }
}
