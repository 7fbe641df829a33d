//! [`step_response`]: rise time and overshoot of a measured step.

/// How a measured signal followed a step of its command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResponse {
    /// The step's size (from the value before it).
    pub commanded: f64,
    /// From 10 % to 90 % of the step, s (`NaN` if it never got there).
    pub rise_time_s: f64,
    /// How far the peak went past the step, as a fraction of it (0 if it never did).
    pub overshoot: f64,
    /// The peak, in the command's unit.
    pub peak: f64,
}

/// The response of `measured` (sampled at `times_s`) to a step of its command from `before` to
/// `after` at `at_s`, over the `window_s` after it.
pub fn step_response(
    times_s: &[f64],
    measured: &[f64],
    at_s: f64,
    window_s: f64,
    before: f64,
    after: f64,
) -> StepResponse {
    let step = after - before;
    let mut t10 = f64::NAN;
    let mut t90 = f64::NAN;
    let mut peak = before;
    for (&t, &y) in times_s.iter().zip(measured) {
        if t < at_s || t > at_s + window_s {
            continue;
        }
        let progress = (y - before) / step;
        if t10.is_nan() && progress >= 0.1 {
            t10 = t;
        }
        if t90.is_nan() && progress >= 0.9 {
            t90 = t;
        }
        if (y - before) / step > (peak - before) / step {
            peak = y;
        }
    }
    StepResponse {
        commanded: step,
        rise_time_s: t90 - t10,
        overshoot: ((peak - before) / step - 1.0).max(0.0),
        peak,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_lag_rises_in_2_2_time_constants_without_overshoot() {
        let tau = 0.02;
        let times: Vec<f64> = (0..2000).map(|k| k as f64 * 1e-4).collect();
        let y: Vec<f64> = times
            .iter()
            .map(|&t| {
                if t < 0.05 {
                    0.0
                } else {
                    2.0 * (1.0 - (-(t - 0.05) / tau).exp())
                }
            })
            .collect();
        let r = step_response(&times, &y, 0.05, 0.15, 0.0, 2.0);
        assert!((r.rise_time_s - tau * 9f64.ln()).abs() < 2e-4, "{r:?}");
        assert_eq!(r.overshoot, 0.0);
        let negative: Vec<f64> = y.iter().map(|v| 1.0 - v * 1.2).collect();
        let r = step_response(&times, &negative, 0.05, 0.15, 1.0, -1.0);
        assert!((r.overshoot - 0.2).abs() < 1e-3, "{r:?}");
    }
}
