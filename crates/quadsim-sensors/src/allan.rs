//! The overlapping Allan deviation of a rate signal (IEEE Std 952, the estimator of Kalibr's
//! and of most IMU datasheets).

/// The overlapping Allan deviation of `samples` (a rate, sampled every `dt_s`) at cluster time
/// `tau_s` (rounded to a whole number `m` of samples, at least 1): with `θ` the running integral
/// of the samples, `σ²(τ) = Σ (θ_{k+2m} − 2θ_{k+m} + θ_k)² / (2 τ² (n − 2m))`. `None` when the
/// series holds fewer than `2m + 1` samples.
pub fn allan_deviation(samples: &[f64], dt_s: f64, tau_s: f64) -> Option<f64> {
    let m = ((tau_s / dt_s).round() as usize).max(1);
    let n = samples.len();
    if n < 2 * m + 1 {
        return None;
    }
    let mut theta = Vec::with_capacity(n + 1);
    theta.push(0.0);
    let mut sum = 0.0;
    for s in samples {
        sum += s * dt_s;
        theta.push(sum);
    }
    let tau = m as f64 * dt_s;
    let terms = n + 1 - 2 * m;
    let total: f64 = (0..terms)
        .map(|k| {
            let d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
            d * d
        })
        .sum();
    Some((total / (2.0 * tau * tau * terms as f64)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_has_none_and_a_too_short_series_gives_nothing_to_read() {
        assert!(allan_deviation(&[2.0; 100], 0.1, 1.0).unwrap() < 1e-12);
        assert_eq!(allan_deviation(&[1.0; 20], 0.1, 1.0), None);
    }

    #[test]
    fn a_square_wave_has_the_textbook_value() {
        // ±1 alternating every sample: at τ = one sample the cluster means alternate ±1 and
        // σ² = ½ ⟨(ȳ₂ − ȳ₁)²⟩ = ½ · 4 = 2.
        let s: Vec<f64> = (0..1001)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let a = allan_deviation(&s, 1.0, 1.0).unwrap();
        assert!((a - 2f64.sqrt()).abs() < 1e-12, "{a}");
        // At τ = two samples every cluster averages to 0.
        assert!(allan_deviation(&s, 1.0, 2.0).unwrap() < 1e-12);
    }
}
