//! [`SensorError`]: a sensor parameter out of its range, and the checks that raise it.

/// A parameter out of its range: which, its value, what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: allowed: {allowed}")]
pub struct SensorError {
    /// The parameter, as in a world file (`gyroscope.noise_density`).
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What it may be.
    pub allowed: &'static str,
}

impl SensorError {
    /// `Ok` when `ok`, else the error of `field` = `value`.
    pub(crate) fn check(
        field: &'static str,
        value: f64,
        ok: bool,
        allowed: &'static str,
    ) -> Result<(), SensorError> {
        if ok {
            Ok(())
        } else {
            Err(SensorError {
                field,
                value,
                allowed,
            })
        }
    }

    /// `field` must be finite and ≥ 0.
    pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), SensorError> {
        Self::check(
            field,
            value,
            value.is_finite() && value >= 0.0,
            "a finite number ≥ 0",
        )
    }

    /// A sample rate `field` must be finite and > 0 (Hz).
    pub(crate) fn rate(field: &'static str, rate_hz: f64) -> Result<(), SensorError> {
        Self::check(
            field,
            rate_hz,
            rate_hz.is_finite() && rate_hz > 0.0,
            "a finite number > 0 (Hz)",
        )
    }

    /// The simulation's step `dt_s` must be finite and > 0.
    pub(crate) fn step(dt_s: f64) -> Result<(), SensorError> {
        Self::check(
            "dt_s",
            dt_s,
            dt_s.is_finite() && dt_s > 0.0,
            "a finite number > 0 (s)",
        )
    }
}
