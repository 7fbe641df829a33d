use crate::{RangeVec, VehicleState};

/// What the vehicle's sensors report at one instant. Controllers and observers see this, never the
/// simulator's ground truth (the two coincide until sensor models are added).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Simulated time, s.
    pub time_s: f64,
    /// The measured state.
    pub state: VehicleState,
    /// Range-finder readings, m, one per beam (empty without a range finder; `max_range` where a
    /// beam hits nothing).
    pub ranges_m: RangeVec,
}

impl Measurement {
    /// A measurement of `state` at `time_s` with no range readings.
    pub fn new(time_s: f64, state: VehicleState) -> Self {
        Self {
            time_s,
            state,
            ranges_m: RangeVec::new(),
        }
    }
}
