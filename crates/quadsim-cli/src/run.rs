//! `quadsim run`.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_core::NullSink;
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;
use serde::Serialize;

use crate::Failure;

/// `quadsim run <world>`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The world file.
    world: PathBuf,
    /// Print one JSON object instead of the human summary.
    #[arg(long)]
    json: bool,
    /// Override the world's dynamics backend.
    #[arg(long, value_parser = parse_backend)]
    backend: Option<BackendKind>,
}

fn parse_backend(s: &str) -> Result<BackendKind, String> {
    s.parse()
}

#[derive(Serialize)]
struct JsonSummary<'a> {
    world: &'a str,
    vehicle: &'a str,
    controller: String,
    backend: BackendKind,
    outcome: &'static str,
    outcome_detail: &'a quadsim_sim::Outcome,
    outcome_message: String,
    sim_time_s: f64,
    steps: u64,
    wall_time_s: f64,
    real_time_factor: f64,
    final_position_error_m: f64,
    max_position_error_m: f64,
    rms_position_error_m: f64,
    saturated_steps: u64,
    final_position_world: [f64; 3],
}

pub(crate) fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    for w in &scenario.warnings {
        eprintln!("{w}");
    }
    let mut sim = scenario.simulation().map_err(Failure::bad_input)?;
    let controller = scenario.controller().name().to_string();
    let summary = sim
        .run(&mut NullSink)
        .with_context(|| format!("running {}", scenario.path.display()))?;
    let rtf = summary.sim_time_s / summary.wall_time_s.max(1e-9);
    if args.json {
        let out = JsonSummary {
            world: &scenario.name,
            vehicle: &scenario.model.name,
            controller,
            backend: scenario.config.backend,
            outcome: summary.outcome.kind(),
            outcome_detail: &summary.outcome,
            outcome_message: summary.outcome.to_string(),
            sim_time_s: summary.sim_time_s,
            steps: summary.steps,
            wall_time_s: summary.wall_time_s,
            real_time_factor: rtf,
            final_position_error_m: summary.final_position_error_m,
            max_position_error_m: summary.max_position_error_m,
            rms_position_error_m: summary.rms_position_error_m,
            saturated_steps: summary.saturated_steps,
            final_position_world: summary.final_position_world,
        };
        println!(
            "{}",
            serde_json::to_string_pretty(&out).context("encoding the summary")?
        );
    } else {
        println!("world      {} ({})", scenario.name, scenario.path.display());
        println!(
            "vehicle    {} ({:.3} kg, {} rotors, {} actuators)",
            scenario.model.name,
            scenario.model.mass_kg(),
            scenario.model.rotors.len(),
            if scenario.model.has_limited_actuators() {
                "limited"
            } else {
                "ideal"
            }
        );
        println!(
            "controller {controller}   backend {}",
            scenario.config.backend
        );
        println!("outcome    {}", summary.outcome);
        println!(
            "flown      {:.3} s in {} steps, {:.3} s wall ({:.0}× real time)",
            summary.sim_time_s, summary.steps, summary.wall_time_s, rtf
        );
        println!(
            "position error: final {:.4} m, max {:.4} m, rms {:.4} m",
            summary.final_position_error_m,
            summary.max_position_error_m,
            summary.rms_position_error_m
        );
        if summary.saturated_steps > 0 {
            println!(
                "rotor limits: command did not fit during {} steps",
                summary.saturated_steps
            );
        }
    }
    Ok(())
}
