//! `quadsim.replay`: a logged flight's rotor speeds replayed open loop, the multi-step errors.

use std::path::PathBuf;

use pyo3::prelude::*;
use quadsim_experiments::ExperimentError;
use quadsim_experiments::replay::{FlightLog, ReplayOptions, load_vehicle, replay_multistep};

use crate::errors;

/// The multi-step errors of the flight log `log` (CSV) replayed by the vehicle of `vehicle` (a
/// URDF or world file) `horizon` samples ahead: `quadsim replay --json`'s object, as JSON text.
#[pyfunction]
#[pyo3(signature = (vehicle, log, horizon=50, backend="rapier", physics_rate_hz=1000.0))]
pub(crate) fn replay_json(
    py: Python<'_>,
    vehicle: PathBuf,
    log: PathBuf,
    horizon: usize,
    backend: &str,
    physics_rate_hz: f64,
) -> PyResult<String> {
    let backend = backend.parse().map_err(|e: String| {
        errors::experiment_error(
            py,
            ExperimentError::Argument {
                argument: "backend",
                message: format!("backend {backend:?}: {e}"),
            },
        )
    })?;
    py.detach(|| {
        let model = load_vehicle(&vehicle)?;
        let flight = FlightLog::read_csv(&log)?;
        let options = ReplayOptions {
            backend,
            physics_rate_hz,
        };
        let report = replay_multistep(&model, &flight, horizon, options)?;
        let json = serde_json::json!({
            "vehicle": model.name,
            "log": log.display().to_string(),
            "backend": backend,
            "sample_period_s": flight.sample_period_s,
            "report": report,
        });
        serde_json::to_string(&json).map_err(|e| ExperimentError::write("encoding the report", e))
    })
    .map_err(|e| errors::experiment_error(py, e))
}
