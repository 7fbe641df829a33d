//! One error type for everything a user of quadsim can `?` through.

/// Any error of quadsim's libraries: a world file, a vehicle file, building or flying a run, a
/// log. Each variant wraps its crate's own error, whose message names the file, the field and
/// the allowed range.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A world file could not be loaded or a run of it built ([`crate::world::WorldError`]).
    #[error(transparent)]
    World(#[from] quadsim_world::WorldError),
    /// A vehicle (URDF) could not be loaded ([`crate::model::ModelError`]).
    #[error(transparent)]
    Model(#[from] quadsim_model::ModelError),
    /// A run could not be built or flown ([`crate::sim::SimError`]).
    #[error(transparent)]
    Sim(#[from] quadsim_sim::SimError),
    /// A log sink failed ([`crate::core::LogError`]).
    #[error(transparent)]
    Log(#[from] quadsim_core::LogError),
    /// An MCAP log could not be read ([`crate::mcap::ReadError`]).
    #[error(transparent)]
    Read(#[from] quadsim_mcap::ReadError),
    /// A figure could not be drawn ([`crate::plot::PlotError`]).
    #[error(transparent)]
    Plot(#[from] quadsim_plot::PlotError),
}
