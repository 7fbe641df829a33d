//! [`Barometer`]: altitude from static pressure, with white noise and a drifting bias, at its
//! own rate.

use quadsim_core::{OutOfRange, SplitMix64};
use serde::{Deserialize, Serialize};

use crate::ziggurat::normal;

/// Air density of the ISA at sea level, kg/m³, and standard gravity, m/s²: a pressure error of
/// `δp` Pa reads as `δp / (ρ g)` m of altitude.
const RHO_G: f64 = 1.225 * 9.806_65;

/// A barometer's parameters, in metres of altitude. Read from a file, a key left out keeps the
/// value of [`BarometerParams::PX4_SITL`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BarometerParams {
    /// Standard deviation of the white noise of a sample, m.
    pub sigma_m: f64,
    /// Random walk of the bias (thermal drift, weather), m/√s.
    pub bias_random_walk_m: f64,
    /// Standard deviation of the bias at power-on, m (0: the barometer is zeroed at take-off).
    pub turn_on_bias_sigma_m: f64,
    /// Samples per second, Hz (rounded to whole physics steps).
    pub rate_hz: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl BarometerParams {
    /// PX4's Gazebo barometer plugin (`gazebo_barometer_plugin.cpp`): 1 Pa RMS of white noise on
    /// the absolute pressure (0.083 m of altitude at sea level), published at 50 Hz, no drift by
    /// default. The plugin's drift knob is `baro_drift_pa_per_sec`; here a small random walk of
    /// 1 mm/√s stands for a real part's slow drift.
    pub const PX4_SITL: BarometerParams = BarometerParams {
        sigma_m: 1.0 / RHO_G,
        bias_random_walk_m: 0.001,
        turn_on_bias_sigma_m: 0.0,
        rate_hz: 50.0,
        seed: 0,
    };

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        OutOfRange::non_negative("sigma_m", self.sigma_m)?;
        OutOfRange::non_negative("bias_random_walk_m", self.bias_random_walk_m)?;
        OutOfRange::non_negative("turn_on_bias_sigma_m", self.turn_on_bias_sigma_m)?;
        crate::checks::rate("rate_hz", self.rate_hz)
    }
}

impl Default for BarometerParams {
    fn default() -> Self {
        Self::PX4_SITL
    }
}

/// A barometric altimeter fed the true altitude every physics step.
#[derive(Debug, Clone)]
pub struct Barometer {
    params: BarometerParams,
    every: u64,
    step: u64,
    bias_m: f64,
    walk_sigma_m: f64,
    rng: SplitMix64,
}

impl Barometer {
    /// A barometer of `params` on a simulation stepped every `dt_s`; its turn-on bias is drawn
    /// now.
    pub fn new(params: &BarometerParams, dt_s: f64) -> Result<Self, OutOfRange> {
        params.validate()?;
        crate::checks::step(dt_s)?;
        let every = crate::steps_per_sample(params.rate_hz, dt_s);
        let mut rng = SplitMix64::stream(params.seed, quadsim_core::stream_ids::BAROMETER);
        let bias_m = params.turn_on_bias_sigma_m * rng.normal();
        Ok(Self {
            params: *params,
            every,
            step: 0,
            bias_m,
            walk_sigma_m: params.bias_random_walk_m * (every as f64 * dt_s).sqrt(),
            rng,
        })
    }

    /// The sample period actually used, s.
    pub fn period_s(&self, dt_s: f64) -> f64 {
        self.every as f64 * dt_s
    }

    /// The bias now, m.
    pub fn bias_m(&self) -> f64 {
        self.bias_m
    }

    /// One physics step: the true altitude now; the altitude read, when a sample is due.
    pub fn step(&mut self, altitude_m: f64) -> Option<f64> {
        let k = self.step;
        self.step += 1;
        if !k.is_multiple_of(self.every) {
            return None;
        }
        let (white, walk) = (normal(&mut self.rng), normal(&mut self.rng));
        let reading = altitude_m + self.bias_m + self.params.sigma_m * white;
        self.bias_m += self.walk_sigma_m * walk;
        Some(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_at_its_rate_with_the_configured_spread_and_drift() {
        let p = BarometerParams {
            bias_random_walk_m: 0.0,
            seed: 3,
            ..BarometerParams::PX4_SITL
        };
        let mut b = Barometer::new(&p, 0.001).unwrap();
        let readings: Vec<(u64, f64)> = (0..200_000)
            .filter_map(|k| b.step(10.0).map(|r| (k, r)))
            .collect();
        // 50 Hz at 1 kHz: every 20th step.
        assert_eq!(readings.len(), 10_000);
        assert!(readings.iter().all(|(k, _)| k % 20 == 0));
        let n = readings.len() as f64;
        let mean = readings.iter().map(|r| r.1).sum::<f64>() / n;
        let var = readings.iter().map(|r| (r.1 - mean).powi(2)).sum::<f64>() / n;
        assert!((mean - 10.0).abs() < 0.01, "{mean}");
        assert!(
            (var.sqrt() / p.sigma_m - 1.0).abs() < 0.05,
            "{}",
            var.sqrt()
        );
        // The drift: the bias after T seconds spreads as K √T across seeds.
        let t_s: f64 = 100.0;
        let spread: f64 = (0..400)
            .map(|seed| {
                let q = BarometerParams {
                    sigma_m: 0.0,
                    bias_random_walk_m: 0.01,
                    seed,
                    ..BarometerParams::PX4_SITL
                };
                let mut b = Barometer::new(&q, 0.001).unwrap();
                for _ in 0..(t_s * 1000.0) as u64 {
                    b.step(0.0);
                }
                b.bias_m().powi(2)
            })
            .sum::<f64>()
            / 400.0;
        let expected = 0.01 * t_s.sqrt();
        assert!(
            (spread.sqrt() / expected - 1.0).abs() < 0.1,
            "{}",
            spread.sqrt()
        );
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let p = BarometerParams {
            rate_hz: 0.0,
            ..BarometerParams::PX4_SITL
        };
        let e = Barometer::new(&p, 0.001).unwrap_err();
        assert_eq!(e.field, "rate_hz");
        let p = BarometerParams {
            sigma_m: -1.0,
            ..BarometerParams::PX4_SITL
        };
        assert_eq!(p.validate().unwrap_err().field, "sigma_m");
    }
}
