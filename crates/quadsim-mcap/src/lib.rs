//! # quadsim-mcap
//!
//! Runs as MCAP files that open in [Foxglove](https://foxglove.dev), and live: [`McapSink`]
//! writes them behind [`quadsim_core::LogSink`] (and hands every message to a [`MessageTee`],
//! such as the live view of the `live` feature), [`McapLog`] reads them back (channels, counts,
//! metadata, typed messages, CSV export).
//!
//! Every channel is protobuf, with its schema in the file, encoded with the
//! [Foxglove SDK](https://docs.rs/foxglove): Foxglove's `foxglove.FrameTransforms` (`/tf`:
//! `world` → `base_link` → `rotor_<i>`, ROS REP 103/105), `foxglove.SceneUpdate`
//! (`/scene/world`: obstacles and the reference path, once; `/scene/vehicle`: the vehicle and the
//! funnel tube, at 30 Hz), `foxglove.Log` (`/log`: outcome, contacts, funnel violations,
//! warnings), `foxglove.PoseInFrame` (`/reference/pose`) and `foxglove.PointCloud`
//! (`/ranges/points`: the range finder's beams; `/lidar/<name>`: a lidar's returns),
//! `foxglove.RawImage` and `foxglove.CameraCalibration` (`/camera/<name>/depth` and
//! `/camera/<name>/calibration`: a depth camera's images, `32FC1`), and quadsim's own `quadsim.State`, `Reference`, `TrackingError` (with `±B(t)`),
//! `Control`, `Disturbance` (true against estimated, per observer), `Ranges` and `Telemetry`
//! ([`messages`]). Logs of quadsim 0.1.0 (JSON) still read back.
#![warn(missing_docs)]

mod body_cloud;
pub mod channels;
mod decode;
mod hand_encoded;
#[cfg(feature = "live")]
pub mod live;
mod mapping;
pub mod messages;
mod naming;
mod nested;
mod options;
mod output;
mod range_cloud;
mod ray_images;
mod reader;
mod registry;
mod scene;
mod sink;
mod swarm_log;
mod tee;
mod telemetry_lookup;
mod tf;
mod vehicle_log;
pub mod views;
mod writer;

pub use messages::{
    ControlMsg, DisturbanceMsg, EstimatorMsg, RangesMsg, ReferenceMsg, SensorsMsg, StateMsg,
    TelemetryMsg, TrackingErrorMsg, TrueVsEstimated,
};
pub use options::{LogCompression, McapOptions, RaySensorInfo, RunInfo};
pub use ray_images::optical_frame;
pub use reader::{ChannelInfo, McapLog, ReadError};
pub use sink::McapSink;
pub use swarm_log::{SwarmMcap, SwarmVehicleSink, vehicle_metadata_name, vehicle_summary_name};
pub use tee::MessageTee;
pub use tf::TfMsg;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
