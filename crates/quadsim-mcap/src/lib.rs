//! # quadsim-mcap
//!
//! Runs as MCAP files that open in [Foxglove](https://foxglove.dev): [`McapSink`] writes them
//! behind [`quadsim_core::LogSink`], [`McapLog`] reads them back (channels, counts, metadata, typed
//! messages, CSV export).
//!
//! Channels (JSON messages, JSON Schema schemas embedded verbatim): Foxglove's
//! `foxglove.FrameTransform` (`/tf`, world → vehicle), `foxglove.SceneUpdate` (`/scene/world`:
//! obstacles and the reference path, once; `/scene/vehicle`: the vehicle and the funnel tube, at
//! 30 Hz) and `foxglove.Log` (`/log`: outcome, contacts, funnel violations, warnings), and quadsim's
//! own `quadsim.State`, `Reference`, `TrackingError` (with `±B(t)`), `Control`, `Disturbance` (true
//! against estimated, per observer), `Ranges` and `Telemetry`.
#![warn(missing_docs)]

pub mod channels;
pub mod foxglove;
mod mapping;
mod messages;
mod options;
mod reader;
mod scene;
mod sink;
mod ticker;

pub use messages::{
    ControlMsg, DisturbanceMsg, RangesMsg, ReferenceMsg, StateMsg, TelemetryMsg, TrackingErrorMsg,
    TrueVsEstimated,
};
pub use options::{LogCompression, McapOptions, RunInfo};
pub use reader::{ChannelInfo, McapLog, ReadError};
pub use sink::McapSink;
