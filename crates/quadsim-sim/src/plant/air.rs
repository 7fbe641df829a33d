//! [`Air`]: the wind the vehicle flies through: the world's mean wind and, on top of it, the
//! turbulence's gust.

use nalgebra::{Rotation3, Vector3};

use crate::{Dryden, SimulationConfig};

/// The mean wind and the turbulence, stepped with the physics.
pub(crate) struct Air {
    mean_world: Vector3<f64>,
    /// The wind now, world frame, m/s: the mean wind plus the turbulence's gust.
    now_world: Vector3<f64>,
    /// The turbulence and the rotation from its axes to the world (`None`: none).
    gusts: Option<(Dryden, Rotation3<f64>)>,
}

impl Air {
    /// The air of `config`, its first gust drawn.
    pub(crate) fn new(config: &SimulationConfig, dt_s: f64) -> Self {
        let mut air = Self {
            mean_world: config.plant.wind_world,
            now_world: config.plant.wind_world,
            gusts: config
                .plant
                .turbulence
                .map(|t| t.process(&config.plant.wind_world, dt_s)),
        };
        air.step();
        air
    }

    /// The next gust (the mean wind alone without turbulence).
    pub(crate) fn step(&mut self) {
        if let Some((gusts, to_world)) = self.gusts.as_mut() {
            self.now_world = self.mean_world + *to_world * gusts.step();
        }
    }

    /// The wind now, world frame, m/s.
    pub(crate) fn now_world(&self) -> Vector3<f64> {
        self.now_world
    }
}
