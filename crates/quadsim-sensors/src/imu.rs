//! [`Imu`]: a three-axis gyroscope and accelerometer with the noise of a real part.

use nalgebra::Vector3;
use quadsim_core::{OutOfRange, SplitMix64};
use serde::{Deserialize, Serialize};

use crate::ziggurat::normal;

use crate::noise::NoisyAxis;

/// The noise of one kind of axis (datasheet style; Kalibr's names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisNoise {
    /// White-noise density `N`: rad/s/√Hz (gyroscope), m/s²/√Hz (accelerometer). The Allan
    /// deviation's −½ slope crosses `τ = 1 s` at `N`.
    pub noise_density: f64,
    /// Bias random walk `K`: rad/s²/√Hz, m/s³/√Hz. The +½ slope crosses `τ = 3 s` at `K`.
    pub bias_random_walk: f64,
    /// Standard deviation of the bias at power-on: rad/s, m/s².
    pub turn_on_bias_sigma: f64,
    /// Full-scale range: readings saturate at `±range` (rad/s, m/s²).
    pub range: f64,
}

impl AxisNoise {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        OutOfRange::non_negative("noise_density", self.noise_density)?;
        OutOfRange::non_negative("bias_random_walk", self.bias_random_walk)?;
        OutOfRange::non_negative("turn_on_bias_sigma", self.turn_on_bias_sigma)?;
        let r = self.range;
        OutOfRange::check("range", r, r > 0.0, "a number > 0 (∞: no saturation)")
    }
}

/// An IMU's parameters. Read from a file, a key left out keeps the ADIS16448's value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImuParams {
    /// The gyroscope's axes.
    pub gyroscope: AxisNoise,
    /// The accelerometer's axes.
    pub accelerometer: AxisNoise,
    /// Seed of the noise.
    pub seed: u64,
}

impl ImuParams {
    /// The Analog Devices ADIS16448 as the RotorS Gazebo IMU plugin (and PX4's, derived from
    /// it) sets its defaults (`gazebo_imu_plugin.h`, the datasheet's figures doubled):
    /// gyroscope `N` = 3.39 × 10⁻⁴ rad/s/√Hz, `K` = 3.88 × 10⁻⁵ rad/s²/√Hz, turn-on bias
    /// 0.5 °/s; accelerometer `N` = 4 × 10⁻³ m/s²/√Hz, `K` = 6 × 10⁻³ m/s³/√Hz, turn-on bias
    /// 20 mg. Ranges are the datasheet's: ±1000 °/s, ±18 g. (The plugin's biases are
    /// Gauss–Markov with correlation times of 1000 s and 300 s; here they are the random walk
    /// of Kalibr's model, which the Allan deviation's +½ slope describes.)
    pub const ADIS16448: ImuParams = ImuParams {
        gyroscope: AxisNoise {
            noise_density: 0.000_339_198,
            bias_random_walk: 0.000_038_765,
            turn_on_bias_sigma: 0.5 / 180.0 * std::f64::consts::PI,
            range: 1000.0 / 180.0 * std::f64::consts::PI,
        },
        accelerometer: AxisNoise {
            noise_density: 0.004,
            bias_random_walk: 0.006,
            turn_on_bias_sigma: 0.020 * 9.8,
            range: 18.0 * 9.80665,
        },
        seed: 0,
    };

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        self.gyroscope
            .validate()
            .map_err(|e| e.within("gyroscope"))?;
        self.accelerometer
            .validate()
            .map_err(|e| e.within("accelerometer"))
    }
}

impl Default for ImuParams {
    fn default() -> Self {
        Self::ADIS16448
    }
}

/// One IMU sample, body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuReading {
    /// Angular rate, rad/s.
    pub rates_body: Vector3<f64>,
    /// Specific force (acceleration minus gravity), m/s².
    pub specific_force_body: Vector3<f64>,
}

/// A three-axis gyroscope and accelerometer sampled every `dt_s`.
#[derive(Debug, Clone)]
pub struct Imu {
    gyroscope: [NoisyAxis; 3],
    accelerometer: [NoisyAxis; 3],
    rng: SplitMix64,
    samples: u32,
    dt_s: f64,
}

impl Imu {
    /// An IMU of `params` sampled every `dt_s`; its turn-on biases are drawn now.
    pub fn new(params: &ImuParams, dt_s: f64) -> Result<Self, OutOfRange> {
        params.validate()?;
        crate::checks::step(dt_s)?;
        let mut rng = SplitMix64::stream(params.seed, quadsim_core::stream_ids::IMU);
        let gyroscope = std::array::from_fn(|_| NoisyAxis::new(&params.gyroscope, dt_s, &mut rng));
        let accelerometer =
            std::array::from_fn(|_| NoisyAxis::new(&params.accelerometer, dt_s, &mut rng));
        Ok(Self {
            gyroscope,
            accelerometer,
            rng,
            samples: 0,
            dt_s,
        })
    }

    /// The sample period, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// What the IMU reads for the true body rates and specific force.
    pub fn sample(
        &mut self,
        rates_body: &Vector3<f64>,
        specific_force_body: &Vector3<f64>,
    ) -> ImuReading {
        let mut out = ImuReading {
            rates_body: Vector3::zeros(),
            specific_force_body: Vector3::zeros(),
        };
        for i in 0..3 {
            let (g, a) = (normal(&mut self.rng), normal(&mut self.rng));
            out.rates_body[i] = self.gyroscope[i].sample(rates_body[i], g);
            out.specific_force_body[i] = self.accelerometer[i].sample(specific_force_body[i], a);
        }
        self.samples += 1;
        if self.samples == crate::noise::BIAS_WALK_EVERY {
            self.samples = 0;
            for i in 0..3 {
                let (g, a) = (normal(&mut self.rng), normal(&mut self.rng));
                self.gyroscope[i].walk(g);
                self.accelerometer[i].walk(a);
            }
        }
        out
    }

    /// The biases now: gyroscope (rad/s), accelerometer (m/s²).
    pub fn biases(&self) -> (Vector3<f64>, Vector3<f64>) {
        (
            Vector3::from_fn(|i, _| self.gyroscope[i].bias()),
            Vector3::from_fn(|i, _| self.accelerometer[i].bias()),
        )
    }
}
