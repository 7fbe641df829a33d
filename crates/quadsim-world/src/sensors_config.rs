//! `[[sensors]]` and `[estimator]`: what the vehicle carries and what fuses it, as the world
//! file writes them, and the [`quadsim_sim::Sensing`] built from them.

use quadsim_estimation::{EkfParams, EstimatorError};
use quadsim_sensors::{
    AxisNoise, BarometerParams, ImuParams, MagnetometerParams, PositionSensorParams,
    SensorSuiteParams,
};
use quadsim_sim::Sensing;
use serde::{Deserialize, Serialize};

use crate::validation::Invalid;
use crate::{WorldError, WorldFile};

/// One `[[sensors]]` entry, chosen by `type`. Every key but `type` is optional: the defaults are
/// the named part's or class's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SensorConfig {
    /// Gyroscope and accelerometer (the ADIS16448 as PX4's and RotorS's Gazebo plugins model it).
    Imu {
        /// Samples per second, Hz (default: the physics rate, which it must divide).
        #[serde(default)]
        rate_hz: Option<f64>,
        /// Overrides of the gyroscope's noise.
        #[serde(default)]
        gyroscope: AxisNoiseConfig,
        /// Overrides of the accelerometer's noise.
        #[serde(default)]
        accelerometer: AxisNoiseConfig,
        /// Seed of its noise (mixed with `estimator.seed`).
        #[serde(default)]
        seed: u64,
    },
    /// Motion capture or GNSS: position (and attitude or velocity), at a rate, with a latency.
    Position {
        /// `"mocap"` (default), `"rtk_gnss"` or `"gnss"`.
        #[serde(default)]
        class: PositionClass,
        /// Horizontal noise σ, m (the vertical keeps the class's ratio to it unless
        /// `sigma_vertical_m` is given).
        #[serde(default)]
        sigma_m: Option<f64>,
        /// Vertical noise σ, m.
        #[serde(default)]
        sigma_vertical_m: Option<f64>,
        /// Velocity noise σ, m/s (GNSS classes).
        #[serde(default)]
        sigma_velocity_m_s: Option<f64>,
        /// Attitude noise σ, rad (mocap).
        #[serde(default)]
        sigma_attitude_rad: Option<f64>,
        /// Samples per second, Hz.
        #[serde(default)]
        rate_hz: Option<f64>,
        /// Latency, s.
        #[serde(default)]
        latency_s: Option<f64>,
        /// Seed of its noise.
        #[serde(default)]
        seed: u64,
    },
    /// A barometric altimeter (PX4's Gazebo plugin).
    Barometer {
        /// White noise σ, m.
        #[serde(default)]
        sigma_m: Option<f64>,
        /// Bias random walk, m/√s.
        #[serde(default)]
        bias_random_walk_m: Option<f64>,
        /// Bias at power-on σ, m.
        #[serde(default)]
        turn_on_bias_sigma_m: Option<f64>,
        /// Samples per second, Hz.
        #[serde(default)]
        rate_hz: Option<f64>,
        /// Seed of its noise.
        #[serde(default)]
        seed: u64,
    },
    /// A three-axis magnetometer (PX4's Gazebo plugin).
    Magnetometer {
        /// The field, world frame (x east, y north, z up), gauss.
        #[serde(default)]
        field_world_gauss: Option<[f64; 3]>,
        /// White-noise density, gauss/√Hz.
        #[serde(default)]
        noise_density: Option<f64>,
        /// Bias random walk, gauss/√s.
        #[serde(default)]
        bias_random_walk: Option<f64>,
        /// Samples per second, Hz.
        #[serde(default)]
        rate_hz: Option<f64>,
        /// Seed of its noise.
        #[serde(default)]
        seed: u64,
    },
}

/// `sensors.position.class`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PositionClass {
    /// Motion capture, σ 1 mm, 120 Hz, 10 ms, with attitude.
    #[default]
    Mocap,
    /// RTK GNSS, σ 2 cm / 4 cm, velocity, 10 Hz, 100 ms.
    RtkGnss,
    /// GNSS, σ 1.5 m / 3 m, velocity, 5 Hz, 200 ms.
    Gnss,
}

/// Overrides of one inertial axis kind's noise (`sensors.gyroscope`, `sensors.accelerometer`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AxisNoiseConfig {
    /// White-noise density (rad/s/√Hz, m/s²/√Hz).
    #[serde(default)]
    pub noise_density: Option<f64>,
    /// Bias random walk (rad/s²/√Hz, m/s³/√Hz).
    #[serde(default)]
    pub bias_random_walk: Option<f64>,
    /// Bias at power-on σ (rad/s, m/s²).
    #[serde(default)]
    pub turn_on_bias_sigma: Option<f64>,
    /// Full-scale range (rad/s, m/s²).
    #[serde(default)]
    pub range: Option<f64>,
}

impl AxisNoiseConfig {
    fn over(&self, base: AxisNoise) -> AxisNoise {
        AxisNoise {
            noise_density: self.noise_density.unwrap_or(base.noise_density),
            bias_random_walk: self.bias_random_walk.unwrap_or(base.bias_random_walk),
            turn_on_bias_sigma: self.turn_on_bias_sigma.unwrap_or(base.turn_on_bias_sigma),
            range: self.range.unwrap_or(base.range),
        }
    }
}

/// `[estimator]`: the EKF's settings (every key optional) and the seed of the run's sensing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct EstimatorConfig {
    /// `"ekf"` (the only estimator a world file can name; the default).
    #[serde(default, rename = "type")]
    pub kind: EstimatorKind,
    /// Initial position error σ, m.
    #[serde(default)]
    pub initial_sigma_position_m: Option<f64>,
    /// Initial velocity error σ, m/s.
    #[serde(default)]
    pub initial_sigma_velocity_m_s: Option<f64>,
    /// Initial attitude error σ, rad.
    #[serde(default)]
    pub initial_sigma_attitude_rad: Option<f64>,
    /// Covariance propagation rate, Hz.
    #[serde(default)]
    pub covariance_rate_hz: Option<f64>,
    /// Extra acceleration process noise, m/s²/√Hz.
    #[serde(default)]
    pub extra_accel_noise: Option<f64>,
    /// Low-pass cut-off of the rates handed to the controller, Hz (0: none).
    #[serde(default)]
    pub rates_cutoff_hz: Option<f64>,
    /// Seed of the run's sensing: every sensor's noise (mixed with each one's own seed) and the
    /// filter's initial error.
    #[serde(default)]
    pub seed: u64,
}

/// `estimator.type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// The error-state EKF.
    #[default]
    Ekf,
}

/// The world-file key of a sensor parameter named `field` by the sensors crate, in entry `i`.
fn world_key(i: usize, field: &str) -> String {
    let key = match field {
        "position.sigma_horizontal_m" => "sigma_m",
        "imu.divider" => "rate_hz",
        f => f.split_once('.').map_or(f, |(kind, rest)| match kind {
            "gyroscope" | "accelerometer" => f,
            _ => rest,
        }),
    };
    format!("sensors[{i}].{key}")
}

/// The sensing of `file` (`None` without `[[sensors]]`), checked; errors name the entry and key.
pub(crate) fn build_sensing(
    file: &WorldFile,
    invalid: &Invalid,
) -> Result<Option<Sensing>, WorldError> {
    if file.sensors.is_empty() {
        if file.estimator.is_some() {
            return Err(invalid(
                "estimator",
                "[estimator]".into(),
                "an estimator needs sensors: add [[sensors]] entries (an imu at least)",
            ));
        }
        return Ok(None);
    }
    let mut suite = SensorSuiteParams::default();
    let mut seen = [None::<usize>; 4];
    for (i, s) in file.sensors.iter().enumerate() {
        let (kind, name) = match s {
            SensorConfig::Imu { .. } => (0, "imu"),
            SensorConfig::Position { .. } => (1, "position sensor"),
            SensorConfig::Barometer { .. } => (2, "barometer"),
            SensorConfig::Magnetometer { .. } => (3, "magnetometer"),
        };
        if let Some(first) = seen[kind] {
            return Err(invalid(
                &format!("sensors[{i}].type"),
                format!("{name:?}"),
                &format!("a second {name} (the first is sensors[{first}]); allowed: one of each"),
            ));
        }
        seen[kind] = Some(i);
        s.apply(i, file.run.physics_rate_hz, &mut suite, invalid)?;
    }
    if seen[0].is_none() {
        return Err(invalid(
            "sensors",
            format!("{} entries", file.sensors.len()),
            "the estimator integrates an IMU: add a [[sensors]] entry with type = \"imu\"",
        ));
    }
    let index_of = |field: &str| -> usize {
        let kind = match field.split('.').next().unwrap_or("") {
            "gyroscope" | "accelerometer" | "imu" => 0,
            "position" => 1,
            "barometer" => 2,
            _ => 3,
        };
        seen[kind].unwrap_or(0)
    };
    suite.validate().map_err(|e| {
        invalid(
            &world_key(index_of(e.field), e.field),
            e.value.to_string(),
            &format!("allowed: {}", e.allowed),
        )
    })?;
    let est = file.estimator.clone().unwrap_or_default();
    suite.seed = est.seed;
    let ekf = est.ekf_params(invalid)?;
    let range_noise_std_m = file.range_finder.as_ref().map_or(0.0, |r| r.noise_std_m);
    Ok(Some(Sensing {
        sensors: suite,
        ekf,
        range_noise_std_m,
    }))
}

impl SensorConfig {
    /// Puts entry `i` into `suite`, over its part's or class's defaults.
    fn apply(
        &self,
        i: usize,
        physics_rate_hz: f64,
        suite: &mut SensorSuiteParams,
        invalid: &Invalid,
    ) -> Result<(), WorldError> {
        match self {
            SensorConfig::Imu {
                rate_hz,
                gyroscope,
                accelerometer,
                seed,
            } => {
                suite.imu = ImuParams {
                    gyroscope: gyroscope.over(ImuParams::ADIS16448.gyroscope),
                    accelerometer: accelerometer.over(ImuParams::ADIS16448.accelerometer),
                    seed: *seed,
                };
                if let Some(rate) = rate_hz {
                    suite.imu_divider = imu_divider(i, *rate, physics_rate_hz, invalid)?;
                }
            }
            SensorConfig::Position { .. } => suite.position = Some(self.position(i, invalid)?),
            SensorConfig::Barometer {
                sigma_m,
                bias_random_walk_m,
                turn_on_bias_sigma_m,
                rate_hz,
                seed,
            } => {
                let b = BarometerParams::PX4_SITL;
                suite.barometer = Some(BarometerParams {
                    sigma_m: sigma_m.unwrap_or(b.sigma_m),
                    bias_random_walk_m: bias_random_walk_m.unwrap_or(b.bias_random_walk_m),
                    turn_on_bias_sigma_m: turn_on_bias_sigma_m.unwrap_or(b.turn_on_bias_sigma_m),
                    rate_hz: rate_hz.unwrap_or(b.rate_hz),
                    seed: *seed,
                });
            }
            SensorConfig::Magnetometer {
                field_world_gauss,
                noise_density,
                bias_random_walk,
                rate_hz,
                seed,
            } => {
                let m = MagnetometerParams::PX4_SITL;
                suite.magnetometer = Some(MagnetometerParams {
                    field_world_gauss: field_world_gauss
                        .map_or(m.field_world_gauss, nalgebra::Vector3::from),
                    noise_density: noise_density.unwrap_or(m.noise_density),
                    bias_random_walk: bias_random_walk.unwrap_or(m.bias_random_walk),
                    rate_hz: rate_hz.unwrap_or(m.rate_hz),
                    seed: *seed,
                });
            }
        }
        Ok(())
    }

    /// A position entry (entry `i`) over its class's defaults.
    fn position(&self, i: usize, invalid: &Invalid) -> Result<PositionSensorParams, WorldError> {
        let SensorConfig::Position {
            class,
            sigma_m,
            sigma_vertical_m,
            sigma_velocity_m_s,
            sigma_attitude_rad,
            rate_hz,
            latency_s,
            seed,
        } = self
        else {
            unreachable!("called on position entries only")
        };
        let base = match class {
            PositionClass::Mocap => PositionSensorParams::MOCAP,
            PositionClass::RtkGnss => PositionSensorParams::RTK_GNSS,
            PositionClass::Gnss => PositionSensorParams::GNSS,
        };
        let ratio = base.sigma_vertical_m / base.sigma_horizontal_m;
        let horizontal = sigma_m.unwrap_or(base.sigma_horizontal_m);
        if sigma_attitude_rad.is_some() && base.sigma_attitude_rad.is_none() {
            return Err(invalid(
                &format!("sensors[{i}].sigma_attitude_rad"),
                format!("{sigma_attitude_rad:?}"),
                "a GNSS class reports no attitude; allowed with class = \"mocap\"",
            ));
        }
        if sigma_velocity_m_s.is_some() && !base.velocity {
            return Err(invalid(
                &format!("sensors[{i}].sigma_velocity_m_s"),
                format!("{sigma_velocity_m_s:?}"),
                "motion capture reports no velocity; allowed with a GNSS class",
            ));
        }
        Ok(PositionSensorParams {
            sigma_horizontal_m: horizontal,
            sigma_vertical_m: sigma_vertical_m.unwrap_or(horizontal * ratio),
            sigma_velocity_m_s: sigma_velocity_m_s.unwrap_or(base.sigma_velocity_m_s),
            sigma_attitude_rad: sigma_attitude_rad.or(base.sigma_attitude_rad),
            rate_hz: rate_hz.unwrap_or(base.rate_hz),
            latency_s: latency_s.unwrap_or(base.latency_s),
            seed: *seed,
            ..base
        })
    }
}

/// Physics steps per IMU sample for entry `i`'s `rate_hz`, which must divide the physics rate.
fn imu_divider(
    i: usize,
    rate_hz: f64,
    physics_rate_hz: f64,
    invalid: &Invalid,
) -> Result<u64, WorldError> {
    quadsim_core::PeriodSteps::of(rate_hz, 1.0 / physics_rate_hz)
        .exact()
        .ok_or_else(|| {
            invalid(
                &format!("sensors[{i}].rate_hz"),
                rate_hz.to_string(),
                &format!("allowed: a rate that divides run.physics_rate_hz = {physics_rate_hz}"),
            )
        })
}

impl EstimatorConfig {
    /// The EKF's parameters: each key given, else its default; checked.
    fn ekf_params(&self, invalid: &Invalid) -> Result<EkfParams, WorldError> {
        let d = EkfParams::default();
        let ekf = EkfParams {
            initial_sigma_position_m: self
                .initial_sigma_position_m
                .unwrap_or(d.initial_sigma_position_m),
            initial_sigma_velocity_m_s: self
                .initial_sigma_velocity_m_s
                .unwrap_or(d.initial_sigma_velocity_m_s),
            initial_sigma_attitude_rad: self
                .initial_sigma_attitude_rad
                .unwrap_or(d.initial_sigma_attitude_rad),
            covariance_rate_hz: self.covariance_rate_hz.unwrap_or(d.covariance_rate_hz),
            extra_accel_noise: self.extra_accel_noise.unwrap_or(d.extra_accel_noise),
            rates_cutoff_hz: self.rates_cutoff_hz.unwrap_or(d.rates_cutoff_hz),
            seed: self.seed,
        };
        ekf.validate().map_err(|e| match e {
            EstimatorError::OutOfRange {
                field,
                value,
                allowed,
            } => invalid(
                &format!("estimator.{field}"),
                value.to_string(),
                &format!("allowed: {allowed}"),
            ),
            other => invalid("estimator", String::new(), &other.to_string()),
        })?;
        Ok(ekf)
    }
}
