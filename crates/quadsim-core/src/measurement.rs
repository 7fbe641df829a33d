use crate::VehicleState;

/// What the vehicle's sensors report at one instant. Controllers and observers see this, never the
/// simulator's ground truth (the two coincide until sensor models are added).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Simulated time, s.
    pub time_s: f64,
    /// The measured state.
    pub state: VehicleState,
}
