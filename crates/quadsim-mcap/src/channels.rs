//! The channels of a quadsim MCAP log: topic, schema name and the exact schema text.

/// How often a channel is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cadence {
    /// At the data rate (the control rate by default).
    Data,
    /// At the scene rate (30 Hz by default).
    Scene,
    /// Once, at the start.
    Once,
    /// When something happens.
    Events,
    /// At the telemetry rate (30 Hz by default).
    Telemetry,
}

/// One channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelSpec {
    /// The topic.
    pub topic: &'static str,
    /// The schema's name (Foxglove's exactly, or `quadsim.*`).
    pub schema_name: &'static str,
    /// The JSON Schema text, embedded in the file's schema record.
    pub schema: &'static str,
    /// How often it is written.
    pub cadence: Cadence,
}

macro_rules! schema {
    ($dir:literal, $file:literal) => {
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/schemas/",
            $dir,
            "/",
            $file
        ))
    };
}

/// `foxglove.FrameTransform`: world → vehicle.
pub const TF: ChannelSpec = ChannelSpec {
    topic: "/tf",
    schema_name: "foxglove.FrameTransform",
    schema: schema!("foxglove", "FrameTransform.json"),
    cadence: Cadence::Data,
};
/// `foxglove.SceneUpdate`: obstacles and the reference path, once.
pub const SCENE_WORLD: ChannelSpec = ChannelSpec {
    topic: "/scene/world",
    schema_name: "foxglove.SceneUpdate",
    schema: schema!("foxglove", "SceneUpdate.json"),
    cadence: Cadence::Once,
};
/// `foxglove.SceneUpdate`: the vehicle and the funnel tube around the reference.
pub const SCENE_VEHICLE: ChannelSpec = ChannelSpec {
    topic: "/scene/vehicle",
    schema_name: "foxglove.SceneUpdate",
    schema: schema!("foxglove", "SceneUpdate.json"),
    cadence: Cadence::Scene,
};
/// `foxglove.Log`: outcome, contacts, funnel violations, warnings.
pub const LOG: ChannelSpec = ChannelSpec {
    topic: "/log",
    schema_name: "foxglove.Log",
    schema: schema!("foxglove", "Log.json"),
    cadence: Cadence::Events,
};
/// `quadsim.State`.
pub const STATE: ChannelSpec = ChannelSpec {
    topic: "/vehicle/state",
    schema_name: "quadsim.State",
    schema: schema!("quadsim", "State.json"),
    cadence: Cadence::Data,
};
/// `quadsim.Reference`.
pub const REFERENCE: ChannelSpec = ChannelSpec {
    topic: "/reference",
    schema_name: "quadsim.Reference",
    schema: schema!("quadsim", "Reference.json"),
    cadence: Cadence::Data,
};
/// `quadsim.TrackingError`.
pub const TRACKING_ERROR: ChannelSpec = ChannelSpec {
    topic: "/tracking_error",
    schema_name: "quadsim.TrackingError",
    schema: schema!("quadsim", "TrackingError.json"),
    cadence: Cadence::Data,
};
/// `quadsim.Control`.
pub const CONTROL: ChannelSpec = ChannelSpec {
    topic: "/control",
    schema_name: "quadsim.Control",
    schema: schema!("quadsim", "Control.json"),
    cadence: Cadence::Data,
};
/// `quadsim.Disturbance`.
pub const DISTURBANCE: ChannelSpec = ChannelSpec {
    topic: "/disturbance",
    schema_name: "quadsim.Disturbance",
    schema: schema!("quadsim", "Disturbance.json"),
    cadence: Cadence::Data,
};
/// `quadsim.Ranges` (only in worlds with a range finder).
pub const RANGES: ChannelSpec = ChannelSpec {
    topic: "/ranges",
    schema_name: "quadsim.Ranges",
    schema: schema!("quadsim", "Ranges.json"),
    cadence: Cadence::Data,
};
/// `quadsim.Telemetry`: everything the controller reports, at the telemetry rate (the values
/// the figures need are in the data channels at the data rate).
pub const TELEMETRY: ChannelSpec = ChannelSpec {
    topic: "/controller/telemetry",
    schema_name: "quadsim.Telemetry",
    schema: schema!("quadsim", "Telemetry.json"),
    cadence: Cadence::Telemetry,
};

/// Every channel, in the order the sink registers them (`/ranges` only with a range finder).
pub const ALL: [ChannelSpec; 11] = [
    TF,
    SCENE_WORLD,
    SCENE_VEHICLE,
    LOG,
    STATE,
    REFERENCE,
    TRACKING_ERROR,
    CONTROL,
    DISTURBANCE,
    RANGES,
    TELEMETRY,
];
