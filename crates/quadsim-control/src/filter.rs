//! First-order filters, discretised exactly.

use nalgebra::Vector3;

/// The exact discretisation of `τ ẏ + y = x` over a step `dt`, its coefficients computed once per
/// step length (a run's control period is fixed, so `exp` runs once per run, not once per update).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FirstOrderLag {
    tau_s: f64,
    /// The step the coefficients are for, s (NaN: none yet).
    dt_s: f64,
    /// `e^{−h}`, `h = dt/τ`.
    decay: f64,
    /// `1 − e^{−h}`.
    gain: f64,
    /// `1 − (1 − e^{−h})/h`: the weight of an input's change over the step (first-order hold).
    ramp: f64,
}

impl FirstOrderLag {
    /// A lag with time constant `tau_s` (s, > 0).
    pub(crate) fn new(tau_s: f64) -> Self {
        Self {
            tau_s,
            dt_s: f64::NAN,
            decay: f64::NAN,
            gain: f64::NAN,
            ramp: f64::NAN,
        }
    }

    /// The time constant, s.
    pub(crate) fn tau_s(&self) -> f64 {
        self.tau_s
    }

    fn at(&mut self, dt_s: f64) -> &Self {
        if dt_s != self.dt_s {
            let h = dt_s / self.tau_s;
            self.dt_s = dt_s;
            self.decay = (-h).exp();
            self.gain = 1.0 - self.decay;
            self.ramp = 1.0 - self.gain / h;
        }
        self
    }

    /// `y` advanced by `dt_s` with the exact solution for an input that moves linearly from
    /// `x_prev` to `x` over the step (first-order hold).
    pub(crate) fn linear_input(
        &mut self,
        y: Vector3<f64>,
        x_prev: Vector3<f64>,
        x: Vector3<f64>,
        dt_s: f64,
    ) -> Vector3<f64> {
        let c = self.at(dt_s);
        c.decay * y + c.gain * x_prev + c.ramp * (x - x_prev)
    }

    /// `y` advanced by `dt_s` with the exact solution for an input `u` held over the step
    /// (zero-order hold).
    pub(crate) fn held_input(
        &mut self,
        y: Vector3<f64>,
        u: Vector3<f64>,
        dt_s: f64,
    ) -> Vector3<f64> {
        let c = self.at(dt_s);
        c.decay * y + c.gain * u
    }
}

/// The dirty derivative `s/(τ_c s + 1)`: `ẏ ≈ (x − x_f)/τ_c` with `τ_c ẋ_f + x_f = x`, the filter
/// discretised exactly for a signal linear between samples (so a ramp's slope is read exactly once
/// the `e^{−t/τ_c}` transient has passed). Started at the signal's first value, so it reads 0 at
/// the first sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirtyDerivative {
    lag: FirstOrderLag,
    filtered: Vector3<f64>,
    previous: Vector3<f64>,
    started: bool,
}

impl DirtyDerivative {
    /// A differentiator with time constant `tau_s` (s, > 0).
    pub fn new(tau_s: f64) -> Self {
        Self {
            lag: FirstOrderLag::new(tau_s),
            filtered: Vector3::zeros(),
            previous: Vector3::zeros(),
            started: false,
        }
    }

    /// The time constant, s.
    pub fn tau_s(&self) -> f64 {
        self.lag.tau_s()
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
        self.filtered = self.lag.linear_input(self.filtered, self.previous, x, dt_s);
        self.previous = x;
        (x - self.filtered) / self.lag.tau_s()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cached coefficients give the very bits of the formulas evaluated afresh each step.
    #[test]
    fn cached_coefficients_match_the_formulas_bit_for_bit() {
        let (tau, dt) = (0.02, 1e-3);
        let mut lag = FirstOrderLag::new(tau);
        let (mut y, mut z) = (Vector3::new(0.3, -1.0, 2.0), Vector3::new(0.1, 0.2, 0.3));
        let (mut y_ref, mut z_ref) = (y, z);
        let mut x_prev = Vector3::zeros();
        for k in 0..100 {
            let step = if k % 10 == 9 { 2.0 * dt } else { dt };
            let x = Vector3::new((k as f64).sin(), (k as f64).cos(), k as f64 * 0.01);
            y = lag.linear_input(y, x_prev, x, step);
            z = lag.held_input(z, x, step);
            let h = step / tau;
            let decay = (-h).exp();
            let gain = 1.0 - decay;
            y_ref = decay * y_ref + gain * x_prev + (1.0 - gain / h) * (x - x_prev);
            z_ref = decay * z_ref + (1.0 - decay) * x;
            assert_eq!(y, y_ref);
            assert_eq!(z, z_ref);
            x_prev = x;
        }
    }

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

    #[test]
    fn reset_starts_the_signal_afresh() {
        let mut d = DirtyDerivative::new(0.02);
        assert_eq!(d.tau_s(), 0.02);
        d.update(1e-3, Vector3::new(1.0, 1.0, 1.0));
        assert!(d.update(1e-3, Vector3::new(2.0, 2.0, 2.0)).x > 0.0);
        d.reset();
        // A jump across the reset reads 0: the first sample after it starts the signal again.
        assert_eq!(
            d.update(1e-3, Vector3::new(50.0, 0.0, 0.0)),
            Vector3::zeros()
        );
        assert!(d.update(1e-3, Vector3::new(50.0, 0.0, 0.0)).norm() < 1e-12);
    }
}
