//! Reading a quadsim MCAP log back: channels, counts, metadata, typed messages, CSV export.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// Why a log could not be read or exported.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not a valid (finished) MCAP file.
    #[error("{path}: not a readable MCAP file: {message}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What the mcap crate said.
        message: String,
    },
    /// A message that does not decode as its channel's type.
    #[error("{path}: {topic}: message {index}: {message}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// The channel.
        topic: String,
        /// Index of the message in its channel.
        index: usize,
        /// What serde said.
        message: String,
    },
}

/// One channel of a log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema_name: String,
    /// Schema encoding (`protobuf`; `jsonschema` in logs of quadsim 0.1.0).
    pub schema_encoding: String,
    /// The schema record's data (a protobuf `FileDescriptorSet`, or a JSON Schema's text).
    pub schema: Vec<u8>,
    /// Message encoding (`protobuf`; `json` in logs of quadsim 0.1.0).
    pub message_encoding: String,
    /// Messages in the file.
    pub message_count: u64,
}

/// A whole MCAP log in memory.
#[derive(Debug, Clone)]
pub struct McapLog {
    path: PathBuf,
    bytes: Vec<u8>,
    /// Channels, by topic.
    pub channels: BTreeMap<String, ChannelInfo>,
    /// Metadata records, by name (`quadsim`, `quadsim.summary`).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// First and last message times, ns.
    pub time_range_ns: (u64, u64),
    /// The protobuf message type of each protobuf channel, by topic.
    decoders: BTreeMap<String, prost_reflect::MessageDescriptor>,
    /// `Some(why)` for a log that was never finished (the writer was killed, the disk filled
    /// up): it has no summary section, and what it holds was recovered by reading its records
    /// in order up to the first incomplete one.
    pub unfinished: Option<String>,
}

impl McapLog {
    /// Reads and indexes `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, ReadError> {
        let path = path.as_ref().to_path_buf();
        let bytes = std::fs::read(&path).map_err(|source| ReadError::Io {
            path: path.clone(),
            source,
        })?;
        let bad = |message: String| ReadError::Mcap {
            path: path.clone(),
            message,
        };
        let summary = match mcap::Summary::read(&bytes) {
            Ok(Some(summary)) => summary,
            Ok(None) => return Self::recover(path, bytes, "no summary section".into()),
            Err(e) => return Self::recover(path, bytes, e.to_string()),
        };
        let stats = summary
            .stats
            .clone()
            .ok_or_else(|| bad("no statistics record".into()))?;
        let mut channels = BTreeMap::new();
        for (id, c) in &summary.channels {
            let mut info = channel_info(c);
            info.message_count = stats.channel_message_counts.get(id).copied().unwrap_or(0);
            channels.insert(c.topic.clone(), info);
        }
        let mut metadata = BTreeMap::new();
        for index in &summary.metadata_indexes {
            let m = mcap::read::metadata(&bytes, index).map_err(|e| bad(e.to_string()))?;
            metadata.insert(m.name, m.metadata);
        }
        let decoders = decoders(&path, &channels)?;
        Ok(Self {
            path,
            bytes,
            channels,
            metadata,
            decoders,
            time_range_ns: (stats.message_start_time, stats.message_end_time),
            unfinished: None,
        })
    }

    /// Reads an unfinished log record by record, keeping everything up to the first record that
    /// is incomplete or damaged (a chunk cut off by a full disk). `why` is what the summary
    /// reader said.
    fn recover(path: PathBuf, bytes: Vec<u8>, why: String) -> Result<Self, ReadError> {
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(ReadError::Mcap {
                path,
                message: "no MCAP magic at the start".into(),
            });
        }
        let mut channels: BTreeMap<String, ChannelInfo> = BTreeMap::new();
        let mut metadata = BTreeMap::new();
        let mut time_range_ns = (u64::MAX, 0);
        let mut stopped = None;
        let options = enumset::enum_set!(mcap::read::Options::IgnoreEndMagic);
        if let Ok(records) = mcap::read::LinearReader::new_with_options(&bytes, options) {
            for record in records {
                match record {
                    Ok(mcap::records::Record::Metadata(m)) => {
                        metadata.insert(m.name, m.metadata);
                    }
                    Ok(_) => {}
                    Err(e) => {
                        stopped = Some(e.to_string());
                        break;
                    }
                }
            }
        }
        if let Ok(messages) = mcap::MessageStream::new_with_options(&bytes, options) {
            for m in messages {
                let Ok(m) = m else { break };
                let c = channels
                    .entry(m.channel.topic.clone())
                    .or_insert_with(|| channel_info(&m.channel));
                c.message_count += 1;
                time_range_ns = (
                    time_range_ns.0.min(m.log_time),
                    time_range_ns.1.max(m.log_time),
                );
            }
        }
        if time_range_ns.0 > time_range_ns.1 {
            time_range_ns = (0, 0);
        }
        let why = match stopped {
            Some(at) => format!("{why}; records read up to: {at}"),
            None => why,
        };
        let decoders = decoders(&path, &channels)?;
        Ok(Self {
            path,
            bytes,
            channels,
            metadata,
            decoders,
            time_range_ns,
            unfinished: Some(why),
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Duration covered by messages, s.
    pub fn duration_s(&self) -> f64 {
        (self.time_range_ns.1 - self.time_range_ns.0) as f64 * 1e-9
    }

    /// Every message of `topic` in file order: log time (ns) and raw JSON.
    pub fn raw(&self, topic: &str) -> Result<Vec<(u64, Vec<u8>)>, ReadError> {
        let options = if self.unfinished.is_some() {
            enumset::enum_set!(mcap::read::Options::IgnoreEndMagic)
        } else {
            enumset::EnumSet::empty()
        };
        let stream = mcap::MessageStream::new_with_options(&self.bytes, options).map_err(|e| {
            ReadError::Mcap {
                path: self.path.clone(),
                message: e.to_string(),
            }
        })?;
        let mut out = Vec::new();
        for m in stream {
            let m = match m {
                Ok(m) => m,
                // An unfinished log ends at its first incomplete record.
                Err(_) if self.unfinished.is_some() => break,
                Err(e) => {
                    return Err(ReadError::Mcap {
                        path: self.path.clone(),
                        message: e.to_string(),
                    });
                }
            };
            if m.channel.topic == topic {
                out.push((m.log_time, m.data.into_owned()));
            }
        }
        Ok(out)
    }

    /// Every message of `topic` in file order as JSON, whatever the log's encoding: protobuf
    /// messages are decoded with the schema the file carries (see [`crate::McapLog`]'s readers
    /// for the form), JSON ones are parsed.
    pub fn json(&self, topic: &str) -> Result<Vec<(u64, serde_json::Value)>, ReadError> {
        let decoder = self.decoders.get(topic);
        self.raw(topic)?
            .iter()
            .enumerate()
            .map(|(index, (t, data))| {
                let value = match decoder {
                    Some(d) => crate::decode::to_json(d, data),
                    None => serde_json::from_slice(data).map_err(|e| e.to_string()),
                };
                value.map(|v| (*t, v)).map_err(|message| ReadError::Decode {
                    path: self.path.clone(),
                    topic: topic.to_string(),
                    index,
                    message,
                })
            })
            .collect()
    }

    /// Every message of `topic` with its log time (ns), decoded as `T` (quadsim's messages, or
    /// the views of Foxglove's in [`crate::views`]), from either format.
    pub fn decode_timed<T: DeserializeOwned>(
        &self,
        topic: &str,
    ) -> Result<Vec<(u64, T)>, ReadError> {
        self.json(topic)?
            .into_iter()
            .enumerate()
            .map(|(index, (t, value))| {
                T::deserialize(value)
                    .map(|m| (t, m))
                    .map_err(|e| ReadError::Decode {
                        path: self.path.clone(),
                        topic: topic.to_string(),
                        index,
                        message: e.to_string(),
                    })
            })
            .collect()
    }

    /// Every message of `topic`, decoded as `T` (see [`McapLog::decode_timed`]).
    pub fn decode<T: DeserializeOwned>(&self, topic: &str) -> Result<Vec<T>, ReadError> {
        Ok(self
            .decode_timed(topic)?
            .into_iter()
            .map(|(_, m)| m)
            .collect())
    }

    /// The `quadsim.summary` metadata's outcome, if the log has one.
    pub fn outcome(&self) -> Option<&str> {
        self.metadata
            .get("quadsim.summary")
            .and_then(|m| m.get("outcome"))
            .map(String::as_str)
    }

    /// The vehicles of a swarm's log ([`crate::SwarmMcap`]), in the swarm's order; none for a
    /// run's.
    pub fn vehicles(&self) -> Vec<&str> {
        self.metadata
            .get("quadsim")
            .and_then(|m| m.get("vehicles"))
            .map(|v| v.split(',').filter(|n| !n.is_empty()).collect())
            .unwrap_or_default()
    }

    /// Vehicle `name`'s outcome in a swarm's log, if the log has it.
    pub fn vehicle_outcome(&self, name: &str) -> Option<&str> {
        self.metadata
            .get(&crate::vehicle_summary_name(name))
            .and_then(|m| m.get("outcome"))
            .map(String::as_str)
    }

    /// Writes one CSV file per channel into `dir` (`vehicle_state.csv` for `/vehicle/state`):
    /// a header row of dotted field names (`position_world.x`, `rotor_thrusts_n.0`) after
    /// `log_time_s`, then one row per message. Returns the files written.
    pub fn export_csv(&self, dir: &Path) -> Result<Vec<PathBuf>, ReadError> {
        std::fs::create_dir_all(dir).map_err(|source| ReadError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let mut written = Vec::new();
        for topic in self.channels.keys() {
            let rows: Vec<(u64, Vec<(String, String)>)> = self
                .json(topic)?
                .into_iter()
                .map(|(t, value)| {
                    let mut fields = Vec::new();
                    flatten("", &value, &mut fields);
                    (t, fields)
                })
                .collect();
            let mut columns: Vec<String> = Vec::new();
            let mut seen = std::collections::HashSet::new();
            for (_, fields) in &rows {
                for (k, _) in fields {
                    if seen.insert(k.clone()) {
                        columns.push(k.clone());
                    }
                }
            }
            let name = topic.trim_start_matches('/').replace('/', "_");
            let file = dir.join(format!("{name}.csv"));
            let io = |source| ReadError::Io {
                path: file.clone(),
                source,
            };
            let csv_io = |e: csv::Error| io(std::io::Error::from(e));
            let mut out = csv::Writer::from_writer(std::fs::File::create(&file).map_err(io)?);
            out.write_record(
                std::iter::once("log_time_s").chain(columns.iter().map(String::as_str)),
            )
            .map_err(csv_io)?;
            let mut record = Vec::with_capacity(columns.len() + 1);
            for (t, fields) in &rows {
                let map: BTreeMap<&str, &str> = fields
                    .iter()
                    .map(|(k, v)| (k.as_str(), v.as_str()))
                    .collect();
                record.clear();
                record.push(format!("{}", *t as f64 * 1e-9));
                record.extend(
                    columns
                        .iter()
                        .map(|c| map.get(c.as_str()).copied().unwrap_or("").to_string()),
                );
                out.write_record(&record).map_err(csv_io)?;
            }
            out.flush().map_err(io)?;
            written.push(file);
        }
        Ok(written)
    }
}

fn channel_info(c: &mcap::Channel<'_>) -> ChannelInfo {
    let schema = c.schema.as_ref();
    ChannelInfo {
        topic: c.topic.clone(),
        schema_name: schema.map(|s| s.name.clone()).unwrap_or_default(),
        schema_encoding: schema.map(|s| s.encoding.clone()).unwrap_or_default(),
        schema: schema.map(|s| s.data.to_vec()).unwrap_or_default(),
        message_encoding: c.message_encoding.clone(),
        message_count: 0,
    }
}

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        serde_json::Value::Object(m) => {
            for (k, v) in m {
                flatten(&key(k), v, out);
            }
        }
        serde_json::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                flatten(&key(&i.to_string()), v, out);
            }
        }
        serde_json::Value::Null => out.push((prefix.to_string(), String::new())),
        serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        other => out.push((prefix.to_string(), other.to_string())),
    }
}

/// The message types of the protobuf channels, from the schemas the file carries.
fn decoders(
    path: &Path,
    channels: &BTreeMap<String, ChannelInfo>,
) -> Result<BTreeMap<String, prost_reflect::MessageDescriptor>, ReadError> {
    channels
        .values()
        .filter(|c| c.message_encoding == "protobuf")
        .map(|c| {
            crate::decode::descriptor(&c.schema_name, &c.schema)
                .map(|d| (c.topic.clone(), d))
                .map_err(|message| ReadError::Mcap {
                    path: path.to_path_buf(),
                    message,
                })
        })
        .collect()
}
