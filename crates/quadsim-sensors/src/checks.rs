//! The range checks the sensors' parameters share, raising [`OutOfRange`].

use quadsim_core::OutOfRange;

/// A sample rate `field` must be finite and > 0 (Hz).
pub(crate) fn rate(field: &str, rate_hz: f64) -> Result<(), OutOfRange> {
    OutOfRange::check(
        field,
        rate_hz,
        rate_hz.is_finite() && rate_hz > 0.0,
        "a finite number > 0 (Hz)",
    )
}

/// The simulation's step `dt_s` must be finite and > 0.
pub(crate) fn step(dt_s: f64) -> Result<(), OutOfRange> {
    OutOfRange::check(
        "dt_s",
        dt_s,
        dt_s.is_finite() && dt_s > 0.0,
        "a finite number > 0 (s)",
    )
}
