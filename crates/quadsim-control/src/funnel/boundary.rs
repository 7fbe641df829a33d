use quadsim_core::OutOfRange;

/// Why a funnel cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FunnelError {
    /// A parameter outside its range, named as [`crate::FunnelParams`] names it (with the
    /// axis's index for the per-axis ones: `phi0_m[2]`).
    #[error("funnel: {0}")]
    OutOfRange(OutOfRange),
    /// The initial error lies outside the funnel.
    #[error(
        "funnel {axis}: the initial error |e(0)| = {error_m} m is not inside the funnel \
         B(0) = phi_0 = {phi0_m} m; allowed: |e(0)| < phi_0 (make phi_0 larger or start closer)"
    )]
    StartsOutside {
        /// `x`, `y` or `z`.
        axis: char,
        /// `|e(0)|`, m.
        error_m: f64,
        /// `ϕ_0`, m.
        phi0_m: f64,
    },
}

/// The appointed-time performance boundary (17) of one axis:
///
/// ```text
/// B(t) = ((T − t)/T)^{1/(1−ε)} (ϕ_0 − ϕ_∞) + ϕ_∞     0 ≤ t ≤ T
/// B(t) = ϕ_∞                                        t > T
/// Ḃ(t) = −(ϕ_0 − ϕ_∞)/(T(1−ε)) · ((T − t)/T)^{ε/(1−ε)}   (0 after T)
/// ```
/// It shrinks from `ϕ_0` to `ϕ_∞` exactly at the appointed time `T`, with `B` and `Ḃ` continuous.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FunnelBoundary {
    phi0_m: f64,
    phi_inf_m: f64,
    appointed_time_s: f64,
    epsilon: f64,
}

impl FunnelBoundary {
    /// Validates `0 < ε < 1`, `0 < ϕ_∞ < ϕ_0`, `T > 0` (all finite) for `axis`.
    pub fn new(
        axis: char,
        phi0_m: f64,
        phi_inf_m: f64,
        appointed_time_s: f64,
        epsilon: f64,
    ) -> Result<Self, FunnelError> {
        let index = match axis {
            'x' => "[0]",
            'y' => "[1]",
            'z' => "[2]",
            _ => "",
        };
        let check = |field: &str, value: f64, ok: bool, allowed: String| {
            OutOfRange::check(&format!("{field}{index}"), value, ok, allowed)
                .map_err(FunnelError::OutOfRange)
        };
        check(
            "epsilon",
            epsilon,
            epsilon.is_finite() && epsilon > 0.0 && epsilon < 1.0,
            "0 < epsilon < 1".into(),
        )?;
        check(
            "phi_inf_m",
            phi_inf_m,
            phi_inf_m.is_finite() && phi_inf_m > 0.0,
            "a finite number > 0 (m)".into(),
        )?;
        check(
            "phi0_m",
            phi0_m,
            phi0_m.is_finite() && phi0_m > phi_inf_m,
            format!("> phi_inf_m{index} = {phi_inf_m} m"),
        )?;
        check(
            "appointed_time_s",
            appointed_time_s,
            appointed_time_s.is_finite() && appointed_time_s > 0.0,
            "a finite number > 0 (s)".into(),
        )?;
        Ok(Self {
            phi0_m,
            phi_inf_m,
            appointed_time_s,
            epsilon,
        })
    }

    /// `ϕ_0`, m.
    pub fn phi0_m(&self) -> f64 {
        self.phi0_m
    }

    /// `ϕ_∞`, m.
    pub fn phi_inf_m(&self) -> f64 {
        self.phi_inf_m
    }

    /// The appointed time `T`, s.
    pub fn appointed_time_s(&self) -> f64 {
        self.appointed_time_s
    }

    /// `ε`.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// `B(t)`, m.
    pub fn value(&self, t_s: f64) -> f64 {
        let big_t = self.appointed_time_s;
        if t_s >= big_t {
            return self.phi_inf_m;
        }
        let s = ((big_t - t_s.max(0.0)) / big_t).max(0.0);
        s.powf(1.0 / (1.0 - self.epsilon)) * (self.phi0_m - self.phi_inf_m) + self.phi_inf_m
    }

    /// `Ḃ(t)`, m/s.
    pub fn derivative(&self, t_s: f64) -> f64 {
        let big_t = self.appointed_time_s;
        if t_s >= big_t {
            return 0.0;
        }
        let s = ((big_t - t_s.max(0.0)) / big_t).max(0.0);
        -(self.phi0_m - self.phi_inf_m) / (big_t * (1.0 - self.epsilon))
            * s.powf(self.epsilon / (1.0 - self.epsilon))
    }

    /// Checks `|e(0)| < ϕ_0`.
    pub fn check_initial_error(&self, axis: char, error_m: f64) -> Result<(), FunnelError> {
        if error_m.abs() < self.phi0_m {
            Ok(())
        } else {
            Err(FunnelError::StartsOutside {
                axis,
                error_m: error_m.abs(),
                phi0_m: self.phi0_m,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> FunnelBoundary {
        FunnelBoundary::new('x', 5.0, 0.5, 2.0, 0.5).unwrap()
    }

    #[test]
    fn reaches_phi_inf_at_the_appointed_time() {
        let b = paper();
        assert_eq!(b.value(0.0), 5.0);
        assert_eq!(b.value(2.0), 0.5);
        assert_eq!(b.value(7.0), 0.5);
        assert_eq!(b.derivative(2.0), 0.0);
    }

    #[test]
    fn value_and_derivative_are_continuous_at_the_appointed_time() {
        let b = paper();
        let h = 1e-7;
        assert!((b.value(2.0 - h) - b.value(2.0 + h)).abs() < 1e-6);
        assert!((b.derivative(2.0 - h) - b.derivative(2.0 + h)).abs() < 1e-5);
    }

    #[test]
    fn derivative_matches_finite_differences_and_is_never_positive() {
        for eps in [0.2, 0.5, 0.8] {
            let b = FunnelBoundary::new('y', 6.0, 0.5, 2.0, eps).unwrap();
            for k in 0..40 {
                let t = 0.01 + k as f64 * 0.05;
                let h = 1e-6;
                let fd = (b.value(t + h) - b.value(t - h)) / (2.0 * h);
                assert!(
                    (fd - b.derivative(t)).abs() < 1e-5,
                    "eps {eps} t {t}: {fd} vs {}",
                    b.derivative(t)
                );
                assert!(b.derivative(t) <= 0.0);
            }
        }
    }

    #[test]
    fn rejects_parameters_outside_their_ranges() {
        assert!(FunnelBoundary::new('x', 5.0, 0.5, 2.0, 1.0).is_err());
        assert!(FunnelBoundary::new('x', 5.0, 0.5, 2.0, 0.0).is_err());
        assert!(FunnelBoundary::new('x', 0.4, 0.5, 2.0, 0.5).is_err());
        assert!(FunnelBoundary::new('x', 5.0, 0.0, 2.0, 0.5).is_err());
        assert!(FunnelBoundary::new('x', 5.0, 0.5, 0.0, 0.5).is_err());
        assert!(FunnelBoundary::new('x', f64::NAN, 0.5, 2.0, 0.5).is_err());
        let e = paper()
            .check_initial_error('y', -5.5)
            .unwrap_err()
            .to_string();
        assert!(e.contains("funnel y") && e.contains("5.5"), "{e}");
    }

    #[test]
    fn the_parameters_read_back_and_the_start_must_be_strictly_inside() {
        let f = FunnelBoundary::new('y', 6.0, 0.5, 2.0, 0.4).unwrap();
        assert_eq!(
            (f.phi0_m(), f.phi_inf_m(), f.appointed_time_s(), f.epsilon()),
            (6.0, 0.5, 2.0, 0.4)
        );
        assert_eq!(f.value(0.0), 6.0);
        assert_eq!(f.value(2.0), 0.5);
        assert!(f.check_initial_error('y', 5.999).is_ok());
        assert!(
            f.check_initial_error('y', -6.0).is_err(),
            "on the boundary is outside"
        );
    }
}
