//! [`GainError`]: a controller's gain outside its allowed range, refused by its constructor.

/// A gain (or other parameter) of a controller outside its allowed range. `field` is the
/// parameter's name as a world file's `[controller]` table spells it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: allowed: {allowed}")]
pub struct GainError {
    /// The parameter, e.g. `ks1`, `observer_position.lambda`, `max_tilt_rad`.
    pub field: String,
    /// Its value, as written.
    pub value: String,
    /// What it may be.
    pub allowed: &'static str,
}

impl GainError {
    pub(crate) fn new(
        field: impl Into<String>,
        value: impl std::fmt::Debug,
        allowed: &'static str,
    ) -> Self {
        Self {
            field: field.into(),
            value: format!("{value:?}"),
            allowed,
        }
    }
}

/// `Ok` if `value` is finite and > 0.
pub(crate) fn positive(field: &str, value: f64) -> Result<(), GainError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GainError::new(field, value, "a finite number > 0"))
    }
}

/// `Ok` if `value` is finite and ≥ 0.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<(), GainError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(GainError::new(field, value, "a finite number >= 0"))
    }
}

#[cfg(test)]
mod tests {
    use crate::{GeometricController, GeometricGains, SlidingModeController, SmcParams};

    #[test]
    fn the_constructors_refuse_gains_out_of_range_naming_the_field() {
        let g = GeometricGains {
            velocity: -1.0,
            ..GeometricGains::default()
        };
        let e = GeometricController::new(g).unwrap_err();
        assert_eq!((e.field.as_str(), e.value.as_str()), ("velocity", "-1.0"));
        let g = GeometricGains {
            max_tilt_rad: 2.0,
            ..GeometricGains::default()
        };
        assert_eq!(
            GeometricController::new(g).unwrap_err().field,
            "max_tilt_rad"
        );
        let g = GeometricGains {
            integral: f64::NAN,
            ..GeometricGains::default()
        };
        assert_eq!(GeometricController::new(g).unwrap_err().field, "integral");
        let g = GeometricGains {
            integral: 0.0,
            ..GeometricGains::default()
        };
        assert!(
            GeometricController::new(g).is_ok(),
            "0 integral gain is allowed"
        );

        let mut p = SmcParams::default();
        p.ks4[2] = 0.0;
        let e = SlidingModeController::new(p).unwrap_err();
        assert_eq!(e.field, "ks4");
        assert_eq!(
            e.to_string(),
            format!("ks4 = {:?}: allowed: finite numbers > 0", p.ks4)
        );
        let p = SmcParams {
            exponent: 2.0,
            ..SmcParams::default()
        };
        assert_eq!(SlidingModeController::new(p).unwrap_err().field, "exponent");
        let p = SmcParams {
            differentiator_tau_s: 0.0,
            ..SmcParams::default()
        };
        assert_eq!(
            SlidingModeController::new(p).unwrap_err().field,
            "differentiator_tau_s"
        );
        assert!(SlidingModeController::new(SmcParams::default()).is_ok());
    }
}
