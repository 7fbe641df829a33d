use std::path::PathBuf;

use crate::Outcome;
use crate::{
    AppliedInput, FlatOutput, LumpedDisturbance, RangeVec, Telemetry, VehicleState, Wrench,
};
use crate::{DepthImageFrame, PointCloudFrame};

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
    /// The estimator's latest report (runs with sensors only).
    pub estimate: Option<&'a crate::Estimate>,
    /// The sensors' latest readings (runs with sensors only).
    pub sensors: Option<&'a crate::SensorRecord>,
}

/// Why a sink failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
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

/// How much an event matters (the levels of Foxglove's `foxglove.Log`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EventLevel {
    /// Something that happened as expected (a run completed).
    Info,
    /// Something to look at (a contact with `continue`, a configuration warning).
    Warning,
    /// Something went wrong (a collision, a NaN, an interruption).
    Error,
}

/// Something that happened during a run, at a time: an outcome, a contact, a warning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogEvent<'a> {
    /// Simulated time, s.
    pub time_s: f64,
    /// How much it matters.
    pub level: EventLevel,
    /// What kind: `"outcome"`, `"contact"`, `"warning"`, `"funnel_violation"`.
    pub kind: &'a str,
    /// What happened, in words.
    pub message: &'a str,
}

/// Where a run's records go: memory, an MCAP file, CSV, or nowhere.
pub trait LogSink {
    /// Takes one step's record.
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError>;
    /// Whether the sink keeps records at all (`true` unless it says otherwise). A simulation
    /// builds no record for a sink that does not (nor what only a record needs: the
    /// controller's telemetry, the true lumped disturbance); events and the outcome still come.
    fn takes_records(&self) -> bool {
        true
    }
    /// Takes an event. The simulation reports each contact that begins (with
    /// `on_collision = "continue"`) and, last, the run's outcome. Sinks without an event channel
    /// ignore events (the default).
    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        let _ = event;
        Ok(())
    }
    /// Takes the run's outcome, once, when the run ends (just before its `"outcome"` event).
    /// Sinks that do not keep it ignore it (the default).
    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        let _ = outcome;
        Ok(())
    }
    /// Takes a depth image, at its camera's rate, from a sink that takes records. Sinks without
    /// an image channel ignore it (the default).
    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        let _ = image;
        Ok(())
    }
    /// Takes a lidar scan, at its lidar's rate, from a sink that takes records. Sinks without a
    /// point-cloud channel ignore it (the default).
    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        let _ = cloud;
        Ok(())
    }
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
    fn takes_records(&self) -> bool {
        false
    }
    fn finish(&mut self) -> Result<(), LogError> {
        Ok(())
    }
}

/// Two sinks fed the same records and events (memory and a file, say). Both are finished even
/// when the first fails; the first error is returned.
#[derive(Debug, Default)]
pub struct Tee<A, B>(pub A, pub B);

impl<A: LogSink, B: LogSink> LogSink for Tee<A, B> {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        self.0.record(record)?;
        self.1.record(record)
    }
    fn takes_records(&self) -> bool {
        self.0.takes_records() || self.1.takes_records()
    }
    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.0.event(event)?;
        self.1.event(event)
    }
    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        self.0.outcome(outcome)?;
        self.1.outcome(outcome)
    }
    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        self.0.depth_image(image)?;
        self.1.depth_image(image)
    }
    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        self.0.point_cloud(cloud)?;
        self.1.point_cloud(cloud)
    }
    fn finish(&mut self) -> Result<(), LogError> {
        let a = self.0.finish();
        let b = self.1.finish();
        a.and(b)
    }
}

/// A sink behind a pointer (`&mut S`, `Box<S>`) is the sink it points to.
macro_rules! pointer_sink {
    ($pointer:ty) => {
        impl<S: LogSink + ?Sized> LogSink for $pointer {
            fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
                (**self).record(record)
            }
            fn takes_records(&self) -> bool {
                (**self).takes_records()
            }
            fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
                (**self).event(event)
            }
            fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
                (**self).outcome(outcome)
            }
            fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
                (**self).depth_image(image)
            }
            fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
                (**self).point_cloud(cloud)
            }
            fn finish(&mut self) -> Result<(), LogError> {
                (**self).finish()
            }
        }
    };
}

pointer_sink!(&mut S);
pointer_sink!(Box<S>);

impl<S: LogSink> LogSink for Option<S> {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        self.as_mut().map_or(Ok(()), |s| s.record(record))
    }
    fn takes_records(&self) -> bool {
        self.as_ref().is_some_and(|s| s.takes_records())
    }
    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.as_mut().map_or(Ok(()), |s| s.event(event))
    }
    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        self.as_mut().map_or(Ok(()), |s| s.outcome(outcome))
    }
    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        self.as_mut().map_or(Ok(()), |s| s.depth_image(image))
    }
    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        self.as_mut().map_or(Ok(()), |s| s.point_cloud(cloud))
    }
    fn finish(&mut self) -> Result<(), LogError> {
        self.as_mut().map_or(Ok(()), |s| s.finish())
    }
}
