//! First-order filters, discretised exactly.

use nalgebra::Vector3;

/// `τ ẏ + y = x` advanced by `dt` with the exact solution for an input that moves linearly from
/// `x_prev` to `x` over the step (first-order hold).
pub(crate) fn lag_linear_input(
    y: Vector3<f64>,
    x_prev: Vector3<f64>,
    x: Vector3<f64>,
    dt_s: f64,
    tau_s: f64,
) -> Vector3<f64> {
    let h = dt_s / tau_s;
    let decay = (-h).exp();
    let gain = 1.0 - decay;
    decay * y + gain * x_prev + (1.0 - gain / h) * (x - x_prev)
}

/// `τ ẏ + y = u` advanced by `dt` with the exact solution for an input held over the step
/// (zero-order hold).
pub(crate) fn lag_held_input(
    y: Vector3<f64>,
    u: Vector3<f64>,
    dt_s: f64,
    tau_s: f64,
) -> Vector3<f64> {
    let decay = (-dt_s / tau_s).exp();
    decay * y + (1.0 - decay) * u
}

/// The dirty derivative `s/(τ_c s + 1)`: `ẏ ≈ (x − x_f)/τ_c` with `τ_c ẋ_f + x_f = x`, the filter
/// discretised exactly for a signal linear between samples (so a ramp's slope is read exactly once
/// the `e^{−t/τ_c}` transient has passed). Started at the signal's first value, so it reads 0 at
/// the first sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirtyDerivative {
    tau_s: f64,
    filtered: Vector3<f64>,
    previous: Vector3<f64>,
    started: bool,
}

impl DirtyDerivative {
    /// A differentiator with time constant `tau_s` (s, > 0).
    pub fn new(tau_s: f64) -> Self {
        Self {
            tau_s,
            filtered: Vector3::zeros(),
            previous: Vector3::zeros(),
            started: false,
        }
    }

    /// The time constant, s.
    pub fn tau_s(&self) -> f64 {
        self.tau_s
    }

    /// Forgets the signal: the next sample starts it again.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// Takes the sample `x` taken `dt_s` after the previous one; returns the derivative estimate.
    pub fn update(&mut self, dt_s: f64, x: Vector3<f64>) -> Vector3<f64> {
        if !self.started {
            self.started = true;
            self.filtered = x;
            self.previous = x;
            return Vector3::zeros();
        }
        self.filtered = lag_linear_input(self.filtered, self.previous, x, dt_s, self.tau_s);
        self.previous = x;
        (x - self.filtered) / self.tau_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_zero_first_then_a_ramps_slope_exactly() {
        let mut d = DirtyDerivative::new(0.01);
        let slope = Vector3::new(2.0, -1.0, 0.5);
        assert_eq!(d.update(1e-3, Vector3::zeros()), Vector3::zeros());
        let mut out = Vector3::zeros();
        for k in 1..=300 {
            out = d.update(1e-3, slope * (k as f64 * 1e-3));
        }
        assert!((out - slope).norm() < 1e-9, "{out}");
    }

    #[test]
    fn follows_a_sinusoid_with_a_lag_of_about_tau() {
        let mut d = DirtyDerivative::new(0.01);
        let dt = 1e-3;
        let mut worst: f64 = 0.0;
        for k in 0..5000 {
            let t = k as f64 * dt;
            let out = d.update(dt, Vector3::new(t.sin(), 0.0, 0.0));
            if t > 0.2 {
                worst = worst.max((out.x - t.cos()).abs());
            }
        }
        // Amplitude and phase error of s/(τs+1) at 1 rad/s: about τ·ω = 0.01.
        assert!(worst < 0.011, "{worst}");
    }
}
