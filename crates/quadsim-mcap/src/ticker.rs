//! [`Ticker`]: a channel written at its own rate, below the physics rate.

/// Something due at `k / rate` for k = 0, 1, …: due at the first record at or after each.
pub(crate) struct Ticker {
    every_s: f64,
    next: u64,
}

impl Ticker {
    pub(crate) fn new(rate_hz: f64) -> Self {
        Self {
            every_s: 1.0 / rate_hz.max(1e-9),
            next: 0,
        }
    }

    pub(crate) fn due(&mut self, time_s: f64) -> bool {
        let at = |k: u64| k as f64 * self.every_s - 1e-9;
        if time_s < at(self.next) {
            return false;
        }
        while time_s >= at(self.next) {
            self.next += 1;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::Ticker;

    #[test]
    fn thirty_hertz_of_a_kilohertz_stream() {
        let mut ticker = Ticker::new(30.0);
        let due: Vec<u64> = (0..1000).filter(|&k| ticker.due(k as f64 * 1e-3)).collect();
        assert_eq!(due.len(), 30);
        assert_eq!(&due[..3], &[0, 34, 67]);
    }
}
