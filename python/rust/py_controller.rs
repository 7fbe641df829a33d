//! A Python object with `update(observation) -> command` as a quadsim [`Controller`], and a
//! wrapper that lets `Simulation.step(command)` override a controller for one period.

use std::sync::{Arc, Mutex};

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quadsim_core::{
    Command, ControlInput, Controller, Measurement, RotorVec, Telemetry, VehicleParams,
};

/// Where a Python controller leaves the exception that ended its run, for the caller to raise.
pub(crate) type ErrorSlot = Arc<Mutex<Option<PyErr>>>;

/// A Python controller: `update(observation)` at the control rate, `reset(vehicle)` (optional)
/// at the start. An exception is kept and the command made NaN, so the run ends `non_finite`
/// (its log finished) and the caller raises the exception with its traceback.
pub(crate) struct PyController {
    object: Py<PyAny>,
    name: String,
    error: ErrorSlot,
}

impl PyController {
    pub(crate) fn new(py: Python<'_>, object: Py<PyAny>, error: ErrorSlot) -> PyResult<Self> {
        let bound = object.bind(py);
        if !bound.hasattr("update")? {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "a controller needs a method update(observation) -> command",
            ));
        }
        let name = match bound.getattr("name") {
            Ok(n) => n.extract::<String>().unwrap_or_else(|_| "python".into()),
            Err(_) => bound.get_type().name()?.to_string(),
        };
        Ok(Self {
            object,
            name,
            error,
        })
    }

    fn keep(&self, e: PyErr) {
        let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
        if slot.is_none() {
            *slot = Some(e);
        }
    }
}

pub(crate) fn vector<'py>(
    py: Python<'py>,
    v: &nalgebra::Vector3<f64>,
) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A state and its reference as a dict: `time_s`, `position_world`, `velocity_world`,
/// `attitude_quat` (w, x, y, z), `rates_body` and `reference_position`.
pub(crate) fn state_dict<'py>(
    py: Python<'py>,
    time_s: f64,
    s: &quadsim_core::VehicleState,
    reference: &quadsim_core::FlatOutput,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time_s", time_s)?;
    d.set_item("position_world", vector(py, &s.position_world))?;
    d.set_item("velocity_world", vector(py, &s.velocity_world))?;
    let q = s.attitude;
    d.set_item(
        "attitude_quat",
        PyArray1::from_slice(py, &[q.w, q.i, q.j, q.k]),
    )?;
    d.set_item("rates_body", vector(py, &s.rates_body))?;
    d.set_item("reference_position", vector(py, &reference.position_world))?;
    Ok(d)
}

/// The observation a Python controller's `update` receives: a dict of floats and numpy arrays.
fn observation<'py>(py: Python<'py>, input: &ControlInput<'_>) -> PyResult<Bound<'py, PyDict>> {
    let m = input.measurement;
    let r = input.reference;
    let d = state_dict(py, m.time_s, &m.state, r)?;
    d.set_item("dt_s", input.dt_s)?;
    d.set_item("reference_velocity", vector(py, &r.velocity_world))?;
    d.set_item("reference_acceleration", vector(py, &r.acceleration_world))?;
    d.set_item("reference_yaw_rad", r.yaw_rad)?;
    d.set_item("reference_yaw_rate_rad_s", r.yaw_rate_rad_s)?;
    d.set_item("ranges_m", PyArray1::from_slice(py, m.ranges_m.as_slice()))?;
    Ok(d)
}

/// What the vehicle's designer knows, for a controller's `reset(vehicle)`.
pub(crate) fn vehicle_dict<'py>(
    py: Python<'py>,
    v: &VehicleParams,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mass_kg", v.mass_kg)?;
    let j = v.inertia_body;
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|r| (0..3).map(|c| j[(r, c)]).collect())
        .collect();
    d.set_item("inertia_body", PyList::new(py, rows)?)?;
    d.set_item("gravity_m_s2", v.gravity_m_s2)?;
    d.set_item("max_thrust_n", v.max_thrust_n)?;
    d.set_item("linear_drag_per_s", vector(py, &v.linear_drag_per_s))?;
    Ok(d)
}

/// A command from Python: `{"thrust_n": T, "torque_body": [x, y, z]}`,
/// `{"rotor_thrusts_n": [...]}`, or a sequence of four numbers (thrust, torque x, y, z).
pub(crate) fn command(value: &Bound<'_, PyAny>) -> PyResult<Command> {
    if let Ok(d) = value.cast::<PyDict>() {
        if let Some(t) = d.get_item("rotor_thrusts_n")? {
            let t: Vec<f64> = t.extract()?;
            if t.len() > quadsim_core::MAX_ROTORS {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "rotor_thrusts_n: {} rotors; allowed: at most {}",
                    t.len(),
                    quadsim_core::MAX_ROTORS
                )));
            }
            return Ok(Command::RotorThrusts(RotorVec::from_slice(&t)));
        }
        let thrust_n: f64 = d
            .get_item("thrust_n")?
            .ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(
                    "a command dict needs \"thrust_n\" and \"torque_body\", or \"rotor_thrusts_n\"",
                )
            })?
            .extract()?;
        let tau: [f64; 3] = match d.get_item("torque_body")? {
            Some(t) => t.extract()?,
            None => [0.0; 3],
        };
        return Ok(Command::ThrustTorque {
            thrust_n,
            torque_body: nalgebra::Vector3::from(tau),
        });
    }
    let v: Vec<f64> = value.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "a command is a dict {\"thrust_n\", \"torque_body\"} or {\"rotor_thrusts_n\"}, or four numbers (thrust N, torque x, y, z N·m)",
        )
    })?;
    if v.len() != 4 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "a command sequence of {} numbers; allowed: 4 (thrust N, torque x, y, z N·m)",
            v.len()
        )));
    }
    Ok(Command::ThrustTorque {
        thrust_n: v[0],
        torque_body: nalgebra::Vector3::new(v[1], v[2], v[3]),
    })
}

const NAN_COMMAND: Command = Command::ThrustTorque {
    thrust_n: f64::NAN,
    torque_body: nalgebra::Vector3::new(0.0, 0.0, 0.0),
};

impl Controller for PyController {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self, vehicle: &VehicleParams, _initial: &Measurement) {
        Python::attach(|py| {
            let object = self.object.bind(py);
            let result = (|| -> PyResult<()> {
                if object.hasattr("reset")? {
                    object.call_method1("reset", (vehicle_dict(py, vehicle)?,))?;
                }
                Ok(())
            })();
            if let Err(e) = result {
                self.keep(e);
            }
        });
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return NAN_COMMAND;
        }
        Python::attach(|py| {
            let result = (|| -> PyResult<Command> {
                let obs = observation(py, input)?;
                let value = self.object.bind(py).call_method1("update", (obs,))?;
                command(&value)
            })();
            result.unwrap_or_else(|e| {
                self.keep(e);
                NAN_COMMAND
            })
        })
    }
}

/// A controller whose command `Simulation.step(command)` can set for one control period.
pub(crate) struct Overridable {
    pub(crate) inner: Box<dyn Controller>,
    pub(crate) next: Arc<Mutex<Option<Command>>>,
}

impl Controller for Overridable {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn check_start(
        &self,
        vehicle: &VehicleParams,
        initial: &Measurement,
        reference: &quadsim_core::FlatOutput,
    ) -> Result<(), quadsim_core::StartRefused> {
        self.inner.check_start(vehicle, initial, reference)
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        self.inner.reset(vehicle, initial);
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let given = self.next.lock().unwrap_or_else(|p| p.into_inner()).take();
        match given {
            Some(command) => command,
            None => self.inner.update(input),
        }
    }

    fn telemetry(&self, out: &mut Telemetry) {
        self.inner.telemetry(out);
    }

    fn observe(&mut self, frame: &quadsim_core::SensorFrame<'_>) {
        self.inner.observe(frame);
    }
}
