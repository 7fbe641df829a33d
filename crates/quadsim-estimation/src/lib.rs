//! # quadsim-estimation
//!
//! What stands between a vehicle's sensors and its controller: the [`Estimator`] trait, and
//! [`Ekf`], an error-state extended Kalman filter of 16 states (position, velocity, attitude,
//! gyroscope and accelerometer biases, barometer bias) propagated by the IMU and updated by
//! position, velocity and attitude (motion capture, GNSS), barometric altitude and the magnetic
//! field. Delayed measurements are fused at their own time: the filter runs on a horizon behind
//! the present by the sensors' latest latency, and its state is carried to the present through
//! the IMU samples since (PX4's EKF2 does the same).
//!
//! ```
//! use nalgebra::Vector3;
//! use quadsim_core::VehicleState;
//! use quadsim_estimation::{Ekf, EkfParams, Estimator};
//! use quadsim_sensors::{PositionSensorParams, SensorSuite, SensorSuiteParams};
//!
//! let sensors = SensorSuiteParams {
//!     position: Some(PositionSensorParams::MOCAP),
//!     ..SensorSuiteParams::default()
//! };
//! let dt = 0.001;
//! let mut suite = SensorSuite::new(&sensors, dt)?;
//! let mut ekf = Ekf::new(&EkfParams::default(), &sensors, dt)?;
//! let truth = VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0));
//! ekf.reset(&truth);
//! let specific_force_body = Vector3::new(0.0, 0.0, 9.80665); // hovering
//! for _ in 0..2000 {
//!     ekf.update(&suite.step(&truth, &specific_force_body));
//! }
//! let seen = ekf.measurement();
//! assert!((seen.state.position_world - truth.position_world).norm() < 0.01);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod ekf;
mod error;
mod estimator;
mod ring;

pub use ekf::{Ekf, EkfParams};
pub use error::EstimatorError;
pub use estimator::Estimator;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
