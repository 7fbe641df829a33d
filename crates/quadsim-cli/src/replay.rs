//! `quadsim replay <vehicle> <log.csv>`: a logged flight's rotor speeds flown open loop by
//! quadsim's physics from its logged states, and the multi-step errors per horizon.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::replay::{FlightLog, ReplayOptions, replay_multistep};
use quadsim_sim::BackendKind;

use crate::Failure;
use crate::text_table::TextTable;

/// `quadsim replay <vehicle> <log>`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The vehicle: a URDF file, or a world file (its vehicle).
    vehicle: PathBuf,
    /// The flight log: a CSV file with t, x, y, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz and
    /// the rotor speeds w1 … wN in rad/s (docs/validation.md).
    log: PathBuf,
    /// Samples predicted from each logged state.
    #[arg(long, value_name = "STEPS", default_value_t = 50)]
    horizon: usize,
    /// `rapier` or `model`.
    #[arg(long, value_name = "BACKEND", default_value = "rapier")]
    backend: BackendKind,
    /// Physics steps per second (a whole number per sample of the log).
    #[arg(long, value_name = "HZ", default_value_t = 1000.0)]
    physics_rate: f64,
    /// Pair each logged state with the rotor speeds logged this many samples before it (a log
    /// whose speed telemetry leads its state estimate).
    #[arg(long, value_name = "SAMPLES", default_value_t = 0)]
    speeds_delay: usize,
    /// Print JSON (every horizon) instead of the table.
    #[arg(long)]
    json: bool,
}

pub(crate) fn replay(args: &ReplayArgs) -> Result<(), Failure> {
    let model = quadsim_experiments::replay::load_vehicle(&args.vehicle)?;
    let log = FlightLog::read_csv(&args.log)?.with_speeds_delayed(args.speeds_delay);
    let options = ReplayOptions {
        backend: args.backend,
        physics_rate_hz: args.physics_rate,
    };
    let report = replay_multistep(&model, &log, args.horizon, options)?;
    if args.json {
        let json = serde_json::json!({
            "vehicle": model.name,
            "log": args.log.display().to_string(),
            "backend": args.backend,
            "sample_period_s": log.sample_period_s,
            "report": report,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&json).context("encoding the report")?
        );
        return Ok(());
    }
    println!(
        "{} replayed on {}: {} windows of {} samples ({:.3} s) from {}",
        model.name,
        args.backend,
        report.windows,
        args.horizon,
        args.horizon as f64 * log.sample_period_s,
        args.log.display()
    );
    let shown: Vec<usize> = [1, 10, 25, 50]
        .into_iter()
        .filter(|&h| h < args.horizon)
        .chain(std::iter::once(args.horizon))
        .collect();
    let table = TextTable {
        header: [
            "horizon",
            "position (m)",
            "velocity (m/s)",
            "orientation (rad)",
            "body rates (rad/s)",
        ]
        .map(String::from)
        .to_vec(),
        rows: shown
            .iter()
            .filter_map(|&h| report.at(h))
            .map(|e| {
                vec![
                    e.horizon.to_string(),
                    format!("{:.4}", e.position_m),
                    format!("{:.4}", e.velocity_m_s),
                    format!("{:.4}", e.orientation_rad),
                    format!("{:.4}", e.rates_rad_s),
                ]
            })
            .collect(),
        label_columns: 1,
    };
    print!("{}", table.aligned());
    Ok(())
}
