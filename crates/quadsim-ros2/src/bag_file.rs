//! [`BagFile`]: one rosbag2 bag on disk — its MCAP storage (profile `ros2`, `ros2msg` schemas
//! with their dependencies, CDR messages, the `rosbag2` metadata record) and `metadata.yaml` —
//! written by one vehicle's [`crate::BagSink`] or by every vehicle of a [`crate::SwarmBag`].

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use byteorder::LittleEndian;
use quadsim_core::LogError;
use serde::Serialize;

use crate::msg::{RosMessage, definitions, time_from_s};

/// A topic of the bag: its channel, type and count.
#[derive(Debug, Clone)]
struct BagTopic {
    name: String,
    ros_type: String,
    channel: u16,
    count: u64,
    latched: bool,
}

/// An error of the bag's file `path`.
pub(crate) fn io_error(path: &Path, e: impl std::fmt::Display) -> LogError {
    LogError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// The bag's folder and MCAP file, its topics (each registered once, by name) and their counts.
pub(crate) struct BagFile {
    writer: mcap::Writer<BufWriter<File>>,
    folder: PathBuf,
    file_name: String,
    topics: Vec<BagTopic>,
    first_ns: Option<u64>,
    /// The latest message time written, ns.
    pub last_ns: u64,
    buffer: Vec<u8>,
    finished: bool,
    /// Who records `/clock`: the first vehicle at each time (a swarm's vehicles share the bag).
    clock: crate::ClockPublisher,
}

impl BagFile {
    /// Creates the bag folder `folder` and its MCAP file `<folder name>_0.mcap`.
    pub(crate) fn create(folder: &Path) -> Result<Self, LogError> {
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
        Ok(Self {
            writer,
            folder: folder.to_path_buf(),
            file_name,
            topics: Vec::new(),
            first_ns: None,
            last_ns: 0,
            buffer: Vec::new(),
            finished: false,
            clock: crate::ClockPublisher::default(),
        })
    }

    /// Whether `/clock` at `time_ns` is still to be recorded (once per time, whichever vehicle
    /// records first).
    pub(crate) fn clock_due(&self, time_ns: i64) -> bool {
        self.clock.take(time_ns)
    }

    /// The bag's folder.
    pub(crate) fn folder(&self) -> &Path {
        &self.folder
    }

    /// The index of topic `name` of type `M`, registered (with its schema) the first time.
    pub(crate) fn topic<M: RosMessage>(
        &mut self,
        name: String,
        latched: bool,
    ) -> Result<usize, LogError> {
        if let Some(i) = self.topics.iter().position(|t| t.name == name) {
            return Ok(i);
        }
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
        Ok(self.topics.len() - 1)
    }

    /// Writes `message` on topic `topic` at `time_s`: CDR (little endian) behind its 4-byte
    /// encapsulation header, as DDS carries it.
    pub(crate) fn write<M: Serialize>(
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

    /// Writes the `rosbag2` metadata record, the MCAP's summary and `metadata.yaml` (once).
    pub(crate) fn finish(&mut self) -> Result<(), LogError> {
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
