use nalgebra::{Matrix3, Vector3};

use crate::STANDARD_GRAVITY_M_S2;

/// What a controller may know about its vehicle: the nominal physical parameters a designer would
/// have measured. The simulator's true vehicle is a `quadsim_model::VehicleModel`.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParams {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Inertia about the centre of mass in the body frame, kg·m².
    pub inertia_body: Matrix3<f64>,
    /// Gravity magnitude, m/s².
    pub gravity_m_s2: f64,
    /// Largest collective thrust the rotors can make, N (`f64::INFINITY` for ideal actuators).
    pub max_thrust_n: f64,
    /// Linear damping `k_p` (acceleration per velocity, 1/s), body axes.
    pub linear_drag_per_s: Vector3<f64>,
    /// Angular damping `k_a` (angular acceleration per rate, 1/s), body axes.
    pub angular_drag_per_s: Vector3<f64>,
}

impl VehicleParams {
    /// Thrust that balances gravity, N.
    pub fn hover_thrust_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2
    }

    /// Parameters of a vehicle with no drag and unlimited thrust, for tests and examples.
    pub fn rigid_body(mass_kg: f64, inertia_body: Matrix3<f64>) -> Self {
        Self {
            mass_kg,
            inertia_body,
            gravity_m_s2: STANDARD_GRAVITY_M_S2,
            max_thrust_n: f64::INFINITY,
            linear_drag_per_s: Vector3::zeros(),
            angular_drag_per_s: Vector3::zeros(),
        }
    }
}
