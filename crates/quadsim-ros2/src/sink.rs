//! [`Ros2Sink`]: what the run's monitor writes, published on ROS 2 — the depth cameras' images,
//! the lidars' clouds, their frames on `/tf_static`, and the run's state on `diagnostics`.

use quadsim_core::{
    DepthImageFrame, LogError, LogEvent, LogSink, Outcome, PointCloudFrame, StepRecord,
    telemetry_keys,
};
use quadsim_sim::RaySensor;

use crate::bridge::{TopicPublisher, latched_qos, publisher};
use crate::error::Ros2Error;
use crate::frames::VehicleFrames;
use crate::msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use crate::msg::geometry_msgs::{Quaternion, Transform, TransformStamped};
use crate::msg::sensor_msgs::{
    Bytes, CameraInfo, Image, PointCloud2, PointField, Projection, RegionOfInterest,
};
use crate::msg::std_msgs::Header;
use crate::msg::tf2_msgs::TFMessage;
use crate::msg::{Covariance3, Time, time_from_s};

/// A depth camera's publishers.
struct CameraPublishers {
    name: String,
    image: TopicPublisher<Image>,
    info: TopicPublisher<CameraInfo>,
}

/// A lidar's publisher.
struct LidarPublisher {
    name: String,
    points: TopicPublisher<PointCloud2>,
}

/// The publishers of what the monitor writes, made with the bridge's node.
pub struct SensorPublishers {
    cameras: Vec<CameraPublishers>,
    lidars: Vec<LidarPublisher>,
    tf_static: TopicPublisher<TFMessage>,
    diagnostics: TopicPublisher<DiagnosticArray>,
}

impl SensorPublishers {
    /// `<ns>/<camera>/depth` and `<ns>/<camera>/camera_info` for each depth camera,
    /// `<ns>/<lidar>/points` for each lidar, `/tf_static` and `<ns>/diagnostics`.
    pub(crate) fn new(
        node: &mut ros2_client::Node,
        namespace: &str,
        ray_sensors: &[RaySensor],
    ) -> Result<Self, Ros2Error> {
        let mut cameras = Vec::new();
        let mut lidars = Vec::new();
        for sensor in ray_sensors {
            let ns = format!("{namespace}/{}", sensor.name);
            match sensor.kind {
                quadsim_sim::RaySensorKind::DepthCamera(_) => cameras.push(CameraPublishers {
                    name: sensor.name.clone(),
                    image: publisher(node, &ns, "depth", image_qos())?,
                    info: publisher(node, &ns, "camera_info", image_qos())?,
                }),
                quadsim_sim::RaySensorKind::Lidar(_) => lidars.push(LidarPublisher {
                    name: sensor.name.clone(),
                    points: publisher(node, &ns, "points", image_qos())?,
                }),
            }
        }
        Ok(Self {
            cameras,
            lidars,
            tf_static: publisher(node, "/", "tf_static", latched_qos())?,
            diagnostics: publisher(node, namespace, "diagnostics", crate::reliable_qos())?,
        })
    }
}

/// Images and clouds: reliable, the last 2. A best-effort reader (ROS's
/// `qos_profile_sensor_data`) matches too, but a large image travels in many fragments, and one
/// lost fragment loses the image: measured here, no 640 × 480 image (1.2 MB) reached a
/// best-effort rclpy reader, and 2 of 5 lidar clouds of 2.7 MB did; a reliable reader gets them
/// all.
fn image_qos() -> ros2_client::QosProfile {
    crate::reliable_qos().history(ros2_client::qos::History::KeepLast { depth: 2 })
}

/// How long [`Ros2Sink::finish`] waits for the last messages to be delivered.
const LINGER: std::time::Duration = std::time::Duration::from_millis(300);

/// The diagnostics' rate, Hz of sim time.
const DIAGNOSTICS_HZ: f64 = 10.0;

/// What the run's monitor writes, on ROS 2 (hand it to the run beside its other sinks, e.g.
/// `quadsim_experiments::FlightOptions::sink`):
///
/// - each depth image on `<ns>/<camera>/depth` (`sensor_msgs/Image`, `32FC1`, in
///   `<camera>_optical`) with its `camera_info`;
/// - each lidar scan on `<ns>/<lidar>/points` (`sensor_msgs/PointCloud2`, `x y z` `f32`, in
///   `base_link`, the beams that returned nothing left out);
/// - on `/tf_static` (latched), `base_link → <sensor>` of each sensor and
///   `<camera> → <camera>_optical`, as each sensor first reports;
/// - on `<ns>/diagnostics` (`diagnostic_msgs/DiagnosticArray`) at 10 Hz of sim time the status
///   `quadsim/run` (`level` 0, or 1 with the error at or beyond the funnel's bound) with the
///   funnel margins `B_i − |e_i|` and the position error, each contact as it begins
///   (`quadsim/contact`, level 1), and the outcome once at the end (level 0 when completed,
///   else 2).
pub struct Ros2Sink {
    publishers: SensorPublishers,
    frames: VehicleFrames,
    hardware_id: String,
    static_transforms: Vec<TransformStamped>,
    /// The step of the last diagnostics.
    next_diagnostics_s: f64,
}

impl std::fmt::Debug for Ros2Sink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ros2Sink")
            .field("cameras", &self.publishers.cameras.len())
            .field("lidars", &self.publishers.lidars.len())
            .finish_non_exhaustive()
    }
}

fn encode(e: Ros2Error) -> LogError {
    LogError::Encode {
        channel: "ros2".into(),
        message: e.to_string(),
    }
}

impl Ros2Sink {
    pub(crate) fn new(
        publishers: SensorPublishers,
        frames: VehicleFrames,
        hardware_id: &str,
    ) -> Self {
        Self {
            publishers,
            frames,
            hardware_id: hardware_id.to_string(),
            static_transforms: Vec::new(),
            next_diagnostics_s: 0.0,
        }
    }

    /// Adds `child`'s transforms to `/tf_static` the first time it reports.
    fn add_static(
        &mut self,
        child: &str,
        mount: &quadsim_core::SensorMount,
        optical: bool,
    ) -> Result<(), Ros2Error> {
        if self
            .static_transforms
            .iter()
            .any(|t| t.child_frame_id == child)
        {
            return Ok(());
        }
        self.static_transforms.push(TransformStamped {
            header: Header::new(Time::ZERO, &self.frames.base_link),
            child_frame_id: child.to_string(),
            transform: Transform {
                translation: mount.position_body.into(),
                rotation: Quaternion::from(mount.rotation_body),
            },
        });
        if optical {
            self.static_transforms.push(TransformStamped {
                header: Header::new(Time::ZERO, child),
                child_frame_id: format!("{child}_optical"),
                transform: Transform {
                    translation: nalgebra::Vector3::zeros().into(),
                    rotation: Quaternion::from(quadsim_core::optical_to_link()),
                },
            });
        }
        // Latched, the last message only: each one carries every static transform so far.
        self.publishers.tf_static.publish(TFMessage {
            transforms: self.static_transforms.clone(),
        })
    }

    fn status(
        &self,
        level: u8,
        name: &str,
        message: String,
        values: Vec<KeyValue>,
    ) -> DiagnosticStatus {
        DiagnosticStatus {
            level,
            name: name.to_string(),
            message,
            hardware_id: self.hardware_id.clone(),
            values,
        }
    }

    fn diagnostics(&self, time_s: f64, status: DiagnosticStatus) -> Result<(), LogError> {
        self.publishers
            .diagnostics
            .publish(DiagnosticArray {
                header: Header::new(time_from_s(time_s), ""),
                status: vec![status],
            })
            .map_err(encode)
    }
}

fn kv(key: &str, value: String) -> KeyValue {
    KeyValue {
        key: key.to_string(),
        value,
    }
}

impl LogSink for Ros2Sink {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        if record.time_s + 1e-9 < self.next_diagnostics_s {
            return Ok(());
        }
        self.next_diagnostics_s = record.time_s + 1.0 / DIAGNOSTICS_HZ;
        let error = record.state.position_world - record.reference.position_world;
        let mut values = vec![kv("position_error_m", format!("{:.6}", error.norm()))];
        let mut outside = false;
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            if let Some(bound) = record.telemetry.get(telemetry_keys::FUNNEL_BOUND_M[i]) {
                let margin = bound - error[i].abs();
                outside |= margin <= 0.0;
                values.push(kv(
                    &format!("funnel_margin_{axis}_m"),
                    format!("{margin:.6}"),
                ));
            }
        }
        let (level, message) = if outside {
            (
                1,
                "the error is at or beyond the funnel's bound".to_string(),
            )
        } else {
            (0, "flying".to_string())
        };
        let status = self.status(level, "quadsim/run", message, values);
        self.diagnostics(record.time_s, status)
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        if event.kind != "contact" {
            return Ok(());
        }
        let status = self.status(1, "quadsim/contact", event.message.to_string(), Vec::new());
        self.diagnostics(event.time_s, status)
    }

    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        let level = if outcome.is_completed() { 0 } else { 2 };
        let time_s = match outcome {
            Outcome::NonFinite { time_s, .. }
            | Outcome::Collision { time_s, .. }
            | Outcome::Interrupted { time_s }
            | Outcome::FlyAway { time_s, .. }
            | Outcome::FirmwareSilent { time_s, .. }
            | Outcome::FirmwareRestarted { time_s, .. }
            | Outcome::NodeSilent { time_s, .. } => *time_s,
            _ => self.next_diagnostics_s,
        };
        let status = self.status(
            level,
            "quadsim/outcome",
            outcome.to_string(),
            vec![kv("outcome", outcome.kind().to_string())],
        );
        self.diagnostics(time_s, status)
    }

    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        let Some(i) = self
            .publishers
            .cameras
            .iter()
            .position(|c| c.name == image.name)
        else {
            return Ok(());
        };
        let name = self.publishers.cameras[i].name.clone();
        self.add_static(&name, image.mount, true).map_err(encode)?;
        let optical = format!("{name}_optical");
        let stamp = time_from_s(image.time_s);
        let k = image.intrinsics;
        let mut data = Vec::with_capacity(image.depth_m.len() * 4);
        for d in image.depth_m {
            data.extend_from_slice(&d.to_le_bytes());
        }
        let camera = &self.publishers.cameras[i];
        camera
            .image
            .publish(Image {
                header: Header::new(stamp, &optical),
                height: k.height,
                width: k.width,
                encoding: "32FC1".into(),
                is_bigendian: 0,
                step: k.width * 4,
                data: Bytes(data),
            })
            .map_err(encode)?;
        camera
            .info
            .publish(CameraInfo {
                header: Header::new(stamp, &optical),
                height: k.height,
                width: k.width,
                distortion_model: "plumb_bob".into(),
                d: vec![0.0; 5],
                k: Covariance3(k.k()),
                r: Covariance3::diagonal([1.0; 3]),
                p: Projection(k.p()),
                binning_x: 0,
                binning_y: 0,
                roi: RegionOfInterest::default(),
            })
            .map_err(encode)
    }

    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        let Some(i) = self
            .publishers
            .lidars
            .iter()
            .position(|l| l.name == cloud.name)
        else {
            return Ok(());
        };
        let name = self.publishers.lidars[i].name.clone();
        self.add_static(&name, cloud.mount, false).map_err(encode)?;
        let mut data = Vec::with_capacity(cloud.points_body.len() * 12);
        for p in cloud.points_body {
            for c in p {
                data.extend_from_slice(&c.to_le_bytes());
            }
        }
        let field = |name: &str, offset: u32| PointField {
            name: name.into(),
            offset,
            datatype: 7,
            count: 1,
        };
        let n = cloud.points_body.len() as u32;
        self.publishers.lidars[i]
            .points
            .publish(PointCloud2 {
                header: Header::new(time_from_s(cloud.time_s), &self.frames.base_link),
                height: 1,
                width: n,
                fields: vec![field("x", 0), field("y", 4), field("z", 8)],
                is_bigendian: false,
                point_step: 12,
                row_step: 12 * n,
                data: Bytes(data),
                is_dense: true,
            })
            .map_err(encode)
    }

    /// Gives the reliable writers a moment (wall clock) to deliver and repair what they sent
    /// last before the run's participant goes: a large image's fragments are still in flight
    /// when the run's last step is done.
    fn finish(&mut self) -> Result<(), LogError> {
        std::thread::sleep(LINGER);
        Ok(())
    }
}
