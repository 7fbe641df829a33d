//! [`SetpointTrajectory`]: the world's controller's reference made of a ROS 2 node's set-points.

use std::sync::{Arc, Mutex, PoisonError};

use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

use crate::input::Setpoint;

/// The set-point stream so far: the reference at any time from the last set-point (and, for
/// positions, the velocity the last two imply).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stream {
    /// The reference when the last set-point came.
    anchor: FlatOutput,
    /// When, s.
    anchor_time_s: f64,
    /// The last position set-point and its time (for the next one's velocity).
    last_pose: Option<(Vector3<f64>, f64)>,
}

impl Stream {
    fn sample(&self, t_s: f64) -> FlatOutput {
        let dt = (t_s - self.anchor_time_s).max(0.0);
        let a = &self.anchor;
        FlatOutput {
            position_world: a.position_world + a.velocity_world * dt,
            yaw_rad: a.yaw_rad + a.yaw_rate_rad_s * dt,
            ..*a
        }
    }
}

/// A reference flown through set-points: a position set-point is the reference from its time
/// on, moving on at the velocity from the previous position set-point to it (a stream of
/// set-points along a path is flown with its speed as feed-forward; a lone set-point is held
/// still); a velocity set-point moves the reference from where it is at that velocity and yaw
/// rate. Before the first set-point, the world's reference at the start is held.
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
    /// A trajectory holding `start` (still) until the first set-point, and its handle.
    pub fn new(start: &FlatOutput) -> (Self, SetpointHandle) {
        let stream = Arc::new(Mutex::new(Stream {
            anchor: FlatOutput::stationary(start.position_world, start.yaw_rad),
            anchor_time_s: 0.0,
            last_pose: None,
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

impl SetpointHandle {
    /// `setpoint` holds from `time_s` on.
    pub fn set(&self, setpoint: &Setpoint, time_s: f64) {
        let mut s = self.stream.lock().unwrap_or_else(PoisonError::into_inner);
        let now = s.sample(time_s);
        match *setpoint {
            Setpoint::Pose {
                position_world,
                yaw_rad,
            } => {
                let velocity_world = match s.last_pose {
                    Some((p, t)) if time_s > t => (position_world - p) / (time_s - t),
                    _ => Vector3::zeros(),
                };
                s.anchor = FlatOutput {
                    velocity_world,
                    ..FlatOutput::stationary(position_world, yaw_rad)
                };
                s.last_pose = Some((position_world, time_s));
            }
            Setpoint::Velocity {
                velocity_world,
                yaw_rate_rad_s,
            } => {
                s.anchor = FlatOutput {
                    velocity_world,
                    yaw_rate_rad_s,
                    ..FlatOutput::stationary(now.position_world, now.yaw_rad)
                };
                s.last_pose = None;
            }
        }
        s.anchor_time_s = time_s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_setpoints_carry_their_speed_and_velocity_setpoints_integrate() {
        let start = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0);
        let (trajectory, handle) = SetpointTrajectory::new(&start);
        assert_eq!(trajectory.sample(3.0), start);
        let pose = |x: f64| Setpoint::Pose {
            position_world: Vector3::new(x, 0.0, 1.0),
            yaw_rad: 0.0,
        };
        handle.set(&pose(0.0), 1.0);
        assert_eq!(trajectory.sample(1.5).position_world.x, 0.0);
        handle.set(&pose(0.1), 1.1);
        let r = trajectory.sample(1.15);
        assert!((r.velocity_world.x - 1.0).abs() < 1e-9, "{r:?}");
        assert!((r.position_world.x - 0.15).abs() < 1e-9, "{r:?}");
        handle.set(
            &Setpoint::Velocity {
                velocity_world: Vector3::new(0.0, 2.0, 0.0),
                yaw_rate_rad_s: 0.5,
            },
            2.0,
        );
        let r = trajectory.sample(3.0);
        assert!(
            (r.position_world - Vector3::new(1.0, 2.0, 1.0)).norm() < 1e-9,
            "{r:?}"
        );
        assert!((r.yaw_rad - 0.5).abs() < 1e-12);
    }
}
