//! The `quadsim._quadsim` extension module: quadsim's worlds, runs, stepping, Python controllers
//! and the reinforcement-learning environments, for the pure-Python layer `quadsim`.
//!
//! Everything a Python user touches is documented in `quadsim/_quadsim.pyi`.

mod errors;
mod gym;
mod py_controller;
mod recording;
mod replay;
mod scenario;
mod simulation;
mod swarm;

use pyo3::prelude::*;

#[pymodule]
fn _quadsim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<gym::PyEnv>()?;
    m.add_class::<gym::PyVecEnv>()?;
    m.add_class::<swarm::PySwarmWorld>()?;
    m.add_class::<swarm::PySwarmEnv>()?;
    m.add_function(wrap_pyfunction!(swarm::is_swarm_world, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::sweep_csv, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::sweep_resumable, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::sweep_merge, m)?)?;
    m.add_function(wrap_pyfunction!(replay::replay_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
