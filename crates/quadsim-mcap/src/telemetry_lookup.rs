//! [`TelemetryLookup`]: a group of telemetry names the sink reads at every record, each looked
//! up where it was found the time before.

use quadsim_core::Telemetry;

/// `K` telemetry names read together (all or none), with the index each was last found at.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TelemetryLookup<const K: usize> {
    names: [&'static str; K],
    at: [usize; K],
}

impl<const K: usize> TelemetryLookup<K> {
    /// The lookup of `names`.
    pub(crate) fn new(names: [&'static str; K]) -> Self {
        Self { names, at: [0; K] }
    }

    /// The values of every name, or `None` if the controller reports one of them not.
    pub(crate) fn get(&mut self, telemetry: &Telemetry) -> Option<[f64; K]> {
        let mut out = [0.0; K];
        for ((value, name), at) in out.iter_mut().zip(self.names).zip(&mut self.at) {
            *value = telemetry.get_hinted(name, at)?;
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_names_or_none() {
        static X: &str = "x";
        static Y: &str = "y";
        let mut t = Telemetry::new();
        t.push(Y, 2.0);
        t.push(X, 1.0);
        let mut both = TelemetryLookup::new([X, Y]);
        assert_eq!(both.get(&t), Some([1.0, 2.0]));
        assert_eq!(both.get(&t), Some([1.0, 2.0]));
        t.clear();
        t.push(X, 5.0);
        assert_eq!(both.get(&t), None);
    }
}
