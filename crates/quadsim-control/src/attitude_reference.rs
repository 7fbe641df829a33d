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

#[cfg(test)]
mod tests {
    use super::*;
    use quadsim_core::euler::thrust_direction_world;

    #[test]
    fn thrust_and_attitude_invert_the_translational_dynamics() {
        let (mass, g) = (2.0, 9.81);
        for (alpha2, yaw) in [
            (Vector3::new(1.0, -2.0, 0.5), 0.3),
            (Vector3::new(-3.0, 0.5, -4.0), -2.0),
            (Vector3::new(0.0, 0.0, 0.0), 1.0),
            (Vector3::new(0.2, 4.0, 3.0), 3.0),
        ] {
            let (thrust_n, r, clamps) = thrust_and_attitude(&alpha2, yaw, mass, g);
            assert_eq!(clamps, 0);
            assert_eq!(r.z, yaw);
            // (25): the thrust along the body z axis at attitude r, minus gravity, is α₂.
            let acc = thrust_direction_world(&r) * thrust_n / mass - Vector3::new(0.0, 0.0, g);
            assert!((acc - alpha2).norm() < 1e-12, "{acc:?} vs {alpha2:?}");
        }
    }

    #[test]
    fn the_guards_clamp_a_falling_command_and_count_it() {
        let (mass, g) = (2.0, 9.81);
        // α_z2 + g < 0.1 g: held at 0.1 g.
        let (thrust_n, r, clamps) =
            thrust_and_attitude(&Vector3::new(0.0, 0.0, -20.0), 0.0, mass, g);
        assert_eq!(clamps, 1);
        assert!((thrust_n - mass * 0.1 * g).abs() < 1e-12);
        assert_eq!((r.x, r.y), (0.0, 0.0));
        // Just above 0.1 g: not clamped.
        let (_, _, clamps) = thrust_and_attitude(&Vector3::new(0.0, 0.0, -0.89 * g), 0.0, mass, g);
        assert_eq!(clamps, 0);
    }

    #[test]
    fn angles_wrap_into_minus_pi_to_pi() {
        use std::f64::consts::PI;
        for (a, w) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (PI + 0.5, -PI + 0.5),
            (-PI - 0.5, PI - 0.5),
            (7.0, 7.0 - 2.0 * PI),
        ] {
            assert!(
                (wrap_angle(a) - w).abs() < 1e-12,
                "{a}: {} vs {w}",
                wrap_angle(a)
            );
        }
    }

    #[test]
    fn common_telemetry_reports_under_the_shared_names() {
        use quadsim_core::telemetry_keys as key;
        let c = CommonTelemetry {
            error_m: Vector3::new(1.0, 2.0, 3.0),
            d_hat_p: Vector3::new(4.0, 5.0, 6.0),
            d_hat_a: Vector3::new(7.0, 8.0, 9.0),
            r_theta: Vector3::new(0.1, 0.2, 0.3),
            thrust_n: 19.6,
            torque_body: Vector3::new(-1.0, -2.0, -3.0),
        };
        let mut t = quadsim_core::Telemetry::new();
        c.push(&mut t);
        for i in 0..3 {
            assert_eq!(t.get(key::POSITION_ERROR_M[i]), Some(c.error_m[i]));
            assert_eq!(
                t.get(key::POSITION_DISTURBANCE_ESTIMATE[i]),
                Some(c.d_hat_p[i])
            );
            assert_eq!(
                t.get(key::ATTITUDE_DISTURBANCE_ESTIMATE[i]),
                Some(c.d_hat_a[i])
            );
            assert_eq!(t.get(key::ATTITUDE_REFERENCE_RAD[i]), Some(c.r_theta[i]));
            assert_eq!(t.get(key::TORQUE_COMMAND_NM[i]), Some(c.torque_body[i]));
        }
        assert_eq!(t.get(key::THRUST_COMMAND_N), Some(19.6));
    }
}
