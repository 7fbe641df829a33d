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

/// Who publishes `/clock`: shared by every vehicle of a swarm, it lets the first vehicle still
/// flying at each time publish it, once (a vehicle that dropped out no longer stops the clock);
/// a run's own (the default) publishes at every exchange.
#[derive(Debug, Clone)]
pub struct ClockPublisher {
    /// The latest time published, ns (`i64::MIN` before the first).
    last_ns: std::sync::Arc<std::sync::atomic::AtomicI64>,
}

impl Default for ClockPublisher {
    fn default() -> Self {
        Self {
            last_ns: std::sync::Arc::new(std::sync::atomic::AtomicI64::new(i64::MIN)),
        }
    }
}

impl ClockPublisher {
    /// Whether `/clock` at `time_ns` is due (later than any published), marking it published.
    pub fn take(&self, time_ns: i64) -> bool {
        use std::sync::atomic::Ordering;
        self.last_ns.fetch_max(time_ns, Ordering::Relaxed) < time_ns
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shared_clock_is_published_once_per_time_by_whoever_comes_first() {
        let clock = ClockPublisher::default();
        let other = clock.clone();
        assert!(clock.take(0));
        assert!(!other.take(0));
        // The first vehicle dropped out: the second publishes from now on.
        assert!(other.take(10));
        assert!(!other.take(10) && !clock.take(5));
        assert!(
            ClockPublisher::default().take(0),
            "a run's own clock starts at 0"
        );
    }
}
