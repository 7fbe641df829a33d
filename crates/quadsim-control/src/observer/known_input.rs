use nalgebra::Vector3;
use quadsim_core::{AppliedInput, Measurement, euler};

/// The known part of the translational acceleration, `u_v = Φ(Θ) u_T / m − g e_z` (world frame,
/// m/s²), at the measured attitude under the applied thrust: what every position-level observer
/// subtracts so that only the lumped disturbance `D_p` is left to estimate.
pub fn position_known_acceleration(
    m: &Measurement,
    applied: &AppliedInput,
    mass_kg: f64,
    gravity_m_s2: f64,
) -> Vector3<f64> {
    known_acceleration_along(
        &euler::thrust_direction_world(&m.state.euler_rpy()),
        applied,
        mass_kg,
        gravity_m_s2,
    )
}

/// [`position_known_acceleration`] with the thrust direction `Φ(Θ)` (world frame) already
/// computed.
pub(crate) fn known_acceleration_along(
    thrust_direction_world: &Vector3<f64>,
    applied: &AppliedInput,
    mass_kg: f64,
    gravity_m_s2: f64,
) -> Vector3<f64> {
    thrust_direction_world * (applied.thrust_n / mass_kg) - Vector3::new(0.0, 0.0, gravity_m_s2)
}
