//! [`Mission`]: the reference a firmware's run is measured against.

use quadsim_core::{FlatOutput, Trajectory};

/// The world's trajectory, sampled as the physics advances: what the firmware was told to do
/// (not what it decided), for the run's statistics and for quadsim's outer loop.
pub struct Mission {
    trajectory: Box<dyn Trajectory>,
    reference: FlatOutput,
}

impl std::fmt::Debug for Mission {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mission")
            .field("trajectory", &self.trajectory.name())
            .field("reference", &self.reference)
            .finish()
    }
}

impl Mission {
    /// `trajectory` from `t = 0`.
    pub fn new(trajectory: Box<dyn Trajectory>) -> Self {
        let reference = trajectory.sample(0.0);
        Self {
            trajectory,
            reference,
        }
    }

    /// The reference now.
    pub fn reference(&self) -> &FlatOutput {
        &self.reference
    }

    /// The physics has advanced to `time_s`.
    pub fn advance(&mut self, time_s: f64) {
        self.reference = self.trajectory.sample(time_s);
    }
}
