//! Helpers shared by the end-to-end tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::Arc;

use quadsim::core::{LogError, LogSink, StepRecord, VehicleState};
use quadsim::model::{VehicleModel, load_urdf};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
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
