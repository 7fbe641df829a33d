//! `Scenario`: a world file, loaded and checked; its runs; the sweep CSV.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadsim_experiments::sweep::{Shard, SweepPlan};
use quadsim_experiments::{ExperimentError, NoHooks, Preflight, RunOptions};
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;

use crate::errors;
use crate::py_controller::{ErrorSlot, PyController};
use crate::recording::recording_dict;
use crate::simulation::PySimulation;

/// A world file, loaded and checked.
#[pyclass(name = "Scenario", module = "quadsim._quadsim", frozen)]
pub struct PyScenario {
    pub(crate) inner: Arc<Scenario>,
}

/// `"rapier"` or `"model"`.
pub(crate) fn backend(py: Python<'_>, name: Option<&str>) -> PyResult<Option<BackendKind>> {
    name.map(|b| {
        b.parse::<BackendKind>()
            .map_err(|e| errors::quadsim_error(py, format!("backend {b:?}: {e}")))
    })
    .transpose()
}

/// `json.loads(text)`.
pub(crate) fn json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// Raises the exception a Python controller left, if it left one.
pub(crate) fn raise_kept(error: &ErrorSlot) -> PyResult<()> {
    match error.lock().unwrap_or_else(|p| p.into_inner()).take() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

impl PyScenario {
    /// The world with `backend` instead of its own.
    pub(crate) fn with_backend(&self, backend: Option<BackendKind>) -> Arc<Scenario> {
        match backend {
            None => Arc::clone(&self.inner),
            Some(b) => {
                let mut s = (*self.inner).clone();
                s.set_backend(b);
                Arc::new(s)
            }
        }
    }
}

#[pymethods]
impl PyScenario {
    /// Loads and checks a world file.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let scenario = py
            .detach(|| Scenario::load(&path))
            .map_err(|e| errors::world_error(py, &e))?;
        Ok(Self {
            inner: Arc::new(scenario),
        })
    }

    /// The world's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// The world file's path.
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path().to_path_buf()
    }

    /// The run's duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.config().duration_s
    }

    /// Physics rate, Hz.
    #[getter]
    fn physics_rate_hz(&self) -> f64 {
        self.inner.config().physics_rate_hz
    }

    /// Control rate, Hz.
    #[getter]
    fn control_rate_hz(&self) -> f64 {
        self.inner.config().stack.control_rate_hz
    }

    /// `"rapier"` or `"model"`.
    #[getter]
    fn backend(&self) -> String {
        self.inner.config().plant.backend.to_string()
    }

    /// The world's controller's name.
    #[getter]
    fn controller(&self) -> String {
        self.inner.controller().name().to_string()
    }

    /// The number of obstacles.
    #[getter]
    fn obstacles(&self) -> usize {
        self.inner.obstacles().len()
    }

    /// Flies the world: returns the summary's JSON text (`quadsim run --json`'s) and the
    /// recording (a dict of numpy arrays).
    #[pyo3(signature = (backend=None, log_dir=None, controller=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        backend: Option<&str>,
        log_dir: Option<PathBuf>,
        controller: Option<Py<PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
        let scenario = self.with_backend(self::backend(py, backend)?);
        if let Some(dir) = &log_dir {
            std::fs::create_dir_all(dir).map_err(|e| {
                errors::quadsim_error(py, format!("log_dir {}: {e}", dir.display()))
            })?;
        }
        let (json_text, rec) = match controller {
            None => py.detach(|| report_json(&scenario, log_dir.as_deref(), None)),
            Some(object) => {
                let error: ErrorSlot = Arc::new(Mutex::new(None));
                let c = PyController::new(py, object, Arc::clone(&error))?;
                let result = report_json(&scenario, log_dir.as_deref(), Some(Box::new(c)));
                raise_kept(&error)?;
                result
            }
        }
        .map_err(|e| errors::experiment_error(py, e))?;
        Ok((json(py, &json_text)?, recording_dict(py, &rec)?))
    }

    /// A run to step: with `controller` (a Python object with `update(observation)`) instead of
    /// the world's own, on `backend` instead of the world's.
    #[pyo3(signature = (controller=None, backend=None))]
    fn simulation(
        &self,
        py: Python<'_>,
        controller: Option<Py<PyAny>>,
        backend: Option<&str>,
    ) -> PyResult<PySimulation> {
        let scenario = self.with_backend(self::backend(py, backend)?);
        PySimulation::new(py, scenario, controller)
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.inner.path().display().to_string())
    }
}

/// What `quadsim run --json` prints for `scenario` (no figures; the logs in `log_dir` when
/// given; the world's warnings on stderr), and the main run's recording.
fn report_json(
    scenario: &quadsim_world::Scenario,
    log_dir: Option<&std::path::Path>,
    controller: Option<Box<dyn quadsim_core::Controller>>,
) -> Result<(String, quadsim_log::Recording), ExperimentError> {
    let preflight = Preflight::check(scenario)?;
    for w in &preflight.warnings {
        eprintln!("{w}");
    }
    let options = RunOptions {
        log_dir,
        controller,
        ..RunOptions::default()
    };
    let flown = quadsim_experiments::run(scenario, &preflight, options, &NoHooks)?;
    let json = serde_json::to_string(&flown.report)
        .map_err(|e| ExperimentError::write("encoding the summary", e))?;
    Ok((json, flown.main.recording))
}

/// The rows a partial sweep CSV at `path` already holds, as CSV text with its header, and their
/// sample indices (Rust's resume: a row cut short is left out, another sweep's header refused).
#[pyfunction]
pub(crate) fn sweep_resumable(
    py: Python<'_>,
    path: PathBuf,
    world: PathBuf,
    vary: Vec<String>,
) -> PyResult<(String, Vec<u64>)> {
    let plan = SweepPlan::new(world, 0, &vary).map_err(|e| errors::experiment_error(py, e))?;
    quadsim_experiments::sweep::resumable(&path, &plan.vary)
        .map_err(|e| errors::experiment_error(py, e))
}

/// Sweep CSV texts (shards, a resumed file) merged into one sweep's CSV text in sample order
/// (Rust's merge: one header, duplicates refused); `names` name the texts in errors, `merged`
/// the result.
#[pyfunction]
pub(crate) fn sweep_merge(
    py: Python<'_>,
    texts: Vec<String>,
    names: Vec<PathBuf>,
    merged: PathBuf,
) -> PyResult<String> {
    let named: Vec<(PathBuf, String)> = names.into_iter().zip(texts).collect();
    quadsim_experiments::sweep::merge_texts(&named, &merged)
        .map_err(|e| errors::experiment_error(py, e))
}

/// The CSV text `quadsim sweep` writes for shard `(k, n)` of a sweep, without the samples in
/// `skip` (those a partial CSV already holds).
#[pyfunction]
#[pyo3(signature = (world, samples, seed, vary, shard=(1, 1), threads=None, skip=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep_csv(
    py: Python<'_>,
    world: PathBuf,
    samples: u64,
    seed: u64,
    vary: Vec<String>,
    shard: (u64, u64),
    threads: Option<usize>,
    skip: Vec<u64>,
) -> PyResult<String> {
    py.detach(|| {
        let mut plan = SweepPlan::new(world, samples, &vary)?;
        plan.seed = seed;
        plan.shard = Shard::new(shard.0, shard.1)?;
        plan.threads = threads;
        quadsim_experiments::sweep::sweep_csv(&plan, &skip)
    })
    .map_err(|e| errors::experiment_error(py, e))
}
