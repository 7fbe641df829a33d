//! [`Magnetometer`]: the Earth's field in the body frame, with white noise and a drifting bias,
//! at its own rate.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{OutOfRange, SplitMix64};
use serde::{Deserialize, Serialize};

use crate::ziggurat::normal;

/// A magnetometer's parameters (gauss, as PX4's plugin). Read from a file, a key left out keeps
/// the value of [`MagnetometerParams::PX4_SITL`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MagnetometerParams {
    /// The field where the vehicle flies, world frame (x east, y north, z up: REP 103), gauss.
    pub field_world_gauss: Vector3<f64>,
    /// White-noise density, gauss/√Hz.
    pub noise_density: f64,
    /// Bias random walk, gauss/√s.
    pub bias_random_walk: f64,
    /// Samples per second, Hz (rounded to whole physics steps).
    pub rate_hz: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl MagnetometerParams {
    /// PX4's Gazebo magnetometer plugin (`gazebo_magnetometer_plugin.h`, "default values for use
    /// with ADIS16448"): noise density 0.4 mG/√Hz, bias random walk 6.4 µG·√Hz, 100 Hz. The
    /// field is that of PX4 SITL's default home (Zurich, 47.40° N, 8.55° E) as the World
    /// Magnetic Model gives it, rounded: 0.48 G, inclination 63.3° down, declination 3° east.
    /// (The plugin's bias is Gauss–Markov with a 600 s correlation time; here it is the random
    /// walk of the same strength, the same over a flight of minutes.)
    pub const PX4_SITL: MagnetometerParams = MagnetometerParams {
        field_world_gauss: Vector3::new(0.0113, 0.2154, -0.4289),
        noise_density: 0.4e-3,
        bias_random_walk: 6.4e-6,
        rate_hz: 100.0,
        seed: 0,
    };

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        let f = self.field_world_gauss;
        OutOfRange::check(
            "field_world_gauss",
            format!("[{}, {}, {}]", f.x, f.y, f.z),
            f.iter().all(|x| x.is_finite()) && f.xy().norm() > 1e-3,
            "finite, with a horizontal part of at least 1 mG (else it gives no heading)",
        )?;
        OutOfRange::non_negative("noise_density", self.noise_density)?;
        OutOfRange::non_negative("bias_random_walk", self.bias_random_walk)?;
        crate::checks::rate("rate_hz", self.rate_hz)
    }

    /// The standard deviation of one sample's noise per axis at a sample period of `period_s`,
    /// gauss.
    pub fn sigma_gauss(&self, period_s: f64) -> f64 {
        self.noise_density / period_s.sqrt()
    }
}

impl Default for MagnetometerParams {
    fn default() -> Self {
        Self::PX4_SITL
    }
}

/// A three-axis magnetometer fed the true attitude every physics step.
#[derive(Debug, Clone)]
pub struct Magnetometer {
    params: MagnetometerParams,
    every: u64,
    step: u64,
    white_sigma: f64,
    walk_sigma: f64,
    bias_body: Vector3<f64>,
    rng: SplitMix64,
}

impl Magnetometer {
    /// A magnetometer of `params` on a simulation stepped every `dt_s`.
    pub fn new(params: &MagnetometerParams, dt_s: f64) -> Result<Self, OutOfRange> {
        params.validate()?;
        crate::checks::step(dt_s)?;
        let every = crate::steps_per_sample(params.rate_hz, dt_s);
        let period = every as f64 * dt_s;
        Ok(Self {
            params: *params,
            every,
            step: 0,
            white_sigma: params.sigma_gauss(period),
            walk_sigma: params.bias_random_walk * period.sqrt(),
            bias_body: Vector3::zeros(),
            rng: SplitMix64::stream(params.seed, quadsim_core::stream_ids::MAGNETOMETER),
        })
    }

    /// The sample period actually used, s.
    pub fn period_s(&self, dt_s: f64) -> f64 {
        self.every as f64 * dt_s
    }

    /// One physics step: the true attitude (body to world) now; the field read in the body
    /// frame, gauss, when a sample is due.
    pub fn step(&mut self, attitude: &UnitQuaternion<f64>) -> Option<Vector3<f64>> {
        let k = self.step;
        self.step += 1;
        if !k.is_multiple_of(self.every) {
            return None;
        }
        let truth = attitude.inverse_transform_vector(&self.params.field_world_gauss);
        let mut reading = truth + self.bias_body;
        for i in 0..3 {
            let (white, walk) = (normal(&mut self.rng), normal(&mut self.rng));
            reading[i] += self.white_sigma * white;
            self.bias_body[i] += self.walk_sigma * walk;
        }
        Some(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_field_in_the_body_frame_with_its_noise() {
        let p = MagnetometerParams {
            bias_random_walk: 0.0,
            seed: 5,
            ..MagnetometerParams::PX4_SITL
        };
        let mut m = Magnetometer::new(&p, 0.001).unwrap();
        // Yawed 90° left, the nose points north (world +y): the field's north part lies along body
        // +x, its east part along body −y.
        let q = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let readings: Vec<Vector3<f64>> = (0..100_000).filter_map(|_| m.step(&q)).collect();
        assert_eq!(readings.len(), 10_000);
        let mean = readings.iter().sum::<Vector3<f64>>() / readings.len() as f64;
        let expected = q.inverse_transform_vector(&p.field_world_gauss);
        assert!((expected.x - 0.2154).abs() < 1e-9 && (expected.y + 0.0113).abs() < 1e-9);
        assert!((mean - expected).norm() < 1e-4, "{mean} vs {expected}");
        let sigma = p.sigma_gauss(0.01);
        let var_x =
            readings.iter().map(|r| (r.x - mean.x).powi(2)).sum::<f64>() / readings.len() as f64;
        assert!((var_x.sqrt() / sigma - 1.0).abs() < 0.05);
    }

    #[test]
    fn a_field_without_a_horizontal_part_is_refused() {
        let p = MagnetometerParams {
            field_world_gauss: Vector3::new(0.0, 0.0, -0.5),
            ..MagnetometerParams::PX4_SITL
        };
        let e = Magnetometer::new(&p, 0.001).unwrap_err();
        assert_eq!(e.field, "field_world_gauss");
        assert!(e.to_string().contains("horizontal"));
    }
}
