use nalgebra::Vector3;

use crate::RotorVec;

/// What a controller asks of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// A thrust for each rotor, N, in the vehicle's rotor order.
    RotorThrusts(RotorVec),
    /// Collective thrust along the body z axis (N) and torque about the centre of mass in the body
    /// frame (N·m); the vehicle's mixer allocates them to rotors.
    ThrustTorque {
        /// Collective thrust, N.
        thrust_n: f64,
        /// Torque, body frame, N·m.
        torque_body: Vector3<f64>,
    },
}

impl Command {
    /// True when every number in the command is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Command::RotorThrusts(t) => t.is_finite(),
            Command::ThrustTorque {
                thrust_n,
                torque_body,
            } => thrust_n.is_finite() && torque_body.iter().all(|x| x.is_finite()),
        }
    }
}

/// The input the actuators actually produced during the last control period, after allocation,
/// saturation and motor lag. Observers use it as the "known input" `u`; it is what a flight
/// controller would reconstruct from its own motor commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedInput {
    /// Thrust of each rotor, N.
    pub rotor_thrusts_n: RotorVec,
    /// Collective thrust along the body z axis, N.
    pub thrust_n: f64,
    /// Torque of the rotors about the centre of mass (thrust moments and reaction torques),
    /// body frame, N·m.
    pub torque_body: Vector3<f64>,
}

impl AppliedInput {
    /// No thrust and no torque from `rotor_count` rotors.
    pub fn zero(rotor_count: usize) -> Self {
        Self {
            rotor_thrusts_n: RotorVec::zeros(rotor_count),
            thrust_n: 0.0,
            torque_body: Vector3::zeros(),
        }
    }
}
