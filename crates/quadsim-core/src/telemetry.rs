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
    #[inline]
    pub fn push(&mut self, name: &'static str, value: f64) {
        self.entries.push((name, value));
    }

    /// [`Self::get`] looking first at entry `*hint` (and leaving there the index it found
    /// `name` at): a reader that asks for the same names at every update, of a controller that
    /// reports them in the same order, finds each at its first look instead of scanning. The
    /// entry at the hint is taken when it holds the very string `name` (same address); if `name`
    /// was recorded more than once, that may be another of its entries than [`Self::get`]'s.
    #[inline]
    pub fn get_hinted(&self, name: &str, hint: &mut usize) -> Option<f64> {
        if let Some((n, v)) = self.entries.get(*hint)
            && std::ptr::eq(n.as_ptr(), name.as_ptr())
            && n.len() == name.len()
        {
            return Some(*v);
        }
        let same = |n: &&str| std::ptr::eq(n.as_ptr(), name.as_ptr()) && n.len() == name.len();
        let at = self
            .entries
            .iter()
            .position(|(n, _)| same(n))
            .or_else(|| self.entries.iter().position(|(n, _)| *n == name))?;
        *hint = at;
        Some(self.entries[at].1)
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

    #[test]
    fn a_hinted_lookup_finds_what_get_finds_wherever_the_hint_points() {
        static A: &str = "a";
        static B: &str = "b";
        let mut t = Telemetry::new();
        t.push(A, 1.0);
        t.push(B, 2.0);
        for start in [0, 1, 2, 99] {
            let mut hint = start;
            assert_eq!(t.get_hinted(B, &mut hint), Some(2.0));
            assert_eq!(hint, 1);
            assert_eq!(t.get_hinted(B, &mut hint), Some(2.0));
            let mut hint = start;
            assert_eq!(t.get_hinted(&String::from("a"), &mut hint), Some(1.0));
            assert_eq!(t.get_hinted("c", &mut hint), None);
        }
        // The same names in another order: found again, the hint follows.
        t.clear();
        t.push(B, 3.0);
        t.push(A, 4.0);
        let mut hint = 1;
        assert_eq!(t.get_hinted(B, &mut hint), Some(3.0));
        assert_eq!(hint, 0);
    }
}
