//! [`BagSink`]: a run as a ROS 2 bag — the topics the bridge publishes, recorded into rosbag2's
//! MCAP storage (profile `ros2`, `ros2msg` schemas with their dependencies, CDR messages, the
//! `rosbag2` metadata record) and its `metadata.yaml`, which ROS 2's tools, `rosbags` and
//! Foxglove read.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use byteorder::LittleEndian;
use quadsim_core::{
    DepthImageFrame, LogError, LogEvent, LogSink, Outcome, PointCloudFrame, StepRecord,
};
use quadsim_model::VehicleModel;
use quadsim_sensors::ImuTruth;
use serde::Serialize;

use crate::frames::{self, VehicleFrames};
use crate::messages;
use crate::msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use crate::msg::geometry_msgs::{PoseStamped, TransformStamped};
use crate::msg::nav_msgs::Odometry;
use crate::msg::rosgraph_msgs::Clock;
use crate::msg::sensor_msgs::{CameraInfo, Image, Imu, PointCloud2, Range};
use crate::msg::std_msgs::{Float64MultiArray, Header};
use crate::msg::tf2_msgs::TFMessage;
use crate::msg::visualization_msgs::MarkerArray;
use crate::msg::{RosMessage, definitions, time_from_s};

/// How a bag is written.
#[derive(Debug, Clone, PartialEq)]
pub struct BagOptions {
    /// The vehicle's namespace (its topics are `/<namespace>/odom`, …).
    pub namespace: String,
    /// The vehicle's frames.
    pub frames: VehicleFrames,
    /// `/clock`, `odom`, `pose`, `imu`, `/tf` and `rotor_speeds` per second of sim time (every
    /// physics step at most); images and clouds come at their sensors' rates, diagnostics at
    /// 10 Hz.
    pub state_rate_hz: f64,
    /// The IMU model's covariances, for a world with sensors ([`messages::imu_covariances`]).
    pub imu_covariances: Option<[crate::msg::Covariance3; 2]>,
}

impl Default for BagOptions {
    fn default() -> Self {
        Self {
            namespace: "quad".into(),
            frames: VehicleFrames::default(),
            state_rate_hz: 100.0,
            imu_covariances: None,
        }
    }
}

/// A topic of the bag: its channel, type and count.
#[derive(Debug, Clone)]
struct BagTopic {
    name: String,
    ros_type: String,
    channel: u16,
    count: u64,
    latched: bool,
}

/// The channels of one sensor.
#[derive(Debug, Clone)]
struct SensorTopics {
    name: String,
    first: usize,
}

/// A run recorded as a ROS 2 bag: a folder with `metadata.yaml` and `<folder name>_0.mcap`.
/// Hand it to the run as a sink (e.g. `quadsim_experiments::FlightOptions::sink`); finishing
/// it writes the MCAP's summary and `metadata.yaml`.
pub struct BagSink {
    writer: mcap::Writer<BufWriter<File>>,
    folder: PathBuf,
    file_name: String,
    topics: Vec<BagTopic>,
    cameras: Vec<SensorTopics>,
    lidars: Vec<SensorTopics>,
    options: BagOptions,
    model: std::sync::Arc<VehicleModel>,
    imu: ImuTruth,
    /// Sim time of the next state record and the next diagnostics, s.
    next_state_s: f64,
    next_diagnostics_s: f64,
    first_ns: Option<u64>,
    last_ns: u64,
    static_transforms: Vec<TransformStamped>,
    /// The range finder's first topic (0: none), its range, its beams' frames (until recorded).
    ranges_first: usize,
    max_range_m: f64,
    range_frames: Vec<TransformStamped>,
    buffer: Vec<u8>,
    finished: bool,
}

impl std::fmt::Debug for BagSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BagSink")
            .field("folder", &self.folder)
            .field("topics", &self.topics.len())
            .finish_non_exhaustive()
    }
}

/// Topics of every bag, in this order (their index in [`BagSink::topics`]).
const CLOCK: usize = 0;
const ODOM: usize = 1;
const POSE: usize = 2;
const IMU: usize = 3;
const TF: usize = 4;
const TF_STATIC: usize = 5;
const ROTOR_SPEEDS: usize = 6;
const DIAGNOSTICS: usize = 7;
const OBSTACLES: usize = 8;

fn io_error(path: &Path, e: impl std::fmt::Display) -> LogError {
    LogError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl BagSink {
    /// Creates the bag folder `folder` (it must not hold a bag already) for a run of `model`
    /// of `plant` (its cameras, lidars, range finder and obstacles), at a physics step of
    /// `dt_s`; the obstacles are recorded at once (`/obstacles`, at t = 0).
    ///
    /// # Errors
    /// [`LogError::Io`] when the folder or its MCAP file cannot be made.
    pub fn create(
        folder: &Path,
        model: std::sync::Arc<VehicleModel>,
        plant: &quadsim_sim::PlantConfig,
        dt_s: f64,
        options: BagOptions,
    ) -> Result<Self, LogError> {
        std::fs::create_dir_all(folder).map_err(|source| LogError::Io {
            path: folder.to_path_buf(),
            source,
        })?;
        let stem = folder
            .file_name()
            .map_or_else(|| "bag".to_string(), |n| n.to_string_lossy().into_owned());
        let file_name = format!("{stem}_0.mcap");
        let path = folder.join(&file_name);
        let file = File::create(&path).map_err(|source| LogError::Io {
            path: path.clone(),
            source,
        })?;
        let writer = mcap::WriteOptions::new()
            .profile("ros2")
            .compression(Some(mcap::Compression::Zstd))
            .library(concat!("quadsim-ros2 ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| io_error(&path, e))?;
        let mut bag = Self {
            writer,
            folder: folder.to_path_buf(),
            file_name,
            topics: Vec::new(),
            cameras: Vec::new(),
            lidars: Vec::new(),
            imu: ImuTruth::new(dt_s),
            model,
            next_state_s: 0.0,
            next_diagnostics_s: 0.0,
            first_ns: None,
            last_ns: 0,
            static_transforms: Vec::new(),
            ranges_first: 0,
            max_range_m: 0.0,
            range_frames: Vec::new(),
            buffer: Vec::new(),
            finished: false,
            options,
        };
        bag.add_topics(plant)?;
        let markers = messages::obstacle_markers(&plant.environment.obstacles, &bag.options.frames);
        bag.write(OBSTACLES, 0.0, &markers)?;
        Ok(bag)
    }

    /// Every topic of a run of `plant`, in the order of the indices above, then the
    /// range finder's beams, then each sensor's.
    fn add_topics(&mut self, plant: &quadsim_sim::PlantConfig) -> Result<(), LogError> {
        let ns = format!("/{}", self.options.namespace.trim_matches('/'));
        self.add_topic::<Clock>("/clock".into(), false)?;
        self.add_topic::<Odometry>(format!("{ns}/odom"), false)?;
        self.add_topic::<PoseStamped>(format!("{ns}/pose"), false)?;
        self.add_topic::<Imu>(format!("{ns}/imu"), false)?;
        self.add_topic::<TFMessage>("/tf".into(), false)?;
        self.add_topic::<TFMessage>("/tf_static".into(), true)?;
        self.add_topic::<Float64MultiArray>(format!("{ns}/rotor_speeds"), false)?;
        self.add_topic::<DiagnosticArray>(format!("{ns}/diagnostics"), false)?;
        self.add_topic::<MarkerArray>("/obstacles".into(), true)?;
        if let Some(r) = &plant.range_finder {
            self.ranges_first = self.topics.len();
            self.max_range_m = r.max_range_m;
            for i in 0..r.directions_body.len() {
                self.add_topic::<Range>(format!("{ns}/{}", messages::range_frame(i)), false)?;
            }
            self.range_frames = messages::range_frames(r, &self.options.frames);
        }
        for sensor in &plant.ray_sensors {
            let first = self.topics.len();
            let base = format!("{ns}/{}", sensor.name);
            let topics = SensorTopics {
                name: sensor.name.clone(),
                first,
            };
            match sensor.kind {
                quadsim_sim::plant::RaySensorKind::DepthCamera(_) => {
                    self.add_topic::<Image>(format!("{base}/depth"), false)?;
                    self.add_topic::<CameraInfo>(format!("{base}/camera_info"), false)?;
                    self.cameras.push(topics);
                }
                quadsim_sim::plant::RaySensorKind::Lidar(_) => {
                    self.add_topic::<PointCloud2>(format!("{base}/points"), false)?;
                    self.lidars.push(topics);
                }
            }
        }
        Ok(())
    }

    /// The bag's folder.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    fn add_topic<M: RosMessage>(&mut self, name: String, latched: bool) -> Result<(), LogError> {
        let path = self.folder.join(&self.file_name);
        let ros_type = format!("{}/msg/{}", M::PACKAGE, M::NAME);
        let definition = definitions::ros2msg(M::PACKAGE, M::NAME)
            .ok_or_else(|| io_error(&path, format!("no definition of {ros_type}")))?;
        let schema = self
            .writer
            .add_schema(&ros_type, "ros2msg", definition.as_bytes())
            .map_err(|e| io_error(&path, e))?;
        let mut metadata = BTreeMap::new();
        metadata.insert("offered_qos_profiles".to_string(), qos_yaml(latched));
        let channel = self
            .writer
            .add_channel(schema, &name, "cdr", &metadata)
            .map_err(|e| io_error(&path, e))?;
        self.topics.push(BagTopic {
            name,
            ros_type,
            channel,
            count: 0,
            latched,
        });
        Ok(())
    }

    /// Writes `message` on topic `topic` at `time_s`: CDR (little endian) behind its 4-byte
    /// encapsulation header, as DDS carries it.
    fn write<M: Serialize>(
        &mut self,
        topic: usize,
        time_s: f64,
        message: &M,
    ) -> Result<(), LogError> {
        self.buffer.clear();
        self.buffer.extend_from_slice(&[0, 1, 0, 0]);
        let mut serializer = cdr_encoding::CdrSerializer::<_, LittleEndian>::new(&mut self.buffer);
        message
            .serialize(&mut serializer)
            .map_err(|e| LogError::Encode {
                channel: self.topics[topic].name.clone(),
                message: e.to_string(),
            })?;
        let time_ns = time_from_s(time_s).to_nanos().max(0) as u64;
        let t = &mut self.topics[topic];
        let header = mcap::records::MessageHeader {
            channel_id: t.channel,
            sequence: t.count as u32,
            log_time: time_ns,
            publish_time: time_ns,
        };
        t.count += 1;
        self.first_ns = Some(self.first_ns.map_or(time_ns, |f| f.min(time_ns)));
        self.last_ns = self.last_ns.max(time_ns);
        let path = self.folder.join(&self.file_name);
        self.writer
            .write_to_known_channel(&header, &self.buffer)
            .map_err(|e| io_error(&path, e))
    }

    fn write_state(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        let stamp = time_from_s(record.time_s);
        let f = self.options.frames.clone();
        let t = record.time_s;
        self.write(CLOCK, t, &Clock { clock: stamp })?;
        self.write(ODOM, t, &frames::odometry(record.state, stamp, &f))?;
        self.write(POSE, t, &frames::pose_stamped(record.state, stamp, &f))?;
        let imu = messages::imu(
            record.state,
            record.sensors.zip(self.options.imu_covariances.as_ref()),
            self.imu.specific_force_body(record.state),
            stamp,
            &f,
        );
        self.write(IMU, t, &imu)?;
        let tf = TFMessage {
            transforms: vec![frames::odom_to_base_link(record.state, stamp, &f)],
        };
        self.write(TF, t, &tf)?;
        let speeds = messages::rotor_speeds(&self.model, record.applied);
        self.write(ROTOR_SPEEDS, t, &speeds)?;
        if self.ranges_first == 0 {
            return Ok(());
        }
        if !self.range_frames.is_empty() {
            self.static_transforms.append(&mut self.range_frames);
            let message = TFMessage {
                transforms: self.static_transforms.clone(),
            };
            self.write(TF_STATIC, t, &message)?;
        }
        for (i, r) in record.ranges_m.iter().enumerate() {
            let message = messages::range(i, *r, self.max_range_m, stamp, &self.options.frames);
            self.write(self.ranges_first + i, t, &message)?;
        }
        Ok(())
    }

    fn diagnostics(&mut self, time_s: f64, status: DiagnosticStatus) -> Result<(), LogError> {
        let message = DiagnosticArray {
            header: Header::new(time_from_s(time_s), ""),
            status: vec![status],
        };
        self.write(DIAGNOSTICS, time_s, &message)
    }

    fn add_static(
        &mut self,
        name: &str,
        mount: &quadsim_core::SensorMount,
        optical: bool,
        time_s: f64,
    ) -> Result<(), LogError> {
        let f = self.options.frames.clone();
        if messages::add_sensor_frames(&mut self.static_transforms, name, mount, optical, &f) {
            let message = TFMessage {
                transforms: self.static_transforms.clone(),
            };
            self.write(TF_STATIC, time_s, &message)?;
        }
        Ok(())
    }

    /// `metadata.yaml` of the bag as written so far (rosbag2's version 9).
    fn metadata_yaml(&self) -> String {
        let start = self.first_ns.unwrap_or(0);
        let duration = self.last_ns.saturating_sub(start);
        let total: u64 = self.topics.iter().map(|t| t.count).sum();
        let mut y = String::new();
        y.push_str("rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n");
        y.push_str(&format!("  duration:\n    nanoseconds: {duration}\n"));
        y.push_str(&format!(
            "  starting_time:\n    nanoseconds_since_epoch: {start}\n"
        ));
        y.push_str(&format!(
            "  message_count: {total}\n  topics_with_message_count:\n"
        ));
        for t in &self.topics {
            y.push_str(&format!(
                "    - topic_metadata:\n        name: {}\n        type: {}\n        \
                 serialization_format: cdr\n        offered_qos_profiles:\n{}        \
                 type_description_hash: \"\"\n      message_count: {}\n",
                t.name,
                t.ros_type,
                qos_list_yaml(t.latched, "          "),
                t.count
            ));
        }
        y.push_str("  compression_format: \"\"\n  compression_mode: \"\"\n");
        y.push_str(&format!(
            "  relative_file_paths:\n    - {}\n",
            self.file_name
        ));
        y.push_str(&format!(
            "  files:\n    - path: {}\n      starting_time:\n        nanoseconds_since_epoch: \
             {start}\n      duration:\n        nanoseconds: {duration}\n      message_count: \
             {total}\n",
            self.file_name
        ));
        y.push_str("  custom_data: {}\n  ros_distro: kilted\n");
        y
    }
}

/// A topic's offered QoS in rosbag2's version-9 YAML, one profile, as a list under `indent`.
fn qos_list_yaml(latched: bool, indent: &str) -> String {
    let (reliability, durability) = if latched {
        ("reliable", "transient_local")
    } else {
        ("reliable", "volatile")
    };
    format!(
        "{indent}- history: keep_last\n{indent}  depth: 10\n{indent}  reliability: {reliability}\n\
         {indent}  durability: {durability}\n{indent}  deadline:\n{indent}    sec: 0\n\
         {indent}    nsec: 0\n{indent}  lifespan:\n{indent}    sec: 0\n{indent}    nsec: 0\n\
         {indent}  liveliness: automatic\n{indent}  liveliness_lease_duration:\n\
         {indent}    sec: 0\n{indent}    nsec: 0\n{indent}  avoid_ros_namespace_conventions: false\n"
    )
}

/// The same, as a channel's `offered_qos_profiles` metadata (a YAML document).
fn qos_yaml(latched: bool) -> String {
    qos_list_yaml(latched, "")
}

impl LogSink for BagSink {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        if record.time_s + 1e-9 >= self.next_state_s {
            self.next_state_s = record.time_s + 1.0 / self.options.state_rate_hz;
            self.write_state(record)?;
        }
        self.imu.observe(record.state);
        if record.time_s + 1e-9 >= self.next_diagnostics_s {
            self.next_diagnostics_s = record.time_s + 0.1;
            let status = messages::run_status(record, &self.model.name);
            self.diagnostics(record.time_s, status)?;
        }
        Ok(())
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        if event.kind != "contact" {
            return Ok(());
        }
        let status = messages::contact_status(event.message, &self.model.name);
        self.diagnostics(event.time_s, status)
    }

    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        let time_s = messages::outcome_time_s(outcome).unwrap_or(self.last_ns as f64 * 1e-9);
        let status = messages::outcome_status(outcome, &self.model.name);
        self.diagnostics(time_s, status)
    }

    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        let Some(first) = self
            .cameras
            .iter()
            .find(|c| c.name == image.name)
            .map(|c| c.first)
        else {
            return Ok(());
        };
        self.add_static(image.name, image.mount, true, image.time_s)?;
        let (message, info) = messages::depth_image(image, &self.options.frames);
        self.write(first, image.time_s, &message)?;
        self.write(first + 1, image.time_s, &info)
    }

    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        let Some(first) = self
            .lidars
            .iter()
            .find(|l| l.name == cloud.name)
            .map(|l| l.first)
        else {
            return Ok(());
        };
        self.add_static(cloud.name, cloud.mount, false, cloud.time_s)?;
        let message = messages::point_cloud(cloud, &self.options.frames);
        self.write(first, cloud.time_s, &message)
    }

    fn finish(&mut self) -> Result<(), LogError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        let yaml = self.metadata_yaml();
        let path = self.folder.join(&self.file_name);
        let mut metadata = BTreeMap::new();
        metadata.insert("serialized_metadata".to_string(), yaml.clone());
        metadata.insert("ROS_DISTRO".to_string(), "kilted".to_string());
        self.writer
            .write_metadata(&mcap::records::Metadata {
                name: "rosbag2".into(),
                metadata,
            })
            .map_err(|e| io_error(&path, e))?;
        self.writer.finish().map_err(|e| io_error(&path, e))?;
        let yaml_path = self.folder.join("metadata.yaml");
        std::fs::write(&yaml_path, yaml).map_err(|source| LogError::Io {
            path: yaml_path,
            source,
        })
    }
}
