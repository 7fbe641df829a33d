//! [`EstimatorError`]: what an estimator refuses to be built from.

use quadsim_core::OutOfRange;

/// A parameter of an estimator, or of the sensors it is built for, out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EstimatorError {
    /// One of the estimator's own parameters (named as its parameter struct names it), or the
    /// step `dt_s`.
    #[error("estimator: {0}")]
    OutOfRange(OutOfRange),
    /// A parameter of the sensors (named as [`quadsim_sensors::SensorSuiteParams`] names it).
    #[error("sensors: {0}")]
    Sensor(OutOfRange),
}
