//! [`Estimator`]: the trait between the sensors and the controller.

use quadsim_core::{Estimate, Measurement, VehicleState};
use quadsim_sensors::SensorReadings;

/// A state estimator: fed what the sensors deliver at every physics step, it gives the controller
/// the [`Measurement`] it flies on, and reports its [`Estimate`] (state at its horizon,
/// covariance, biases, innovations) for logs.
///
/// The simulation calls [`Estimator::reset`] once, then [`Estimator::update`] at every physics
/// step before the controller's update, and [`Estimator::measurement`] when the controller is
/// due. Implementations allocate nothing per step.
pub trait Estimator: Send {
    /// A short name for tables and logs.
    fn name(&self) -> &str;

    /// Prepares a new run whose true initial state is `initial` (an estimator that models its own
    /// initial uncertainty draws its initial error from it, seeded).
    fn reset(&mut self, initial: &VehicleState);

    /// One physics step's sensor readings.
    fn update(&mut self, readings: &SensorReadings);

    /// What the controller sees now: the estimated state at the present time.
    fn measurement(&self) -> Measurement;

    /// The estimator's report for the log.
    fn estimate(&self) -> &Estimate;
}
