//! The reinforcement-learning environments' engines: `Env` (one world) and `VecEnv` (N of
//! them stepped in one call with the GIL released), wrapped by `quadsim.gym`.

use std::sync::{Arc, Mutex};

use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use quadsim_gym::{ActionKind, Env, EnvOptions, RewardWeights, StepResult, VecEnv};

use crate::errors;
use crate::scenario::{PyScenario, backend};

/// The options of an environment: each one not given (`None`) is [`EnvOptions::default`]'s, the
/// one place the defaults live.
pub(crate) fn options(
    py: Python<'_>,
    action: Option<&str>,
    backend_name: Option<&str>,
    initial_spread_m: Option<f64>,
    residual_scale: Option<f64>,
    reward: Option<(f64, f64, f64, f64)>,
) -> PyResult<EnvOptions> {
    let defaults = EnvOptions::default();
    Ok(EnvOptions {
        action: match action {
            Some(name) => ActionKind::from_name(name).map_err(|e| errors::env_error(py, e))?,
            None => defaults.action,
        },
        backend: backend(py, backend_name)?,
        initial_spread_m: initial_spread_m.unwrap_or(defaults.initial_spread_m),
        residual_scale: residual_scale.unwrap_or(defaults.residual_scale),
        reward: reward.map_or(defaults.reward, |r| RewardWeights {
            tracking: r.0,
            velocity: r.1,
            effort: r.2,
            crash: r.3,
        }),
    })
}

/// `layout` as `{"depth": (name, rows, columns, max_m) | None, "lidar": … | None}`.
fn image_layout<'py>(
    py: Python<'py>,
    layout: &quadsim_gym::ImageLayout,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let d = pyo3::types::PyDict::new(py);
    for (key, sensor) in [("depth", &layout.depth), ("lidar", &layout.lidar)] {
        match sensor {
            Some(s) => d.set_item(key, (s.name.as_str(), s.rows, s.columns, s.max_m))?,
            None => d.set_item(key, py.None())?,
        }
    }
    Ok(d)
}

/// One world as an environment.
#[pyclass(name = "Env", module = "quadsim._quadsim")]
pub struct PyEnv {
    env: Mutex<Env>,
    obs: Mutex<Vec<f64>>,
}

impl PyEnv {
    fn env(&self) -> std::sync::MutexGuard<'_, Env> {
        self.env.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl PyEnv {
    #[new]
    #[pyo3(signature = (scenario, action=None, backend=None, initial_spread_m=None, residual_scale=None, reward=None))]
    fn new(
        py: Python<'_>,
        scenario: &PyScenario,
        action: Option<&str>,
        backend: Option<&str>,
        initial_spread_m: Option<f64>,
        residual_scale: Option<f64>,
        reward: Option<(f64, f64, f64, f64)>,
    ) -> PyResult<Self> {
        let options = options(
            py,
            action,
            backend,
            initial_spread_m,
            residual_scale,
            reward,
        )?;
        let env =
            Env::new(Arc::clone(&scenario.inner), options).map_err(|e| errors::env_error(py, e))?;
        let obs = vec![0.0; env.observation_len()];
        Ok(Self {
            env: Mutex::new(env),
            obs: Mutex::new(obs),
        })
    }

    /// Starts an episode; returns the first observation.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut env = self.env();
        let mut obs = self.obs.lock().unwrap_or_else(|p| p.into_inner());
        env.reset(seed, &mut obs)
            .map_err(|e| errors::env_error(py, e))?;
        Ok(PyArray1::from_slice(py, &obs))
    }

    /// One control period: `(observation, reward, terminated, truncated, cost, funnel_margin,
    /// outcome)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        f64,
        bool,
        bool,
        f64,
        (f64, f64, f64),
        Option<&'static str>,
    )> {
        let mut env = self.env();
        let mut obs = self.obs.lock().unwrap_or_else(|p| p.into_inner());
        let action = action.as_slice()?;
        let r = env
            .step(action, &mut obs)
            .map_err(|e| errors::env_error(py, e))?;
        let m = r.funnel_margin_m;
        Ok((
            PyArray1::from_slice(py, &obs),
            r.reward,
            r.terminated,
            r.truncated,
            r.cost,
            (m[0], m[1], m[2]),
            r.outcome.as_ref().map(|o| o.kind()),
        ))
    }

    /// Numbers in an observation.
    #[getter]
    fn observation_len(&self) -> usize {
        self.env().observation_len()
    }

    /// Numbers in an action.
    #[getter]
    fn action_len(&self) -> usize {
        self.env().action_len()
    }

    /// The action's kind (`thrust_torque`, `rotor_thrusts`, `residual`).
    #[getter]
    fn action_kind(&self) -> &'static str {
        self.env().action_map().kind().name()
    }

    /// Range-finder beams in an observation.
    #[getter]
    fn beams(&self) -> usize {
        let env = self.env();
        env.observation_len() - quadsim_gym::ObservationLayout::STATE_LEN
    }

    /// The range finder's longest range, m.
    #[getter]
    fn max_range_m(&self) -> Option<f64> {
        self.env().max_range_m()
    }

    /// Control periods in a whole episode.
    #[getter]
    fn max_episode_steps(&self) -> u64 {
        self.env().max_episode_steps()
    }

    /// The obstacles and the sampled reference path with its funnel, for drawing (see
    /// [`scene_static`]).
    #[allow(clippy::type_complexity)]
    fn scene_static(&self) -> (Vec<(String, Vec<f64>)>, Vec<[f64; 7]>) {
        scene_static(self.env().scenario(), 600)
    }

    /// Simulated time of the episode, s.
    #[getter]
    fn time_s(&self) -> f64 {
        self.env().simulation().time_s()
    }

    /// The depth camera and the lidar the observation may carry: `{"depth": (name, rows,
    /// columns, max_m) | None, "lidar": … | None}`.
    #[getter]
    fn images<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        image_layout(py, self.env().images())
    }

    /// The latest depth image (rows × columns, float32, clipped to [0, max]) and lidar scan
    /// (channels × samples), each `None` without its sensor.
    #[allow(clippy::type_complexity)]
    fn read_images<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Option<Bound<'py, PyArray2<f32>>>,
        Option<Bound<'py, PyArray2<f32>>>,
    )> {
        let env = self.env();
        let layout = env.images();
        let mut depth = vec![0.0f32; layout.depth_len()];
        let mut lidar = vec![0.0f32; layout.lidar_len()];
        env.write_images(&mut depth, &mut lidar);
        let shaped = |buf: Vec<f32>, s: &Option<quadsim_gym::ImageSensor>| match s {
            Some(s) => PyArray1::from_vec(py, buf)
                .reshape([s.rows, s.columns])
                .map(Some),
            None => Ok(None),
        };
        Ok((shaped(depth, &layout.depth)?, shaped(lidar, &layout.lidar)?))
    }

    /// The vehicle's and reference's positions now (world frame, m), and the obstacles' as
    /// `(x, y, radius)` circles seen from above, for drawing.
    #[allow(clippy::type_complexity)]
    fn scene(&self) -> ([f64; 3], [f64; 3], Vec<(f64, f64, f64)>) {
        let env = self.env();
        let sim = env.simulation();
        let p = sim.state().position_world;
        let r = sim.reference().position_world;
        let circles =
            env.scenario()
                .obstacles()
                .iter()
                .filter_map(|o| {
                    let c = o.pose_world.translation.vector;
                    let radius = match &o.shape {
                        quadsim_core::ObstacleShape::Primitive(
                            quadsim_core::Primitive::Sphere { radius },
                        )
                        | quadsim_core::ObstacleShape::Primitive(
                            quadsim_core::Primitive::Cylinder { radius, .. },
                        )
                        | quadsim_core::ObstacleShape::Primitive(
                            quadsim_core::Primitive::Capsule { radius, .. },
                        ) => *radius,
                        quadsim_core::ObstacleShape::Primitive(quadsim_core::Primitive::Box {
                            half_extents,
                        }) => half_extents[0].max(half_extents[1]),
                        _ => return None,
                    };
                    Some((c.x, c.y, radius))
                })
                .collect();
        ([p.x, p.y, p.z], [r.x, r.y, r.z], circles)
    }
}

/// What a picture of the world needs once: the obstacles seen from above and from the side —
/// `("circle", x, y, radius, z_min, z_max)` for upright cylinders, spheres and capsules,
/// `("box", x, y, half_x, half_y, yaw, z_min, z_max)` for boxes (and meshes, by their vertices'
/// box) — and the reference path sampled with the funnel's bounds: rows of `(t, x, y, z, B_x,
/// B_y, B_z)` (`B` infinite without a funnel).
#[allow(clippy::type_complexity)]
pub(crate) fn scene_static(
    scenario: &quadsim_world::Scenario,
    samples: usize,
) -> (Vec<(String, Vec<f64>)>, Vec<[f64; 7]>) {
    use quadsim_core::{ObstacleShape, Primitive};
    let mut obstacles = Vec::new();
    for o in scenario.obstacles() {
        let c = o.pose_world.translation.vector;
        let (_, _, yaw) = o.pose_world.rotation.euler_angles();
        let circle = |r: f64, h: f64| ("circle".to_string(), vec![c.x, c.y, r, c.z - h, c.z + h]);
        let entry = match &o.shape {
            ObstacleShape::Ground => continue,
            ObstacleShape::Primitive(Primitive::Cylinder {
                radius,
                half_length,
            }) => circle(*radius, *half_length),
            ObstacleShape::Primitive(Primitive::Sphere { radius }) => circle(*radius, *radius),
            ObstacleShape::Primitive(Primitive::Capsule {
                radius,
                half_length,
            }) => circle(*radius, half_length + radius),
            ObstacleShape::Primitive(Primitive::Box { half_extents: h }) => (
                "box".to_string(),
                vec![c.x, c.y, h[0], h[1], yaw, c.z - h[2], c.z + h[2]],
            ),
            ObstacleShape::TriMesh { vertices, .. } => {
                let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for v in vertices.iter() {
                    let w = o.pose_world * nalgebra::Point3::new(v[0], v[1], v[2]);
                    for k in 0..3 {
                        lo[k] = lo[k].min(w[k]);
                        hi[k] = hi[k].max(w[k]);
                    }
                }
                (
                    "box".to_string(),
                    vec![
                        0.5 * (lo[0] + hi[0]),
                        0.5 * (lo[1] + hi[1]),
                        0.5 * (hi[0] - lo[0]),
                        0.5 * (hi[1] - lo[1]),
                        0.0,
                        lo[2],
                        hi[2],
                    ],
                )
            }
        };
        obstacles.push(entry);
    }
    let duration = scenario.config().duration_s;
    let funnels = scenario.funnels();
    let trajectory = scenario.trajectory();
    let path = (0..=samples)
        .map(|k| {
            let t = duration * k as f64 / samples as f64;
            let p = trajectory.sample(t).position_world;
            let b = funnels.as_ref().map_or([f64::INFINITY; 3], |f| {
                [f[0].value(t), f[1].value(t), f[2].value(t)]
            });
            [t, p.x, p.y, p.z, b[0], b[1], b[2]]
        })
        .collect();
    (obstacles, path)
}

/// `num_envs` environments of one world, stepped together with the GIL released.
#[pyclass(name = "VecEnv", module = "quadsim._quadsim")]
pub struct PyVecEnv {
    inner: Mutex<VecState>,
}

struct VecState {
    envs: VecEnv,
    obs: Vec<f64>,
    results: Vec<StepResult>,
    obs_len: usize,
    act_len: usize,
}

#[pymethods]
impl PyVecEnv {
    #[new]
    #[pyo3(signature = (scenario, num_envs, action=None, backend=None, initial_spread_m=None, residual_scale=None, reward=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &PyScenario,
        num_envs: &Bound<'_, PyAny>,
        action: Option<&str>,
        backend: Option<&str>,
        initial_spread_m: Option<f64>,
        residual_scale: Option<f64>,
        reward: Option<(f64, f64, f64, f64)>,
    ) -> PyResult<Self> {
        // Taken as any Python object, so that a negative or huge count gets quadsim's error
        // naming the parameter and its range (not pyo3's OverflowError of an unsigned).
        let num_envs = match num_envs
            .extract::<u64>()
            .ok()
            .and_then(|n| usize::try_from(n).ok())
        {
            Some(n) if n > 0 => n,
            _ => {
                return Err(errors::quadsim_error(
                    py,
                    format!("num_envs = {num_envs}: allowed: at least 1"),
                ));
            }
        };
        let options = options(
            py,
            action,
            backend,
            initial_spread_m,
            residual_scale,
            reward,
        )?;
        let s = Arc::clone(&scenario.inner);
        let envs = py
            .detach(|| VecEnv::new(s, options, num_envs))
            .map_err(|e| errors::env_error(py, e))?;
        let (obs_len, act_len) = (envs.observation_len(), envs.action_len());
        Ok(Self {
            inner: Mutex::new(VecState {
                envs,
                obs: vec![0.0; num_envs * obs_len],
                results: vec![StepResult::after_reset(); num_envs],
                obs_len,
                act_len,
            }),
        })
    }

    /// Resets every environment (environment `i` with `seeds[i]`, or each continuing its
    /// draws); returns the observations.
    #[pyo3(signature = (seeds=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seeds: Option<Vec<u64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let st = &mut *guard;
        let n = st.envs.len();
        if let Some(s) = &seeds
            && s.len() != n
        {
            return Err(errors::quadsim_error(
                py,
                format!("{} seeds; allowed: one per environment ({n})", s.len()),
            ));
        }
        py.detach(|| st.envs.reset_each(seeds.as_deref(), &mut st.obs))
            .map_err(|e| errors::env_error(py, e))?;
        let n = st.envs.len();
        PyArray1::from_slice(py, &st.obs).reshape([n, st.obs_len])
    }

    /// Steps every environment with its row of `actions` (N × action_len): `(observations,
    /// rewards, terminated, truncated, cost, funnel_margin)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let st = &mut *guard;
        let n = st.envs.len();
        let shape = actions.shape();
        if shape != [n, st.act_len] {
            return Err(errors::quadsim_error(
                py,
                format!("actions of shape {shape:?}; allowed: ({n}, {})", st.act_len),
            ));
        }
        let actions = actions.as_slice()?;
        py.detach(|| st.envs.step(actions, &mut st.obs, &mut st.results))
            .map_err(|e| errors::env_error(py, e))?;
        let rewards: Vec<f64> = st.results.iter().map(|r| r.reward).collect();
        let terminated: Vec<bool> = st.results.iter().map(|r| r.terminated).collect();
        let truncated: Vec<bool> = st.results.iter().map(|r| r.truncated).collect();
        let cost: Vec<f64> = st.results.iter().map(|r| r.cost).collect();
        let margin: Vec<f64> = st.results.iter().flat_map(|r| r.funnel_margin_m).collect();
        Ok((
            PyArray1::from_slice(py, &st.obs).reshape([n, st.obs_len])?,
            PyArray1::from_vec(py, rewards),
            PyArray1::from_vec(py, terminated),
            PyArray1::from_vec(py, truncated),
            PyArray1::from_vec(py, cost),
            PyArray1::from_vec(py, margin).reshape([n, 3])?,
        ))
    }

    /// The range finder's longest range, m (`None` without one).
    #[getter]
    fn max_range_m(&self) -> Option<f64> {
        let guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        guard.envs.max_range_m()
    }

    /// The depth camera and the lidar each observation may carry (as `Env.images`).
    #[getter]
    fn images<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        image_layout(py, &guard.envs.images())
    }

    /// Every environment's latest depth image (N × rows × columns, float32, one batch) and
    /// lidar scan (N × channels × samples), each `None` without its sensor.
    #[allow(clippy::type_complexity)]
    fn read_images<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Option<Bound<'py, PyArray3<f32>>>,
        Option<Bound<'py, PyArray3<f32>>>,
    )> {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let st = &mut *guard;
        let n = st.envs.len();
        let layout = st.envs.images();
        let mut depth = vec![0.0f32; n * layout.depth_len()];
        let mut lidar = vec![0.0f32; n * layout.lidar_len()];
        py.detach(|| st.envs.write_images(&mut depth, &mut lidar));
        let shaped = |buf: Vec<f32>, s: &Option<quadsim_gym::ImageSensor>| match s {
            Some(s) => PyArray1::from_vec(py, buf)
                .reshape([n, s.rows, s.columns])
                .map(Some),
            None => Ok(None),
        };
        Ok((shaped(depth, &layout.depth)?, shaped(lidar, &layout.lidar)?))
    }

    /// Environments in the vector.
    #[getter]
    fn num_envs(&self) -> usize {
        self.inner
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .envs
            .len()
    }

    /// Numbers in an observation.
    #[getter]
    fn observation_len(&self) -> usize {
        self.inner.lock().unwrap_or_else(|p| p.into_inner()).obs_len
    }

    /// Numbers in an action.
    #[getter]
    fn action_len(&self) -> usize {
        self.inner.lock().unwrap_or_else(|p| p.into_inner()).act_len
    }
}
