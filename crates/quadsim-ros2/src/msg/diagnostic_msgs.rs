//! `diagnostic_msgs`: the run's state (outcome, funnel margin, contacts) as key-value pairs.

use serde::{Deserialize, Serialize};

use super::ros_message;
use super::std_msgs::Header;

/// `diagnostic_msgs/KeyValue`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KeyValue {
    /// The key.
    pub key: String,
    /// The value, as text.
    pub value: String,
}

/// `diagnostic_msgs/DiagnosticStatus`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// `OK` 0, `WARN` 1, `ERROR` 2, `STALE` 3.
    pub level: u8,
    /// What it is about.
    pub name: String,
    /// In words.
    pub message: String,
    /// The hardware (the vehicle's name).
    pub hardware_id: String,
    /// The values.
    pub values: Vec<KeyValue>,
}

/// `diagnostic_msgs/DiagnosticArray`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// Stamp.
    pub header: Header,
    /// The statuses.
    pub status: Vec<DiagnosticStatus>,
}

ros_message!(DiagnosticArray, "diagnostic_msgs", "DiagnosticArray");
