//! `tf2_msgs`: the transform tree's message.

use serde::{Deserialize, Serialize};

use super::geometry_msgs::TransformStamped;
use super::ros_message;

/// `tf2_msgs/TFMessage`: on `/tf` and `/tf_static`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TFMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}

ros_message!(TFMessage, "tf2_msgs", "TFMessage");
