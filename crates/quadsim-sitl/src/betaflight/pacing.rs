//! [`SendPacing`]: when [`super::BetaflightLink`] sends the next flight dynamics packet, and when
//! it sends an unanswered one again.
//!
//! Betaflight's SITL rates its clock by each new packet: `simRate` = the timestamp's advance over
//! the wall-clock time since the previous datagram (a packet sent again, of the same timestamp,
//! counts as the previous datagram but sets no rate), and its `micros()` and `millis()` run at
//! that rate until the next new packet, each accumulating from its own last call. A new packet
//! sent a few microseconds after the previous datagram — the answer to a packet sent again
//! arriving just after it went — sets a rate of hundreds, and `millis()` leaps by as much as its
//! last interval times that. Seen here on a starved host (×0.2–0.6 real time, where the round
//! trip reached the old fixed 2 ms resend time, so two datagrams were often in flight): the iris
//! disarmed at 1 m with the arming switch on and centred sticks. The firmware's reason was not
//! read out of it; of its disarms, the only one a clock leap alone sets off with those sticks is
//! its failsafe (the RC link counts as lost when `millis()` passes the last valid frame by the
//! failsafe delay).
//!
//! So the link never sends a new packet sooner than half the usual interval between new packets
//! after the previous datagram (the rate the firmware sets is then at most about twice the run's,
//! unless the firmware itself is held up and takes two datagrams at once), and
//! sends an unanswered packet again only after three usual intervals (2 ms at least): on a slow
//! host a late answer is waited for, not raced.

use std::time::{Duration, Instant};

/// The shortest wait before a packet is sent again (a host at real time answers in about 1 ms).
const RESEND_AFTER_MIN: Duration = Duration::from_millis(2);

/// The weight of the newest interval in the usual interval (an exponential mean over about 16
/// packets).
const SMOOTHING: f64 = 1.0 / 16.0;

/// The link's send times, and the usual wall-clock interval between its new packets.
#[derive(Debug, Clone, Default)]
pub(crate) struct SendPacing {
    last_datagram: Option<Instant>,
    last_new: Option<Instant>,
    usual_interval_s: Option<f64>,
}

impl SendPacing {
    /// Waits (sleeping) until a new packet may go: half the usual interval after the previous
    /// datagram. Returns how long it waited.
    pub(crate) fn wait_for_new(&self) -> Duration {
        let (Some(last), Some(usual_s)) = (self.last_datagram, self.usual_interval_s) else {
            return Duration::ZERO;
        };
        let earliest = last + Duration::from_secs_f64(0.5 * usual_s);
        let now = Instant::now();
        if now >= earliest {
            return Duration::ZERO;
        }
        std::thread::sleep(earliest - now);
        earliest - now
    }

    /// A new packet has gone now.
    pub(crate) fn sent_new(&mut self) {
        let now = Instant::now();
        if let Some(previous) = self.last_new {
            let interval_s = (now - previous).as_secs_f64();
            self.usual_interval_s = Some(match self.usual_interval_s {
                Some(usual) => usual + SMOOTHING * (interval_s - usual),
                None => interval_s,
            });
        }
        self.last_new = Some(now);
        self.last_datagram = Some(now);
    }

    /// The packet has gone again now.
    pub(crate) fn sent_again(&mut self) {
        self.last_datagram = Some(Instant::now());
    }

    /// How long to wait for an answer before sending the packet again: three usual intervals,
    /// [`RESEND_AFTER_MIN`] at least.
    pub(crate) fn resend_after(&self) -> Duration {
        let usual = Duration::from_secs_f64(3.0 * self.usual_interval_s.unwrap_or(0.0));
        usual.max(RESEND_AFTER_MIN)
    }

    /// The usual interval between new packets, s (none before the second packet).
    #[cfg(test)]
    fn usual_interval_s(&self) -> Option<f64> {
        self.usual_interval_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_packet_waits_half_the_usual_interval_after_the_last_datagram() {
        let mut pacing = SendPacing::default();
        assert_eq!(pacing.wait_for_new(), Duration::ZERO);
        pacing.sent_new();
        std::thread::sleep(Duration::from_millis(8));
        pacing.sent_new();
        let usual = pacing.usual_interval_s().unwrap();
        assert!((0.008..0.05).contains(&usual), "{usual}");
        // Sent again just now: the next new packet goes half the usual interval after it, not
        // sooner (a loaded host may only make it later).
        pacing.sent_again();
        let sent_again = pacing.last_datagram.unwrap();
        let waited = pacing.wait_for_new();
        assert!(
            sent_again.elapsed().as_secs_f64() >= 0.5 * usual,
            "{waited:?} for {usual}"
        );
        assert!(
            waited.as_secs_f64() <= 0.5 * usual,
            "{waited:?} for {usual}"
        );
        // Long after the last datagram: no wait.
        std::thread::sleep(Duration::from_secs_f64(usual));
        assert_eq!(pacing.wait_for_new(), Duration::ZERO);
    }

    #[test]
    fn an_unanswered_packet_goes_again_after_three_usual_intervals_and_2_ms_at_least() {
        let mut pacing = SendPacing::default();
        assert_eq!(pacing.resend_after(), RESEND_AFTER_MIN);
        pacing.usual_interval_s = Some(0.0002);
        assert_eq!(pacing.resend_after(), RESEND_AFTER_MIN);
        pacing.usual_interval_s = Some(0.005);
        assert_eq!(pacing.resend_after(), Duration::from_millis(15));
    }

    #[test]
    fn the_usual_interval_follows_the_new_packets() {
        let mut pacing = SendPacing {
            usual_interval_s: Some(0.001),
            last_new: Some(Instant::now() - Duration::from_millis(17)),
            ..SendPacing::default()
        };
        pacing.sent_new();
        let usual = pacing.usual_interval_s().unwrap();
        // 1 ms + (17 ms - 1 ms) / 16 = 2 ms (and a little for the time the test took).
        assert!((0.002..0.0021).contains(&usual), "{usual}");
    }
}
