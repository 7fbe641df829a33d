use std::path::PathBuf;

/// Why a world could not be loaded. Every variant names the world file.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// The file could not be read.
    #[error("{path}: cannot read the world file: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not valid TOML, an unknown key, a wrong type, an unknown `type = "…"`.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        column: usize,
        /// What is wrong (for enums, with the valid choices).
        message: String,
    },
    /// A value that parses but is not allowed.
    #[error("{path}: {field} = {value}: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The key, dotted (`run.physics_rate_hz`).
        field: String,
        /// Its value as written.
        value: String,
        /// Why it is wrong, with the allowed range.
        reason: String,
    },
    /// The vehicle file named by `vehicle.urdf` could not be loaded.
    #[error("{path}: vehicle.urdf: {source}")]
    Vehicle {
        /// The world file.
        path: PathBuf,
        /// What the model loader said.
        source: Box<quadsim_model::ModelError>,
    },
}
