//! The reward of a step.

/// The reward of one step (one control period):
///
/// ```text
/// r = −tracking·‖e_p‖ − velocity·‖e_v‖ − effort·‖a‖² / len(a)  (− crash, on the step that ends
///     in a collision, a non-finite state or command, or a fly-away)
/// ```
/// with `e_p`, `e_v` the position and velocity errors at the step's end (m, m/s) and `a` the
/// action as given (clipped to [−1, 1]; a NaN counts as 1). The reward is always finite: when
/// the errors are not (a state lost to NaN), the step's reward is the crash penalty and the
/// effort alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RewardWeights {
    /// Per metre of position error (default 1).
    pub tracking: f64,
    /// Per m/s of velocity error (default 0.1).
    pub velocity: f64,
    /// On the mean squared action (default 0.01).
    pub effort: f64,
    /// Once, on a crash (default 100).
    pub crash: f64,
}

impl Default for RewardWeights {
    fn default() -> Self {
        Self {
            tracking: 1.0,
            velocity: 0.1,
            effort: 0.01,
            crash: 100.0,
        }
    }
}

impl RewardWeights {
    /// The reward of a step ending with errors `position_error_m`, `velocity_error_m_s` after
    /// `action`, `crashed` or not.
    pub fn reward(
        &self,
        position_error_m: f64,
        velocity_error_m_s: f64,
        action: &[f64],
        crashed: bool,
    ) -> f64 {
        let n = action.len().max(1) as f64;
        let effort = action
            .iter()
            .map(|a| {
                let a = if a.is_nan() { 1.0 } else { a.clamp(-1.0, 1.0) };
                a * a
            })
            .sum::<f64>()
            / n;
        if !(position_error_m.is_finite() && velocity_error_m_s.is_finite()) {
            return -self.crash - self.effort * effort;
        }
        let mut r = -self.tracking * position_error_m
            - self.velocity * velocity_error_m_s
            - self.effort * effort;
        if crashed {
            r -= self.crash;
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reward_weighs_errors_effort_and_a_crash() {
        let w = RewardWeights::default();
        assert_eq!(w.reward(0.0, 0.0, &[0.0; 4], false), 0.0);
        let r = w.reward(2.0, 1.0, &[1.0, -1.0, 3.0, 0.0], false);
        assert!((r - (-2.0 - 0.1 - 0.01 * 0.75)).abs() < 1e-12);
        assert_eq!(w.reward(0.0, 0.0, &[0.0; 4], true), -100.0);
    }

    #[test]
    fn a_nan_action_or_a_lost_state_gives_a_finite_reward() {
        let w = RewardWeights::default();
        let nan = f64::NAN;
        assert_eq!(
            w.reward(0.0, 0.0, &[nan, 0.0, 0.0, 0.0], false),
            -0.01 * 0.25
        );
        assert_eq!(w.reward(nan, 1.0, &[0.0; 4], true), -100.0);
        assert_eq!(w.reward(1.0, f64::INFINITY, &[nan; 4], true), -100.0 - 0.01);
    }
}
