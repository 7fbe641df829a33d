//! How a run is logged ([`McapOptions`], [`LogCompression`]) and what the log says about it
//! besides its steps ([`RunInfo`]).

use quadsim_core::{Obstacle, PinholeIntrinsics, SensorMount};

/// Chunk compression of the MCAP file (compressed on the log's writer thread when the machine
/// has more than one core: [`McapOptions::writer_thread`]).
///
/// The default, LZ4, was chosen by measurement (`quadsim bench`'s MCAP rows and instruction
/// counts of whole runs, docs/performance.md): on `paper_case1` (40 s at 1 kHz, rapier) the log's
/// work over the unlogged run was 0.65 G instructions uncompressed (31.0 MB), 1.56 G with LZ4
/// (20.8 MB) and 1.84 G with Zstandard (18.0 MB).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LogCompression {
    /// None: the cheapest to write, the largest file.
    None,
    /// LZ4 (the default).
    #[default]
    Lz4,
    /// Zstandard at level 1: files about 14 % smaller than LZ4's, for about 18 % more work.
    Zstd,
}

/// How a run is logged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct McapOptions {
    /// Rate of the data channels, Hz (`None`: the control rate). Rounded to a whole number of
    /// physics steps.
    pub data_rate_hz: Option<f64>,
    /// Rate of `/scene/vehicle`, Hz (30 by default). Rounded to a whole number of physics steps
    /// (`PeriodSteps::nearest`: every 33 steps at 1 kHz), as every rate in quadsim.
    pub scene_rate_hz: f64,
    /// Rate of `/controller/telemetry`, Hz (30 by default), rounded as the scene's.
    pub telemetry_rate_hz: f64,
    /// Chunk compression.
    pub compression: LogCompression,
    /// Write, index and compress on a thread of the log's own, the simulating thread only
    /// encoding the messages (the default on a machine with more than one core). The file is
    /// the same either way.
    pub writer_thread: bool,
    /// Zstandard's own worker threads (0, the default: zstd runs in the writing thread; more
    /// costs a lock per record written and was slower in `quadsim bench`).
    pub compression_threads: u32,
}

impl Default for McapOptions {
    fn default() -> Self {
        Self {
            data_rate_hz: None,
            scene_rate_hz: 30.0,
            telemetry_rate_hz: 30.0,
            compression: LogCompression::default(),
            writer_thread: std::thread::available_parallelism().is_ok_and(|n| n.get() > 1),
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
    /// The range finder's beams, unit directions in the body frame (none: no range finder;
    /// with some, `/ranges` and `/ranges/points` exist).
    pub range_directions_body: Vec<[f64; 3]>,
    /// Whether the vehicle flies on an estimator (`[[sensors]]`): then `/estimator` exists.
    pub has_estimator: bool,
    /// The depth cameras and lidars: each has its channels (`/camera/<name>/depth` and
    /// `/camera/<name>/calibration`, or `/lidar/<name>`) and its frames in `/tf`.
    pub ray_sensors: Vec<RaySensorInfo>,
}

impl RunInfo {
    /// The `quadsim` metadata record: the world, its file verbatim, seeds, backend, rates,
    /// version.
    pub(crate) fn metadata(&self) -> std::collections::BTreeMap<String, String> {
        [
            ("world", self.world_name.clone()),
            ("world_path", self.world_path.clone()),
            ("world_file", self.world_text.clone()),
            ("seed", self.seed.clone()),
            ("backend", self.backend.clone()),
            ("controller", self.controller.clone()),
            ("vehicle", self.vehicle.clone()),
            ("physics_rate_hz", self.physics_rate_hz.to_string()),
            ("control_rate_hz", self.control_rate_hz.to_string()),
            ("duration_s", self.duration_s.to_string()),
            ("vehicle_radius_m", self.vehicle_radius_m.to_string()),
            ("quadsim_version", env!("CARGO_PKG_VERSION").to_string()),
            ("message_encoding", "protobuf".to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}

/// A depth camera or a lidar, as the log needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct RaySensorInfo {
    /// Its name (unique in the run).
    pub name: String,
    /// Where it sits on the vehicle.
    pub mount: SensorMount,
    /// A camera's intrinsics (`None`: a lidar).
    pub camera: Option<PinholeIntrinsics>,
    /// Its rays (a camera's pixels, a lidar's beams): the most points a message holds.
    pub beams: usize,
}
