use nalgebra::Vector3;

/// The true lumped disturbance of the paper's model (1): everything in the vehicle's acceleration
/// that is not the known input. Known to the simulator only (observers estimate it).
///
/// `D_p = v̇ − (Φ(Θ) u_T/m − G_z)` (drag, external forces) and
/// `D_a = ω̇ − J⁻¹ u_ω` (drag, external torques and, on rigid-body physics, `−J⁻¹ ω × Jω`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LumpedDisturbance {
    /// `D_p`, world frame, m/s².
    pub acceleration_world: Vector3<f64>,
    /// `D_a`, body frame, rad/s².
    pub angular_acceleration_body: Vector3<f64>,
}
