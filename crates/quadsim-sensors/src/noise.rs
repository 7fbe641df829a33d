//! [`NoisyAxis`]: one axis of an inertial sensor, the continuous-time model of Kalibr's IMU noise
//! model, sampled.

use quadsim_core::SplitMix64;

use crate::imu::AxisNoise;

/// One axis: reading = truth + bias + white noise, the bias a random walk that starts at a
/// turn-on offset, the reading clamped to the range.
///
/// Sampled every `dt` s: the white noise has standard deviation `N / √dt` and the bias steps by
/// `K √dt` times a standard normal number (`N` the white-noise density, `K` the bias random
/// walk), so that the Allan deviation is `N / √τ` at short `τ` and `K √(τ/3)` at long `τ`.
#[derive(Debug, Clone)]
pub struct NoisyAxis {
    white_sigma: f64,
    walk_sigma: f64,
    bias: f64,
    range: f64,
}

impl NoisyAxis {
    /// An axis with `noise`, sampled every `dt_s`, whose turn-on bias is drawn from `rng`.
    pub fn new(noise: &AxisNoise, dt_s: f64, rng: &mut SplitMix64) -> Self {
        Self {
            white_sigma: noise.noise_density / dt_s.sqrt(),
            walk_sigma: noise.bias_random_walk * dt_s.sqrt(),
            bias: noise.turn_on_bias_sigma * rng.normal(),
            range: noise.range,
        }
    }

    /// The reading of `truth`; the bias then walks one step.
    pub fn sample(&mut self, truth: f64, rng: &mut SplitMix64) -> f64 {
        let reading = truth + self.bias + self.white_sigma * rng.normal();
        self.bias += self.walk_sigma * rng.normal();
        reading.clamp(-self.range, self.range)
    }

    /// The bias now.
    pub fn bias(&self) -> f64 {
        self.bias
    }
}
