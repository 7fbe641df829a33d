//! [`Hooks`]: what a front end watches of a running experiment and how it asks it to stop.

/// What a front end watches of a running experiment, and how it asks it to stop (Ctrl-C): a
/// flight stops after its current step (its log finished, its outcome `interrupted`), a sweep
/// starts no new sample and keeps the rows it has. Every method has a default that does nothing.
pub trait Hooks: Sync {
    /// True once the experiment should stop.
    fn stop_requested(&self) -> bool {
        false
    }

    /// A flight has taken its `step`-th physics step and reached `time_s` (called every step of
    /// the main flight of a run: keep it cheap).
    fn stepped(&self, step: u64, time_s: f64) {
        let _ = (step, time_s);
    }
}

/// Hooks that watch nothing and never stop.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoHooks;

impl Hooks for NoHooks {}
