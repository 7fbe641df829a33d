//! [`EkfParams`]: what the filter is told beyond its sensors' datasheets.

use quadsim_core::OutOfRange;
use serde::{Deserialize, Serialize};

/// The filter's own settings. Its process and measurement noise come from the sensors it is
/// built for (their datasheet figures: a filter tuned to its parts); these are the rest. Read
/// from a file, a key left out keeps its default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EkfParams {
    /// Standard deviation of the initial position error per axis, m.
    pub initial_sigma_position_m: f64,
    /// Standard deviation of the initial velocity error per axis, m/s.
    pub initial_sigma_velocity_m_s: f64,
    /// Standard deviation of the initial attitude error about each axis, rad.
    pub initial_sigma_attitude_rad: f64,
    /// Rate of the covariance propagation, Hz (the nominal state follows every IMU sample; PX4's
    /// EKF2 runs at 100 Hz).
    pub covariance_rate_hz: f64,
    /// Acceleration noise added to the accelerometer's own, m/s²/√Hz: what the IMU-driven model
    /// misses (vibration, unmodelled dynamics). 0 by default: a simulated IMU reads the simulated
    /// motion exactly up to its own noise, and the filter is then consistent on rapier (NEES ≈ 3).
    pub extra_accel_noise: f64,
    /// Cut-off of the first-order low-pass on the body rates handed to the controller, Hz
    /// (PX4's `IMU_GYRO_CUTOFF` default, 40 Hz); 0 hands the raw bias-corrected gyro on.
    pub rates_cutoff_hz: f64,
    /// Seed of the initial error's draw.
    pub seed: u64,
}

impl Default for EkfParams {
    fn default() -> Self {
        Self {
            initial_sigma_position_m: 0.02,
            initial_sigma_velocity_m_s: 0.02,
            initial_sigma_attitude_rad: 0.02,
            covariance_rate_hz: 100.0,
            extra_accel_noise: 0.0,
            rates_cutoff_hz: 40.0,
            seed: 0,
        }
    }
}

impl EkfParams {
    /// Checks every parameter (named as its field is).
    pub fn validate(&self) -> Result<(), OutOfRange> {
        for (field, v) in [
            ("initial_sigma_position_m", self.initial_sigma_position_m),
            (
                "initial_sigma_velocity_m_s",
                self.initial_sigma_velocity_m_s,
            ),
            (
                "initial_sigma_attitude_rad",
                self.initial_sigma_attitude_rad,
            ),
            ("extra_accel_noise", self.extra_accel_noise),
            ("rates_cutoff_hz", self.rates_cutoff_hz),
        ] {
            OutOfRange::non_negative(field, v)?;
        }
        let r = self.covariance_rate_hz;
        OutOfRange::check(
            "covariance_rate_hz",
            r,
            r.is_finite() && r > 0.0,
            "a finite number > 0 (Hz)",
        )
    }
}
