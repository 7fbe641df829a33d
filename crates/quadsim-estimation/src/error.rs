//! [`EstimatorError`]: what an estimator refuses to be built from.

/// A parameter of an estimator, or of the sensors it is built for, out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EstimatorError {
    /// An estimator parameter: which, its value, what is allowed.
    #[error("estimator.{field} = {value}: allowed: {allowed}")]
    OutOfRange {
        /// The parameter, as in a world file.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it may be.
        allowed: &'static str,
    },
    /// A sensor parameter.
    #[error(transparent)]
    Sensor(#[from] quadsim_sensors::SensorError),
}
