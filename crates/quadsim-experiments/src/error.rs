//! [`ExperimentError`]: why an experiment could not be done.

use std::path::PathBuf;

/// Why an experiment could not be done. [`ExperimentError::is_bad_input`] tells a refusal of its
/// input (a world that cannot be flown, an argument out of range, an output that cannot be
/// created: the command-line tool's exit code 2) from a failure on the way (exit code 1).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A world or vehicle file that cannot be loaded or flown.
    #[error(transparent)]
    World(Box<quadsim_world::WorldError>),
    /// An argument of the experiment out of its range: `argument` names it as the command line
    /// does (`--vary`, `--shard`), `message` says so too, with the value and what is allowed.
    #[error("{message}")]
    Argument {
        /// The argument, as the command line names it.
        argument: &'static str,
        /// The argument, the value given and what is allowed.
        message: String,
    },
    /// A file or folder the experiment writes could not be created (refused before flying).
    #[error("{context}")]
    Output {
        /// What was being created, and what is allowed.
        context: String,
        /// The reason.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A file the experiment reads back (a sweep's CSV to resume or merge) is not what it
    /// should be.
    #[error("{path}: {message}")]
    Input {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A flight failed on the way (its log could not be written, say).
    #[error("{context}")]
    Flight {
        /// Which run, and where it stopped.
        context: String,
        /// The simulation's error.
        #[source]
        source: Box<quadsim_sim::SimError>,
    },
    /// A log could not be finished, or a result not written.
    #[error("{context}")]
    Write {
        /// What was being written.
        context: String,
        /// The reason.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

impl ExperimentError {
    /// True for a refusal of the experiment's input (exit code 2 of the command-line tool).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            Self::World(_) | Self::Argument { .. } | Self::Output { .. } | Self::Input { .. }
        )
    }

    /// The world's refusal, if that is what this is.
    pub fn world_error(&self) -> Option<&quadsim_world::WorldError> {
        match self {
            Self::World(e) => Some(e),
            _ => None,
        }
    }

    /// An argument refused: `argument` as the command line names it, `message` the whole
    /// sentence (naming the argument, the value and what is allowed).
    pub fn argument(argument: &'static str, message: impl Into<String>) -> Self {
        Self::Argument {
            argument,
            message: message.into(),
        }
    }

    /// A failure writing `context`.
    pub fn write(
        context: impl Into<String>,
        source: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        Self::Write {
            context: context.into(),
            source: source.into(),
        }
    }
}

impl From<quadsim_world::WorldError> for ExperimentError {
    fn from(error: quadsim_world::WorldError) -> Self {
        Self::World(Box::new(error))
    }
}
