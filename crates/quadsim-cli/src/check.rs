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
