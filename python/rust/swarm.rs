//! `SwarmWorld`: a world file with `[[vehicles]]`, loaded and checked; its run and its
//! separation certificate.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use quadsim_experiments::{ExperimentError, NoHooks};
use quadsim_world::SwarmWorld;

use crate::errors;
use crate::scenario::json;

/// A swarm world file, loaded and checked.
#[pyclass(name = "SwarmWorld", module = "quadsim._quadsim", frozen)]
pub struct PySwarmWorld {
    inner: Arc<SwarmWorld>,
}

/// Whether the world file at `path` is a swarm world (it has `[[vehicles]]`).
#[pyfunction]
pub(crate) fn is_swarm_world(path: PathBuf) -> bool {
    std::fs::read_to_string(path).is_ok_and(|t| SwarmWorld::is_swarm(&t))
}

#[pymethods]
impl PySwarmWorld {
    /// Loads and checks a swarm world file.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let world = py
            .detach(|| SwarmWorld::load(&path))
            .map_err(|e| errors::world_error(py, &e))?;
        Ok(Self {
            inner: Arc::new(world),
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

    /// The vehicles' names, in order.
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.inner
            .vehicles()
            .iter()
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// The longest vehicle's run, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner
            .vehicles()
            .iter()
            .map(|(_, s)| s.config().duration_s)
            .fold(0.0, f64::max)
    }

    /// The physics rate every vehicle shares, Hz.
    #[getter]
    fn physics_rate_hz(&self) -> f64 {
        self.inner.vehicles()[0].1.config().physics_rate_hz
    }

    /// The obstacles the vehicles share.
    #[getter]
    fn obstacles(&self) -> usize {
        self.inner.environment().obstacles.len()
    }

    /// Flies every vehicle to its end: returns the summary (`quadsim run --json`'s: a row per
    /// vehicle, the contacts, the smallest separation, the certified margin); with `log_dir`, the
    /// swarm's MCAP log `run.mcap` there (every vehicle under its name).
    #[pyo3(signature = (log_dir=None))]
    fn run<'py>(&self, py: Python<'py>, log_dir: Option<PathBuf>) -> PyResult<Bound<'py, PyAny>> {
        let world = Arc::clone(&self.inner);
        let text = py
            .detach(|| {
                let options = quadsim_experiments::SwarmFlightOptions {
                    log_dir: log_dir.as_deref(),
                    ..Default::default()
                };
                let report = quadsim_experiments::fly_swarm(&world, options, &NoHooks)?;
                serde_json::to_string(&report)
                    .map_err(|e| ExperimentError::write("encoding the summary", e))
            })
            .map_err(|e| errors::experiment_error(py, e))?;
        json(py, &text)
    }

    /// The separation certificate (`quadsim check`'s, sampled every `step_s`): every pair's
    /// smallest margin and the first violation (`None`: certified).
    #[pyo3(signature = (step_s=0.01))]
    fn separation<'py>(&self, py: Python<'py>, step_s: f64) -> PyResult<Bound<'py, PyAny>> {
        let report = self
            .inner
            .separation(step_s)
            .map_err(|e| errors::world_error(py, &e))?;
        let text = serde_json::to_string(&report)
            .map_err(|e| errors::quadsim_error(py, format!("encoding the report: {e}")))?;
        json(py, &text)
    }

    fn __repr__(&self) -> String {
        format!("SwarmWorld({:?})", self.inner.path().display().to_string())
    }
}

/// A swarm world as a multi-agent environment (wrapped by `quadsim.pettingzoo`).
#[pyclass(name = "SwarmEnv", module = "quadsim._quadsim")]
pub struct PySwarmEnv {
    env: std::sync::Mutex<quadsim_gym::SwarmEnv>,
    obs: std::sync::Mutex<Vec<Vec<f64>>>,
}

/// One agent's result of a step: `(observation, reward, terminated, truncated, outcome)`.
type AgentStep<'py> = (
    Bound<'py, numpy::PyArray1<f64>>,
    f64,
    bool,
    bool,
    Option<&'static str>,
);

impl PySwarmEnv {
    fn env(&self) -> std::sync::MutexGuard<'_, quadsim_gym::SwarmEnv> {
        self.env.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl PySwarmEnv {
    #[new]
    #[pyo3(signature = (world, action=None, initial_spread_m=None))]
    fn new(
        py: Python<'_>,
        world: &PySwarmWorld,
        action: Option<&str>,
        initial_spread_m: Option<f64>,
    ) -> PyResult<Self> {
        let options = crate::gym::options(py, action, None, initial_spread_m, None, None)?;
        let env = quadsim_gym::SwarmEnv::new(Arc::clone(&world.inner), options)
            .map_err(|e| errors::env_error(py, e))?;
        let obs = (0..env.agents().len())
            .map(|i| vec![0.0; env.observation_len(i)])
            .collect();
        Ok(Self {
            env: std::sync::Mutex::new(env),
            obs: std::sync::Mutex::new(obs),
        })
    }

    /// The agents' names, in order.
    #[getter]
    fn agents(&self) -> Vec<String> {
        self.env().agents()
    }

    /// Numbers in agent `i`'s observation.
    fn observation_len(&self, i: usize) -> usize {
        self.env().observation_len(i)
    }

    /// Numbers in agent `i`'s action.
    fn action_len(&self, i: usize) -> usize {
        self.env().action_len(i)
    }

    /// Control periods in a whole episode.
    #[getter]
    fn max_episode_steps(&self) -> u64 {
        self.env().max_episode_steps()
    }

    /// Starts an episode; returns each agent's first observation.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Vec<Bound<'py, numpy::PyArray1<f64>>>> {
        let mut env = self.env();
        let mut obs = self.obs.lock().unwrap_or_else(|p| p.into_inner());
        env.reset(seed, &mut obs)
            .map_err(|e| errors::env_error(py, e))?;
        Ok(obs
            .iter()
            .map(|o| numpy::PyArray1::from_slice(py, o))
            .collect())
    }

    /// One control period with each active agent's action (`None` for the others): each
    /// agent's `(observation, reward, terminated, truncated, outcome)`, `None` for an agent that
    /// had ended before.
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: Vec<Option<Vec<f64>>>,
    ) -> PyResult<Vec<Option<AgentStep<'py>>>> {
        let mut env = self.env();
        let mut obs = self.obs.lock().unwrap_or_else(|p| p.into_inner());
        let actions: Vec<Vec<f64>> = actions
            .into_iter()
            .enumerate()
            .map(|(i, a)| a.unwrap_or_else(|| vec![0.0; env.action_len(i)]))
            .collect();
        let (env, obs) = (&mut *env, &mut *obs);
        let results = py
            .detach(|| env.step(&actions, obs))
            .map_err(|e| errors::env_error(py, e))?;
        Ok(results
            .into_iter()
            .zip(obs.iter())
            .map(|(r, o)| {
                r.map(|r| {
                    (
                        numpy::PyArray1::from_slice(py, o),
                        r.reward,
                        r.terminated,
                        r.truncated,
                        r.outcome.as_ref().map(|o| o.kind()),
                    )
                })
            })
            .collect())
    }
}
