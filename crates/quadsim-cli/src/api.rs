//! What the command-line tool computes, for other front ends (the Python package): the summary
//! of `quadsim run --json` and the CSV of `quadsim sweep`, without printing.

use std::path::Path;

use quadsim_log::Recording;
use quadsim_world::Scenario;

use crate::Failure;

/// Flies `scenario` (and its variants) as `quadsim run --json` does and returns that JSON
/// object's text and the main run's recording; with `log_dir`, the MCAP logs are written there
/// (`run.mcap`, `variant-<name>.mcap`). No figures, no progress output (warnings go to stderr).
/// With `controller`, that controller flies the main run instead of the world's (and the
/// variants are not flown).
pub fn run_report_json(
    scenario: &Scenario,
    log_dir: Option<&Path>,
    controller: Option<Box<dyn quadsim_core::Controller>>,
) -> Result<(String, Recording), Failure> {
    crate::run::report_json(scenario, log_dir, controller)
}

/// The CSV text `quadsim sweep <world> --samples … --seed … --vary … --shard K/N --csv` writes,
/// for shard `(k, n)` (1-based; `(1, 1)` for all), on `threads` workers (default: all cores).
pub fn sweep_csv(
    world: &Path,
    samples: u64,
    seed: u64,
    vary: &[String],
    shard: (u64, u64),
    threads: Option<usize>,
) -> Result<String, Failure> {
    crate::sweep::sweep_csv(world, samples, seed, vary, shard, threads)
}
