//! The ROS 2 messages quadsim publishes and takes, as serde structs whose field order is the
//! `.msg` definition's (CDR encodes fields in order, without names), in modules named after
//! their ROS packages.

mod covariance;
pub mod definitions;
pub mod diagnostic_msgs;
pub mod geometry_msgs;
pub mod nav_msgs;
pub mod rosgraph_msgs;
pub mod sensor_msgs;
pub mod std_msgs;
pub mod tf2_msgs;
pub mod visualization_msgs;

pub use covariance::{Covariance3, Covariance6};
pub use ros2_client::builtin_interfaces::Time;

/// A message type's ROS name: `package/msg/Name` (for the DDS type name
/// `package::msg::dds_::Name_`).
pub trait RosMessage: serde::Serialize + std::fmt::Debug {
    /// The ROS package, `geometry_msgs`.
    const PACKAGE: &'static str;
    /// The type's name in it, `PoseStamped`.
    const NAME: &'static str;
}

macro_rules! ros_message {
    ($ty:ty, $package:literal, $name:literal) => {
        impl $crate::msg::RosMessage for $ty {
            const PACKAGE: &'static str = $package;
            const NAME: &'static str = $name;
        }
    };
}
pub(crate) use ros_message;

/// The ROS time of a simulated time: nanoseconds from the run's start, rounded to the nearest.
pub fn time_from_s(time_s: f64) -> Time {
    Time::from_nanos((time_s * 1e9).round() as i64)
}

/// The simulated time of a ROS time, s.
pub fn s_from_time(time: &Time) -> f64 {
    time.to_nanos() as f64 * 1e-9
}
