//! [`Ros2Sink`]: what the run's monitor writes, published on ROS 2 — the depth cameras' images,
//! the lidars' clouds, their frames on `/tf_static`, and the run's state on `diagnostics`.

use quadsim_core::{
    DepthImageFrame, LogError, LogEvent, LogSink, Outcome, PointCloudFrame, StepRecord,
};
use quadsim_sim::PlantConfig;

use crate::bridge::{TopicPublisher, latched_qos, publisher};
use crate::error::Ros2Error;
use crate::frames::VehicleFrames;
use crate::messages;
use crate::msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use crate::msg::geometry_msgs::TransformStamped;
use crate::msg::sensor_msgs::{CameraInfo, Image, PointCloud2, Range};
use crate::msg::std_msgs::Header;
use crate::msg::tf2_msgs::TFMessage;
use crate::msg::time_from_s;
use crate::msg::visualization_msgs::MarkerArray;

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
    ranges: Vec<TopicPublisher<Range>>,
    tf_static: TopicPublisher<TFMessage>,
    obstacles: TopicPublisher<MarkerArray>,
    diagnostics: TopicPublisher<DiagnosticArray>,
}

impl SensorPublishers {
    /// `<ns>/<camera>/depth` and `<ns>/<camera>/camera_info` for each depth camera,
    /// `<ns>/<lidar>/points` for each lidar, `<ns>/range_<i>` for each beam of the range finder,
    /// `/tf_static`, `/obstacles` and `<ns>/diagnostics`.
    pub(crate) fn new(
        node: &mut ros2_client::Node,
        namespace: &str,
        plant: &PlantConfig,
    ) -> Result<Self, Ros2Error> {
        let mut cameras = Vec::new();
        let mut lidars = Vec::new();
        let beams = plant
            .range_finder
            .as_ref()
            .map_or(0, |r| r.directions_body.len());
        let ranges = (0..beams)
            .map(|i| {
                publisher(
                    node,
                    namespace,
                    &messages::range_frame(i),
                    crate::sensor_qos(),
                )
            })
            .collect::<Result<_, _>>()?;
        for sensor in &plant.ray_sensors {
            let ns = format!("{namespace}/{}", sensor.name);
            match sensor.kind {
                quadsim_sim::plant::RaySensorKind::DepthCamera(_) => {
                    cameras.push(CameraPublishers {
                        name: sensor.name.clone(),
                        image: publisher(node, &ns, "depth", image_qos())?,
                        info: publisher(node, &ns, "camera_info", image_qos())?,
                    })
                }
                quadsim_sim::plant::RaySensorKind::Lidar(_) => lidars.push(LidarPublisher {
                    name: sensor.name.clone(),
                    points: publisher(node, &ns, "points", image_qos())?,
                }),
            }
        }
        Ok(Self {
            cameras,
            lidars,
            ranges,
            tf_static: publisher(node, "/", "tf_static", latched_qos())?,
            obstacles: publisher(node, "/", "obstacles", latched_qos())?,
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
    /// Sim time of the next diagnostics and range readings, s.
    next_diagnostics_s: f64,
    next_ranges_s: f64,
    /// The range readings' period, s, and the range finder's range, m.
    ranges_period_s: f64,
    max_range_m: f64,
    range_frames: Vec<TransformStamped>,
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
    /// The sink of `publishers` for a run of `plant`, its range readings at
    /// `ranges_rate_hz`; publishes the obstacles (latched) now.
    pub(crate) fn new(
        publishers: SensorPublishers,
        frames: VehicleFrames,
        hardware_id: &str,
        plant: &PlantConfig,
        ranges_rate_hz: f64,
    ) -> Result<Self, Ros2Error> {
        publishers.obstacles.publish(messages::obstacle_markers(
            &plant.environment.obstacles,
            &frames,
        ))?;
        let range_frames = plant
            .range_finder
            .as_ref()
            .map_or_else(Vec::new, |r| messages::range_frames(r, &frames));
        Ok(Self {
            publishers,
            hardware_id: hardware_id.to_string(),
            static_transforms: Vec::new(),
            next_diagnostics_s: 0.0,
            next_ranges_s: 0.0,
            ranges_period_s: 1.0 / ranges_rate_hz,
            max_range_m: plant.range_finder.as_ref().map_or(0.0, |r| r.max_range_m),
            range_frames,
            frames,
        })
    }

    /// The range finder's readings of `record`, due at its rate (its frames onto `/tf_static`
    /// first).
    fn ranges(&mut self, record: &StepRecord<'_>) -> Result<(), Ros2Error> {
        if self.publishers.ranges.is_empty() || record.time_s + 1e-9 < self.next_ranges_s {
            return Ok(());
        }
        if !self.range_frames.is_empty() {
            self.static_transforms.append(&mut self.range_frames);
            self.publishers.tf_static.publish(TFMessage {
                transforms: self.static_transforms.clone(),
            })?;
        }
        self.next_ranges_s = record.time_s + self.ranges_period_s;
        let stamp = time_from_s(record.time_s);
        for (i, (p, r)) in self
            .publishers
            .ranges
            .iter()
            .zip(record.ranges_m.iter())
            .enumerate()
        {
            p.publish(messages::range(
                i,
                *r,
                self.max_range_m,
                stamp,
                &self.frames,
            ))?;
        }
        Ok(())
    }

    /// Adds `name`'s frames to `/tf_static` the first time it reports.
    fn add_static(
        &mut self,
        name: &str,
        mount: &quadsim_core::SensorMount,
        optical: bool,
    ) -> Result<(), Ros2Error> {
        if !messages::add_sensor_frames(
            &mut self.static_transforms,
            name,
            mount,
            optical,
            &self.frames,
        ) {
            return Ok(());
        }
        // Latched, the last message only: each one carries every static transform so far.
        self.publishers.tf_static.publish(TFMessage {
            transforms: self.static_transforms.clone(),
        })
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

impl LogSink for Ros2Sink {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        self.ranges(record).map_err(encode)?;
        if record.time_s + 1e-9 < self.next_diagnostics_s {
            return Ok(());
        }
        self.next_diagnostics_s = record.time_s + 1.0 / DIAGNOSTICS_HZ;
        self.diagnostics(
            record.time_s,
            messages::run_status(record, &self.hardware_id),
        )
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        if event.kind != "contact" {
            return Ok(());
        }
        self.diagnostics(
            event.time_s,
            messages::contact_status(event.message, &self.hardware_id),
        )
    }

    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        let time_s = messages::outcome_time_s(outcome).unwrap_or(self.next_diagnostics_s);
        self.diagnostics(time_s, messages::outcome_status(outcome, &self.hardware_id))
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
        self.add_static(image.name, image.mount, true)
            .map_err(encode)?;
        let (message, info) = messages::depth_image(image, &self.frames);
        let camera = &self.publishers.cameras[i];
        camera.image.publish(message).map_err(encode)?;
        camera.info.publish(info).map_err(encode)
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
        self.add_static(cloud.name, cloud.mount, false)
            .map_err(encode)?;
        self.publishers.lidars[i]
            .points
            .publish(messages::point_cloud(cloud, &self.frames))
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
