//! [`StickPilot`]: quadsim's outer loop for a firmware flying in acro (rate) mode: position and
//! attitude in, sticks out — the collective thrust as throttle, body rates as roll, pitch and
//! yaw sticks — as a pilot (or gym-pybullet-drones' Betaflight example) would fly it.

use nalgebra::{Matrix3, Vector3};
use quadsim_core::{FlatOutput, VehicleState};

/// A roll-rate step flown in place of the attitude loop's roll command, to measure the
/// firmware's rate loop: `rate_rad_s` from `at_s` for `duration_s`, then its opposite for as
/// long (the attitude comes back level), then the attitude loop again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateStep {
    /// When the step starts, s.
    pub at_s: f64,
    /// The commanded roll rate, rad/s (body forward axis; positive: right side down).
    pub rate_rad_s: f64,
    /// How long each half lasts, s.
    pub duration_s: f64,
}

impl RateStep {
    /// The commanded roll rate at `t_s`, if the step is on.
    pub fn roll_rate_at(&self, t_s: f64) -> Option<f64> {
        let since = t_s - self.at_s;
        if (0.0..self.duration_s).contains(&since) {
            Some(self.rate_rad_s)
        } else if (self.duration_s..2.0 * self.duration_s).contains(&since) {
            Some(-self.rate_rad_s)
        } else {
            None
        }
    }
}

/// What the pilot commands: the firmware's sticks and what they mean.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sticks {
    /// The 16 RC channels, µs (AETR: roll, pitch, throttle, yaw, AUX1 = arm, …).
    pub channels_us: [u16; 16],
    /// The body rates asked for, FLU, rad/s.
    pub rates_body: Vector3<f64>,
    /// The collective thrust asked for, N.
    pub thrust_n: f64,
}

/// The outer loop: a PD on position (with an integral on height, for the throttle curve the
/// firmware puts between the stick and its motors), the tilt that gives the wanted
/// acceleration, and body rates proportional to the attitude error (the geometric attitude
/// error of Lee et al.), as sticks of the firmware's linear rates (`rc_rate = srate`, no expo:
/// full stick is `max_rate_rad_s`).
#[derive(Debug, Clone, PartialEq)]
pub struct StickPilot {
    /// Arm (AUX1 high) from this time on, s: after the firmware's boot grace and gyro
    /// calibration, counted on its clock, which runs on the packets' timestamps.
    pub arm_at_s: f64,
    /// Full-stick body rate of the firmware's rates, rad/s.
    pub max_rate_rad_s: f64,
    /// Position gain, 1/s².
    pub position_gain: f64,
    /// Velocity gain, 1/s.
    pub velocity_gain: f64,
    /// Height integral gain, 1/s³.
    pub height_integral_gain: f64,
    /// Body rate per radian of attitude error, 1/s.
    pub attitude_gain: f64,
    /// The largest tilt asked for, rad.
    pub max_tilt_rad: f64,
    /// A roll-rate step to measure the rate loop.
    pub rate_step: Option<RateStep>,
    mass_kg: f64,
    max_thrust_n: f64,
    gravity_m_s2: f64,
    height_integral: f64,
}

impl StickPilot {
    /// A pilot for a vehicle of `mass_kg` whose rotors give `max_thrust_n` together.
    pub fn new(mass_kg: f64, max_thrust_n: f64, gravity_m_s2: f64) -> Self {
        Self {
            arm_at_s: 6.0,
            max_rate_rad_s: 500f64.to_radians(),
            position_gain: 3.0,
            velocity_gain: 3.0,
            height_integral_gain: 1.0,
            attitude_gain: 6.0,
            max_tilt_rad: 0.5,
            rate_step: None,
            mass_kg,
            max_thrust_n,
            gravity_m_s2,
            height_integral: 0.0,
        }
    }

    /// The sticks at `t_s` (after `dt_s` since the last call) for the true `state` and the
    /// `reference`; `armed` when the firmware spins its motors.
    pub fn sticks(
        &mut self,
        t_s: f64,
        dt_s: f64,
        state: &VehicleState,
        reference: &FlatOutput,
        armed: bool,
    ) -> Sticks {
        let mut channels_us = [1000u16; 16];
        channels_us[0] = 1500;
        channels_us[1] = 1500;
        channels_us[3] = 1500;
        channels_us[4] = if t_s >= self.arm_at_s { 1500 } else { 1000 };
        if !armed {
            self.height_integral = 0.0;
            return Sticks {
                channels_us,
                ..Sticks::default()
            };
        }
        let g = self.gravity_m_s2;
        let e_p = reference.position_world - state.position_world;
        let e_v = reference.velocity_world - state.velocity_world;
        self.height_integral = (self.height_integral + e_p.z * dt_s).clamp(-2.0, 2.0);
        let mut a = self.position_gain * e_p
            + self.velocity_gain * e_v
            + reference.acceleration_world
            + Vector3::new(
                0.0,
                0.0,
                g + self.height_integral_gain * self.height_integral,
            );
        // No more tilt than the limit, no less than 0.2 g up.
        a.z = a.z.max(0.2 * g);
        let horizontal = Vector3::new(a.x, a.y, 0.0);
        let max_horizontal = a.z * self.max_tilt_rad.tan();
        if horizontal.norm() > max_horizontal {
            let h = horizontal * (max_horizontal / horizontal.norm());
            a.x = h.x;
            a.y = h.y;
        }
        let rotation = state.attitude.to_rotation_matrix().into_inner();
        let b3 = rotation.column(2).into_owned();
        let thrust_n = (self.mass_kg * a.dot(&b3)).clamp(0.0, self.max_thrust_n);
        let desired = desired_rotation(&a, reference.yaw_rad);
        let e = desired.transpose() * rotation - rotation.transpose() * desired;
        let e_r = 0.5 * Vector3::new(e[(2, 1)], e[(0, 2)], e[(1, 0)]);
        let mut rates_body = -self.attitude_gain * e_r;
        if let Some(roll) = self.rate_step.and_then(|s| s.roll_rate_at(t_s)) {
            rates_body.x = roll;
        }
        let stick = |rate: f64| {
            let x = (rate / self.max_rate_rad_s).clamp(-1.0, 1.0);
            (1500.0 + 500.0 * x).round() as u16
        };
        // The firmware's roll and pitch are quadsim's rates about forward and left; its yaw is
        // clockwise from above (nose right), quadsim's counter-clockwise.
        channels_us[0] = stick(rates_body.x);
        channels_us[1] = stick(rates_body.y);
        channels_us[3] = stick(-rates_body.z);
        // Equal motors: the thrust goes with the square of the motor output.
        let output = (thrust_n / self.max_thrust_n).sqrt();
        channels_us[2] = (1000.0 + 1000.0 * output).round().clamp(1000.0, 2000.0) as u16;
        Sticks {
            channels_us,
            rates_body,
            thrust_n,
        }
    }
}

/// The rotation whose z axis is along `acceleration` and whose x axis points as near `yaw_rad`
/// as it can.
fn desired_rotation(acceleration: &Vector3<f64>, yaw_rad: f64) -> Matrix3<f64> {
    let b3 = acceleration.normalize();
    let heading = Vector3::new(yaw_rad.cos(), yaw_rad.sin(), 0.0);
    let b2 = b3.cross(&heading).normalize();
    let b1 = b2.cross(&b3);
    Matrix3::from_columns(&[b1, b2, b3])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pilot() -> StickPilot {
        StickPilot::new(1.5, 41.4, 9.80665)
    }

    #[test]
    fn disarmed_until_the_arming_time_and_level_at_hover() {
        let mut p = pilot();
        let state = VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        let reference = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0);
        let s = p.sticks(1.0, 0.001, &state, &reference, false);
        assert_eq!(&s.channels_us[..5], &[1500, 1500, 1000, 1500, 1000]);
        let s = p.sticks(7.0, 0.001, &state, &reference, true);
        assert_eq!(s.channels_us[4], 1500);
        assert_eq!(&s.channels_us[..2], &[1500, 1500]);
        assert_eq!(s.channels_us[3], 1500);
        // Hover: m g of 41.4 N is 0.355, an output of 0.596.
        assert!((s.thrust_n - 1.5 * 9.80665).abs() < 1e-9);
        assert_eq!(s.channels_us[2], 1596);
    }

    #[test]
    fn a_target_to_the_right_rolls_right_side_down_and_ahead_pitches_nose_down() {
        let mut p = pilot();
        let state = VehicleState::at_rest(Vector3::zeros());
        let right = FlatOutput::stationary(Vector3::new(0.0, -1.0, 0.0), 0.0);
        // Facing +x (east), the target 1 m to the right (−y): right side down is +x roll.
        let s = p.sticks(7.0, 0.001, &state, &right, true);
        assert!(s.rates_body.x > 0.0 && s.channels_us[0] > 1500, "{s:?}");
        // Ahead (+x): nose down is +y in FLU, the firmware's positive pitch.
        let ahead = FlatOutput::stationary(Vector3::new(1.0, 0.0, 0.0), 0.0);
        let s = p.sticks(7.0, 0.001, &state, &ahead, true);
        assert!(s.rates_body.y > 0.0 && s.channels_us[1] > 1500, "{s:?}");
        // A yaw to the left (counter-clockwise) is a left yaw stick.
        let left = FlatOutput::stationary(Vector3::zeros(), 0.5);
        let s = p.sticks(7.0, 0.001, &state, &left, true);
        assert!(s.rates_body.z > 0.0 && s.channels_us[3] < 1500, "{s:?}");
    }

    #[test]
    fn the_rate_step_overrides_the_roll_command_then_reverses() {
        let step = RateStep {
            at_s: 10.0,
            rate_rad_s: 2.0,
            duration_s: 0.2,
        };
        assert_eq!(step.roll_rate_at(9.99), None);
        assert_eq!(step.roll_rate_at(10.1), Some(2.0));
        assert_eq!(step.roll_rate_at(10.3), Some(-2.0));
        assert_eq!(step.roll_rate_at(10.4), None);
    }
}
