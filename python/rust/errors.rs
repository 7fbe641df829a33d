//! quadsim's errors as the Python exceptions of `quadsim.errors`: a `WorldError` carrying the
//! file, line and key, a `QuadsimError` for the rest.

use pyo3::prelude::*;

/// The exception class `name` of `quadsim.errors`.
fn class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("quadsim.errors")?.getattr(name)
}

/// An exception instance as the error to raise (or the error of making it).
fn raised(instance: PyResult<Bound<'_, PyAny>>) -> PyErr {
    match instance {
        Ok(instance) => PyErr::from_value(instance),
        Err(e) => e,
    }
}

/// A world's refusal as `quadsim.errors.WorldError(message, file, line, key, value, reason)`.
pub(crate) fn world_error(py: Python<'_>, e: &quadsim_world::WorldError) -> PyErr {
    use quadsim_world::WorldError as W;
    let message = e.to_string();
    let (file, line, key, value, reason): (
        String,
        Option<usize>,
        Option<String>,
        Option<String>,
        String,
    ) = match e {
        W::Io { path, source } => (
            path.display().to_string(),
            None,
            None,
            None,
            source.to_string(),
        ),
        W::Parse {
            path,
            line,
            message,
            ..
        } => (
            path.display().to_string(),
            Some(*line),
            None,
            None,
            message.clone(),
        ),
        W::Invalid {
            path,
            line,
            field,
            value,
            reason,
        } => (
            path.display().to_string(),
            *line,
            Some(field.clone()),
            Some(value.clone()),
            reason.clone(),
        ),
        W::Vehicle { path, line, error } => (
            path.display().to_string(),
            *line,
            Some("vehicle.urdf".into()),
            None,
            error.to_string(),
        ),
        other => (String::new(), None, None, None, other.to_string()),
    };
    raised(class(py, "WorldError").and_then(|c| c.call1((message, file, line, key, value, reason))))
}

/// Any other failure as `quadsim.errors.QuadsimError(message)`.
pub(crate) fn quadsim_error(py: Python<'_>, message: String) -> PyErr {
    raised(class(py, "QuadsimError").and_then(|c| c.call1((message,))))
}

/// An experiment's failure: a world's refusal if that is what it is.
pub(crate) fn experiment_error(py: Python<'_>, e: quadsim_experiments::ExperimentError) -> PyErr {
    if let Some(w) = e.world_error() {
        return world_error(py, w);
    }
    let mut message = e.to_string();
    let mut source = std::error::Error::source(&e);
    while let Some(cause) = source {
        let text = cause.to_string();
        if !message.ends_with(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
        source = cause.source();
    }
    quadsim_error(py, message)
}

/// An environment's error.
pub(crate) fn env_error(py: Python<'_>, e: quadsim_gym::EnvError) -> PyErr {
    match &e {
        quadsim_gym::EnvError::World(w) => world_error(py, w),
        _ => quadsim_error(py, e.to_string()),
    }
}
