//! How a rate becomes whole physics steps: the one rule every part of quadsim that runs at a
//! rate of its own (controllers, sensors, the estimator's covariance, the log's data channels)
//! goes by.

/// The period of a rate measured in physics steps, before it is made a whole number.
///
/// ```
/// use quadsim_core::PeriodSteps;
///
/// // A 120 Hz motion-capture system on a 1 kHz simulation samples every 8 steps (at 125 Hz) …
/// assert_eq!(PeriodSteps::of(120.0, 1e-3).nearest(), 8);
/// // … but a 120 Hz controller must divide the physics rate exactly, and does not.
/// assert_eq!(PeriodSteps::of(120.0, 1e-3).exact(), None);
/// assert_eq!(PeriodSteps::of(500.0, 1e-3).exact(), Some(2));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodSteps {
    /// `(1 / rate) / dt`.
    ratio: f64,
}

impl PeriodSteps {
    /// The period of `rate_hz` in physics steps of `dt_s`.
    pub fn of(rate_hz: f64, dt_s: f64) -> Self {
        Self {
            ratio: (1.0 / rate_hz) / dt_s,
        }
    }

    /// The nearest whole number of steps, at least one: what a sensor samples on (its rate is
    /// then the nearest the physics step allows).
    pub fn nearest(self) -> u64 {
        self.ratio.round().max(1.0) as u64
    }

    /// The whole number of steps when the period is one (within 1e-9, relative), else `None`:
    /// what a rate that must divide the physics rate (a controller's, an IMU's) is held to.
    pub fn exact(self) -> Option<u64> {
        let rounded = self.ratio.round();
        (self.ratio.is_finite()
            && rounded >= 1.0
            && (self.ratio - rounded).abs() <= 1e-9 * self.ratio)
            .then_some(rounded as u64)
    }
}

/// A latency in whole physics steps of `dt_s`: the nearest, zero allowed (a reading delivered
/// the step it is taken). What a delayed sensor holds its readings for.
///
/// ```
/// use quadsim_core::delay_steps;
///
/// assert_eq!(delay_steps(0.0, 1e-3), 0);
/// assert_eq!(delay_steps(0.0204, 1e-3), 20);
/// ```
pub fn delay_steps(latency_s: f64, dt_s: f64) -> u64 {
    (latency_s / dt_s).round().max(0.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_that_divide_are_exact_and_the_others_round_to_the_nearest_step() {
        assert_eq!(PeriodSteps::of(1000.0, 1e-3).exact(), Some(1));
        assert_eq!(PeriodSteps::of(250.0, 1e-3).exact(), Some(4));
        assert_eq!(PeriodSteps::of(300.0, 1e-3).exact(), None);
        assert_eq!(PeriodSteps::of(300.0, 1e-3).nearest(), 3);
        // Faster than the physics: one step at the most often, and never exact.
        assert_eq!(PeriodSteps::of(5000.0, 1e-3).nearest(), 1);
        assert_eq!(PeriodSteps::of(5000.0, 1e-3).exact(), None);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(PeriodSteps::of(bad, 1e-3).exact(), None, "{bad}");
        }
    }
}
