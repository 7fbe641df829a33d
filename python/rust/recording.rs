//! A run's [`Recording`] as numpy arrays.

use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadsim_core::telemetry_keys as key;
use quadsim_log::Recording;

/// `rows` × `cols` of `f(k)` as a 2-D array.
fn rows<'py>(
    py: Python<'py>,
    n: usize,
    cols: usize,
    mut f: impl FnMut(usize, &mut [f64]),
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut data = vec![0.0; n * cols];
    for (k, row) in data.chunks_mut(cols.max(1)).enumerate().take(n) {
        f(k, row);
    }
    data.into_pyarray(py).reshape([n, cols])
}

/// A telemetry triple per record (NaN where the controller does not report it).
fn telemetry3<'py>(
    py: Python<'py>,
    rec: &Recording,
    names: [&str; 3],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = rec.len();
    let columns: Vec<Option<Vec<f64>>> = names.iter().map(|k| rec.telemetry(k)).collect();
    rows(py, n, 3, |k, row| {
        for (i, c) in columns.iter().enumerate() {
            row[i] = c.as_ref().map_or(f64::NAN, |c| c[k]);
        }
    })
}

/// The recording as a dict of numpy arrays (one row per physics step):
/// `t` (s), `position_world`, `velocity_world`, `attitude_quat` (w, x, y, z), `rates_body`,
/// `reference_position`, `error` (p − p_ref), `command` (applied thrust N and torque N·m),
/// `rotor_thrusts`, `disturbance_true` (the lumped acceleration D_p, m/s²),
/// `disturbance_estimate` (D̂_p, NaN without an observer), `funnel_bound` (B(t), NaN without a
/// funnel).
pub(crate) fn recording_dict<'py>(
    py: Python<'py>,
    rec: &Recording,
) -> PyResult<Bound<'py, PyDict>> {
    let n = rec.len();
    let d = PyDict::new(py);
    let v3 = |v: &[nalgebra::Vector3<f64>]| {
        rows(py, n, 3, |k, row| row.copy_from_slice(v[k].as_slice()))
    };
    d.set_item("t", rec.time_s.clone().into_pyarray(py))?;
    d.set_item("position_world", v3(&rec.position_world)?)?;
    d.set_item("velocity_world", v3(&rec.velocity_world)?)?;
    d.set_item(
        "attitude_quat",
        rows(py, n, 4, |k, row| {
            let q = rec.attitude[k];
            row.copy_from_slice(&[q.w, q.i, q.j, q.k]);
        })?,
    )?;
    d.set_item("rates_body", v3(&rec.rates_body)?)?;
    d.set_item("reference_position", v3(&rec.reference_position_world)?)?;
    d.set_item(
        "error",
        rows(py, n, 3, |k, row| {
            let e = rec.position_world[k] - rec.reference_position_world[k];
            row.copy_from_slice(e.as_slice());
        })?,
    )?;
    d.set_item(
        "command",
        rows(py, n, 4, |k, row| {
            row[0] = rec.thrust_n[k];
            row[1..].copy_from_slice(rec.torque_body[k].as_slice());
        })?,
    )?;
    let rotors = rec.rotor_thrusts_n.first().map_or(0, |r| r.len());
    d.set_item(
        "rotor_thrusts",
        rows(py, n, rotors, |k, row| {
            row.copy_from_slice(rec.rotor_thrusts_n[k].as_slice())
        })?,
    )?;
    d.set_item("disturbance_true", v3(&rec.lumped_acceleration_world)?)?;
    d.set_item(
        "disturbance_estimate",
        telemetry3(py, rec, key::POSITION_DISTURBANCE_ESTIMATE)?,
    )?;
    d.set_item("funnel_bound", telemetry3(py, rec, key::FUNNEL_BOUND_M)?)?;
    Ok(d)
}
