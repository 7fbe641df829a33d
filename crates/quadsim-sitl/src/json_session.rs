//! [`fly_json`]: a world flown for a firmware over its JSON backend, run after run while the
//! firmware restarts.

use std::sync::{Arc, Mutex};

use quadsim_core::Outcome;
use quadsim_sim::RunSummary;

use crate::JsonLink;

/// Flies runs for the firmware on `link` until one ends otherwise than by the firmware's
/// restart: `fly(k, link)` builds run `k` (0, 1, …) with an [`crate::ArduPilotStack`] on the
/// link, flies it to its end (its sink finished) and returns its summary. A restarted firmware
/// (its frame count went back: [`Outcome::FirmwareRestarted`]) gets the world again from its
/// beginning, with its restart frame the first of the new run.
///
/// # Errors
/// The first error `fly` returns.
pub fn fly_json<E>(
    link: &Arc<Mutex<JsonLink>>,
    mut fly: impl FnMut(usize, Arc<Mutex<JsonLink>>) -> Result<RunSummary, E>,
) -> Result<Vec<RunSummary>, E> {
    let mut runs = Vec::new();
    loop {
        let summary = fly(runs.len(), Arc::clone(link))?;
        let restarted = matches!(summary.outcome, Outcome::FirmwareRestarted { .. });
        runs.push(summary);
        if !restarted {
            return Ok(runs);
        }
    }
}
