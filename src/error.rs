//! One error type for everything a user of quadsim can `?` through.

/// Any error of quadsim's libraries: a world file, a vehicle file, building or flying a run, a
/// log, a figure. Each variant holds its crate's own error (boxed, so that a `Result` stays
/// small), whose message names the file, the field and the allowed range.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A world file could not be loaded or a run of it built ([`crate::world::WorldError`]).
    #[error(transparent)]
    World(Box<quadsim_world::WorldError>),
    /// A vehicle (URDF) could not be loaded ([`crate::model::ModelError`]).
    #[error(transparent)]
    Model(Box<quadsim_model::ModelError>),
    /// A run could not be built or flown ([`crate::sim::SimError`]).
    #[error(transparent)]
    Sim(Box<quadsim_sim::SimError>),
    /// A log sink failed ([`crate::core::LogError`]).
    #[error(transparent)]
    Log(Box<quadsim_core::LogError>),
    /// An MCAP log could not be read (`quadsim::mcap::ReadError`; feature `mcap`).
    #[cfg(feature = "mcap")]
    #[error(transparent)]
    Read(Box<quadsim_mcap::ReadError>),
    /// A figure could not be drawn (`quadsim::plot::PlotError`; feature `plot`).
    #[cfg(feature = "plot")]
    #[error(transparent)]
    Plot(Box<quadsim_plot::PlotError>),
    /// An experiment could not be done (`quadsim::experiments::ExperimentError`; feature
    /// `experiments`).
    #[cfg(feature = "experiments")]
    #[error(transparent)]
    Experiment(Box<quadsim_experiments::ExperimentError>),
}

macro_rules! from_boxed {
    ($($(#[$cfg:meta])? $variant:ident($error:ty)),* $(,)?) => {$(
        $(#[$cfg])?
        impl From<$error> for Error {
            fn from(error: $error) -> Self {
                Self::$variant(Box::new(error))
            }
        }
    )*};
}

from_boxed!(
    World(quadsim_world::WorldError),
    Model(quadsim_model::ModelError),
    Sim(quadsim_sim::SimError),
    Log(quadsim_core::LogError),
    #[cfg(feature = "mcap")]
    Read(quadsim_mcap::ReadError),
    #[cfg(feature = "plot")]
    Plot(quadsim_plot::PlotError),
    #[cfg(feature = "experiments")]
    Experiment(quadsim_experiments::ExperimentError),
);

#[cfg(test)]
mod tests {
    #[test]
    fn a_result_of_quadsims_error_is_two_words() {
        assert!(std::mem::size_of::<Result<(), super::Error>>() <= 16);
    }
}
