use nalgebra::Vector3;

use crate::{AppliedInput, Measurement, VehicleParams};

/// An estimator of a lumped disturbance (for example the unknown acceleration acting on the
/// vehicle), usable by any controller.
pub trait Observer: Send {
    /// A short name for tables and logs.
    fn name(&self) -> &str;

    /// Forgets all internal state before a run.
    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement);

    /// Advances the estimate by `dt_s` given the latest measurement and the input that was applied,
    /// and returns the new estimate.
    fn update(
        &mut self,
        dt_s: f64,
        measurement: &Measurement,
        applied: &AppliedInput,
    ) -> Vector3<f64>;

    /// The latest estimate.
    fn estimate(&self) -> Vector3<f64>;
}
