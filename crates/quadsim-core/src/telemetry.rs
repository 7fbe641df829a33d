/// Named scalar signals a block reports for logging, reused from step to step (its storage is kept,
/// so filling it allocates only the first time).
#[derive(Debug, Clone, Default)]
pub struct Telemetry {
    entries: Vec<(&'static str, f64)>,
}

impl Telemetry {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes all entries, keeping the storage.
    pub fn clear(&mut self) {
        self.entries.clear();
    }

    /// Records `value` under `name`.
    pub fn push(&mut self, name: &'static str, value: f64) {
        self.entries.push((name, value));
    }

    /// The value recorded under `name`, if any.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.entries
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }

    /// All entries in the order they were recorded.
    pub fn entries(&self) -> &[(&'static str, f64)] {
        &self.entries
    }
}
