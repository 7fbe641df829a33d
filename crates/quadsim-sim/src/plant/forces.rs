use nalgebra::Vector3;
use quadsim_core::{RotorVec, Wrench};

/// What acts on the vehicle during one physics step besides gravity and drag (drag depends on the
/// state, so each backend evaluates it itself).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalForces {
    /// Thrust of each rotor, N, along body +z at the rotor's position.
    pub rotor_thrusts_n: RotorVec,
    /// External disturbance (ground truth).
    pub disturbance: Wrench,
    /// Wind velocity in the world frame, m/s (drag acts on velocity minus wind).
    pub wind_world: Vector3<f64>,
}
