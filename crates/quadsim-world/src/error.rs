use std::path::PathBuf;

/// Why a world could not be loaded. Every variant names the world file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WorldError {
    /// The file could not be read.
    #[error("{}: cannot read the world file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not valid TOML, an unknown key, a wrong type, an unknown `type = "…"`.
    #[error("{}:{line}:{column}: {message}", path.display())]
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
    #[error("{}{}: {field} = {value}: {reason}", path.display(), at_line(*line))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The line the key is on (or its table's), when it is written in the file.
        line: Option<usize>,
        /// The key, dotted (`run.physics_rate_hz`).
        field: String,
        /// Its value as written.
        value: String,
        /// Why it is wrong, with the allowed range.
        reason: String,
    },
    /// The vehicle file named by `vehicle.urdf` could not be loaded.
    #[error("{}{}: vehicle.urdf: {error}", path.display(), at_line(*line))]
    Vehicle {
        /// The world file.
        path: PathBuf,
        /// The line of `urdf = …`.
        line: Option<usize>,
        /// What the model loader said (it names the URDF file).
        error: Box<quadsim_model::ModelError>,
    },
    /// A vehicle of a swarm world: the vehicle named, then what is wrong (with its key and line
    /// in the file).
    #[error("{}", in_vehicle_message(vehicle, error))]
    InVehicle {
        /// The vehicle's name.
        vehicle: String,
        /// What is wrong.
        error: Box<WorldError>,
    },
}

/// `file:line: vehicle <name>: …`: the inner error's message with the vehicle named after its
/// place.
fn in_vehicle_message(vehicle: &str, error: &WorldError) -> String {
    let message = error.to_string();
    let place = match error {
        WorldError::Io { path, .. } => path.display().to_string(),
        WorldError::Parse {
            path, line, column, ..
        } => format!("{}:{line}:{column}", path.display()),
        WorldError::Invalid { path, line, .. } | WorldError::Vehicle { path, line, .. } => {
            format!("{}{}", path.display(), at_line(*line))
        }
        WorldError::InVehicle { .. } => return format!("vehicle {vehicle}: {message}"),
    };
    match message.strip_prefix(&place) {
        Some(rest) => format!("{place}: vehicle {vehicle}{rest}"),
        None => format!("vehicle {vehicle}: {message}"),
    }
}

fn at_line(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

impl WorldError {
    /// Fills in the line of the offending key from the world file's text.
    pub(crate) fn located(self, text: &str) -> Self {
        match self {
            Self::Invalid {
                path,
                line: None,
                field,
                value,
                reason,
            } => Self::Invalid {
                line: crate::locate::line_of(text, &field),
                path,
                field,
                value,
                reason,
            },
            Self::Vehicle {
                path,
                line: None,
                error,
            } => Self::Vehicle {
                line: crate::locate::line_of(text, "vehicle.urdf"),
                path,
                error,
            },
            other => other,
        }
    }
}
