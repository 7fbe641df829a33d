//! The noise and the checks the ray-cast sensors (the depth camera, the lidar) share.

use quadsim_core::{OutOfRange, SplitMix64};

/// Dropout and Gaussian noise over a buffer of ray readings, one seeded stream for the whole
/// buffer in its order (the same readings and seed give the same result, bit for bit).
#[derive(Debug, Clone)]
pub(crate) struct RayNoise {
    rng: SplitMix64,
    dropout: f64,
}

impl RayNoise {
    pub(crate) fn new(rng: SplitMix64, dropout_probability: f64) -> Self {
        Self {
            rng,
            dropout: dropout_probability,
        }
    }

    pub(crate) fn drops(&self) -> bool {
        self.dropout > 0.0
    }

    /// Each finite reading `r` becomes NaN with the dropout probability, else `noisy(r, n)` with
    /// `n` standard normal (the ziggurat's); infinite readings (nothing within range, too near)
    /// stay. The readings to drop are found by their gaps, geometric with the dropout
    /// probability (one logarithm per dropped reading, not a draw per reading).
    pub(crate) fn apply(&mut self, readings: &mut [f32], noisy: impl Fn(f64, f64) -> f64) {
        let mut next_drop = self.gap();
        for r in readings.iter_mut().filter(|r| r.is_finite()) {
            if next_drop == 0 {
                *r = f32::NAN;
                next_drop = self.gap();
                continue;
            }
            next_drop -= 1;
            let n = crate::ziggurat::normal(&mut self.rng);
            *r = noisy(*r as f64, n).max(0.0) as f32;
        }
    }

    /// Readings kept before the next dropped one: `⌊ln U / ln(1 − p)⌋`, geometric on
    /// {0, 1, …} with success probability `p` (never, without dropout).
    fn gap(&mut self) -> u64 {
        if self.dropout <= 0.0 {
            return u64::MAX;
        }
        if self.dropout >= 1.0 {
            return 0;
        }
        let u = 1.0 - self.rng.next_unit();
        let g = (u.ln() / (-self.dropout).ln_1p()).floor();
        if g >= u64::MAX as f64 {
            u64::MAX
        } else {
            g as u64
        }
    }
}

/// A mount's `xyz` (m) and `rpy` (rad) must be finite.
pub(crate) fn check_mount(xyz: &[f64; 3], rpy: &[f64; 3]) -> Result<(), OutOfRange> {
    for (field, v) in [("xyz", xyz), ("rpy", rpy)] {
        OutOfRange::check(
            field,
            format!("{v:?}"),
            v.iter().all(|x| x.is_finite()),
            "three finite numbers",
        )?;
    }
    Ok(())
}

/// A probability must be in [0, 1].
pub(crate) fn check_probability(field: &str, p: f64) -> Result<(), OutOfRange> {
    OutOfRange::check(field, p, (0.0..=1.0).contains(&p), "a number from 0 to 1")
}
