use crate::{Disturbance, VehicleParams, VehicleState, Wrench};

/// A force and torque that never change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantWrench {
    /// The wrench applied at every instant.
    pub wrench: Wrench,
}

impl Disturbance for ConstantWrench {
    fn name(&self) -> &str {
        "constant"
    }

    fn wrench(&mut self, _t_s: f64, _state: &VehicleState, _vehicle: &VehicleParams) -> Wrench {
        self.wrench
    }
}
