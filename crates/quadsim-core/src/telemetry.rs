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
        // Names are `'static` (`telemetry_keys` are statics): the very string pushed is most often
        // the one asked for, found by its address without comparing bytes.
        let same = |n: &&str| std::ptr::eq(n.as_ptr(), name.as_ptr()) && n.len() == name.len();
        self.entries
            .iter()
            .find(|(n, _)| same(n))
            .or_else(|| self.entries.iter().find(|(n, _)| *n == name))
            .map(|(_, v)| *v)
    }

    /// All entries in the order they were recorded.
    pub fn entries(&self) -> &[(&'static str, f64)] {
        &self.entries
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_is_found_by_its_text_not_only_by_its_address() {
        let mut t = Telemetry::new();
        t.push("z_x", 1.0);
        t.push("z_y", 2.0);
        let asked = String::from("z_") + "y";
        assert_eq!(t.get(&asked), Some(2.0));
        assert_eq!(t.get("z_x"), Some(1.0));
        assert_eq!(t.get("z_z"), None);
    }
}
