//! The command line of `quadsim run`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use quadsim_mcap::{LogCompression, McapOptions};
use quadsim_sim::BackendKind;

use crate::Failure;

/// MCAP chunk compression, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompressionArg {
    /// No compression.
    None,
    /// LZ4 (the default: the cheapest compressed log, docs/performance.md).
    Lz4,
    /// Zstandard, level 1 (files about 14 % smaller than LZ4's, its work about 18 % more).
    Zstd,
}

/// `quadsim run <world>`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The world file.
    pub(super) world: PathBuf,
    /// Print one JSON object instead of the human summary.
    #[arg(long)]
    pub(super) json: bool,
    /// Override the world's dynamics backend.
    #[arg(long, value_parser = parse_backend)]
    pub(super) backend: Option<BackendKind>,
    /// Write the run's files (run.mcap, summary.json, plots) into DIR instead of
    /// runs/<world>-<UTC time>/.
    #[arg(long, value_name = "DIR")]
    pub(super) out: Option<PathBuf>,
    /// Write no files at all.
    #[arg(long)]
    pub(super) no_log: bool,
    /// Write the paper's figures into DIR (default: the run's folder).
    #[arg(long, value_name = "DIR")]
    pub(super) plots: Option<PathBuf>,
    /// Draw no figures.
    #[arg(long)]
    pub(super) no_plots: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub(super) quiet: bool,
    /// Rate of the MCAP data channels, Hz (default: the control rate).
    #[arg(long, value_name = "HZ")]
    data_rate: Option<f64>,
    /// Rate of the MCAP scene channel, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 30.0)]
    scene_rate: f64,
    /// Rate of the MCAP controller-telemetry channel, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 30.0)]
    telemetry_rate: f64,
    /// MCAP chunk compression.
    #[arg(long, value_enum, default_value_t = CompressionArg::Lz4)]
    compression: CompressionArg,
    /// Zstandard's own worker threads, besides the log's writer thread (0: none).
    #[arg(long, value_name = "N", default_value_t = 0)]
    log_threads: u32,
    /// Write the log on the simulating thread (by default a thread of its own writes, indexes
    /// and compresses it on a machine with more than one core).
    #[arg(long)]
    log_inline: bool,
    /// Also record the run as a ROS 2 bag, the topics `quadsim ros2` publishes (rosbag2's MCAP
    /// storage, CDR): the folder `bag/` of the run's folder (docs/ros2.md).
    #[arg(long)]
    pub(super) bag: bool,
    /// The bag's state topics (/clock, odom, pose, imu, /tf, rotor_speeds) per second of sim
    /// time.
    #[arg(long, value_name = "HZ", default_value_t = 100.0, requires = "bag")]
    pub(super) bag_rate: f64,
    /// Serve the run live to the Foxglove app (Foxglove WebSocket on 127.0.0.1) while it flies.
    #[arg(long)]
    pub(super) live: bool,
    /// The live view's port (0: any free port; the one taken is printed).
    #[arg(long, value_name = "PORT", default_value_t = 8765, requires = "live")]
    pub(super) port: u16,
    /// The live run's pace: this many times real time, or `max`.
    #[arg(long, value_name = "X|max", default_value = "1", requires = "live")]
    pub(super) speed: super::live::Speed,
}

impl RunArgs {
    pub(super) fn mcap_options(&self) -> Result<McapOptions, Failure> {
        if let Some(r) = self.data_rate
            && !(r.is_finite() && r > 0.0)
        {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "--data-rate {r}: allowed: a finite number > 0 (Hz)"
            )));
        }
        for (flag, rate) in [
            ("--scene-rate", self.scene_rate),
            ("--telemetry-rate", self.telemetry_rate),
        ] {
            if !(rate.is_finite() && rate > 0.0) {
                return Err(Failure::bad_input(anyhow::anyhow!(
                    "{flag} {rate}: allowed: a finite number > 0 (Hz)"
                )));
            }
        }
        Ok(McapOptions {
            data_rate_hz: self.data_rate,
            scene_rate_hz: self.scene_rate,
            telemetry_rate_hz: self.telemetry_rate,
            compression: match self.compression {
                CompressionArg::None => LogCompression::None,
                CompressionArg::Lz4 => LogCompression::Lz4,
                CompressionArg::Zstd => LogCompression::Zstd,
            },
            writer_thread: !self.log_inline && McapOptions::default().writer_thread,
            compression_threads: self.log_threads,
        })
    }
}

fn parse_backend(s: &str) -> Result<BackendKind, String> {
    s.parse()
}
