//! # quadsim-cli
//!
//! The `quadsim` command-line tool (the binary `quadsim` of this package); the experiments
//! behind its commands are the library `quadsim-experiments`.
//!
//! Exit codes: `run`: 0 when a run was flown to an outcome (whatever the outcome); `check`: 0 when
//! the world is certified collision-free, 1 when it is not; both: 2 for bad input (a world or
//! vehicle file that cannot be used), 1 for any other failure; `run` interrupted by Ctrl-C: 130
//! (its log and summary are written).
#![warn(missing_docs)]

mod allocations;
mod bench;
mod check;
mod compare;
mod compare_observers;
mod export;
mod hooks;
mod identify;
mod inspect;
mod interrupt;
mod output;
mod plot;
mod progress;
mod replay;
mod robustness;
#[cfg(feature = "ros2")]
mod ros2;
#[cfg(not(feature = "ros2"))]
#[path = "ros2_absent.rs"]
mod ros2;
mod run;
mod sitl;
mod sweep;
mod table3;
mod text_table;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use allocations::CountingAllocator;

/// Command-line arguments.
#[derive(Debug, Parser)]
#[command(
    name = "quadsim",
    version,
    about = "Quadrotor simulation on rapier, and flight-controller tests"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Fly a world file and print a summary.
    Run(run::RunArgs),
    /// Certify a world without flying it: sweep the funnel tube around the reference against
    /// every obstacle (exit 0 certified, 1 not, 2 bad input).
    Check(check::CheckArgs),
    /// Throughput: µs per physics step and real-time factor, bare rapier step against the closed
    /// loop without logging, with the in-memory recording and with MCAP, on both backends.
    Bench(bench::BenchArgs),
    /// Seeded Monte Carlo batches of a world in parallel (`quadsim sweep <world> --vary KEY=LO..HI`),
    /// sharded with `--shard K/N`; `quadsim sweep merge` combines shards.
    Sweep(sweep::SweepArgs),
    /// Fly one world with several controllers and compare them (the paper's Table 3).
    Compare(compare::CompareArgs),
    /// Case 3: the UIO, the sliding-mode observer and the RBF network estimating the
    /// position-level disturbance on the same flight.
    CompareObservers(compare_observers::CompareObserversArgs),
    /// A sensor world flown by several controllers at several levels of one sensor parameter
    /// (`--vary sensor.position.sigma_m=0.001,0.01,…`): the largest true tracking error and the
    /// funnel verdict per cell, as a table, JSON and a figure.
    Robustness(robustness::RobustnessArgs),
    /// List an MCAP log's channels, message counts, duration and run summary.
    Inspect(inspect::InspectArgs),
    /// Export an MCAP log's channels as CSV files (one per channel, with a header row).
    Export(export::ExportArgs),
    /// Draw the paper's figures (Figs. 3-8, SVG and PNG) from MCAP logs.
    Plot(plot::PlotArgs),
    /// A logged flight's rotor speeds flown open loop from its logged states, and the errors
    /// `H` samples ahead (the multi-step protocol of system-identification benchmarks).
    Replay(replay::ReplayArgs),
    /// A vehicle's thrust constants, inertia, centre of mass, torque per thrust and drag fitted to
    /// logged flights by least squares, written as a vehicle file with each value's uncertainty.
    Identify(identify::IdentifyArgs),
    /// Real flight firmware in the loop: `quadsim sitl ardupilot <world>` flies the world's plant
    /// for ArduPilot's SITL over its JSON backend, in lockstep.
    Sitl(sitl::SitlArgs),
    /// The world on ROS 2, quadsim the clock: `quadsim ros2 <world> --input wrench` publishes
    /// /clock, odom, imu and /tf in sim time and flies the commands of a ROS 2 node, in lockstep
    /// by default (docs/ros2.md).
    Ros2(ros2::Ros2Args),
}

/// An error and the exit code it deserves.
#[derive(Debug)]
pub struct Failure {
    /// 2 for bad input, 130 after Ctrl-C, 1 otherwise.
    pub code: u8,
    /// What went wrong, with its context chain.
    pub error: anyhow::Error,
}

impl Failure {
    pub(crate) fn bad_input(error: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 2,
            error: error.into(),
        }
    }
}

impl From<quadsim_experiments::ExperimentError> for Failure {
    fn from(error: quadsim_experiments::ExperimentError) -> Self {
        Self {
            code: if error.is_bad_input() { 2 } else { 1 },
            error: error.into(),
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(error: anyhow::Error) -> Self {
        Self { code: 1, error }
    }
}

/// The error and its causes, joined by `: `, each said once: library errors that print their
/// source (`{path}: {source}`) would otherwise repeat it.
fn render(error: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in error.chain() {
        let text = cause.to_string();
        if out.ends_with(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

/// Runs the tool with the process's arguments.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Check(args) => check::check(&args),
        Command::Inspect(args) => inspect::inspect(&args),
        Command::Compare(args) => compare::compare(&args),
        Command::Robustness(args) => robustness::robustness(&args),
        Command::Bench(args) => bench::bench(&args),
        Command::Sweep(args) => sweep::sweep(&args),
        Command::CompareObservers(args) => compare_observers::compare_observers(&args),
        Command::Export(args) => export::export(&args),
        Command::Plot(args) => plot::plot(&args),
        Command::Replay(args) => replay::replay(&args),
        Command::Identify(args) => identify::identify_command(&args),
        Command::Sitl(args) => sitl::sitl(&args),
        Command::Ros2(args) => ros2::ros2(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", render(&f.error));
            ExitCode::from(f.code)
        }
    }
}
