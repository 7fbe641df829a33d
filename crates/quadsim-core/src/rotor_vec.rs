use std::ops::{Index, IndexMut};

/// The largest number of rotors a vehicle may have (an octocopter).
pub const MAX_ROTORS: usize = 8;

/// One value per rotor (thrust in N, speed, …) without a heap allocation, so commands can be made
/// and copied every physics step for free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorVec {
    values: [f64; MAX_ROTORS],
    len: usize,
}

impl RotorVec {
    /// `len` zeros. Panics if `len > MAX_ROTORS` (vehicle models are validated against that).
    pub fn zeros(len: usize) -> Self {
        assert!(len <= MAX_ROTORS, "at most {MAX_ROTORS} rotors, got {len}");
        Self {
            values: [0.0; MAX_ROTORS],
            len,
        }
    }

    /// `len` copies of `value`.
    pub fn splat(len: usize, value: f64) -> Self {
        let mut v = Self::zeros(len);
        v.as_mut_slice().fill(value);
        v
    }

    /// The values of a slice. Panics if it has more than `MAX_ROTORS` entries.
    pub fn from_slice(values: &[f64]) -> Self {
        let mut v = Self::zeros(values.len());
        v.as_mut_slice().copy_from_slice(values);
        v
    }

    /// Number of rotors.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True for a vector of no rotors.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The values as a slice.
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }

    /// The values as a mutable slice.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.values[..self.len]
    }

    /// Iterates over the values.
    pub fn iter(&self) -> std::slice::Iter<'_, f64> {
        self.as_slice().iter()
    }

    /// Sum of the values.
    pub fn sum(&self) -> f64 {
        self.iter().sum()
    }

    /// True when every value is finite.
    pub fn is_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }
}

impl Index<usize> for RotorVec {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        &self.as_slice()[i]
    }
}

impl IndexMut<usize> for RotorVec {
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        &mut self.as_mut_slice()[i]
    }
}
