//! [`RotorFault`]: a rotor that fails or weakens from a time on (the plant's fault: it acts on
//! what the rotors make; the measurement faults are the flight stack's, `stack/faults.rs`).

/// A rotor that fails (efficiency 0) or loses efficiency from a time on.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorFault {
    /// The rotor's index in the vehicle's rotor list.
    pub rotor: usize,
    /// From when, s.
    pub start_s: f64,
    /// The fraction of its thrust it still makes, in [0, 1].
    pub efficiency: f64,
}
