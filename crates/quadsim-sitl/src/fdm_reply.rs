//! [`FdmReply`]: the JSON line ArduPilot's JSON backend expects in answer to each frame.

use std::fmt::Write;

use nalgebra::{UnitQuaternion, Vector3};

use crate::frames;

/// The flight dynamics the firmware reads each frame, in quadsim's frames (REP 103: world ENU,
/// body FLU); [`FdmReply::write`] converts them to the firmware's (earth NED, body FRD).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightDynamics {
    /// Physics time, s (from the bridge's integer step counter, so that a repeated frame gets
    /// the very same time).
    pub time_s: f64,
    /// Body rates, FLU, rad/s (the gyroscope's reading).
    pub rates_body: Vector3<f64>,
    /// Specific force, FLU, m/s² (the accelerometer's reading: +g up at rest).
    pub specific_force_body: Vector3<f64>,
    /// Position, ENU, m.
    pub position_world: Vector3<f64>,
    /// Velocity, ENU, m/s.
    pub velocity_world: Vector3<f64>,
    /// Attitude, body (FLU) to world (ENU).
    pub attitude: UnitQuaternion<f64>,
}

/// One reply line, kept from frame to frame: writing it allocates only while its buffer grows
/// (the first frames).
#[derive(Debug, Clone, Default)]
pub struct FdmReply {
    line: String,
}

impl FdmReply {
    /// An empty reply with room for a line.
    pub fn new() -> Self {
        Self {
            line: String::with_capacity(512),
        }
    }

    /// Writes the line for `fdm`:
    /// `{"timestamp":…,"imu":{"gyro":[…],"accel_body":[…]},"position":[…],"velocity":[…],"quaternion":[w,x,y,z]}`
    /// followed by a newline, every number in Rust's shortest exact form. The attitude is sent as
    /// a quaternion, never as Euler angles, and no `no_time_sync` field is ever sent (it switches
    /// ArduPilot to an EKF that reads the truth).
    pub fn write(&mut self, fdm: &FlightDynamics) -> &str {
        let gyro = frames::frd_from_flu(&fdm.rates_body);
        let accel = frames::frd_from_flu(&fdm.specific_force_body);
        let position = frames::ned_from_enu(&fdm.position_world);
        let velocity = frames::ned_from_enu(&fdm.velocity_world);
        let q = frames::attitude_ned_frd_from_enu_flu(&fdm.attitude);
        self.line.clear();
        let v = |v: &Vector3<f64>| [v.x, v.y, v.z];
        // Writing into a String cannot fail.
        let _ = writeln!(
            self.line,
            "{{\"timestamp\":{},\"imu\":{{\"gyro\":{},\"accel_body\":{}}},\"position\":{},\
             \"velocity\":{},\"quaternion\":{}}}",
            fdm.time_s,
            Array(&v(&gyro)),
            Array(&v(&accel)),
            Array(&v(&position)),
            Array(&v(&velocity)),
            Array(&[q.w, q.i, q.j, q.k]),
        );
        &self.line
    }

    /// The line last written.
    pub fn line(&self) -> &str {
        &self.line
    }
}

/// A JSON array of numbers (non-finite values as `null`: JSON has no NaN).
struct Array<'a>(&'a [f64]);

impl std::fmt::Display for Array<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("[")?;
        for (k, x) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str(",")?;
            }
            if x.is_finite() {
                write!(f, "{x}")?;
            } else {
                f.write_str("null")?;
            }
        }
        f.write_str("]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at_rest_facing_north() -> FlightDynamics {
        FlightDynamics {
            time_s: 2.5,
            rates_body: Vector3::new(0.1, 0.2, 0.3),
            specific_force_body: Vector3::new(0.0, 0.0, 9.80665),
            position_world: Vector3::new(1.0, 2.0, 3.0),
            velocity_world: Vector3::new(-0.5, 0.25, 1.0),
            attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        }
    }

    /// The numbers of the array that follows `key` in `line`.
    fn array(line: &str, key: &str) -> Vec<f64> {
        let start = line.find(&format!("\"{key}\":[")).expect("the key") + key.len() + 4;
        let end = start + line[start..].find(']').expect("the array's end");
        line[start..end]
            .split(',')
            .map(|x| x.parse().expect("a number"))
            .collect()
    }

    #[test]
    fn the_line_has_every_field_in_the_firmwares_frames() {
        let mut reply = FdmReply::new();
        let line = reply.write(&at_rest_facing_north()).to_string();
        assert!(line.ends_with('\n') && line.matches('\n').count() == 1);
        assert!(line.starts_with("{\"timestamp\":2.5,"));
        assert!(!line.contains("no_time_sync") && !line.contains("attitude"));
        assert_eq!(array(&line, "gyro"), vec![0.1, -0.2, -0.3]);
        assert_eq!(array(&line, "accel_body"), vec![0.0, -0.0, -9.80665]);
        assert_eq!(array(&line, "position"), vec![2.0, 1.0, -3.0]);
        assert_eq!(array(&line, "velocity"), vec![0.25, -0.5, -1.0]);
        // Facing north, level: the firmware's identity attitude.
        let q = array(&line, "quaternion");
        assert!(
            (q[0] - 1.0).abs() < 1e-12 && q[1..].iter().all(|x| x.abs() < 1e-12),
            "{q:?}"
        );
    }

    #[test]
    fn numbers_are_written_exactly_and_non_finite_ones_as_null() {
        let mut fdm = at_rest_facing_north();
        fdm.position_world.x = 0.1 + 0.2;
        fdm.velocity_world.y = f64::NAN;
        let mut reply = FdmReply::new();
        let line = reply.write(&fdm).to_string();
        assert_eq!(array(&line, "position")[1], 0.1 + 0.2);
        assert!(line.contains("\"velocity\":[null,"), "{line}");
    }
}
