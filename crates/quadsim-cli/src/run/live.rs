//! `quadsim run --live`: the run served to the Foxglove app over WebSocket while it flies, paced
//! at `--speed` × real time.

use std::time::{Duration, Instant};

use quadsim_mcap::live::LiveView;

use crate::Failure;

/// How fast a live run flies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// As fast as the machine can.
    Max,
    /// This many times real time (> 0).
    Times(f64),
}

impl std::str::FromStr for Speed {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        if s == "max" {
            return Ok(Speed::Max);
        }
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(Speed::Times(v)),
            _ => Err(format!(
                "{s:?}: allowed: a finite number > 0 (× real time) or `max`"
            )),
        }
    }
}

/// Holds the simulation back to `speed` × real time.
#[derive(Debug)]
pub(crate) struct Pace {
    speed: Speed,
    started: Instant,
}

impl Pace {
    pub(crate) fn new(speed: Speed) -> Self {
        Self {
            speed,
            started: Instant::now(),
        }
    }

    /// How long to wait before flying on from simulation time `time_s` (zero when behind).
    fn ahead_by(&self, time_s: f64, now: Instant) -> Duration {
        match self.speed {
            Speed::Max => Duration::ZERO,
            Speed::Times(k) => {
                let due = Duration::from_secs_f64(time_s / k);
                due.saturating_sub(now.duration_since(self.started))
            }
        }
    }

    /// Sleeps while the simulation is more than a millisecond ahead of its pace.
    pub(crate) fn wait(&self, time_s: f64) {
        let ahead = self.ahead_by(time_s, Instant::now());
        if ahead > Duration::from_millis(1) {
            std::thread::sleep(ahead);
        }
    }
}

/// A live run: the server and its pace.
pub(crate) struct LiveRun {
    pub(crate) view: LiveView,
    pub(crate) pace: Pace,
}

impl LiveRun {
    /// Starts the server on the loopback interface at `port` (0: any free port) and says where
    /// to connect.
    pub(crate) fn start(port: u16, speed: Speed, world: &str) -> Result<Self, Failure> {
        let view = LiveView::start("127.0.0.1", port, &format!("quadsim {world}"))
            .map_err(|e| Failure::bad_input(anyhow::anyhow!("--live --port {port}: {e}")))?;
        eprintln!(
            "live view: ws://127.0.0.1:{} (Foxglove: Open connection → Foxglove WebSocket; \
             layout docs/foxglove-layout.json); speed {}",
            view.port(),
            match speed {
                Speed::Max => "max".to_string(),
                Speed::Times(k) => format!("{k} × real time"),
            }
        );
        Ok(Self {
            view,
            pace: Pace::new(speed),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_parse_and_bad_ones_say_what_is_allowed() {
        assert_eq!("max".parse::<Speed>(), Ok(Speed::Max));
        assert_eq!("2.5".parse::<Speed>(), Ok(Speed::Times(2.5)));
        for bad in ["0", "-1", "nan", "inf", "fast"] {
            let e = bad.parse::<Speed>().unwrap_err();
            assert!(e.contains("`max`"), "{e}");
        }
    }

    #[test]
    fn the_pace_holds_back_by_the_time_ahead_and_never_at_max() {
        let pace = Pace::new(Speed::Times(2.0));
        let t0 = pace.started;
        // 1 s of simulation at 2 × real time is due 0.5 s after the start.
        assert_eq!(pace.ahead_by(1.0, t0), Duration::from_millis(500));
        assert_eq!(
            pace.ahead_by(1.0, t0 + Duration::from_millis(200)),
            Duration::from_millis(300)
        );
        assert_eq!(
            pace.ahead_by(1.0, t0 + Duration::from_secs(1)),
            Duration::ZERO
        );
        let max = Pace::new(Speed::Max);
        assert_eq!(max.ahead_by(1e6, max.started), Duration::ZERO);
    }
}
