//! Roll/pitch/yaw (ZYX Euler angles) and the matrices of the paper's model (1).
//!
//! `Θ = [φ, θ, ψ]`: the body-to-world rotation is `R = Rz(ψ) Ry(θ) Rx(φ)`.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Roll, pitch, yaw (rad) of a body-to-world rotation, ZYX order; pitch in `[-π/2, π/2]`.
pub fn rpy_from_quaternion(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (roll, pitch, yaw) = q.euler_angles();
    Vector3::new(roll, pitch, yaw)
}

/// Body-to-world rotation from roll, pitch, yaw (rad), ZYX order.
pub fn quaternion_from_rpy(rpy: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
}

/// `Ψ(Θ)`: maps body rates (rad/s) to Euler-angle rates `Θ̇` (rad/s). Singular at `θ = ±π/2`.
pub fn body_rates_to_euler_rates(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let (sphi, cphi) = rpy.x.sin_cos();
    let (sth, cth) = rpy.y.sin_cos();
    let tth = sth / cth;
    Matrix3::new(
        1.0,
        tth * sphi,
        tth * cphi,
        0.0,
        cphi,
        -sphi,
        0.0,
        sphi / cth,
        cphi / cth,
    )
}

/// `Ψ(Θ)⁻¹`: maps Euler-angle rates to body rates. Defined for every attitude.
pub fn euler_rates_to_body_rates(rpy: &Vector3<f64>) -> Matrix3<f64> {
    let (sphi, cphi) = rpy.x.sin_cos();
    let (sth, cth) = rpy.y.sin_cos();
    Matrix3::new(
        1.0,
        0.0,
        -sth,
        0.0,
        cphi,
        sphi * cth,
        0.0,
        -sphi,
        cphi * cth,
    )
}

/// `Φ(Θ)`: the body z axis expressed in the world frame (the thrust direction of model (1)).
pub fn thrust_direction_world(rpy: &Vector3<f64>) -> Vector3<f64> {
    let (sphi, cphi) = rpy.x.sin_cos();
    let (sth, cth) = rpy.y.sin_cos();
    let (spsi, cpsi) = rpy.z.sin_cos();
    Vector3::new(
        cpsi * sth * cphi + spsi * sphi,
        spsi * sth * cphi - cpsi * sphi,
        cth * cphi,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trips() {
        let rpy = Vector3::new(0.4, 0.3, 0.2);
        let back = rpy_from_quaternion(&quaternion_from_rpy(&rpy));
        assert!((back - rpy).norm() < 1e-12);
    }

    #[test]
    fn thrust_direction_is_body_z_in_world() {
        let rpy = Vector3::new(0.4, -0.3, 1.2);
        let q = quaternion_from_rpy(&rpy);
        let z = q * Vector3::z();
        assert!((thrust_direction_world(&rpy) - z).norm() < 1e-12);
    }

    #[test]
    fn psi_and_its_inverse_agree() {
        let rpy = Vector3::new(0.4, 0.3, 0.2);
        let product = body_rates_to_euler_rates(&rpy) * euler_rates_to_body_rates(&rpy);
        assert!((product - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn euler_rates_integrate_to_the_same_attitude_as_body_rates() {
        // Integrate Θ̇ = Ψ ω and q̇ = q ⊗ ω/2 side by side; they must describe one rotation.
        let omega = Vector3::new(0.3, -0.2, 0.5);
        let mut rpy = Vector3::new(0.1, 0.2, 0.3);
        let mut q = quaternion_from_rpy(&rpy);
        let dt = 1e-5;
        for _ in 0..100_000 {
            rpy += body_rates_to_euler_rates(&rpy) * omega * dt;
            q *= UnitQuaternion::from_scaled_axis(omega * dt);
        }
        assert!(q.angle_to(&quaternion_from_rpy(&rpy)) < 1e-4);
    }
}
