//! Helpers shared by the end-to-end tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::Arc;

use quadsim_core::{LogError, LogSink, StepRecord, VehicleState};
use quadsim_model::{VehicleModel, load_urdf};

/// The repository root: the folder with `worlds/` at or above the package of the test (the
/// root package's tests, and the command-line tool's in `crates/quadsim-cli`).
pub fn repo() -> PathBuf {
    let package = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    package
        .ancestors()
        .find(|dir| dir.join("worlds").is_dir() && dir.join("crates").is_dir())
        .unwrap_or(&package)
        .to_path_buf()
}

/// A model from `models/`.
pub fn model(relative: &str) -> VehicleModel {
    load_urdf(repo().join("models").join(relative))
        .unwrap_or_else(|e| panic!("{relative}: {e}"))
        .model
}

/// The paper's vehicle, shared.
pub fn paper_quad() -> Arc<VehicleModel> {
    Arc::new(model("paper_quad.urdf"))
}

/// A sink that tracks the largest position error after a given time, and keeps the last state.
#[derive(Debug)]
pub struct ErrorAfter {
    pub after_s: f64,
    pub max_error_m: f64,
    pub last_state: Option<VehicleState>,
    pub records: u64,
    pub finished: bool,
}

impl ErrorAfter {
    pub fn new(after_s: f64) -> Self {
        Self {
            after_s,
            max_error_m: 0.0,
            last_state: None,
            records: 0,
            finished: false,
        }
    }
}

impl LogSink for ErrorAfter {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        self.records += 1;
        if r.time_s >= self.after_s {
            let e = (r.state.position_world - r.reference.position_world).norm();
            self.max_error_m = self.max_error_m.max(e);
        }
        self.last_state = Some(*r.state);
        Ok(())
    }

    fn finish(&mut self) -> Result<(), LogError> {
        self.finished = true;
        Ok(())
    }
}

/// Where and when `worlds/crash.toml` first touches its wall, from the geometry alone: the
/// vehicle flies level along +x at its initial speed, so its rotor disc (a cylinder about the
/// body z axis) reaches the wall's face when `x(t) + radius = face`.
#[derive(Debug, Clone, Copy)]
pub struct CrashContact {
    /// The analytic time of the first contact, s.
    pub time_s: f64,
    /// The wall's near face, world x, m.
    pub face_x_m: f64,
    /// The world's control period, s: a contact is detected within one of it.
    pub control_period_s: f64,
}

impl CrashContact {
    /// Whether `time_s` is the analytic contact time, within one control period.
    pub fn matches(&self, time_s: f64) -> bool {
        (time_s - self.time_s).abs() <= self.control_period_s
    }
}

/// [`CrashContact`] of `worlds/crash.toml`.
pub fn crash_contact() -> CrashContact {
    use quadsim_core::{ObstacleShape, Primitive};
    let s = quadsim_world::Scenario::load(repo().join("worlds/crash.toml")).unwrap();
    let wall = s.obstacles().iter().find(|o| o.name == "wall").unwrap();
    let ObstacleShape::Primitive(Primitive::Box { half_extents }) = wall.shape else {
        panic!("the wall is a box")
    };
    let face_x_m = wall.pose_world.translation.x - half_extents[0];
    let radius = s
        .model()
        .collision
        .iter()
        .map(|c| match c.geometry {
            Primitive::Cylinder { radius, .. } => c.pose_body.translation.x + radius,
            _ => panic!("the paper quad's collision shape is its rotor disc"),
        })
        .fold(0.0, f64::max);
    let start = s.config().plant.initial_state.position_world.x;
    let speed = s.config().plant.initial_state.velocity_world.x;
    CrashContact {
        time_s: (face_x_m - radius - start) / speed,
        face_x_m,
        control_period_s: 1.0 / s.config().stack.control_rate_hz,
    }
}
