//! [`McapSink`]: a run written as an MCAP file that Foxglove opens.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use foxglove::messages::{Log, PoseInFrame};
use quadsim_core::{EventLevel, FunnelWatch, LogError, LogEvent, LogSink, StepRecord};

use crate::body_cloud::BodyCloud;
use crate::channels::{self, ChannelSpec};
use crate::mapping::{self, DataMessages};
use crate::messages::TelemetryMsg;
use crate::options::{LogCompression, McapOptions, RunInfo};
use crate::output::{Channel, Output, write_error};
use crate::range_cloud::RangeCloud;
use crate::ray_images::DepthImageMsg;
use crate::scene::{self, VehicleScene};
use crate::tee::MessageTee;
use crate::writer::McapWriter;

struct Ids {
    tf: Channel,
    scene_world: Channel,
    scene_vehicle: Channel,
    log: Channel,
    state: Channel,
    reference: Channel,
    tracking_error: Channel,
    control: Channel,
    disturbance: Channel,
    ranges: Option<(Channel, Channel)>,
    estimator: Option<(Channel, Channel)>,
    reference_pose: Channel,
    telemetry: Channel,
    /// Per depth camera: its name, its image and calibration channels.
    cameras: Vec<(String, Channel, Channel)>,
    /// Per lidar: its name and its cloud's channel.
    lidars: Vec<(String, Channel)>,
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

/// A [`LogSink`] writing an MCAP file: Foxglove's `FrameTransforms`, `SceneUpdate` and `Log`
/// channels and quadsim's own (see [`crate::channels`]), protobuf-encoded with their schemas
/// embedded, plus a `quadsim` metadata record (world file, seed, backend, version) and, when
/// finished, a `quadsim.summary` one. With a [`MessageTee`] (the live view), every message
/// written is handed to it too, encoded once.
///
/// [`LogSink::finish`] writes the index and footer: the file is valid whatever the outcome.
/// Dropping an unfinished sink finishes it too. Per record nothing is allocated: the messages
/// are kept and rewritten in place, and encoded into one buffer.
pub struct McapSink<W: Write + Seek + Send + 'static> {
    out: Output<W>,
    ids: Ids,
    specs: Vec<ChannelSpec>,
    data_every: u64,
    /// `/scene/vehicle` and the reference pose every this many physics steps.
    scene_every: u64,
    /// `/controller/telemetry` every this many physics steps.
    telemetry_every: u64,
    messages: DataMessages,
    vehicle_scene: VehicleScene,
    reference_pose: PoseInFrame,
    range_cloud: RangeCloud,
    /// Per depth camera (in `ids.cameras`' order): its image and calibration, rewritten.
    camera_msgs: Vec<(DepthImageMsg, foxglove::messages::CameraCalibration)>,
    /// Per lidar (in `ids.lidars`' order): its cloud, rewritten.
    lidar_msgs: Vec<BodyCloud>,
    telemetry_msg: TelemetryMsg,
    rotor_frames_due: bool,
    funnel: FunnelWatch,
    tally: Tally,
}

impl<W: Write + Seek + Send + 'static> std::fmt::Debug for McapSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapSink")
            .field("path", &self.out.path)
            .field("records", &self.tally.records)
            .finish()
    }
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
        ("message_encoding", "protobuf".to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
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

/// Registers every channel of `info`'s run (schemas shared by name).
fn register<W: Write + Seek>(
    w: &mut mcap::Writer<W>,
    path: &Path,
    info: &RunInfo,
) -> Result<(Ids, Vec<ChannelSpec>), LogError> {
    let io = |e: mcap::McapError| write_error(path, e);
    let mut schema_ids: BTreeMap<&str, u16> = BTreeMap::new();
    let mut specs = Vec::new();
    let mut channel = |w: &mut mcap::Writer<W>, spec: ChannelSpec| -> Result<Channel, LogError> {
        let schema = match schema_ids.get(spec.schema_name) {
            Some(&id) => id,
            None => {
                let schema = spec.schema();
                let id = w
                    .add_schema(&schema.name, &schema.encoding, &schema.data)
                    .map_err(io)?;
                schema_ids.insert(spec.schema_name, id);
                id
            }
        };
        let id = w
            .add_channel(schema, spec.topic, "protobuf", &BTreeMap::new())
            .map_err(io)?;
        specs.push(spec);
        Ok(Channel {
            id,
            topic: spec.topic,
        })
    };
    let mut ids = Ids {
        tf: channel(w, channels::TF)?,
        scene_world: channel(w, channels::SCENE_WORLD)?,
        scene_vehicle: channel(w, channels::SCENE_VEHICLE)?,
        log: channel(w, channels::LOG)?,
        reference_pose: channel(w, channels::REFERENCE_POSE)?,
        state: channel(w, channels::STATE)?,
        reference: channel(w, channels::REFERENCE)?,
        tracking_error: channel(w, channels::TRACKING_ERROR)?,
        control: channel(w, channels::CONTROL)?,
        disturbance: channel(w, channels::DISTURBANCE)?,
        ranges: if info.range_directions_body.is_empty() {
            None
        } else {
            Some((
                channel(w, channels::RANGES)?,
                channel(w, channels::RANGE_POINTS)?,
            ))
        },
        estimator: if info.has_estimator {
            Some((
                channel(w, channels::ESTIMATOR)?,
                channel(w, channels::SENSORS)?,
            ))
        } else {
            None
        },
        telemetry: channel(w, channels::TELEMETRY)?,
        cameras: Vec::new(),
        lidars: Vec::new(),
    };
    for sensor in &info.ray_sensors {
        if sensor.camera.is_some() {
            let image = channel(w, channels::depth_image(&sensor.name))?;
            let calibration = channel(w, channels::camera_calibration(&sensor.name))?;
            ids.cameras.push((sensor.name.clone(), image, calibration));
        } else {
            let cloud = channel(w, channels::lidar_points(&sensor.name))?;
            ids.lidars.push((sensor.name.clone(), cloud));
        }
    }
    Ok((ids, specs))
}

impl<W: Write + Seek + Send + 'static> McapSink<W> {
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
        let (ids, specs) = register(&mut w, path, info)?;
        w.write_metadata(&mcap::records::Metadata {
            name: "quadsim".into(),
            metadata: run_metadata(info),
        })
        .map_err(io)?;
        let data_rate = options.data_rate_hz.unwrap_or(info.control_rate_hz);
        let every = |rate_hz: f64| {
            quadsim_core::PeriodSteps::of(rate_hz, 1.0 / info.physics_rate_hz).nearest()
        };
        let data_every = every(data_rate);
        let writer = if options.writer_thread {
            McapWriter::threaded(w, path.to_path_buf())
        } else {
            McapWriter::inline(w, path.to_path_buf())
        };
        let mut sink = Self {
            out: Output::new(writer, path),
            ids,
            specs,
            data_every,
            scene_every: every(options.scene_rate_hz),
            telemetry_every: every(options.telemetry_rate_hz),
            messages: DataMessages::new(&info.rotor_positions_body, &info.ray_sensors),
            vehicle_scene: VehicleScene::new(info.vehicle_radius_m, &info.rotor_positions_body),
            reference_pose: scene::reference_pose(),
            range_cloud: RangeCloud::new(&info.range_directions_body),
            camera_msgs: info
                .ray_sensors
                .iter()
                .filter_map(|s| {
                    let k = s.camera.as_ref()?;
                    Some((
                        DepthImageMsg::new(&s.name, k),
                        crate::ray_images::calibration(&s.name, k),
                    ))
                })
                .collect(),
            lidar_msgs: info
                .ray_sensors
                .iter()
                .filter(|s| s.camera.is_none())
                .map(|s| BodyCloud::new(s.beams))
                .collect(),
            telemetry_msg: TelemetryMsg::default(),
            rotor_frames_due: true,
            funnel: FunnelWatch::new(),
            tally: Tally::default(),
        };
        sink.write_static_scene(info, 0.0)?;
        Ok(sink)
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.out.path
    }

    /// Bytes of message data written so far: the messages' encoded size, before compression and
    /// without the records' headers and the file's indexes.
    pub fn payload_bytes(&self) -> u64 {
        self.out.payload_bytes
    }

    /// Hands every message written from now on to `tee` as well (the live view); the tee is
    /// told the channels first.
    pub fn set_tee(&mut self, mut tee: Box<dyn MessageTee>) {
        tee.channels(&self.specs);
        self.out.tee = Some(tee);
    }

    /// Writes the static scene (obstacles, reference path) at `time_s`: at the start, and again
    /// for a live viewer that connected later.
    pub fn write_static_scene(&mut self, info: &RunInfo, time_s: f64) -> Result<(), LogError> {
        let update = scene::static_scene(info);
        self.out.put(self.ids.scene_world, time_s, &update)
    }

    fn log(
        &mut self,
        time_s: f64,
        level: EventLevel,
        kind: &str,
        message: &str,
    ) -> Result<(), LogError> {
        use foxglove::messages::log::Level;
        let log = Log {
            timestamp: Some(scene::timestamp(time_s)),
            level: match level {
                EventLevel::Info => Level::Info,
                EventLevel::Warning => Level::Warning,
                EventLevel::Error => Level::Error,
            } as i32,
            message: message.to_string(),
            name: format!("quadsim.{kind}"),
            file: String::new(),
            line: 0,
        };
        self.tally.events += 1;
        self.out.put(self.ids.log, time_s, &log)
    }

    /// Logs a warning on each axis whose error has just left the funnel.
    fn check_funnel(&mut self, r: &StepRecord<'_>, b: [f64; 3]) -> Result<(), LogError> {
        let e = mapping::position_error(r);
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

    /// The data channels of one record (with the rotor frames in `/tf` when they are due).
    fn write_data(&mut self, r: &StepRecord<'_>, bound: Option<[f64; 3]>) -> Result<(), LogError> {
        let t = r.time_s;
        let rotors = std::mem::take(&mut self.rotor_frames_due);
        let m = &mut self.messages;
        self.out.put(self.ids.tf, t, m.tf(r, rotors))?;
        m.fill(r, bound);
        self.out.put(self.ids.state, t, &m.state)?;
        self.out.put(self.ids.reference, t, &m.reference)?;
        self.out
            .put(self.ids.tracking_error, t, &m.tracking_error)?;
        self.out.put(self.ids.control, t, &m.control)?;
        self.out.put(self.ids.disturbance, t, &m.disturbance)?;
        if let Some((ranges, points)) = self.ids.ranges {
            self.out.put(ranges, t, &m.ranges)?;
            let cloud = self
                .range_cloud
                .set(scene::timestamp(t), r.ranges_m.as_slice());
            self.out.put(points, t, cloud)?;
        }
        if let (Some((estimator, sensors)), Some(e), Some(s)) =
            (self.ids.estimator, r.estimate, r.sensors)
        {
            m.estimator = crate::messages::EstimatorMsg::of(e);
            self.out.put(estimator, t, &m.estimator)?;
            m.sensors = crate::messages::SensorsMsg::of(s);
            self.out.put(sensors, t, &m.sensors)?;
        }
        Ok(())
    }
}

impl<W: Write + Seek + Send + 'static> LogSink for McapSink<W> {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        self.tally.records += 1;
        self.tally.last_time_s = r.time_s;
        let error_m = mapping::position_error(r).norm();
        self.tally.max_error_m = self.tally.max_error_m.max(error_m);
        let bound = self.messages.lookups.bound.get(r.telemetry);
        if let Some(b) = bound {
            self.check_funnel(r, b)?;
        }
        if r.step.is_multiple_of(self.scene_every) {
            let update = self
                .vehicle_scene
                .at(r.time_s, r.reference.position_world.into(), bound);
            self.out.put(self.ids.scene_vehicle, r.time_s, update)?;
            scene::set_reference_pose(&mut self.reference_pose, r);
            self.out
                .put(self.ids.reference_pose, r.time_s, &self.reference_pose)?;
            self.rotor_frames_due = true;
        }
        if r.step.is_multiple_of(self.telemetry_every) {
            self.telemetry_msg.fill_from(r.telemetry);
            self.out
                .put(self.ids.telemetry, r.time_s, &self.telemetry_msg)?;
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

    fn depth_image(&mut self, image: &quadsim_core::DepthImageFrame<'_>) -> Result<(), LogError> {
        let Some(i) = self
            .ids
            .cameras
            .iter()
            .position(|(n, _, _)| n == image.name)
        else {
            return Ok(());
        };
        let (_, image_channel, calibration_channel) = self.ids.cameras[i];
        let stamp = scene::timestamp(image.time_s);
        let (msg, calibration) = &mut self.camera_msgs[i];
        msg.set(stamp, image);
        calibration.timestamp = Some(stamp);
        self.out
            .put(image_channel, image.time_s, &self.camera_msgs[i].0)?;
        self.out
            .put(calibration_channel, image.time_s, &self.camera_msgs[i].1)
    }

    fn point_cloud(&mut self, cloud: &quadsim_core::PointCloudFrame<'_>) -> Result<(), LogError> {
        let Some(i) = self.ids.lidars.iter().position(|(n, _)| n == cloud.name) else {
            return Ok(());
        };
        let channel = self.ids.lidars[i].1;
        self.lidar_msgs[i].set(
            scene::timestamp(cloud.time_s),
            cloud.points_body.iter().copied(),
        );
        self.out.put(channel, cloud.time_s, &self.lidar_msgs[i])
    }

    fn finish(&mut self) -> Result<(), LogError> {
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
        let Some(mut inner) = self
            .out
            .writer
            .finish(crate::writer::metadata("quadsim.summary", summary))?
        else {
            return Ok(());
        };
        inner.flush().map_err(|source| LogError::Io {
            path: self.out.path.clone(),
            source,
        })
    }
}

impl<W: Write + Seek + Send + 'static> Drop for McapSink<W> {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
