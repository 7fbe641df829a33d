//! [`McapSink`]: a run written as an MCAP file that Foxglove opens.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use quadsim_core::telemetry_keys as key;
use quadsim_core::{EventLevel, FunnelWatch, LogError, LogEvent, LogSink, StepRecord};

use crate::channels::{self, ChannelSpec};
use crate::foxglove::{Log, Time, Vector3};
use crate::mapping::{self, telemetry3};
use crate::messages::TelemetryOut;
use crate::options::{LogCompression, McapOptions, RunInfo};
use crate::scene::{self, VehicleScene};
use crate::ticker::Ticker;

struct Ids {
    tf: u16,
    scene_world: u16,
    scene_vehicle: u16,
    log: u16,
    state: u16,
    reference: u16,
    tracking_error: u16,
    control: u16,
    disturbance: u16,
    ranges: Option<u16>,
    telemetry: u16,
}

/// Running figures for the summary metadata written at the end.
#[derive(Default)]
struct Tally {
    records: u64,
    last_time_s: f64,
    max_error_m: f64,
    outcome: Option<String>,
    events: u64,
}

/// A [`LogSink`] writing an MCAP file: Foxglove's `FrameTransform`, `SceneUpdate` and `Log`
/// channels and quadsim's own (see [`crate::channels`]), JSON-encoded with their JSON Schemas
/// embedded, plus a `quadsim` metadata record (world file, seed, backend, version) and, when
/// finished, a `quadsim.summary` one.
///
/// [`LogSink::finish`] writes the index and footer: the file is valid whatever the outcome.
/// Dropping an unfinished sink finishes it too.
pub struct McapSink<W: Write + Seek> {
    writer: Option<mcap::Writer<W>>,
    path: PathBuf,
    ids: Ids,
    buf: Vec<u8>,
    data_every: u64,
    scene: Ticker,
    telemetry: Ticker,
    sequence: u32,
    rotors_body: Vec<[f64; 3]>,
    vehicle_radius_m: f64,
    funnel: FunnelWatch,
    tally: Tally,
}

impl<W: Write + Seek> std::fmt::Debug for McapSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapSink")
            .field("path", &self.path)
            .field("records", &self.tally.records)
            .finish()
    }
}

pub(crate) fn nanos(time_s: f64) -> u64 {
    (time_s.max(0.0) * 1e9).round() as u64
}

/// The `quadsim` metadata record: the world, its file verbatim, seeds, backend, rates, version.
fn run_metadata(info: &RunInfo) -> BTreeMap<String, String> {
    [
        ("world", info.world_name.clone()),
        ("world_path", info.world_path.clone()),
        ("world_file", info.world_text.clone()),
        ("seed", info.seed.clone()),
        ("backend", info.backend.clone()),
        ("controller", info.controller.clone()),
        ("vehicle", info.vehicle.clone()),
        ("physics_rate_hz", info.physics_rate_hz.to_string()),
        ("control_rate_hz", info.control_rate_hz.to_string()),
        ("duration_s", info.duration_s.to_string()),
        ("quadsim_version", env!("CARGO_PKG_VERSION").to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// An error of the MCAP writer on `path`: an I/O error (a full disk, a file size limit) names the
/// file and keeps the operating system's error; anything else is an encoding error.
fn write_error(path: &Path, e: mcap::McapError) -> LogError {
    match e {
        mcap::McapError::Io(source) => LogError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => LogError::Encode {
            channel: path.display().to_string(),
            message: other.to_string(),
        },
    }
}

impl McapSink<BufWriter<File>> {
    /// Creates `path` and writes the header, schemas, channels, metadata and the static scene.
    pub fn create(path: &Path, info: &RunInfo, options: McapOptions) -> Result<Self, LogError> {
        let file = File::create(path).map_err(|source| LogError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::new(BufWriter::with_capacity(1 << 20, file), path, info, options)
    }
}

impl<W: Write + Seek> McapSink<W> {
    /// Starts a log on `writer`; `path` names it in errors.
    pub fn new(
        writer: W,
        path: &Path,
        info: &RunInfo,
        options: McapOptions,
    ) -> Result<Self, LogError> {
        let io = |e: mcap::McapError| write_error(path, e);
        let compression = match options.compression {
            LogCompression::None => None,
            LogCompression::Lz4 => Some(mcap::Compression::Lz4),
            LogCompression::Zstd => Some(mcap::Compression::Zstd),
        };
        let mut w = mcap::WriteOptions::new()
            .compression(compression)
            .compression_level(1)
            .compression_threads(options.compression_threads)
            .profile("")
            .library(concat!("quadsim ", env!("CARGO_PKG_VERSION")))
            .create(writer)
            .map_err(io)?;
        let mut schema_ids: BTreeMap<&str, u16> = BTreeMap::new();
        let mut channel = |w: &mut mcap::Writer<W>, spec: &ChannelSpec| -> Result<u16, LogError> {
            let schema = match schema_ids.get(spec.schema_name) {
                Some(&id) => id,
                None => {
                    let id = w
                        .add_schema(spec.schema_name, "jsonschema", spec.schema.as_bytes())
                        .map_err(io)?;
                    schema_ids.insert(spec.schema_name, id);
                    id
                }
            };
            w.add_channel(schema, spec.topic, "json", &BTreeMap::new())
                .map_err(io)
        };
        let ids = Ids {
            tf: channel(&mut w, &channels::TF)?,
            scene_world: channel(&mut w, &channels::SCENE_WORLD)?,
            scene_vehicle: channel(&mut w, &channels::SCENE_VEHICLE)?,
            log: channel(&mut w, &channels::LOG)?,
            state: channel(&mut w, &channels::STATE)?,
            reference: channel(&mut w, &channels::REFERENCE)?,
            tracking_error: channel(&mut w, &channels::TRACKING_ERROR)?,
            control: channel(&mut w, &channels::CONTROL)?,
            disturbance: channel(&mut w, &channels::DISTURBANCE)?,
            ranges: if info.has_range_finder {
                Some(channel(&mut w, &channels::RANGES)?)
            } else {
                None
            },
            telemetry: channel(&mut w, &channels::TELEMETRY)?,
        };
        w.write_metadata(&mcap::records::Metadata {
            name: "quadsim".into(),
            metadata: run_metadata(info),
        })
        .map_err(io)?;
        let data_rate = options.data_rate_hz.unwrap_or(info.control_rate_hz);
        let data_every = (info.physics_rate_hz / data_rate).round().max(1.0) as u64;
        let mut sink = Self {
            writer: Some(w),
            path: path.to_path_buf(),
            ids,
            buf: Vec::with_capacity(64 * 1024),
            data_every,
            scene: Ticker::new(options.scene_rate_hz),
            telemetry: Ticker::new(options.telemetry_rate_hz),
            sequence: 0,
            rotors_body: info.rotor_positions_body.clone(),
            vehicle_radius_m: info.vehicle_radius_m,
            funnel: FunnelWatch::new(),
            tally: Tally::default(),
        };
        sink.write_static_scene(info)?;
        Ok(sink)
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write_json<T: serde::Serialize>(
        &mut self,
        channel_id: u16,
        time_s: f64,
        message: &T,
    ) -> Result<(), LogError> {
        let Some(writer) = self.writer.as_mut() else {
            return Err(LogError::Encode {
                channel: self.path.display().to_string(),
                message: "the log is already finished".into(),
            });
        };
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, message).map_err(|e| LogError::Encode {
            channel: format!("channel {channel_id}"),
            message: e.to_string(),
        })?;
        let t = nanos(time_s);
        self.sequence = self.sequence.wrapping_add(1);
        writer
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id,
                    sequence: self.sequence,
                    log_time: t,
                    publish_time: t,
                },
                &self.buf,
            )
            .map_err(|e| write_error(&self.path, e))
    }

    fn write_static_scene(&mut self, info: &RunInfo) -> Result<(), LogError> {
        let update = scene::static_scene(info);
        self.write_json(self.ids.scene_world, 0.0, &update)
    }

    fn write_vehicle_scene(
        &mut self,
        r: &StepRecord<'_>,
        bound: Option<Vector3>,
    ) -> Result<(), LogError> {
        let rotors_body = std::mem::take(&mut self.rotors_body);
        let view = VehicleScene {
            time_s: r.time_s,
            rotors_body: &rotors_body,
            radius_m: self.vehicle_radius_m,
            reference_world: r.reference.position_world.into(),
            funnel_bound_m: bound,
        };
        let id = self.ids.scene_vehicle;
        let written =
            scene::with_vehicle_scene(&view, |update| self.write_json(id, r.time_s, update));
        self.rotors_body = rotors_body;
        written
    }

    fn log(
        &mut self,
        time_s: f64,
        level: EventLevel,
        kind: &str,
        message: &str,
    ) -> Result<(), LogError> {
        let name = format!("quadsim.{kind}");
        let log = Log {
            timestamp: Time::from_nanos(nanos(time_s)),
            level: match level {
                EventLevel::Info => 2,
                EventLevel::Warning => 3,
                EventLevel::Error => 4,
            },
            message: Cow::Borrowed(message),
            name: Cow::Owned(name),
            file: Cow::Borrowed(""),
            line: 0,
        };
        self.tally.events += 1;
        self.write_json(self.ids.log, time_s, &log)
    }

    /// Logs a warning on each axis whose error has just left the funnel.
    fn check_funnel(&mut self, r: &StepRecord<'_>, bound: &Vector3) -> Result<(), LogError> {
        let e = mapping::position_error(r);
        let b = [bound.x, bound.y, bound.z];
        let entered = self.funnel.update([e.x, e.y, e.z], b);
        for axis in (0..3).filter(|&axis| entered[axis]) {
            let name = ['x', 'y', 'z'][axis];
            let message = format!(
                "funnel violation: |e_{name}| = {:.4} m reached B_{name} = {:.4} m at t = {:.3} s",
                e[axis].abs(),
                b[axis],
                r.time_s
            );
            self.log(r.time_s, EventLevel::Warning, "funnel_violation", &message)?;
        }
        Ok(())
    }

    /// The data channels of one record.
    fn write_data(&mut self, r: &StepRecord<'_>, bound: Option<Vector3>) -> Result<(), LogError> {
        let t = r.time_s;
        let ts = Time::from_nanos(nanos(t));
        self.write_json(self.ids.tf, t, &mapping::transform(r, ts))?;
        self.write_json(self.ids.state, t, &mapping::state(r, ts))?;
        self.write_json(self.ids.reference, t, &mapping::reference(r, ts))?;
        self.write_json(
            self.ids.tracking_error,
            t,
            &mapping::tracking_error(r, ts, bound),
        )?;
        self.write_json(self.ids.control, t, &mapping::control(r, ts))?;
        self.write_json(self.ids.disturbance, t, &mapping::disturbance(r, ts))?;
        if let Some(id) = self.ids.ranges {
            self.write_json(id, t, &mapping::ranges(r, ts))?;
        }
        Ok(())
    }
}

impl<W: Write + Seek> LogSink for McapSink<W> {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        self.tally.records += 1;
        self.tally.last_time_s = r.time_s;
        let error_m = mapping::position_error(r).norm();
        self.tally.max_error_m = self.tally.max_error_m.max(error_m);
        let bound = telemetry3(r, key::FUNNEL_BOUND_M);
        if let Some(b) = &bound {
            self.check_funnel(r, b)?;
        }
        if self.scene.due(r.time_s) {
            self.write_vehicle_scene(r, bound)?;
        }
        if self.telemetry.due(r.time_s) {
            let message = TelemetryOut {
                timestamp: Time::from_nanos(nanos(r.time_s)),
                values: r.telemetry,
            };
            self.write_json(self.ids.telemetry, r.time_s, &message)?;
        }
        if r.step.is_multiple_of(self.data_every) {
            self.write_data(r, bound)?;
        }
        Ok(())
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.log(event.time_s, event.level, event.kind, event.message)
    }

    fn outcome(&mut self, outcome: &quadsim_core::Outcome) -> Result<(), LogError> {
        self.tally.outcome = Some(outcome.to_string());
        Ok(())
    }

    fn finish(&mut self) -> Result<(), LogError> {
        let Some(mut writer) = self.writer.take() else {
            return Ok(());
        };
        let summary: BTreeMap<String, String> = [
            (
                "outcome",
                self.tally
                    .outcome
                    .clone()
                    .unwrap_or_else(|| "unknown: the run ended without an outcome".into()),
            ),
            ("records", self.tally.records.to_string()),
            ("sim_time_s", self.tally.last_time_s.to_string()),
            ("max_position_error_m", self.tally.max_error_m.to_string()),
            ("events", self.tally.events.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        let io = |e: mcap::McapError| write_error(&self.path, e);
        writer
            .write_metadata(&mcap::records::Metadata {
                name: "quadsim.summary".into(),
                metadata: summary,
            })
            .map_err(io)?;
        writer.finish().map_err(io)?;
        let mut inner = writer.into_inner();
        inner.flush().map_err(|source| LogError::Io {
            path: self.path.clone(),
            source,
        })
    }
}

impl<W: Write + Seek> Drop for McapSink<W> {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
