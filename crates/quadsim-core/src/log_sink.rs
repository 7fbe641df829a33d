use std::path::PathBuf;

use crate::{
    AppliedInput, FlatOutput, LumpedDisturbance, RangeVec, Telemetry, VehicleState, Wrench,
};

/// Everything known about one physics step, for logging. Borrowed: a sink copies what it keeps.
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Index of the step (0 is the initial state).
    pub step: u64,
    /// Simulated time, s.
    pub time_s: f64,
    /// True state of the vehicle.
    pub state: &'a VehicleState,
    /// The reference at this time.
    pub reference: &'a FlatOutput,
    /// What the actuators produced over the step that ends here.
    pub applied: &'a AppliedInput,
    /// The external disturbance wrench acting from this step on (ground truth, never shown to the
    /// controller).
    pub disturbance: &'a Wrench,
    /// The true lumped disturbance at this step (ground truth).
    pub lumped: &'a LumpedDisturbance,
    /// Range-finder readings, m (empty without a range finder).
    pub ranges_m: &'a RangeVec,
    /// The controller's latest telemetry.
    pub telemetry: &'a Telemetry,
}

/// Why a sink failed.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// Writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A record could not be encoded.
    #[error("channel {channel}: cannot encode a record: {message}")]
    Encode {
        /// The channel or table.
        channel: String,
        /// What the encoder said.
        message: String,
    },
}

/// Where a run's records go: memory, an MCAP file, CSV, or nowhere.
pub trait LogSink {
    /// Takes one step's record.
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError>;
    /// Completes the output (indexes, footers). Called once, whatever the outcome of the run.
    fn finish(&mut self) -> Result<(), LogError>;
}

/// A sink that keeps nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullSink;

impl LogSink for NullSink {
    fn record(&mut self, _record: &StepRecord<'_>) -> Result<(), LogError> {
        Ok(())
    }
    fn finish(&mut self) -> Result<(), LogError> {
        Ok(())
    }
}
