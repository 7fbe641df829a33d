//! When the tracking error is outside the funnel: the one rule that the funnel controller's
//! counters, the metrics and the log's violation events all apply.

/// Whether an error `error_m` is outside a funnel of bound `bound_m` (m): `|e| ≥ B`. The funnel
/// is open, `|e| < B`, so reaching the bound is already a violation; a NaN error (or bound) is
/// outside.
pub fn outside_funnel(error_m: f64, bound_m: f64) -> bool {
    error_m.abs() >= bound_m || error_m.is_nan() || bound_m.is_nan()
}

/// Per-axis watch of the funnel that reports each *entry* into violation once: an axis counts
/// again only after its error has come back inside.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FunnelWatch {
    outside: [bool; 3],
}

impl FunnelWatch {
    /// A watch with every axis inside.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes the error and bound of one sample (x, y, z, m) and returns, per axis, whether the
    /// error has just left the funnel (outside now, inside at the previous sample).
    pub fn update(&mut self, error_m: [f64; 3], bound_m: [f64; 3]) -> [bool; 3] {
        let mut entered = [false; 3];
        for axis in 0..3 {
            let outside = outside_funnel(error_m[axis], bound_m[axis]);
            entered[axis] = outside && !self.outside[axis];
            self.outside[axis] = outside;
        }
        entered
    }

    /// Per axis, whether the last sample was outside.
    pub fn outside(&self) -> [bool; 3] {
        self.outside
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_itself_is_outside_and_nan_is_outside() {
        assert!(!outside_funnel(0.999, 1.0));
        assert!(!outside_funnel(-0.999, 1.0));
        assert!(outside_funnel(1.0, 1.0));
        assert!(outside_funnel(-1.0, 1.0));
        assert!(outside_funnel(f64::NAN, 1.0));
    }

    #[test]
    fn an_entry_is_reported_once_per_excursion() {
        let mut w = FunnelWatch::new();
        let b = [1.0; 3];
        assert_eq!(w.update([0.5, 0.0, 0.0], b), [false; 3]);
        assert_eq!(w.update([1.5, 0.0, 0.0], b), [true, false, false]);
        assert_eq!(w.update([1.6, 0.0, -2.0], b), [false, false, true]);
        assert_eq!(w.outside(), [true, false, true]);
        assert_eq!(w.update([0.2, 0.0, -2.0], b), [false; 3]);
        assert_eq!(w.update([1.2, 0.0, 0.0], b), [true, false, false]);
    }
}
