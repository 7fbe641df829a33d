//! `rosgraph_msgs`: the clock.

use serde::{Deserialize, Serialize};

use super::{Time, ros_message};

/// `rosgraph_msgs/Clock`: the sim time, on `/clock` (what `use_sim_time` nodes follow).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// The time now.
    pub clock: Time,
}

ros_message!(Clock, "rosgraph_msgs", "Clock");
