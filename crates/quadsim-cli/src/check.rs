//! `quadsim check`: the clearance certificate of a world, without flying it.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use clap::Args;
use quadsim_experiments::{tube_description, verdict};
use quadsim_world::Scenario;

use crate::Failure;

/// `quadsim check <world>`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The world file.
    world: PathBuf,
    /// Sampling step of the sweep, s.
    #[arg(long, default_value_t = 0.01)]
    step: f64,
    /// How many of the closest obstacles to list.
    #[arg(long, default_value_t = 10)]
    top: usize,
    /// Print the report as JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub(crate) fn check(args: &CheckArgs) -> Result<(), Failure> {
    if std::fs::read_to_string(&args.world).is_ok_and(|t| quadsim_world::SwarmWorld::is_swarm(&t)) {
        return check_swarm(args);
    }
    let scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    let report = scenario.clearance(args.step).map_err(Failure::bad_input)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "world": scenario.name(),
                "certified": report.certified(),
                "report": report,
            }))
            .context("encoding the report")?
        );
    } else {
        println!(
            "world      {} ({})",
            scenario.name(),
            scenario.path().display()
        );
        println!("tube       {}", tube_description(&scenario, &report));
        println!("obstacles  {}", report.obstacles.len());
        println!("{}", verdict(&report));
        let mut rows: Vec<_> = report.obstacles.iter().collect();
        rows.sort_by(|a, b| a.min_clearance_m.total_cmp(&b.min_clearance_m));
        if !rows.is_empty() {
            println!();
            println!(
                "{:<28} {:>14} {:>10}",
                "obstacle", "clearance (m)", "at t (s)"
            );
            for row in rows.iter().take(args.top) {
                println!(
                    "{:<28} {:>14.3} {:>10.2}",
                    row.obstacle, row.min_clearance_m, row.time_s
                );
            }
            if rows.len() > args.top {
                println!("… and {} more", rows.len() - args.top);
            }
        }
    }
    if report.certified() {
        Ok(())
    } else {
        let c = report.first_contact.as_ref().expect("not certified");
        Err(Failure {
            code: 1,
            error: anyhow!(
                "{}: not certified: the tube touches obstacle `{}` at t = {:.2} s",
                scenario.path().display(),
                c.obstacle,
                c.time_s
            ),
        })
    }
}

/// `quadsim check` of a swarm world: each vehicle's tube against the obstacles, then every pair
/// of vehicles against each other (the separation certificate).
fn check_swarm(args: &CheckArgs) -> Result<(), Failure> {
    let world = quadsim_world::SwarmWorld::load(&args.world).map_err(Failure::bad_input)?;
    let mut tubes = Vec::new();
    for (name, scenario) in world.vehicles() {
        tubes.push((
            name,
            scenario.clearance(args.step).map_err(Failure::bad_input)?,
        ));
    }
    let pairs = world.separation(args.step).map_err(Failure::bad_input)?;
    let certified = pairs.certified() && tubes.iter().all(|(_, t)| t.certified());
    if args.json {
        let vehicles: Vec<_> = tubes
            .iter()
            .map(|(name, t)| serde_json::json!({ "name": name, "certified": t.certified(), "report": t }))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "world": world.name(),
                "certified": certified,
                "vehicles": vehicles,
                "separation": { "certified": pairs.certified(), "report": pairs },
            }))
            .context("encoding the report")?
        );
    } else {
        println!("world      {} ({})", world.name(), world.path().display());
        println!(
            "tubes      each vehicle's reference ± its funnel B_i(t) per axis (the reference alone \
             without a funnel), grown by its bounding radius, sampled every {} s",
            args.step
        );
        for (name, t) in &tubes {
            println!("{name:<10} {}", verdict(t));
        }
        println!("pairs      {}", separation_verdict(&pairs));
        let mut rows: Vec<_> = pairs.pairs.iter().collect();
        rows.sort_by(|a, b| a.min_margin_m.total_cmp(&b.min_margin_m));
        if !rows.is_empty() {
            println!();
            println!("{:<28} {:>12} {:>10}", "pair", "margin (m)", "at t (s)");
            for row in rows.iter().take(args.top) {
                let pair = format!("{} and {}", row.vehicles[0], row.vehicles[1]);
                println!("{pair:<28} {:>12.3} {:>10.2}", row.min_margin_m, row.time_s);
            }
            if rows.len() > args.top {
                println!("… and {} more", rows.len() - args.top);
            }
        }
    }
    if certified {
        return Ok(());
    }
    let why = match (
        &pairs.first_violation,
        tubes.iter().find(|(_, t)| !t.certified()),
    ) {
        (Some(v), _) => format!(
            "vehicles {} and {} may touch at t = {:.2} s (margin {:.3} m)",
            v.vehicles[0], v.vehicles[1], v.time_s, v.min_margin_m
        ),
        (None, Some((name, t))) => {
            let c = t.first_contact.as_ref().expect("not certified");
            format!(
                "vehicle {name}'s tube touches obstacle `{}` at t = {:.2} s",
                c.obstacle, c.time_s
            )
        }
        (None, None) => unreachable!("not certified"),
    };
    Err(Failure {
        code: 1,
        error: anyhow!("{}: not certified: {why}", world.path().display()),
    })
}

/// One line about a separation certificate.
fn separation_verdict(report: &quadsim_sim::SeparationReport) -> String {
    match (&report.first_violation, report.tightest()) {
        (Some(v), _) => format!(
            "NOT certified: vehicles {} and {} may touch at t = {:.2} s (margin {:.3} m; the \
             certificate is sufficient, not necessary)",
            v.vehicles[0], v.vehicles[1], v.time_s, v.min_margin_m
        ),
        (None, Some(t)) => format!(
            "certified: no two vehicles can touch; smallest margin {:.3} m between {} and {} at t \
             = {:.2} s",
            t.min_margin_m, t.vehicles[0], t.vehicles[1], t.time_s
        ),
        (None, None) => "certified: one vehicle, no pair".into(),
    }
}
