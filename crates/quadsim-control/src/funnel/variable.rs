/// The modified funnel variable (20) and the terms of its derivative (21)–(22) on one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FunnelVariable {
    /// `z = e / sqrt(B² − e²)` (dimensionless).
    pub z: f64,
    /// `γ = B² / (B² − e²)^{3/2}` (1/m), so that `ż = γ (ė + ζ)`.
    pub gamma: f64,
    /// `ζ = −e Ḃ / B` (m/s).
    pub zeta: f64,
    /// True when `|e| ≥ B` and `e` was clamped to `(1 − δ) B` to keep everything finite.
    pub clamped: bool,
}

/// `z`, `γ` and `ζ` for error `e` (m) in a funnel of half-width `b` (m) shrinking at `b_dot` (m/s).
///
/// Where `|e| ≥ (1 − δ) B` the funnel variable is undefined or explodes; `e` is then clamped to
/// `±(1 − δ) B` (the paper spec's §8) and `clamped` says so: the caller counts the violation.
pub fn funnel_variable(e: f64, b: f64, b_dot: f64, delta: f64) -> FunnelVariable {
    let limit = (1.0 - delta) * b;
    let clamped = e.abs() >= limit;
    let e = if clamped { limit.copysign(e) } else { e };
    let gap = b * b - e * e;
    let root = gap.sqrt();
    FunnelVariable {
        z: e / root,
        gamma: b * b / (gap * root),
        zeta: -e * b_dot / b,
        clamped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::funnel::FunnelBoundary;

    #[test]
    fn z_is_odd_finite_and_smooth_through_zero() {
        for e in [0.0, 1e-9, 0.1, 0.49, 0.4999] {
            let a = funnel_variable(e, 0.5, -0.2, 1e-6);
            let b = funnel_variable(-e, 0.5, -0.2, 1e-6);
            assert!(a.z.is_finite() && a.gamma.is_finite());
            assert_eq!(a.z, -b.z);
            assert_eq!(a.gamma, b.gamma);
            assert!(!a.clamped);
        }
        // At e = 0: z = 0 and dz/de = 1/B (no kink, unlike e/(B − |e|)).
        assert_eq!(funnel_variable(0.0, 0.5, 0.0, 1e-6).gamma, 2.0);
    }

    #[test]
    fn gamma_and_zeta_give_the_time_derivative_of_z() {
        // e(t) = 0.3 sin(2t) inside the paper's x funnel; ż by finite differences vs γ(ė + ζ).
        let funnel = FunnelBoundary::new('x', 5.0, 0.5, 2.0, 0.5).unwrap();
        let e = |t: f64| 0.3 * (2.0 * t).sin() + 4.0 * (-3.0 * t).exp() * 0.9;
        let e_dot = |t: f64| 0.6 * (2.0 * t).cos() - 12.0 * (-3.0 * t).exp() * 0.9;
        let z = |t: f64| funnel_variable(e(t), funnel.value(t), funnel.derivative(t), 1e-9).z;
        for k in 1..50 {
            let t = k as f64 * 0.07;
            let h = 1e-6;
            let fd = (z(t + h) - z(t - h)) / (2.0 * h);
            let v = funnel_variable(e(t), funnel.value(t), funnel.derivative(t), 1e-9);
            let analytic = v.gamma * (e_dot(t) + v.zeta);
            assert!(
                (fd - analytic).abs() < 1e-5 * analytic.abs().max(1.0),
                "t {t}: {fd} vs {analytic}"
            );
        }
    }

    #[test]
    fn errors_at_or_beyond_the_boundary_are_clamped_and_stay_finite() {
        for e in [0.5, 0.7, -3.0, 1e9] {
            let v = funnel_variable(e, 0.5, 0.0, 1e-3);
            assert!(v.clamped);
            assert!(v.z.is_finite() && v.gamma.is_finite() && v.zeta.is_finite());
            assert_eq!(v.z.signum(), e.signum());
        }
    }
}
