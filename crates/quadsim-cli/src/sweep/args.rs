//! The command line of `quadsim sweep`.

use std::path::PathBuf;

use clap::{Args, Subcommand};

/// `quadsim sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub(super) action: Option<SweepAction>,
    #[command(flatten)]
    pub(super) run: Option<SweepRun>,
}

#[derive(Debug, Subcommand)]
pub(super) enum SweepAction {
    /// Combine the CSVs of the shards of one sweep into the CSV the unsharded sweep writes.
    Merge {
        /// The shards' CSV files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// The merged CSV.
        #[arg(long, short)]
        output: PathBuf,
    },
}

/// `quadsim sweep <world> …`.
#[derive(Debug, Args)]
pub(super) struct SweepRun {
    /// The world file.
    pub(super) world: PathBuf,
    /// Number of samples.
    #[arg(long, default_value_t = 100)]
    pub(super) samples: u64,
    /// Seed of the draws.
    #[arg(long, default_value_t = 1)]
    pub(super) seed: u64,
    /// `KEY=LO..HI`, uniform in [LO, HI]; KEY is one of `initial.position.x|y|z` (m),
    /// `wind.x|y|z` (m/s), `mass_scale`, `inertia_scale`, `disturbance_scale` (multipliers),
    /// `controller.tau_position_s`, `controller.appointed_time_s` (s; funnel controller).
    #[arg(long = "vary", value_name = "KEY=LO..HI")]
    pub(super) vary: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub(super) threads: Option<usize>,
    /// Run only shard K of N (1-based): the samples i with i mod N = K − 1.
    #[arg(long, value_name = "K/N")]
    pub(super) shard: Option<String>,
    /// Write one CSV row per sample here, each as its sample finishes (in sample order once
    /// the sweep ends).
    #[arg(long)]
    pub(super) csv: Option<PathBuf>,
    /// Keep the rows the `--csv` file already holds (a sweep killed half-way) and fly only the
    /// samples it lacks: the file ends as an uninterrupted sweep's, byte for byte.
    #[arg(long, requires = "csv")]
    pub(super) resume: bool,
    /// Fly the samples N at a time in one shared rapier world (`Fleet`): the same rows, faster
    /// for many samples of a rapier world; N recordings are held in memory per thread.
    #[arg(long, value_name = "N")]
    pub(super) fleet: Option<usize>,
}
