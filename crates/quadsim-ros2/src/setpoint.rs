//! [`SetpointTrajectory`]: the world's controller's reference made of a ROS 2 node's set-points.

use std::sync::{Arc, Mutex, PoisonError};

use nalgebra::{Vector3, Vector4};
use quadsim_core::{FlatOutput, Trajectory};

use crate::input::Setpoint;

/// Position and yaw together: `(x, y, z, ψ)`.
type Pose4 = Vector4<f64>;

fn pose4(position: &Vector3<f64>, yaw_rad: f64) -> Pose4 {
    Pose4::new(position.x, position.y, position.z, yaw_rad)
}

/// The set-point stream so far: the last four control points of a uniform cubic B-spline (the
/// newest last), the time the newest came and the period before it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stream {
    points: [Pose4; 4],
    /// When the newest control point came, s.
    newest_s: f64,
    /// The period it closed, s (0 while the start is held).
    period_s: f64,
    /// Whether a set-point came yet.
    started: bool,
}

impl Stream {
    /// Pose, rate and second derivative of the spline at `t_s` (past its segment's end: on
    /// along the end's rate).
    fn pose(&self, t_s: f64) -> (Pose4, Pose4, Pose4) {
        let [p0, p1, p2, p3] = self.points;
        if self.period_s <= 0.0 {
            // No segment yet: the end of the one the next set-point starts from.
            return ((p1 + p2 * 4.0 + p3) / 6.0, Pose4::zeros(), Pose4::zeros());
        }
        let h = self.period_s;
        let u_raw = (t_s - self.newest_s) / h;
        let u = u_raw.clamp(0.0, 1.0);
        let (u2, u3, w) = (u * u, u * u * u, 1.0 - u);
        let p = (p0 * (w * w * w)
            + p1 * (3.0 * u3 - 6.0 * u2 + 4.0)
            + p2 * (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0)
            + p3 * u3)
            / 6.0;
        let v = (p0 * (-3.0 * w * w)
            + p1 * (9.0 * u2 - 12.0 * u)
            + p2 * (-9.0 * u2 + 6.0 * u + 3.0)
            + p3 * (3.0 * u2))
            / (6.0 * h);
        if u_raw > 1.0 {
            return (p + v * ((u_raw - 1.0) * h), v, Pose4::zeros());
        }
        let a = (p0 * (6.0 * w) + p1 * (18.0 * u - 12.0) + p2 * (-18.0 * u + 6.0) + p3 * (6.0 * u))
            / (6.0 * h * h);
        (p, v, a)
    }

    fn sample(&self, t_s: f64) -> FlatOutput {
        let (p, v, a) = self.pose(t_s);
        FlatOutput {
            position_world: p.xyz(),
            velocity_world: v.xyz(),
            acceleration_world: a.xyz(),
            jerk_world: Vector3::zeros(),
            yaw_rad: p.w,
            yaw_rate_rad_s: v.w,
        }
    }
}

/// A reference flown through set-points, continuous to the acceleration whatever their rate:
/// the set-points are the control points of a uniform cubic B-spline, one segment a set-point
/// period, so the reference follows them smoothly about two periods behind (40 ms at 50 Hz; a
/// constant-velocity stream is flown exactly, at its speed, that much later). A velocity
/// set-point adds the control point that far along from the last one. A yaw turns the short
/// way. The first set-point moves the reference by a sixth of its distance from the start
/// (nothing for a node that starts where the vehicle is), then the spline takes it on. Past the newest segment (no set-point came when one was due) the reference goes on at
/// the rate it had; before the first set-point, the start is held.
///
/// The trajectory and the [`SetpointHandle`] that feeds it share one cell.
#[derive(Debug, Clone)]
pub struct SetpointTrajectory {
    stream: Arc<Mutex<Stream>>,
}

/// Feeds set-points to the [`SetpointTrajectory`] it was made with.
#[derive(Debug, Clone)]
pub struct SetpointHandle {
    stream: Arc<Mutex<Stream>>,
}

impl SetpointTrajectory {
    /// A trajectory holding `start`'s position and yaw (still) until the first set-point, and
    /// its handle.
    pub fn new(start: &FlatOutput) -> (Self, SetpointHandle) {
        let held = pose4(&start.position_world, start.yaw_rad);
        let stream = Arc::new(Mutex::new(Stream {
            points: [held; 4],
            newest_s: 0.0,
            period_s: 0.0,
            started: false,
        }));
        (
            Self {
                stream: stream.clone(),
            },
            SetpointHandle { stream },
        )
    }
}

impl Trajectory for SetpointTrajectory {
    fn name(&self) -> &str {
        "ros2_setpoints"
    }

    fn sample(&self, t_s: f64) -> FlatOutput {
        self.stream
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .sample(t_s)
    }
}

/// `yaw` moved by whole turns to within half a turn of `near`.
fn unwrap_near(yaw: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    yaw - ((yaw - near) / tau).round() * tau
}

impl SetpointHandle {
    /// `setpoint` came at `time_s`.
    pub fn set(&self, setpoint: &Setpoint, time_s: f64) {
        let mut s = self.stream.lock().unwrap_or_else(PoisonError::into_inner);
        let period_s = if s.started {
            (time_s - s.newest_s).max(0.0)
        } else {
            0.0
        };
        let last = s.points[3];
        let point = match *setpoint {
            Setpoint::Pose {
                position_world,
                yaw_rad,
            } => pose4(&position_world, unwrap_near(yaw_rad, last.w)),
            Setpoint::Velocity {
                velocity_world,
                yaw_rate_rad_s,
            } => last + pose4(&velocity_world, yaw_rate_rad_s) * period_s,
        };
        if s.started && period_s > 0.0 {
            s.points = [s.points[1], s.points[2], s.points[3], point];
            s.period_s = period_s;
        } else {
            // The first (or a repeated) set-point replaces the newest control point.
            s.points[3] = point;
        }
        s.newest_s = time_s;
        s.started = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: f64, yaw_rad: f64) -> Setpoint {
        Setpoint::Pose {
            position_world: Vector3::new(x, 0.0, 1.0),
            yaw_rad,
        }
    }

    #[test]
    fn a_stream_of_position_setpoints_is_flown_smoothly_two_periods_behind() {
        let start = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0);
        let (trajectory, handle) = SetpointTrajectory::new(&start);
        assert_eq!(trajectory.sample(0.5), start);
        // Set-points at 50 Hz along x at 1 m/s from t = 1 s, starting where the vehicle is.
        for k in 0..100 {
            let t = 1.0 + 0.02 * f64::from(k);
            let before = trajectory.sample(t);
            handle.set(&pose(0.02 * f64::from(k), 0.0), t);
            let after = trajectory.sample(t);
            // Continuous to the acceleration where a set-point comes.
            assert!((after.position_world - before.position_world).norm() < 1e-12);
            assert!((after.velocity_world - before.velocity_world).norm() < 1e-12);
            assert!((after.acceleration_world - before.acceleration_world).norm() < 1e-9);
        }
        // The last came at 2.98 s (x = 1.98): the reference is at x = 1.94, at 1 m/s.
        let r = trajectory.sample(2.98);
        assert!((r.position_world.x - 1.94).abs() < 1e-9, "{r:?}");
        assert!((r.velocity_world.x - 1.0).abs() < 1e-9, "{r:?}");
        assert!(r.acceleration_world.norm() < 1e-9, "{r:?}");
        // No set-point since: on at 1 m/s from the segment's end (x = 1.96 at 3.0 s).
        let r = trajectory.sample(3.5);
        assert!((r.position_world.x - 2.46).abs() < 1e-9, "{r:?}");
    }

    #[test]
    fn velocity_setpoints_integrate_and_yaw_turns_the_short_way() {
        let start = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 3.0);
        let (trajectory, handle) = SetpointTrajectory::new(&start);
        for k in 0..10 {
            handle.set(&pose(0.0, -3.0), 0.02 * f64::from(k));
        }
        // −3.0 rad is 0.28 rad the other way round from 3.0, not 6 rad.
        let r = trajectory.sample(0.18);
        assert!(
            (r.yaw_rad - (-3.0 + std::f64::consts::TAU)).abs() < 1e-9,
            "{r:?}"
        );
        let velocity = Setpoint::Velocity {
            velocity_world: Vector3::new(0.0, 2.0, 0.0),
            yaw_rate_rad_s: 0.0,
        };
        for k in 10..100 {
            handle.set(&velocity, 0.02 * f64::from(k));
        }
        // Control points 0.04 m apart from t = 0.2 s, y_k = 2 (t_k − 0.18); the reference two
        // periods behind: at the last one's time (1.98 s), y = 2 (1.98 − 0.22).
        let r = trajectory.sample(1.98);
        assert!((r.position_world.y - 3.52).abs() < 1e-9, "{r:?}");
        assert!((r.velocity_world.y - 2.0).abs() < 1e-9, "{r:?}");
    }
}
