//! `quadsim replay <vehicle> <log.csv>`: a logged flight's rotor speeds flown open loop by
//! quadsim's physics from its logged states, and the multi-step errors per horizon.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::replay::{FlightLog, ReplayOptions, replay_multistep, replay_window};
use quadsim_plot::{ReplayWindow, write_replay_figure};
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
    /// Draw a few windows, predicted against logged, into this folder (`replay_windows.svg`
    /// and `.png`).
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// The windows' start times, s, comma-separated (with `--plots`; by default three, at a
    /// quarter, half and three quarters of the log).
    #[arg(long, value_name = "T,T,...", value_delimiter = ',')]
    windows: Vec<f64>,
}

/// The sample each of `times_s` starts at (three through the log when none is given); a time
/// outside the log is refused with the log's span.
fn window_starts(times_s: &[f64], log: &FlightLog, horizon: usize) -> Result<Vec<usize>, Failure> {
    let last = log.states.len().saturating_sub(horizon + 1);
    if times_s.is_empty() {
        return Ok([1, 2, 3].iter().map(|q| q * last / 4).collect());
    }
    let span_s = last as f64 * log.sample_period_s;
    times_s
        .iter()
        .map(|&t| {
            if t.is_finite() && (0.0..=span_s).contains(&t) {
                Ok((t / log.sample_period_s).round() as usize)
            } else {
                Err(Failure::bad_input(anyhow::anyhow!(
                    "--windows {t}: allowed: a start time in [0, {span_s:.3}] s (the log with \
                     {horizon} samples after it)"
                )))
            }
        })
        .collect()
}

/// `--plots`: the chosen windows replayed and drawn.
fn draw_windows(
    args: &ReplayArgs,
    dir: &std::path::Path,
    model: &quadsim_model::VehicleModel,
    log: &FlightLog,
    options: ReplayOptions,
) -> Result<(), Failure> {
    let mut windows = Vec::new();
    for start in window_starts(&args.windows, log, args.horizon)? {
        let (measured, predicted) = replay_window(model, log, start, args.horizon, options)?;
        windows.push(ReplayWindow {
            start_s: start as f64 * log.sample_period_s,
            sample_period_s: log.sample_period_s,
            measured,
            predicted,
        });
    }
    let title = format!(
        "{} replayed on {}: {} (logged solid, quadsim dashed)",
        model.name,
        args.backend,
        args.log.display()
    );
    let written = write_replay_figure(dir, &title, &windows)
        .with_context(|| format!("drawing the replay figure into {}", dir.display()))?;
    for path in written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

pub(crate) fn replay(args: &ReplayArgs) -> Result<(), Failure> {
    let model = quadsim_experiments::replay::load_vehicle(&args.vehicle)?;
    let log = FlightLog::read_csv(&args.log)?.with_speeds_delayed(args.speeds_delay);
    let options = ReplayOptions {
        backend: args.backend,
        physics_rate_hz: args.physics_rate,
    };
    let report = replay_multistep(&model, &log, args.horizon, options)?;
    if let Some(dir) = &args.plots {
        draw_windows(args, dir, &model, &log, options)?;
    }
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
