use nalgebra::Vector3;

/// A force and a torque acting on the vehicle's centre of mass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force in the world frame, N.
    pub force_world: Vector3<f64>,
    /// Torque in the body frame, N·m.
    pub torque_body: Vector3<f64>,
}

impl Wrench {
    /// No force and no torque.
    pub fn zero() -> Self {
        Self::default()
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    fn add(self, rhs: Wrench) -> Wrench {
        Wrench {
            force_world: self.force_world + rhs.force_world,
            torque_body: self.torque_body + rhs.torque_body,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    fn add_assign(&mut self, rhs: Wrench) {
        self.force_world += rhs.force_world;
        self.torque_body += rhs.torque_body;
    }
}
