//! [`EnvError`]: why an environment could not be made or stepped.

/// Why an environment could not be made, reset or stepped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EnvError {
    /// The world refused the run (its message names the file and key).
    #[error(transparent)]
    World(#[from] quadsim_world::WorldError),
    /// The simulator failed (a log, not a flight outcome: outcomes end episodes).
    #[error(transparent)]
    Sim(#[from] quadsim_sim::SimError),
    /// An action of the wrong length.
    #[error("action of {got} numbers; allowed: {expected} ({kind})")]
    ActionLength {
        /// Numbers given.
        got: usize,
        /// Numbers the action space has.
        expected: usize,
        /// The action kind.
        kind: &'static str,
    },
    /// `step` before the first `reset` (gymnasium's contract: reset first).
    #[error("step before reset: call reset first (gymnasium's contract)")]
    NotReset,
    /// `step` on an episode that has ended, before `reset`.
    #[error("the episode has ended ({0}); call reset first")]
    Ended(String),
    /// An option out of its range (named as [`crate::EnvOptions`] names it).
    #[error(transparent)]
    Option(#[from] quadsim_core::OutOfRange),
}
