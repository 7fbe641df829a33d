//! `quadsim bench <world>…`: the throughput report of `quadsim_experiments::bench` — µs per
//! physics step, real-time factor and allocations per step of each world's bare rapier step, its
//! closed loop's forces replayed, its closed loop unlogged, recorded and logged in each MCAP
//! compression, on both backends — printed as a table or as one JSON object. The figures'
//! profile is `fastest` (`cargo run --profile fastest -p quadsim-cli -- bench …`).

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::bench::{BenchOptions, BenchReport, bench as measure};
use quadsim_world::Scenario;

use crate::Failure;

/// `quadsim bench <world>…`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// World files.
    #[arg(required = true)]
    worlds: Vec<PathBuf>,
    /// Physics steps timed per measurement (at most the run's own).
    #[arg(long, default_value_t = 20_000)]
    steps: u64,
    /// Times each measurement is taken (interleaved); the fastest is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
    repeat: u64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Also swarms of the first world's vehicle of these sizes (`10,100,1000`): µs per
    /// vehicle-step with every collider live against the contact-free fleet.
    #[arg(long, value_delimiter = ',', value_name = "N,…")]
    swarm: Vec<usize>,
}

pub(crate) fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let worlds = args
        .worlds
        .iter()
        .map(Scenario::load)
        .collect::<Result<Vec<_>, _>>()
        .map_err(Failure::bad_input)?;
    if let Some(&n) = args.swarm.iter().find(|&&n| n == 0 || n > 100_000) {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "--swarm {n}: allowed: sizes from 1 to 100000 vehicles"
        )));
    }
    let options = BenchOptions {
        steps: args.steps,
        repeat: args.repeat,
        allocations: crate::allocations::count,
    };
    let mut report = measure(&worlds, &options).map_err(Failure::from)?;
    report.swarm = quadsim_experiments::bench::swarm_costs(
        crate::allocations::count,
        &worlds[0],
        &args.swarm,
        args.steps,
        args.repeat,
    )
    .map_err(Failure::from)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).context("encoding the report")?
        );
        return Ok(());
    }
    print_text(&report);
    print_swarm(&report);
    Ok(())
}

/// The swarm rows and the growth of the cost per vehicle-step from the smallest to the largest.
fn print_swarm(report: &BenchReport) {
    for s in &report.swarm {
        println!(
            "swarm of {}: {:.3} µs a vehicle-step with contacts on, {:.3} contact-free (the fleet): \
             {:.2}×",
            s.vehicles,
            s.contacts_on_us_per_vehicle_step,
            s.fleet_us_per_vehicle_step,
            s.contacts_on_us_per_vehicle_step / s.fleet_us_per_vehicle_step
        );
    }
    if let (Some(small), Some(large)) = (report.swarm.first(), report.swarm.last())
        && report.swarm.len() > 1
    {
        println!(
            "swarm: the cost per vehicle-step grows {:.2}× from {} to {} vehicles",
            large.contacts_on_us_per_vehicle_step / small.contacts_on_us_per_vehicle_step,
            small.vehicles,
            large.vehicles
        );
    }
}

fn print_text(report: &BenchReport) {
    println!("fastest of {} interleaved repeats", report.repeat);
    println!(
        "{:<18} {:<8} {:<50} {:>8} {:>10} {:>8} {:>12}",
        "world", "backend", "what", "steps", "µs/step", "× real", "allocs/step"
    );
    let allocations = |a: Option<f64>| a.map_or("-".to_string(), |a| format!("{a:.4}"));
    for r in &report.rows {
        println!(
            "{:<18} {:<8} {:<50} {:>8} {:>10.3} {:>8.0} {:>12}",
            r.world,
            r.backend,
            r.what,
            r.steps,
            r.us_per_step,
            r.real_time_factor,
            allocations(r.allocations_per_step)
        );
    }
    for r in &report.ratios {
        println!(
            "{}: closed loop on rapier = {:.2}× the bare step, {:.2}× the replay; rapier charges \
             {:.3} µs a step for a body whose forces are set; allocations per step: rapier's own \
             {}, quadsim's {} on rapier and {} on the model backend",
            r.world,
            r.closed_loop_over_bare_step,
            r.closed_loop_over_replay,
            r.modified_body_cost_us,
            allocations(r.rapier_allocations_per_step),
            allocations(r.quadsim_allocations_per_step_rapier),
            allocations(r.quadsim_allocations_per_step_model),
        );
        for m in &r.mcap {
            println!(
                "{}: the MCAP log (control rate, {}) on {}: {:.2}× the closed loop (+{:.3} µs a \
                 step), {:.0} bytes of file per second of flight",
                r.world,
                m.compression,
                m.backend,
                m.over_closed_loop,
                m.added_us_per_step,
                m.file_bytes_per_flight_s,
            );
        }
        println!(
            "{}: {:.0} bytes of messages per step (uncompressed)",
            r.world, r.mcap_payload_bytes_per_step
        );
        if let (Some(rapier), Some(model)) = (
            r.ray_sensors_over_blind_rapier,
            r.ray_sensors_over_blind_model,
        ) {
            let each = |what: &str, us: Option<f64>| {
                us.map_or(String::new(), |us| format!("; one {what}: {us:.1} µs"))
            };
            println!(
                "{}: its cameras and lidars cost {rapier:.2}× the closed loop without them on \
                 rapier, {model:.2}× on the model backend{}{}",
                r.world,
                each("depth image", r.depth_image_us),
                each("lidar scan", r.lidar_scan_us),
            );
        }
        if let (Some(model), Some(rapier)) =
            (r.sensing_over_truth_model, r.sensing_over_truth_rapier)
        {
            println!(
                "{}: the sensors and the EKF cost {model:.2}× the closed loop on the true state on \
                 the model backend, {rapier:.2}× on rapier",
                r.world
            );
        }
    }
}
