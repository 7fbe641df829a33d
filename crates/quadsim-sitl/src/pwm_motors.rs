//! [`PwmMotors`]: the firmware's servo outputs (PWM pulse widths) as rotor thrusts.

use quadsim_core::{MAX_ROTORS, OutOfRange, RotorVec};

/// How servo outputs drive the rotors: output `channels[i]` (0-based: ArduPilot's `SERVO1` is 0)
/// drives quadsim's rotor `i`; a pulse of `pwm_min_us` stops it and `pwm_max_us` is full
/// throttle. A throttle `u` in [0, 1] commands the rotor speed `u · ω_max`, so the thrust is
/// `u² · T_max` (thrust goes with the square of the speed): the firmware's thrust curve that
/// linearises it exactly is ArduPilot's `MOT_THST_EXPO = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmMotors {
    /// The pulse that stops a rotor, µs (ArduPilot's `MOT_PWM_MIN`).
    pub pwm_min_us: u16,
    /// The pulse of full throttle, µs (`MOT_PWM_MAX`).
    pub pwm_max_us: u16,
    /// The servo output driving each rotor, in quadsim's rotor order.
    pub channels: [usize; MAX_ROTORS],
    /// How many rotors.
    pub rotors: usize,
}

impl PwmMotors {
    /// `rotors` rotors on outputs 1, 2, … in quadsim's rotor order (ArduPilot's quad X order
    /// for an iris-class model: front right, rear left, front left, rear right), pulses from
    /// 1000 to 2000 µs.
    pub fn in_order(rotors: usize) -> Self {
        let mut channels = [0; MAX_ROTORS];
        for (k, c) in channels.iter_mut().enumerate() {
            *c = k;
        }
        Self {
            pwm_min_us: 1000,
            pwm_max_us: 2000,
            channels,
            rotors: rotors.min(MAX_ROTORS),
        }
    }

    /// Checks the pulse range and the channels (each below `channel_count`).
    ///
    /// # Errors
    /// [`OutOfRange`] naming the field.
    pub fn validate(&self, channel_count: usize) -> Result<(), OutOfRange> {
        if self.pwm_max_us <= self.pwm_min_us {
            return Err(OutOfRange::new(
                "pwm_max_us",
                f64::from(self.pwm_max_us),
                format!("more than pwm_min_us = {}", self.pwm_min_us),
            ));
        }
        for &c in &self.channels[..self.rotors] {
            if c >= channel_count {
                return Err(OutOfRange::new(
                    "channels",
                    c as f64,
                    format!("0 to {} (the firmware's servo outputs)", channel_count - 1),
                ));
            }
        }
        Ok(())
    }

    /// The throttle of one pulse, clamped to [0, 1].
    pub fn throttle(&self, pwm_us: u16) -> f64 {
        let span = f64::from(self.pwm_max_us) - f64::from(self.pwm_min_us);
        ((f64::from(pwm_us) - f64::from(self.pwm_min_us)) / span).clamp(0.0, 1.0)
    }

    /// The rotor thrusts, N, of the servo outputs `pwm_us`, for rotors of full thrust
    /// `max_thrust_n`.
    pub fn thrusts_n(&self, pwm_us: &[u16; 32], max_thrust_n: &RotorVec) -> RotorVec {
        let mut thrusts = RotorVec::zeros(self.rotors);
        for (i, t) in thrusts.as_mut_slice().iter_mut().enumerate() {
            *t = square_law_thrust_n(
                self.throttle(pwm_us[self.channels[i]]),
                max_thrust_n.as_slice()[i],
            );
        }
        thrusts
    }
}

/// A rotor's thrust, N, at the firmware's output `u` (0 to 1) for a full thrust `max_thrust_n`:
/// `u² T_max` (the output sets the rotor's speed, thrust goes with its square). Both firmwares'
/// motor outputs become thrusts through it.
pub(crate) fn square_law_thrust_n(u: f64, max_thrust_n: f64) -> f64 {
    u * u * max_thrust_n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulses_map_to_the_square_of_the_throttle() {
        let m = PwmMotors::in_order(4);
        let max = RotorVec::splat(4, 10.0);
        let mut pwm = [0u16; 32];
        pwm[..4].copy_from_slice(&[1000, 1500, 2000, 2200]);
        let t = m.thrusts_n(&pwm, &max);
        assert_eq!(t.as_slice(), &[0.0, 2.5, 10.0, 10.0]);
        assert_eq!(m.throttle(900), 0.0);
    }

    #[test]
    fn channels_pick_the_outputs() {
        let mut m = PwmMotors::in_order(4);
        m.channels[..4].copy_from_slice(&[3, 2, 1, 0]);
        let mut pwm = [1000u16; 32];
        pwm[3] = 2000;
        let t = m.thrusts_n(&pwm, &RotorVec::splat(4, 8.0));
        assert_eq!(t.as_slice(), &[8.0, 0.0, 0.0, 0.0]);
        assert!(m.validate(16).is_ok());
        m.channels[0] = 16;
        assert!(m.validate(16).unwrap_err().to_string().contains("channels"));
        let mut bad = PwmMotors::in_order(4);
        bad.pwm_max_us = 900;
        assert!(bad.validate(16).is_err());
    }
}
