//! From a desired acceleration to thrust and attitude references, and the Euler-angle kinematics
//! both model-based controllers (funnel, sliding mode) need.

use nalgebra::{Matrix3, Vector3};

/// Thrust and attitude references from a desired acceleration `α₂` (the inverse of (25)):
/// `u_T = m‖α₂ + g e_z‖`, `r_φ = asin((a_x sψ − a_y cψ)/‖a‖)`, `r_θ = atan((a_x cψ + a_y sψ)/a_z)`,
/// `r_ψ` = the reference yaw. The vertical component is kept ≥ 0.1 g and the `asin` argument in
/// [−1, 1]: the third value counts the guards that had to clamp (0 to 2).
pub(crate) fn thrust_and_attitude(
    alpha2: &Vector3<f64>,
    yaw_rad: f64,
    mass_kg: f64,
    g: f64,
) -> (f64, Vector3<f64>, u64) {
    let mut clamps = 0;
    let mut a = alpha2 + Vector3::new(0.0, 0.0, g);
    if a.z < 0.1 * g {
        a.z = 0.1 * g;
        clamps += 1;
    }
    let thrust_n = mass_kg * a.norm();
    let (s_psi, c_psi) = yaw_rad.sin_cos();
    let mut sin_phi = (a.x * s_psi - a.y * c_psi) / a.norm();
    if sin_phi.abs() > 1.0 {
        sin_phi = sin_phi.clamp(-1.0, 1.0);
        clamps += 1;
    }
    let r_theta = Vector3::new(
        sin_phi.asin(),
        ((a.x * c_psi + a.y * s_psi) / a.z).atan(),
        yaw_rad,
    );
    (thrust_n, r_theta, clamps)
}

pub(crate) fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let w = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}

/// `Ψ̇(Θ, Θ̇)`: the time derivative of the body-rate-to-Euler-rate matrix.
pub(crate) fn psi_dot(rpy: &Vector3<f64>, rpy_dot: &Vector3<f64>) -> Matrix3<f64> {
    quadsim_core::euler::EulerTrig::new(rpy).body_rates_to_euler_rates_dot(rpy_dot)
}

/// What both model-based controllers report, under the same names (the metrics, the MCAP sink and
/// the plots read these): position error, both disturbance estimates, the attitude reference and
/// the commanded wrench.
pub(crate) struct CommonTelemetry {
    pub(crate) error_m: Vector3<f64>,
    pub(crate) d_hat_p: Vector3<f64>,
    pub(crate) d_hat_a: Vector3<f64>,
    pub(crate) r_theta: Vector3<f64>,
    pub(crate) thrust_n: f64,
    pub(crate) torque_body: Vector3<f64>,
}

impl CommonTelemetry {
    pub(crate) fn push(&self, out: &mut quadsim_core::Telemetry) {
        use quadsim_core::telemetry_keys as key;
        for i in 0..3 {
            out.push(key::POSITION_ERROR_M[i], self.error_m[i]);
            out.push(key::POSITION_DISTURBANCE_ESTIMATE[i], self.d_hat_p[i]);
            out.push(key::ATTITUDE_DISTURBANCE_ESTIMATE[i], self.d_hat_a[i]);
            out.push(key::ATTITUDE_REFERENCE_RAD[i], self.r_theta[i]);
        }
        out.push(key::THRUST_COMMAND_N, self.thrust_n);
        for i in 0..3 {
            out.push(key::TORQUE_COMMAND_NM[i], self.torque_body[i]);
        }
    }
}
