//! [`OutOfRange`]: the one error every quadsim crate raises for a number outside its range.

use std::fmt::Display;

/// A parameter outside its allowed range: which, its value, what is allowed.
///
/// `field` names the parameter as the struct that holds it does (and so as a world file's table
/// of that struct writes it); a nested parameter is dotted (`gyroscope.noise_density`) and an
/// element of an array indexed (`phi0_m[2]`). Whoever holds the struct adds where it sits with
/// [`OutOfRange::within`]: the world crate adds the table, file and line.
///
/// ```
/// use quadsim_core::OutOfRange;
///
/// let e = OutOfRange::positive("rate_hz", -1.0).unwrap_err().within("barometer");
/// assert_eq!(e.field, "barometer.rate_hz");
/// assert_eq!(e.to_string(), "barometer.rate_hz = -1: allowed: a finite number > 0");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field} = {value}: allowed: {allowed}")]
pub struct OutOfRange {
    /// The parameter (dotted, indexed), relative to the struct that was checked.
    pub field: String,
    /// Its value, as written.
    pub value: String,
    /// What it may be.
    pub allowed: String,
}

impl OutOfRange {
    /// `field` = `value` is refused; `allowed` says what may be.
    pub fn new(field: impl Into<String>, value: impl Display, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// `Ok` when `ok`, else the error of `field` = `value`.
    pub fn check(
        field: &str,
        value: impl Display,
        ok: bool,
        allowed: impl Into<String>,
    ) -> Result<(), Self> {
        if ok {
            Ok(())
        } else {
            Err(Self::new(field, value, allowed))
        }
    }

    /// `value` must be finite and > 0.
    pub fn positive(field: &str, value: f64) -> Result<(), Self> {
        Self::check(
            field,
            value,
            value.is_finite() && value > 0.0,
            "a finite number > 0",
        )
    }

    /// `value` must be finite and ≥ 0.
    pub fn non_negative(field: &str, value: f64) -> Result<(), Self> {
        Self::check(
            field,
            value,
            value.is_finite() && value >= 0.0,
            "a finite number >= 0",
        )
    }

    /// The same error, with `parent` (a struct's field, a table) put before the field.
    #[must_use]
    pub fn within(mut self, parent: &str) -> Self {
        self.field = if parent.is_empty() {
            self.field
        } else {
            format!("{parent}.{}", self.field)
        };
        self
    }
}
