//! [`ClockMode`]: how sim time and the node's commands go together.

use std::time::Duration;

/// How the run's sim time advances against the ROS 2 node on the other side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClockMode {
    /// Each exchange period waits for the node's command stamped with that period's time (the
    /// stamp of the `/clock`, `odom` and `imu` it answers); a node silent for `timeout` of wall
    /// time ends the run `node_silent`. The same world, seed and node give the same flight.
    Lockstep {
        /// How long to wait for a command, wall clock.
        timeout: Duration,
    },
    /// Sim time follows the wall clock; the last command received is held.
    RealTime,
    /// As fast as the machine goes; the last command received is held.
    AsFastAsPossible,
}

impl ClockMode {
    /// Lockstep with a 10 s time-out.
    pub const LOCKSTEP: ClockMode = ClockMode::Lockstep {
        timeout: Duration::from_secs(10),
    };

    /// Its name on the command line: `lockstep`, `real_time`, `fast`.
    pub fn name(&self) -> &'static str {
        match self {
            ClockMode::Lockstep { .. } => "lockstep",
            ClockMode::RealTime => "real_time",
            ClockMode::AsFastAsPossible => "fast",
        }
    }
}
