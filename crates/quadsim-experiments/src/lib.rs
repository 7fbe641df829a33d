//! # quadsim-experiments
//!
//! quadsim's experiments as a library, shared by the `quadsim` command-line tool and the Python
//! package. None of it prints, parses a command line or installs a signal handler; a front end
//! passes [`Hooks`] to watch a flight and to ask it to stop.
//!
//! | what | entry point | the tool's command |
//! |---|---|---|
//! | a world and its variants flown into one report | [`run`], [`RunReport`] | `quadsim run` |
//! | one scenario flown, logged and recorded | [`fly`] | |
//! | a swarm world flown, logged in one file | [`fly_swarm`], [`SwarmFlightOptions`], [`SwarmReport`] | `quadsim run` |
//! | seeded Monte Carlo sweeps, written row by row, resumable | [`sweep::sweep`] | `quadsim sweep` |
//! | a world flown by several controllers (Table 3) | [`compare::compare`] | `quadsim compare` |
//! | UIO, SMO and RBFNN on one flight (Case 3) | [`compare_observers::compare_observers`] | `quadsim compare-observers` |
//! | sensor robustness tables | [`robustness::robustness`] | `quadsim robustness` |
//! | a logged flight's rotor speeds replayed open loop, the multi-step errors | [`replay::replay_multistep`] | `quadsim replay` |
//! | a vehicle fitted to logged flights | [`identify::identify`] | `quadsim identify` |
//!
//! ```no_run
//! use quadsim_experiments::{NoHooks, Preflight, RunOptions, run};
//! use quadsim_world::Scenario;
//!
//! let scenario = Scenario::load("worlds/paper_case1.toml")?;
//! let preflight = Preflight::check(&scenario)?;
//! let flown = run(&scenario, &preflight, RunOptions::default(), &NoHooks)?;
//! println!("{}: {}", flown.report.world, flown.report.outcome_message);
//! # Ok::<(), quadsim_experiments::ExperimentError>(())
//! ```
#![warn(missing_docs)]

pub mod bench;
pub mod compare;
pub mod compare_observers;
mod error;
mod flight;
mod hooks;
pub mod identify;
mod log_info;
mod preflight;
pub mod replay;
mod report;
pub mod robustness;
mod swarm_flight;
pub mod sweep;

pub use error::ExperimentError;
pub use flight::{Flight, FlightOptions, fly, paper_metrics};
pub use hooks::{Hooks, NoHooks};
pub use log_info::{range_directions, run_info};
pub use preflight::{Preflight, tube_description, verdict};
pub use report::{
    FunnelReport, PaperColumn, ReportMetrics, Run, RunOptions, RunReport, VariantRow, run,
};
pub use swarm_flight::{SwarmFlightOptions, SwarmReport, fly_swarm};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
