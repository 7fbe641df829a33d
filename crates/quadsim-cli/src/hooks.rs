//! The tool's [`Hooks`]: Ctrl-C asks a flight or a sweep to stop; the progress bar and the live
//! view's pace follow the main flight.

use std::sync::Mutex;

use quadsim_experiments::Hooks;

use crate::progress::Progress;
use crate::run::Pace;

/// Ctrl-C, and optionally a progress bar and a pace.
pub(crate) struct CliHooks<'a> {
    progress: Option<Mutex<Progress>>,
    pace: Option<&'a Pace>,
}

impl<'a> CliHooks<'a> {
    /// Ctrl-C only (installs the handler).
    pub(crate) fn interrupt_only() -> Self {
        crate::interrupt::install();
        Self {
            progress: None,
            pace: None,
        }
    }

    /// Ctrl-C, `progress` and `pace` (installs the handler).
    pub(crate) fn new(progress: Progress, pace: Option<&'a Pace>) -> Self {
        crate::interrupt::install();
        Self {
            progress: Some(Mutex::new(progress)),
            pace,
        }
    }

    /// Removes the progress bar.
    pub(crate) fn finish(&self) {
        if let Some(p) = &self.progress {
            p.lock().expect("never poisoned").finish();
        }
    }
}

impl Hooks for CliHooks<'_> {
    fn stop_requested(&self) -> bool {
        crate::interrupt::requested()
    }

    fn stepped(&self, step: u64, time_s: f64) {
        // The bar moves every 256 steps: take its lock only then, not every physics step.
        if let Some(p) = &self.progress
            && step.is_multiple_of(Progress::EVERY_STEPS)
        {
            p.lock().expect("never poisoned").update(step, time_s);
        }
        if let Some(pace) = self.pace {
            pace.wait(time_s);
        }
    }
}
