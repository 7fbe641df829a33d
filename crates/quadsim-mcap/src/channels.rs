//! The channels of a quadsim MCAP log (and of the live view): topic, schema and cadence.
//!
//! Every channel is protobuf-encoded; its schema (a `FileDescriptorSet`) is carried in the file,
//! so any MCAP reader with a protobuf decoder reads it. The standard channels carry Foxglove's
//! schemas (`foxglove.*`) from the Foxglove SDK; quadsim's own (`quadsim.*`) are derived from the
//! structs of [`crate::messages`].
//!
//! Frames follow ROS REP 103 (the world frame x-east, y-north, z-up; the body frame x-forward,
//! y-left, z-up) and REP 105's names: `world` → `base_link` (the vehicle's centre of mass),
//! `base_link` → `rotor_<i>` (each rotor hub, fixed).

use foxglove::Encode;

use crate::messages::{
    ControlMsg, DisturbanceMsg, EstimatorMsg, RangesMsg, ReferenceMsg, SensorsMsg, StateMsg,
    TelemetryMsg, TrackingErrorMsg,
};

/// The world frame (REP 105's `world`; z up).
pub const WORLD_FRAME: &str = "world";
/// The vehicle's body frame at its centre of mass (REP 105's `base_link`).
pub const BODY_FRAME: &str = "base_link";

/// The frame of rotor `i` (`rotor_0`, `rotor_1`, …), a child of [`BODY_FRAME`].
pub fn rotor_frame(i: usize) -> String {
    format!("rotor_{i}")
}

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
    /// At its sensor's own rate (a depth camera's images, a lidar's scans).
    Sensor,
}

/// One channel.
#[derive(Debug, Clone, Copy)]
pub struct ChannelSpec {
    /// The topic.
    pub topic: &'static str,
    /// The schema's name (Foxglove's exactly, or `quadsim.*`).
    pub schema_name: &'static str,
    /// How often it is written.
    pub cadence: Cadence,
    schema: fn() -> foxglove::Schema,
}

impl PartialEq for ChannelSpec {
    fn eq(&self, other: &Self) -> bool {
        self.topic == other.topic
    }
}

impl ChannelSpec {
    /// The schema: name, encoding (`protobuf`) and the `FileDescriptorSet`.
    pub fn schema(&self) -> foxglove::Schema {
        (self.schema)()
    }

    /// The same channel on `topic` (a swarm vehicle's `/q0/vehicle/state`).
    pub fn renamed(&self, topic: &str) -> ChannelSpec {
        ChannelSpec {
            topic: interned(topic.to_string()),
            ..*self
        }
    }
}

fn standard<T: Encode>() -> foxglove::Schema {
    T::get_schema().expect("Foxglove's standard messages have schemas")
}

/// The schema the derive gives `T` (package and name from the struct: `statemsg.StateMsg`),
/// renamed `quadsim.<name>`: the main file's package becomes `quadsim` and its message `name`.
/// Nested messages are referenced relative to it, and the files it depends on (Foxglove's,
/// Google's) keep their names.
fn quadsim_schema<T: Encode>(name: &str) -> foxglove::Schema {
    use prost::Message;
    let derived = T::get_schema().expect("derived messages have schemas");
    let mut set = foxglove::prost_types::FileDescriptorSet::decode(&*derived.data)
        .expect("the derive writes a valid FileDescriptorSet");
    let main = set
        .file
        .last_mut()
        .expect("the derive writes the message's own file last");
    main.package = Some("quadsim".into());
    main.name = Some(format!("quadsim/{name}.proto"));
    main.message_type[0].name = Some(name.into());
    foxglove::Schema::new(format!("quadsim.{name}"), "protobuf", set.encode_to_vec())
}

/// `foxglove.FrameTransforms`: `world` → `base_link` at the data rate; `base_link` → `rotor_<i>`
/// in the first message and at the scene rate.
pub const TF: ChannelSpec = ChannelSpec {
    topic: "/tf",
    schema_name: "foxglove.FrameTransforms",
    cadence: Cadence::Data,
    schema: standard::<foxglove::messages::FrameTransforms>,
};
/// `foxglove.SceneUpdate`: obstacles and the reference path, once.
pub const SCENE_WORLD: ChannelSpec = ChannelSpec {
    topic: "/scene/world",
    schema_name: "foxglove.SceneUpdate",
    cadence: Cadence::Once,
    schema: standard::<foxglove::messages::SceneUpdate>,
};
/// `foxglove.SceneUpdate`: the vehicle and the funnel tube around the reference.
pub const SCENE_VEHICLE: ChannelSpec = ChannelSpec {
    topic: "/scene/vehicle",
    schema_name: "foxglove.SceneUpdate",
    cadence: Cadence::Scene,
    schema: standard::<foxglove::messages::SceneUpdate>,
};
/// `foxglove.Log`: outcome, contacts, funnel violations, warnings.
pub const LOG: ChannelSpec = ChannelSpec {
    topic: "/log",
    schema_name: "foxglove.Log",
    cadence: Cadence::Events,
    schema: standard::<foxglove::messages::Log>,
};
/// `foxglove.PoseInFrame`: the reference pose (position, yaw) in `world`, at the scene rate.
pub const REFERENCE_POSE: ChannelSpec = ChannelSpec {
    topic: "/reference/pose",
    schema_name: "foxglove.PoseInFrame",
    cadence: Cadence::Scene,
    schema: standard::<foxglove::messages::PoseInFrame>,
};
/// `foxglove.PointCloud`: the range finder's beams as points in `base_link` (only in worlds
/// with a range finder).
pub const RANGE_POINTS: ChannelSpec = ChannelSpec {
    topic: "/ranges/points",
    schema_name: "foxglove.PointCloud",
    cadence: Cadence::Data,
    schema: standard::<foxglove::messages::PointCloud>,
};
/// `quadsim.State`.
pub const STATE: ChannelSpec = ChannelSpec {
    topic: "/vehicle/state",
    schema_name: "quadsim.State",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<StateMsg>("State"),
};
/// `quadsim.Reference`.
pub const REFERENCE: ChannelSpec = ChannelSpec {
    topic: "/reference",
    schema_name: "quadsim.Reference",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<ReferenceMsg>("Reference"),
};
/// `quadsim.TrackingError`.
pub const TRACKING_ERROR: ChannelSpec = ChannelSpec {
    topic: "/tracking_error",
    schema_name: "quadsim.TrackingError",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<TrackingErrorMsg>("TrackingError"),
};
/// `quadsim.Control`.
pub const CONTROL: ChannelSpec = ChannelSpec {
    topic: "/control",
    schema_name: "quadsim.Control",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<ControlMsg>("Control"),
};
/// `quadsim.Disturbance`.
pub const DISTURBANCE: ChannelSpec = ChannelSpec {
    topic: "/disturbance",
    schema_name: "quadsim.Disturbance",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<DisturbanceMsg>("Disturbance"),
};
/// `quadsim.Ranges` (only in worlds with a range finder).
pub const RANGES: ChannelSpec = ChannelSpec {
    topic: "/ranges",
    schema_name: "quadsim.Ranges",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<RangesMsg>("Ranges"),
};
/// `quadsim.Estimator` (only in runs with `[[sensors]]`).
pub const ESTIMATOR: ChannelSpec = ChannelSpec {
    topic: "/estimator",
    schema_name: "quadsim.Estimator",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<EstimatorMsg>("Estimator"),
};
/// `quadsim.Sensors` (only in runs with `[[sensors]]`).
pub const SENSORS: ChannelSpec = ChannelSpec {
    topic: "/sensors",
    schema_name: "quadsim.Sensors",
    cadence: Cadence::Data,
    schema: || quadsim_schema::<SensorsMsg>("Sensors"),
};
/// `quadsim.Telemetry`: everything the controller reports, at the telemetry rate.
pub const TELEMETRY: ChannelSpec = ChannelSpec {
    topic: "/controller/telemetry",
    schema_name: "quadsim.Telemetry",
    cadence: Cadence::Telemetry,
    schema: || quadsim_schema::<TelemetryMsg>("Telemetry"),
};

/// `topic` as a `&'static str`: each distinct topic is kept once for the life of the process
/// (the ray-cast sensors' topics hold their names; a run has a handful).
fn interned(topic: String) -> &'static str {
    use std::collections::BTreeSet;
    use std::sync::{Mutex, OnceLock};
    static TOPICS: OnceLock<Mutex<BTreeSet<&'static str>>> = OnceLock::new();
    let mut topics = TOPICS
        .get_or_init(|| Mutex::new(BTreeSet::new()))
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(&t) = topics.get(topic.as_str()) {
        return t;
    }
    let t: &'static str = Box::leak(topic.into_boxed_str());
    topics.insert(t);
    t
}

/// `foxglove.RawImage`: depth camera `name`'s images (`32FC1`, metres along the optical axis,
/// REP 118: `+∞` beyond range, `−∞` too near, NaN dropped) in its optical frame, at its rate.
pub fn depth_image(name: &str) -> ChannelSpec {
    ChannelSpec {
        topic: interned(format!("/camera/{name}/depth")),
        schema_name: "foxglove.RawImage",
        cadence: Cadence::Sensor,
        schema: standard::<foxglove::messages::RawImage>,
    }
}

/// `foxglove.CameraCalibration`: depth camera `name`'s intrinsics, with each image.
pub fn camera_calibration(name: &str) -> ChannelSpec {
    ChannelSpec {
        topic: interned(format!("/camera/{name}/calibration")),
        schema_name: "foxglove.CameraCalibration",
        cadence: Cadence::Sensor,
        schema: standard::<foxglove::messages::CameraCalibration>,
    }
}

/// `foxglove.PointCloud`: lidar `name`'s returns in `base_link`, at its rate.
pub fn lidar_points(name: &str) -> ChannelSpec {
    ChannelSpec {
        topic: interned(format!("/lidar/{name}")),
        schema_name: "foxglove.PointCloud",
        cadence: Cadence::Sensor,
        schema: standard::<foxglove::messages::PointCloud>,
    }
}

/// Every channel, in the order the sink registers them (`/ranges` and `/ranges/points` only
/// with a range finder, `/estimator` and `/sensors` only with sensors).
pub const ALL: [ChannelSpec; 15] = [
    TF,
    SCENE_WORLD,
    SCENE_VEHICLE,
    LOG,
    REFERENCE_POSE,
    RANGE_POINTS,
    STATE,
    REFERENCE,
    TRACKING_ERROR,
    CONTROL,
    DISTURBANCE,
    RANGES,
    ESTIMATOR,
    SENSORS,
    TELEMETRY,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_is_named_as_its_channel_says_and_resolves() {
        let sensors = [
            depth_image("front"),
            camera_calibration("front"),
            lidar_points("top"),
        ];
        assert_eq!(sensors[0].topic, "/camera/front/depth");
        assert!(std::ptr::eq(sensors[0].topic, depth_image("front").topic));
        for spec in ALL.into_iter().chain(sensors) {
            let schema = spec.schema();
            assert_eq!(schema.name, spec.schema_name);
            assert_eq!(schema.encoding, "protobuf");
            let pool = prost_reflect::DescriptorPool::decode(&*schema.data).unwrap();
            assert!(
                pool.get_message_by_name(spec.schema_name).is_some(),
                "{}",
                spec.schema_name
            );
        }
    }
}
