//! Roll/pitch/yaw (ZYX Euler angles) and the matrices of the paper's model (1).
//!
//! `Θ = [φ, θ, ψ]`: the body-to-world rotation is `R = Rz(ψ) Ry(θ) Rx(φ)`.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Roll, pitch, yaw (rad) of a body-to-world rotation, ZYX order; pitch in `[-π/2, π/2]`.
pub fn rpy_from_quaternion(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (roll, pitch, yaw) = q.euler_angles();
    Vector3::new(roll, pitch, yaw)
}

/// [`rpy_from_quaternion`] of the rotation matrix (the very same angles: nalgebra reads the
/// quaternion's angles off its matrix).
pub fn rpy_from_rotation(r: &Rotation3<f64>) -> Vector3<f64> {
    let (roll, pitch, yaw) = r.euler_angles();
    Vector3::new(roll, pitch, yaw)
}

/// Body-to-world rotation from roll, pitch, yaw (rad), ZYX order.
pub fn quaternion_from_rpy(rpy: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z)
}

/// `Ψ(Θ)`: maps body rates (rad/s) to Euler-angle rates `Θ̇` (rad/s). Singular at `θ = ±π/2`.
pub fn body_rates_to_euler_rates(rpy: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(rpy).body_rates_to_euler_rates()
}

/// `Ψ(Θ)⁻¹`: maps Euler-angle rates to body rates. Defined for every attitude.
pub fn euler_rates_to_body_rates(rpy: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(rpy).euler_rates_to_body_rates()
}

/// `Φ(Θ)`: the body z axis expressed in the world frame (the thrust direction of model (1)).
pub fn thrust_direction_world(rpy: &Vector3<f64>) -> Vector3<f64> {
    EulerTrig::new(rpy).thrust_direction_world()
}

/// The sines and cosines of `Θ = [φ, θ, ψ]`, computed once for the several matrices of model (1)
/// that one attitude needs (its integrator evaluates them four times per step).
#[derive(Debug, Clone, Copy)]
pub struct EulerTrig {
    sphi: f64,
    cphi: f64,
    sth: f64,
    cth: f64,
    spsi: f64,
    cpsi: f64,
}

impl EulerTrig {
    /// The sines and cosines of roll, pitch, yaw (rad).
    pub fn new(rpy: &Vector3<f64>) -> Self {
        let (sphi, cphi) = rpy.x.sin_cos();
        let (sth, cth) = rpy.y.sin_cos();
        let (spsi, cpsi) = rpy.z.sin_cos();
        Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        }
    }

    /// The sines and cosines of the ZYX Euler angles of `q`, read off its rotation matrix
    /// (`sin θ = −R₃₁`, `cos θ = √(R₃₂² + R₃₃²)`, `sin φ = R₃₂ / cos θ`, `sin ψ = R₂₁ / cos θ`, …)
    /// without computing the angles: what [`rpy_from_quaternion`] followed by [`EulerTrig::new`]
    /// gives, to rounding, with no trigonometric call. At gimbal lock (`|R₃₁| = 1`) the angles
    /// are nalgebra's (`ψ = 0`, `φ` from the first row).
    pub fn from_quaternion(q: &UnitQuaternion<f64>) -> Self {
        Self::from_rotation(&q.to_rotation_matrix())
    }

    /// [`Self::from_quaternion`] of the rotation matrix itself (for a caller that also reads
    /// the angles off it: [`rpy_from_rotation`]).
    pub fn from_rotation(r: &Rotation3<f64>) -> Self {
        let r = r.matrix();
        let r20 = r[(2, 0)];
        // cos θ twice: from the roll column and from the yaw row (equal to rounding), so that
        // each pair of sine and cosine is of unit length even next to gimbal lock.
        let cth = (r[(2, 1)] * r[(2, 1)] + r[(2, 2)] * r[(2, 2)]).sqrt();
        let cth_yaw = (r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)]).sqrt();
        if r20.abs() < 1.0 && cth > 0.0 && cth_yaw > 0.0 {
            return Self {
                sphi: r[(2, 1)] / cth,
                cphi: r[(2, 2)] / cth,
                sth: -r20,
                cth,
                spsi: r[(1, 0)] / cth_yaw,
                cpsi: r[(0, 0)] / cth_yaw,
            };
        }
        // θ = ±π/2: R's first row is (0, ±sin φ, ±cos φ) with ψ = 0 (nalgebra's convention).
        let n = (r[(0, 1)] * r[(0, 1)] + r[(0, 2)] * r[(0, 2)]).sqrt();
        let (sphi, cphi, sth) = if r20 <= 0.0 {
            (r[(0, 1)] / n, r[(0, 2)] / n, 1.0)
        } else {
            (r[(0, 1)] / n, -r[(0, 2)] / n, -1.0)
        };
        Self {
            sphi,
            cphi,
            sth,
            cth: 0.0,
            spsi: 0.0,
            cpsi: 1.0,
        }
    }

    /// `Φ(Θ)`, the body z axis in the world frame (the third column of
    /// [`Self::rotation_world_from_body`]).
    pub fn thrust_direction_world(&self) -> Vector3<f64> {
        let t = self;
        Vector3::new(
            t.cpsi * t.sth * t.cphi + t.spsi * t.sphi,
            t.spsi * t.sth * t.cphi - t.cpsi * t.sphi,
            t.cth * t.cphi,
        )
    }

    /// `(sin φ, cos φ, sin θ, cos θ)`: all that `Ψ`, `Ψ⁻¹` and `Ψ̇` need.
    fn roll_pitch(&self) -> (f64, f64, f64, f64) {
        (self.sphi, self.cphi, self.sth, self.cth)
    }

    /// `Ψ(Θ)`, body rates to Euler-angle rates.
    pub fn body_rates_to_euler_rates(&self) -> Matrix3<f64> {
        let (sphi, cphi, sth, cth) = self.roll_pitch();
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

    /// `Ψ(Θ)⁻¹`, Euler-angle rates to body rates.
    pub fn euler_rates_to_body_rates(&self) -> Matrix3<f64> {
        let (sphi, cphi, sth, cth) = self.roll_pitch();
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

    /// `Ψ̇(Θ, Θ̇)`: the time derivative of `Ψ(Θ)` along the Euler-angle rates `rpy_dot`.
    pub fn body_rates_to_euler_rates_dot(&self, rpy_dot: &Vector3<f64>) -> Matrix3<f64> {
        let (sphi, cphi, sth, cth) = self.roll_pitch();
        let tth = sth / cth;
        let sec2 = 1.0 / (cth * cth);
        let d_phi = Matrix3::new(
            0.0,
            tth * cphi,
            -tth * sphi,
            0.0,
            -sphi,
            -cphi,
            0.0,
            cphi / cth,
            -sphi / cth,
        );
        let d_theta = Matrix3::new(
            0.0,
            sphi * sec2,
            cphi * sec2,
            0.0,
            0.0,
            0.0,
            0.0,
            sphi * sth * sec2,
            cphi * sth * sec2,
        );
        d_phi * rpy_dot.x + d_theta * rpy_dot.y
    }

    /// The body-to-world rotation matrix `R = Rz(ψ) Ry(θ) Rx(φ)` (its third column is `Φ`).
    pub fn rotation_world_from_body(&self) -> Matrix3<f64> {
        let t = self;
        let phi = self.thrust_direction_world();
        Matrix3::new(
            t.cpsi * t.cth,
            t.cpsi * t.sth * t.sphi - t.spsi * t.cphi,
            phi.x,
            t.spsi * t.cth,
            t.spsi * t.sth * t.sphi + t.cpsi * t.cphi,
            phi.y,
            -t.sth,
            t.cth * t.sphi,
            phi.z,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trig_rotation_is_the_quaternion_of_the_same_angles() {
        let rpy = Vector3::new(0.4, -0.3, 2.2);
        let trig = EulerTrig::new(&rpy);
        let r = trig.rotation_world_from_body();
        let q = quaternion_from_rpy(&rpy).to_rotation_matrix().into_inner();
        assert!((r - q).norm() < 1e-15, "{r} vs {q}");
        assert!((r.column(2) - trig.thrust_direction_world()).norm() < 1e-15);
    }

    fn trig_values(t: &EulerTrig) -> [f64; 6] {
        [t.sphi, t.cphi, t.sth, t.cth, t.spsi, t.cpsi]
    }

    fn largest_difference(a: &EulerTrig, b: &EulerTrig) -> f64 {
        let (a, b) = (trig_values(a), trig_values(b));
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// Over a grid of attitudes (pitch up to 1.5 rad, yaw round the circle), the matrix's sines
    /// and cosines are those of the angles nalgebra reads off the quaternion; and at gimbal lock
    /// both take ψ = 0 and the same φ.
    #[test]
    fn the_trig_of_a_quaternion_is_that_of_its_angles() {
        let mut worst: f64 = 0.0;
        for i in 0..11 {
            for j in 0..11 {
                for k in 0..11 {
                    let rpy = Vector3::new(
                        -3.0 + 0.6 * i as f64,
                        -1.5 + 0.3 * j as f64,
                        -3.1 + 0.62 * k as f64,
                    );
                    let q = quaternion_from_rpy(&rpy);
                    let via_angles = EulerTrig::new(&rpy_from_quaternion(&q));
                    worst = worst.max(largest_difference(
                        &EulerTrig::from_quaternion(&q),
                        &via_angles,
                    ));
                }
            }
        }
        assert!(worst < 1e-14, "{worst}");
        // At and next to gimbal lock the split of roll and yaw is not defined: every pair is
        // still a sine and a cosine, and the pitch's is exact.
        for pitch in [std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2] {
            for q in [
                quaternion_from_rpy(&Vector3::new(0.7, pitch, 0.3)),
                UnitQuaternion::from_euler_angles(0.0, pitch, 0.0),
            ] {
                let t = trig_values(&EulerTrig::from_quaternion(&q));
                for pair in t.chunks(2) {
                    assert!((pair[0].hypot(pair[1]) - 1.0).abs() < 1e-12, "{t:?}");
                }
                assert!((t[2] - pitch.sin()).abs() < 1e-12, "{t:?}");
            }
        }
    }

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
