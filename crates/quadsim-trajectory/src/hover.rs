use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

/// Hold a point with a fixed yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hover {
    /// Where to hover, world frame, m.
    pub position_world: Vector3<f64>,
    /// Yaw, rad.
    pub yaw_rad: f64,
}

impl Trajectory for Hover {
    fn name(&self) -> &str {
        "hover"
    }

    fn sample(&self, _t_s: f64) -> FlatOutput {
        FlatOutput::stationary(self.position_world, self.yaw_rad)
    }
}
