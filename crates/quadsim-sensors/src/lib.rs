//! # quadsim-sensors
//!
//! Sensor models, each with its own rate, seed, noise and bias model, in SI units with
//! datasheet-style parameters: [`Imu`] (accelerometer and gyroscope, the noise model of
//! Kalibr and of the RotorS/PX4 Gazebo IMU plugin, defaults of the ADIS16448 as those plugins
//! give them), [`PositionSensor`] (motion capture, RTK GNSS, GNSS: noise, rate, latency),
//! [`Barometer`] and [`Magnetometer`] (PX4's Gazebo plugins' defaults), the ray-cast sensors'
//! parameters and noise ([`DepthCameraParams`], [`LidarParams`]: the casting itself is
//! `quadsim-sim`'s, which holds the world's geometry), the [`SensorSuite`] that
//! steps them together, and [`allan_deviation`], the overlapping Allan deviation that datasheets quote
//! and that checks the models.
//!
//! A sensor samples the truth it is given (the simulator's state) and returns what the part would
//! read; it allocates nothing per sample, and the same seed gives the same readings.
#![warn(missing_docs)]

mod allan;
mod barometer;
mod checks;
mod depth_camera;
mod imu;
mod imu_truth;
mod lidar;
mod magnetometer;
mod noise;
mod position;
mod ray_noise;
mod suite;
mod ziggurat;

pub use allan::allan_deviation;
pub use barometer::{Barometer, BarometerParams};
pub use depth_camera::{DepthCameraParams, DepthNoise, MAX_IMAGE_SIDE};
pub use imu::{AxisNoise, Imu, ImuParams, ImuReading};
pub use imu_truth::ImuTruth;
pub use lidar::{LidarNoise, LidarParams, MAX_LIDAR_BEAMS};
pub use magnetometer::{Magnetometer, MagnetometerParams};
pub use noise::{BIAS_WALK_EVERY, NoisyAxis};
pub use position::{PositionReading, PositionSensor, PositionSensorParams};
pub use suite::{SensorReadings, SensorSuite, SensorSuiteParams};
pub use ziggurat::normal as ziggurat_normal;

/// Physics steps of `dt_s` between two samples of a sensor at `rate_hz`: quadsim's one rule,
/// [`quadsim_core::PeriodSteps::nearest`] (120 Hz at 1 kHz is a sample every 8 steps). Every
/// sensor of the crate samples on it, and an estimator that must know a sensor's period uses it
/// too.
pub fn steps_per_sample(rate_hz: f64, dt_s: f64) -> u64 {
    quadsim_core::PeriodSteps::of(rate_hz, dt_s).nearest()
}

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
