//! Tests of the controllers' refusal of gains out of range ([`quadsim_core::OutOfRange`], named
//! as a world file's `[controller]` table writes them).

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
        assert_eq!((e.field.as_str(), e.value.as_str()), ("velocity", "-1"));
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
