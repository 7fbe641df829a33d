//! `Simulation`: a run stepped from Python, one control period at a time.

use std::sync::{Arc, Mutex};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadsim_core::Command;
use quadsim_sim::{Simulation, StepStatus};
use quadsim_world::Scenario;

use crate::errors;
use crate::py_controller::{self, ErrorSlot, Overridable, PyController};
use crate::scenario::{json, raise_kept};

struct Run {
    scenario: Arc<Scenario>,
    controller: Option<Py<PyAny>>,
    next: Arc<Mutex<Option<Command>>>,
    error: ErrorSlot,
    sim: Simulation,
    control_divider: u64,
}

/// A run of a world, stepped one control period at a time.
#[pyclass(name = "Simulation", module = "quadsim._quadsim")]
pub struct PySimulation {
    run: Mutex<Run>,
}

fn build(
    py: Python<'_>,
    scenario: &Scenario,
    controller: Option<&Py<PyAny>>,
    next: &Arc<Mutex<Option<Command>>>,
    error: &ErrorSlot,
    seed: Option<u64>,
) -> PyResult<Simulation> {
    let inner: Box<dyn quadsim_core::Controller> = match controller {
        Some(object) => Box::new(PyController::new(
            py,
            object.clone_ref(py),
            Arc::clone(error),
        )?),
        None => scenario.controller(),
    };
    let controller = Overridable {
        inner,
        next: Arc::clone(next),
    };
    let mut builder = scenario.builder().controller(controller);
    if let Some(seed) = seed {
        let mut faults = scenario.config().stack.faults.clone();
        if let Some(noise) = &mut faults.noise {
            noise.seed = seed;
        }
        builder = builder.stack_faults(faults);
    }
    let sim = scenario
        .located(builder.build())
        .map_err(|e| errors::world_error(py, &e))?;
    raise_kept(error)?;
    Ok(sim)
}

impl PySimulation {
    pub(crate) fn new(
        py: Python<'_>,
        scenario: Arc<Scenario>,
        controller: Option<Py<PyAny>>,
    ) -> PyResult<Self> {
        let next = Arc::new(Mutex::new(None));
        let error: ErrorSlot = Arc::new(Mutex::new(None));
        let sim = build(py, &scenario, controller.as_ref(), &next, &error, None)?;
        let control_divider = sim
            .config()
            .control_divider()
            .map_err(|e| errors::quadsim_error(py, e.to_string()))?;
        Ok(Self {
            run: Mutex::new(Run {
                scenario,
                controller,
                next,
                error,
                sim,
                control_divider,
            }),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Run> {
        self.run.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl PySimulation {
    /// Starts the run again from the world's initial state; `seed` reseeds the world's sensor
    /// noise (when it has some).
    #[pyo3(signature = (seed=None))]
    fn reset(&self, py: Python<'_>, seed: Option<u64>) -> PyResult<()> {
        let mut run = self.lock();
        let run = &mut *run;
        run.sim = build(
            py,
            &run.scenario,
            run.controller.as_ref(),
            &run.next,
            &run.error,
            seed,
        )?;
        Ok(())
    }

    /// Flies one control period: with `command` (a dict or four numbers, see the controller
    /// protocol) instead of the controller's, when given. Returns whether the run goes on.
    #[pyo3(signature = (command=None))]
    fn step(&self, command: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
        let given = command.map(py_controller::command).transpose()?;
        let mut run = self.lock();
        if run.sim.outcome().is_some() {
            return Ok(false);
        }
        *run.next.lock().unwrap_or_else(|p| p.into_inner()) = given;
        let mut running = true;
        for _ in 0..run.control_divider {
            if let StepStatus::Finished(_) = run.sim.step() {
                running = false;
                break;
            }
        }
        raise_kept(&run.error)?;
        Ok(running)
    }

    /// Flies to the end; returns the outcome (a dict).
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        while self.step(None)? {}
        self.outcome(py).map(|o| o.expect("the run has ended"))
    }

    /// Simulated time, s.
    #[getter]
    fn time_s(&self) -> f64 {
        self.lock().sim.time_s()
    }

    /// The true state: a dict of numpy arrays (`position_world`, `velocity_world`,
    /// `attitude_quat` (w, x, y, z), `rates_body`) and the reference's `reference_position`.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let run = self.lock();
        py_controller::state_dict(py, run.sim.time_s(), run.sim.state(), run.sim.reference())
    }

    /// How the run ended (a dict with `type` and details), or `None` while it goes on.
    #[getter]
    fn outcome<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let run = self.lock();
        match run.sim.outcome() {
            None => Ok(None),
            Some(o) => {
                let text = serde_json_text(o);
                json(py, &text).map(Some)
            }
        }
    }

    /// The controller's latest telemetry, a dict of floats.
    #[getter]
    fn telemetry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut run = self.lock();
        let d = PyDict::new(py);
        for (name, value) in run.sim.telemetry().entries() {
            d.set_item(*name, *value)?;
        }
        Ok(d)
    }

    /// The depth cameras' latest images (height × width, float32, metres along the optical
    /// axis: `inf` beyond range, `-inf` too near, NaN dropped) and the lidars' latest ranges
    /// (channels × samples, float32, m, the same conventions), by name: a dict of numpy arrays
    /// (copies).
    #[getter]
    fn sensors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        use numpy::{PyArray1, PyArrayMethods};
        let run = self.lock();
        let d = PyDict::new(py);
        for name in run.sim.ray_sensor_names() {
            if let (Some(c), Some(image)) = (run.sim.camera(name), run.sim.depth_image(name)) {
                let k = c.intrinsics();
                let image = PyArray1::from_slice(py, image.depth_m())
                    .reshape([k.height as usize, k.width as usize])?;
                d.set_item(name, image)?;
            } else if let (Some(l), Some(scan)) = (run.sim.lidar(name), run.sim.lidar_scan(name)) {
                let p = l.params();
                let ranges = PyArray1::from_slice(py, scan.ranges_m())
                    .reshape([p.channels as usize, p.samples as usize])?;
                d.set_item(name, ranges)?;
            }
        }
        Ok(d)
    }

    /// Lidar `name`'s latest returns, body frame, m: an N × 3 float32 array (`None` without
    /// that lidar).
    fn lidar_points<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<Option<Bound<'py, numpy::PyArray2<f32>>>> {
        use numpy::{PyArray1, PyArrayMethods};
        let run = self.lock();
        let Some(scan) = run.sim.lidar_scan(name) else {
            return Ok(None);
        };
        let flat: Vec<f32> = scan.points_body().iter().flatten().copied().collect();
        let n = scan.points_body().len();
        Ok(Some(PyArray1::from_vec(py, flat).reshape([n, 3])?))
    }

    /// The controller's name.
    #[getter]
    fn controller(&self) -> String {
        self.lock().sim.controller_name().to_string()
    }
}

/// The outcome as the JSON the summaries use.
fn serde_json_text(o: &quadsim_core::Outcome) -> String {
    serde_json::to_string(o).unwrap_or_else(|_| "null".into())
}
