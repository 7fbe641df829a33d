//! `sensor_msgs`: the IMU.

use serde::{Deserialize, Serialize};

use super::geometry_msgs::{Quaternion, Vector3};
use super::std_msgs::Header;
use super::{Covariance3, ros_message};

/// `sensor_msgs/Imu`: orientation, angular velocity and linear acceleration in the IMU's frame;
/// the acceleration is the specific force (REP 145: `+g` up at rest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp and the IMU's frame.
    pub header: Header,
    /// The orientation (the frame's, in the world).
    pub orientation: Quaternion,
    /// Its covariance (`-1` first: unknown).
    pub orientation_covariance: Covariance3,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3,
    /// Its covariance.
    pub angular_velocity_covariance: Covariance3,
    /// Specific force, m/s².
    pub linear_acceleration: Vector3,
    /// Its covariance.
    pub linear_acceleration_covariance: Covariance3,
}

ros_message!(Imu, "sensor_msgs", "Imu");
