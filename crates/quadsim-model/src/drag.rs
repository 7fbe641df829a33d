use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Aerodynamic damping, as in the paper's Remark 1, at the acceleration level:
/// `f_p = −k_p v_air` and `f_a = −k_a ω`, with the coefficients given per body axis.
///
/// Applied on a rigid body as the force `m R diag(k_p) Rᵀ (−v_air)` (world frame) and the torque
/// `J diag(k_a) (−ω)` (body frame). For the paper's equal coefficients the body-axis form equals the
/// paper's world-frame form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    /// `k_p` per body axis, 1/s.
    pub linear_per_s: Vector3<f64>,
    /// `k_a` per body axis, 1/s.
    pub angular_per_s: Vector3<f64>,
}

impl Drag {
    /// No drag.
    pub fn none() -> Self {
        Self {
            linear_per_s: Vector3::zeros(),
            angular_per_s: Vector3::zeros(),
        }
    }

    /// Drag force in the world frame, N, for a vehicle of mass `mass_kg` moving through the air at
    /// `airspeed_world` (velocity minus wind, m/s).
    pub fn force_world(
        &self,
        mass_kg: f64,
        attitude: &UnitQuaternion<f64>,
        airspeed_world: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.force_world_rotated(
            mass_kg,
            attitude.to_rotation_matrix().matrix(),
            airspeed_world,
        )
    }

    /// [`Drag::force_world`] with the attitude as its body-to-world rotation matrix `R`.
    pub fn force_world_rotated(
        &self,
        mass_kg: f64,
        rotation_world_from_body: &Matrix3<f64>,
        airspeed_world: &Vector3<f64>,
    ) -> Vector3<f64> {
        let airspeed_body = rotation_world_from_body.tr_mul(airspeed_world);
        rotation_world_from_body * (-mass_kg * self.linear_per_s.component_mul(&airspeed_body))
    }

    /// Drag torque in the body frame, N·m.
    pub fn torque_body(
        &self,
        inertia_body: &Matrix3<f64>,
        rates_body: &Vector3<f64>,
    ) -> Vector3<f64> {
        -(inertia_body * self.angular_per_s.component_mul(rates_body))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_opposes_motion() {
        let d = Drag {
            linear_per_s: Vector3::new(0.01, 0.02, 0.03),
            angular_per_s: Vector3::repeat(0.012),
        };
        let q = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let v = Vector3::new(3.0, -1.0, 2.0);
        assert!(d.force_world(2.0, &q, &v).dot(&v) < 0.0);
        let w = Vector3::new(1.0, 2.0, -3.0);
        assert!(d.torque_body(&Matrix3::identity(), &w).dot(&w) < 0.0);
    }

    #[test]
    fn equal_coefficients_give_the_papers_world_frame_drag() {
        let d = Drag {
            linear_per_s: Vector3::repeat(0.01),
            angular_per_s: Vector3::zeros(),
        };
        let q = UnitQuaternion::from_euler_angles(0.4, 0.3, 0.2);
        let v = Vector3::new(3.0, -1.0, 2.0);
        assert!((d.force_world(2.0, &q, &v) - (-2.0 * 0.01 * v)).norm() < 1e-15);
    }
}
