//! [`McapSink`]: a run written as an MCAP file that Foxglove opens.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use quadsim_core::telemetry_keys as key;
use quadsim_core::{EventLevel, LogError, LogEvent, LogSink, StepRecord};
use quadsim_core::{Obstacle, ObstacleShape};

use crate::channels::{self, ChannelSpec};
use crate::foxglove::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, LinePrimitive, Log, Pose, SceneEntity,
    SceneUpdate, SpherePrimitive, Time, TriangleListPrimitive, Vector3,
};
use crate::messages::{
    ControlMsg, DisturbanceMsg, RangesMsg, ReferenceMsg, StateMsg, TelemetryOut, TrackingErrorMsg,
    TrueVsEstimated,
};

/// Chunk compression of the MCAP file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LogCompression {
    /// None: the fastest to write, the largest file.
    None,
    /// LZ4.
    Lz4,
    /// Zstandard at level 1 (the default): small files, compressed on the simulating thread
    /// unless [`McapOptions::compression_threads`] asks for workers.
    #[default]
    Zstd,
}

/// How a run is logged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct McapOptions {
    /// Rate of the data channels, Hz (`None`: the control rate). Rounded to a whole number of
    /// physics steps.
    pub data_rate_hz: Option<f64>,
    /// Rate of `/scene/vehicle`, Hz (30 by default).
    pub scene_rate_hz: f64,
    /// Rate of `/controller/telemetry`, Hz (30 by default).
    pub telemetry_rate_hz: f64,
    /// Chunk compression.
    pub compression: LogCompression,
    /// Zstandard worker threads (0, the default: none; compression runs inside the simulation
    /// loop's thread).
    pub compression_threads: u32,
}

impl Default for McapOptions {
    fn default() -> Self {
        Self {
            data_rate_hz: None,
            scene_rate_hz: 30.0,
            telemetry_rate_hz: 30.0,
            compression: LogCompression::Zstd,
            compression_threads: 0,
        }
    }
}

/// What the log says about the run besides its steps: the metadata record and the static scene.
#[derive(Debug, Clone, Default)]
pub struct RunInfo {
    /// The world's name.
    pub world_name: String,
    /// The world file's path, as given.
    pub world_path: String,
    /// The world file's text, verbatim.
    pub world_text: String,
    /// Seeds of the world's random layouts (`name=seed`, comma-separated; `none`).
    pub seed: String,
    /// `rapier` or `model`.
    pub backend: String,
    /// The controller's name.
    pub controller: String,
    /// The vehicle's name.
    pub vehicle: String,
    /// Physics rate, Hz.
    pub physics_rate_hz: f64,
    /// Control rate, Hz.
    pub control_rate_hz: f64,
    /// The run's duration, s.
    pub duration_s: f64,
    /// The obstacles, drawn in `/scene/world`.
    pub obstacles: Vec<Obstacle>,
    /// The reference path, sampled, world frame, m (drawn in `/scene/world`).
    pub reference_path_world: Vec<[f64; 3]>,
    /// The vehicle's bounding radius, m (its drawn disc).
    pub vehicle_radius_m: f64,
    /// Rotor hubs relative to the centre of mass, body frame, m.
    pub rotor_positions_body: Vec<[f64; 3]>,
    /// Whether the world has a range finder (then `/ranges` exists).
    pub has_range_finder: bool,
}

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
    violating: [bool; 3],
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

/// Something due at `k / rate` for k = 0, 1, …: due at the first record at or after each.
struct Ticker {
    every_s: f64,
    next: u64,
}

impl Ticker {
    fn new(rate_hz: f64) -> Self {
        Self {
            every_s: 1.0 / rate_hz.max(1e-9),
            next: 0,
        }
    }

    fn due(&mut self, time_s: f64) -> bool {
        let at = |k: u64| k as f64 * self.every_s - 1e-9;
        if time_s < at(self.next) {
            return false;
        }
        while time_s >= at(self.next) {
            self.next += 1;
        }
        true
    }
}

fn nanos(time_s: f64) -> u64 {
    (time_s.max(0.0) * 1e9).round() as u64
}

fn gray(a: f64) -> Color {
    Color {
        r: 0.55,
        g: 0.55,
        b: 0.58,
        a,
    }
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
        let metadata: BTreeMap<String, String> = [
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
        .collect();
        w.write_metadata(&mcap::records::Metadata {
            name: "quadsim".into(),
            metadata,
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
            violating: [false; 3],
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
        let t = Time::default();
        let mut entities: Vec<SceneEntity<'_>> = Vec::with_capacity(info.obstacles.len() + 1);
        for o in &info.obstacles {
            entities.push(obstacle_entity(o, t));
        }
        let path: Vec<Vector3> = info
            .reference_path_world
            .iter()
            .map(|p| Vector3::from(*p))
            .collect();
        let line = [LinePrimitive {
            line_type: 0,
            pose: Pose::default(),
            thickness: 0.03,
            scale_invariant: false,
            points: Cow::Owned(path),
            color: Color {
                r: 0.2,
                g: 0.8,
                b: 0.3,
                a: 1.0,
            },
            colors: Cow::Borrowed(&[]),
            indices: Cow::Borrowed(&[]),
        }];
        let mut reference = SceneEntity::empty(t, "world", "reference_path");
        reference.lines = Cow::Owned(line.to_vec());
        entities.push(reference);
        let update = SceneUpdate {
            deletions: Cow::Borrowed(&[]),
            entities: Cow::Owned(entities),
        };
        self.write_json(self.ids.scene_world, 0.0, &update)
    }

    fn write_vehicle_scene(
        &mut self,
        r: &StepRecord<'_>,
        bound: Option<Vector3>,
    ) -> Result<(), LogError> {
        let t = Time::from_nanos(nanos(r.time_s));
        let body = [CylinderPrimitive {
            pose: Pose::default(),
            size: Vector3 {
                x: 2.0 * self.vehicle_radius_m,
                y: 2.0 * self.vehicle_radius_m,
                z: 0.04,
            },
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Color {
                r: 0.1,
                g: 0.3,
                b: 0.9,
                a: 0.5,
            },
        }];
        let mut hubs = [SpherePrimitive {
            pose: Pose::default(),
            size: Vector3 {
                x: 0.1,
                y: 0.1,
                z: 0.1,
            },
            color: Color {
                r: 0.9,
                g: 0.4,
                b: 0.1,
                a: 1.0,
            },
        }; quadsim_core::MAX_ROTORS];
        let n = self.rotors_body.len().min(quadsim_core::MAX_ROTORS);
        for (hub, p) in hubs.iter_mut().zip(&self.rotors_body) {
            hub.pose.position = Vector3::from(*p);
        }
        let mut vehicle = SceneEntity::empty(t, "vehicle", "vehicle");
        vehicle.frame_locked = true;
        vehicle.cylinders = Cow::Borrowed(&body);
        vehicle.spheres = Cow::Borrowed(&hubs[..n]);
        let tube = bound.map(|b| CubePrimitive {
            pose: Pose {
                position: r.reference.position_world.into(),
                ..Pose::default()
            },
            size: Vector3 {
                x: 2.0 * b.x,
                y: 2.0 * b.y,
                z: 2.0 * b.z,
            },
            color: Color {
                r: 1.0,
                g: 0.8,
                b: 0.0,
                a: 0.25,
            },
        });
        let mut funnel = SceneEntity::empty(t, "world", "funnel");
        let tube_slice: &[CubePrimitive] = match &tube {
            Some(c) => std::slice::from_ref(c),
            None => &[],
        };
        funnel.cubes = Cow::Borrowed(tube_slice);
        let entities = [vehicle, funnel];
        let update = SceneUpdate {
            deletions: Cow::Borrowed(&[]),
            entities: Cow::Borrowed(&entities),
        };
        self.write_json(self.ids.scene_vehicle, r.time_s, &update)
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

    fn check_funnel(
        &mut self,
        r: &StepRecord<'_>,
        error: &Vector3,
        bound: &Vector3,
    ) -> Result<(), LogError> {
        let e = [error.x, error.y, error.z];
        let b = [bound.x, bound.y, bound.z];
        for axis in 0..3 {
            let outside = e[axis].abs() >= b[axis];
            if outside && !self.violating[axis] {
                let name = ['x', 'y', 'z'][axis];
                let message = format!(
                    "funnel violation: |e_{name}| = {:.4} m reached B_{name} = {:.4} m at t = {:.3} s",
                    e[axis].abs(),
                    b[axis],
                    r.time_s
                );
                self.log(r.time_s, EventLevel::Warning, "funnel_violation", &message)?;
            }
            self.violating[axis] = outside;
        }
        Ok(())
    }
}

fn obstacle_entity(o: &Obstacle, t: Time) -> SceneEntity<'static> {
    let mut e = SceneEntity::empty(t, "world", "");
    e.id = Cow::Owned(o.name.clone());
    e.metadata = Cow::Owned(vec![crate::foxglove::KeyValuePair {
        key: Cow::Borrowed("obstacle"),
        value: Cow::Owned(o.name.clone()),
    }]);
    let pose = Pose::from(o.pose_world);
    let color = gray(0.9);
    match &o.shape {
        ObstacleShape::Ground => {
            let mut p = pose;
            p.position.z -= 0.01;
            e.cubes = Cow::Owned(vec![CubePrimitive {
                pose: p,
                size: Vector3 {
                    x: 200.0,
                    y: 200.0,
                    z: 0.02,
                },
                color: Color {
                    r: 0.35,
                    g: 0.4,
                    b: 0.35,
                    a: 0.6,
                },
            }]);
        }
        ObstacleShape::Box { half_extents: h } => {
            e.cubes = Cow::Owned(vec![CubePrimitive {
                pose,
                size: Vector3::from([2.0 * h[0], 2.0 * h[1], 2.0 * h[2]]),
                color,
            }]);
        }
        ObstacleShape::Sphere { radius } => {
            e.spheres = Cow::Owned(vec![SpherePrimitive {
                pose,
                size: Vector3::from([2.0 * radius; 3]),
                color,
            }]);
        }
        ObstacleShape::Cylinder {
            radius,
            half_length,
        } => {
            e.cylinders = Cow::Owned(vec![CylinderPrimitive {
                pose,
                size: Vector3::from([2.0 * radius, 2.0 * radius, 2.0 * half_length]),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color,
            }]);
        }
        ObstacleShape::Capsule {
            radius,
            half_length,
        } => {
            let cap = |z: f64| SpherePrimitive {
                pose: Pose::from(o.pose_world * nalgebra::Translation3::new(0.0, 0.0, z)),
                size: Vector3::from([2.0 * radius; 3]),
                color,
            };
            e.cylinders = Cow::Owned(vec![CylinderPrimitive {
                pose,
                size: Vector3::from([2.0 * radius, 2.0 * radius, 2.0 * half_length]),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color,
            }]);
            e.spheres = Cow::Owned(vec![cap(*half_length), cap(-half_length)]);
        }
        ObstacleShape::TriMesh {
            vertices,
            triangles,
        } => {
            let points = triangles
                .iter()
                .flat_map(|t| t.iter().map(|&i| Vector3::from(vertices[i as usize])))
                .collect();
            e.triangles = Cow::Owned(vec![TriangleListPrimitive {
                pose,
                points: Cow::Owned(points),
                color,
                colors: Cow::Borrowed(&[]),
                indices: Cow::Borrowed(&[]),
            }]);
        }
    }
    e
}

fn telemetry3(r: &StepRecord<'_>, names: [&str; 3]) -> Option<Vector3> {
    let t = r.telemetry;
    Some(Vector3 {
        x: t.get(names[0])?,
        y: t.get(names[1])?,
        z: t.get(names[2])?,
    })
}

impl<W: Write + Seek> LogSink for McapSink<W> {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        self.tally.records += 1;
        self.tally.last_time_s = r.time_s;
        let error = r.state.position_world - r.reference.position_world;
        self.tally.max_error_m = self.tally.max_error_m.max(error.norm());
        let bound = telemetry3(r, quadsim_core::telemetry_keys::FUNNEL_BOUND_M);
        let error = Vector3::from(error);
        if let Some(b) = &bound {
            self.check_funnel(r, &error, b)?;
        }
        if self.scene.due(r.time_s) {
            self.write_vehicle_scene(r, bound)?;
        }
        if self.telemetry.due(r.time_s) {
            let ts = Time::from_nanos(nanos(r.time_s));
            self.write_json(
                self.ids.telemetry,
                r.time_s,
                &TelemetryOut {
                    timestamp: ts,
                    values: r.telemetry,
                },
            )?;
        }
        if !r.step.is_multiple_of(self.data_every) {
            return Ok(());
        }
        let t = r.time_s;
        let ts = Time::from_nanos(nanos(t));
        let s = r.state;
        self.write_json(
            self.ids.tf,
            t,
            &FrameTransform {
                timestamp: ts,
                parent_frame_id: Cow::Borrowed("world"),
                child_frame_id: Cow::Borrowed("vehicle"),
                translation: s.position_world.into(),
                rotation: s.attitude.into(),
            },
        )?;
        self.write_json(
            self.ids.state,
            t,
            &StateMsg {
                timestamp: ts,
                position_world: s.position_world.into(),
                velocity_world: s.velocity_world.into(),
                attitude: s.attitude.into(),
                rpy_rad: s.euler_rpy().into(),
                rates_body: s.rates_body.into(),
            },
        )?;
        self.write_json(
            self.ids.reference,
            t,
            &ReferenceMsg {
                timestamp: ts,
                position_world: r.reference.position_world.into(),
                velocity_world: r.reference.velocity_world.into(),
                acceleration_world: r.reference.acceleration_world.into(),
                yaw_rad: r.reference.yaw_rad,
                attitude_reference_rad: match (
                    r.telemetry.get(key::ATTITUDE_REFERENCE_RAD[0]),
                    r.telemetry.get(key::ATTITUDE_REFERENCE_RAD[1]),
                ) {
                    (Some(x), Some(y)) => Some(Vector3 {
                        x,
                        y,
                        z: r.reference.yaw_rad,
                    }),
                    _ => None,
                },
            },
        )?;
        self.write_json(
            self.ids.tracking_error,
            t,
            &TrackingErrorMsg {
                timestamp: ts,
                error_m: error,
                bound_m: bound,
                funnel_variable_rate: telemetry3(r, key::FUNNEL_VARIABLE_RATE),
            },
        )?;
        self.write_json(
            self.ids.control,
            t,
            &ControlMsg {
                timestamp: ts,
                thrust_n: r.applied.thrust_n,
                torque_body: r.applied.torque_body.into(),
                rotor_thrusts_n: Cow::Borrowed(r.applied.rotor_thrusts_n.as_slice()),
            },
        )?;
        self.write_json(
            self.ids.disturbance,
            t,
            &DisturbanceMsg {
                timestamp: ts,
                force_world: r.disturbance.force_world.into(),
                torque_body: r.disturbance.torque_body.into(),
                position: TrueVsEstimated {
                    truth: r.lumped.acceleration_world.into(),
                    estimate: telemetry3(r, key::POSITION_DISTURBANCE_ESTIMATE),
                },
                attitude: TrueVsEstimated {
                    truth: r.lumped.angular_acceleration_body.into(),
                    estimate: telemetry3(r, key::ATTITUDE_DISTURBANCE_ESTIMATE),
                },
            },
        )?;
        if let Some(id) = self.ids.ranges {
            self.write_json(
                id,
                t,
                &RangesMsg {
                    timestamp: ts,
                    ranges_m: Cow::Borrowed(r.ranges_m.as_slice()),
                },
            )?;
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
