use std::ops::{Index, IndexMut};

/// The largest number of rotors a vehicle may have (an octocopter).
pub const MAX_ROTORS: usize = 8;

/// The largest number of range-finder beams on a vehicle.
pub const MAX_RANGES: usize = 16;

/// One value per rotor (thrust in N, speed, …).
pub type RotorVec = FixedVec<MAX_ROTORS>;

/// One reading per range-finder beam, m.
pub type RangeVec = FixedVec<MAX_RANGES>;

/// Up to `N` numbers without a heap allocation, so commands and readings can be made and copied
/// every physics step for free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedVec<const N: usize> {
    values: [f64; N],
    len: usize,
}

impl<const N: usize> FixedVec<N> {
    /// `len` zeros. Panics if `len > N` (vehicle models and sensors are validated against that).
    pub fn zeros(len: usize) -> Self {
        assert!(len <= N, "at most {N} values, got {len}");
        Self {
            values: [0.0; N],
            len,
        }
    }

    /// An empty vector.
    pub fn new() -> Self {
        Self::zeros(0)
    }

    /// `len` copies of `value`.
    pub fn splat(len: usize, value: f64) -> Self {
        let mut v = Self::zeros(len);
        v.as_mut_slice().fill(value);
        v
    }

    /// The values of a slice. Panics if it has more than `N` entries.
    pub fn from_slice(values: &[f64]) -> Self {
        let mut v = Self::zeros(values.len());
        v.as_mut_slice().copy_from_slice(values);
        v
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True for a vector of no values.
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

impl<const N: usize> Default for FixedVec<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Index<usize> for FixedVec<N> {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        &self.as_slice()[i]
    }
}

impl<const N: usize> IndexMut<usize> for FixedVec<N> {
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        &mut self.as_mut_slice()[i]
    }
}
