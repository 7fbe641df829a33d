use nalgebra::{Isometry3, Matrix3, Vector3};

/// Mass, centre of mass and inertia of a rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the body frame, m.
    pub com_body: Vector3<f64>,
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia_body: Matrix3<f64>,
}

impl MassProperties {
    /// No mass.
    pub fn zero() -> Self {
        Self {
            mass_kg: 0.0,
            com_body: Vector3::zeros(),
            inertia_body: Matrix3::zeros(),
        }
    }

    /// The same body seen from a frame in which its own frame sits at `pose`.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        Self {
            mass_kg: self.mass_kg,
            com_body: pose * nalgebra::Point3::from(self.com_body).coords,
            inertia_body: r.matrix() * self.inertia_body * r.matrix().transpose(),
        }
    }

    /// Two bodies welded together (parallel-axis theorem).
    pub fn combined(&self, other: &Self) -> Self {
        let mass = self.mass_kg + other.mass_kg;
        if mass <= 0.0 {
            return Self::zero();
        }
        let com = (self.com_body * self.mass_kg + other.com_body * other.mass_kg) / mass;
        let shift = |p: &Self| {
            let d = p.com_body - com;
            p.inertia_body + p.mass_kg * (Matrix3::identity() * d.dot(&d) - d * d.transpose())
        };
        Self {
            mass_kg: mass,
            com_body: com,
            inertia_body: shift(self) + shift(other),
        }
    }

    /// Principal moments of inertia, ascending, kg·m².
    pub fn principal_moments(&self) -> Vector3<f64> {
        let sym = (self.inertia_body + self.inertia_body.transpose()) * 0.5;
        let mut e: Vec<f64> = sym.symmetric_eigenvalues().iter().copied().collect();
        e.sort_by(f64::total_cmp);
        Vector3::new(e[0], e[1], e[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_axis_of_two_points() {
        let a = MassProperties {
            mass_kg: 1.0,
            com_body: Vector3::new(1.0, 0.0, 0.0),
            inertia_body: Matrix3::zeros(),
        };
        let b = MassProperties {
            com_body: Vector3::new(-1.0, 0.0, 0.0),
            ..a
        };
        let c = a.combined(&b);
        assert_eq!(c.mass_kg, 2.0);
        assert!(c.com_body.norm() < 1e-15);
        assert!(
            (c.inertia_body - Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0))).norm() < 1e-12
        );
    }
}
