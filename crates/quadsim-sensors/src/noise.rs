//! [`NoisyAxis`]: one axis of an inertial sensor, the continuous-time model of Kalibr's IMU noise
//! model, sampled.

use quadsim_core::SplitMix64;

use crate::imu::AxisNoise;

/// Samples between two steps of the bias random walk: the walk moves every tenth sample by
/// `K √(10 dt)` (at 1 kHz, every 10 ms), which leaves its Allan deviation unchanged wherever it
/// shows (`τ` of seconds and more) and draws a tenth of the numbers.
pub const BIAS_WALK_EVERY: u32 = 10;

/// One axis: reading = truth + bias + white noise, the bias a random walk that starts at a
/// turn-on offset, the reading clamped to the range.
///
/// Sampled every `dt` s: the white noise has standard deviation `N / √dt`; the bias steps every
/// [`BIAS_WALK_EVERY`] samples by `K √(BIAS_WALK_EVERY · dt)` times a standard normal number
/// (`N` the white-noise density, `K` the bias random walk), so that the Allan deviation is
/// `N / √τ` at short `τ` and `K √(τ/3)` at long `τ`. The caller draws the normal numbers (in
/// pairs, for speed).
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
            walk_sigma: noise.bias_random_walk * (BIAS_WALK_EVERY as f64 * dt_s).sqrt(),
            bias: noise.turn_on_bias_sigma * rng.normal(),
            range: noise.range,
        }
    }

    /// The reading of `truth` with the standard normal number `white` as its white noise.
    pub fn sample(&self, truth: f64, white: f64) -> f64 {
        (truth + self.bias + self.white_sigma * white).clamp(-self.range, self.range)
    }

    /// One step of the bias random walk, with the standard normal number `walk`.
    pub fn walk(&mut self, walk: f64) {
        self.bias += self.walk_sigma * walk;
    }

    /// The bias now.
    pub fn bias(&self) -> f64 {
        self.bias
    }
}
