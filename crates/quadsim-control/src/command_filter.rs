//! [`CommandFilter`]: the second-order command filter of command-filtered backstepping, used as
//! a differentiator that rolls noise off.

use nalgebra::Vector3;

/// `ẍ_f = ω² (x − x_f) − 2ζω ẋ_f`: `x_f` follows the signal through a second-order low-pass
/// and `ẋ_f` is the derivative estimate (Farrell, Polycarpou, Sharma, Dong, "Command filtered
/// backstepping", IEEE TAC 54(6), 2009). Unlike the dirty derivative `s/(τs + 1)`, whose gain
/// at high frequency is a flat `1/τ`, the estimate `sω²/(s² + 2ζωs + ω²)` falls as `ω²/s` above
/// `ω`: white measurement noise is differentiated only up to the filter's bandwidth. A ramp's
/// slope is read exactly once the transient has passed.
///
/// Integrated with classic RK4 per sample, the input linear between samples; started at the
/// signal's first value (reads 0 at the first sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandFilter {
    omega_rad_s: f64,
    damping: f64,
    position: Vector3<f64>,
    rate: Vector3<f64>,
    previous: Vector3<f64>,
    started: bool,
}

impl CommandFilter {
    /// A filter of natural frequency `omega_rad_s` (> 0) and damping ratio `damping` (> 0).
    pub fn new(omega_rad_s: f64, damping: f64) -> Self {
        Self {
            omega_rad_s,
            damping,
            position: Vector3::zeros(),
            rate: Vector3::zeros(),
            previous: Vector3::zeros(),
            started: false,
        }
    }

    /// Forgets the signal: the next sample starts it again.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// The filtered signal `x_f`.
    pub fn filtered(&self) -> Vector3<f64> {
        self.position
    }

    /// Takes the sample `x` taken `dt_s` after the previous one; returns the derivative estimate.
    pub fn update(&mut self, dt_s: f64, x: Vector3<f64>) -> Vector3<f64> {
        if !self.started {
            self.started = true;
            self.position = x;
            self.rate = Vector3::zeros();
            self.previous = x;
            return Vector3::zeros();
        }
        let (w2, c) = (
            self.omega_rad_s.powi(2),
            2.0 * self.damping * self.omega_rad_s,
        );
        let x0 = self.previous;
        let slope = x - x0;
        let f = |s: f64, p: &Vector3<f64>, v: &Vector3<f64>| {
            let input = x0 + slope * s;
            (*v, (input - p) * w2 - v * c)
        };
        let (p, v) = (self.position, self.rate);
        let (k1p, k1v) = f(0.0, &p, &v);
        let (k2p, k2v) = f(0.5, &(p + k1p * (0.5 * dt_s)), &(v + k1v * (0.5 * dt_s)));
        let (k3p, k3v) = f(0.5, &(p + k2p * (0.5 * dt_s)), &(v + k2v * (0.5 * dt_s)));
        let (k4p, k4v) = f(1.0, &(p + k3p * dt_s), &(v + k3v * dt_s));
        self.position = p + (k1p + k2p * 2.0 + k3p * 2.0 + k4p) * (dt_s / 6.0);
        self.rate = v + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt_s / 6.0);
        self.previous = x;
        self.rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadsim_core::SplitMix64;

    #[test]
    fn reads_a_ramps_slope_and_follows_a_slow_sinusoid() {
        let mut f = CommandFilter::new(50.0, 1.0);
        let slope = Vector3::new(2.0, -1.0, 0.5);
        assert_eq!(f.update(1e-3, Vector3::zeros()), Vector3::zeros());
        let mut out = Vector3::zeros();
        for k in 1..=1000 {
            out = f.update(1e-3, slope * (k as f64 * 1e-3));
        }
        assert!((out - slope).norm() < 1e-9, "{out}");
        let mut f = CommandFilter::new(50.0, 1.0);
        let mut worst: f64 = 0.0;
        for k in 0..5000 {
            let t = k as f64 * 1e-3;
            let out = f.update(1e-3, Vector3::new(t.sin(), 0.0, 0.0));
            if t > 0.3 {
                worst = worst.max((out.x - t.cos()).abs());
            }
        }
        // Phase lag 2ζ/ω = 0.04 s at 1 rad/s.
        assert!(worst < 0.045, "{worst}");
    }

    /// The reason it exists: on white noise its derivative is far quieter than the dirty
    /// derivative's of the same lag (2ζ/ω = τ): measured 0.30 of its RMS at 1 kHz (the dirty
    /// derivative passes white noise with a flat gain 1/τ up to the sampling rate).
    #[test]
    fn differentiates_white_noise_far_less_than_the_dirty_derivative() {
        let tau = 0.02;
        let mut filter = CommandFilter::new(2.0 / tau, 1.0);
        let mut dirty = crate::DirtyDerivative::new(tau);
        let mut rng = SplitMix64::new(1);
        let (mut sq_f, mut sq_d) = (0.0, 0.0);
        for _ in 0..100_000 {
            let x = Vector3::new(rng.normal(), 0.0, 0.0) * 1e-3;
            sq_f += filter.update(1e-3, x).x.powi(2);
            sq_d += dirty.update(1e-3, x).x.powi(2);
        }
        let ratio = (sq_f / sq_d).sqrt();
        assert!(
            ratio < 0.35,
            "command filter / dirty derivative noise = {ratio}"
        );
    }
}
