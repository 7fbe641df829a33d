//! `quadsim compare <world> --controllers funnel,smc,geometric`: the same world (same start, same
//! disturbances, same backend) flown by each controller, with the paper's Table 3 beside.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::compare::Comparison;
use quadsim_metrics::table3;
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;

use crate::Failure;
use crate::text_table::TextTable;

/// `quadsim compare <world>`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The world file.
    world: PathBuf,
    /// Controllers, comma-separated: `funnel`, `smc`, `geometric` (the world's own controller
    /// keeps the world's parameters; the others their defaults).
    #[arg(long, value_delimiter = ',', default_value = "funnel,smc,geometric")]
    controllers: Vec<String>,
    /// Override the world's dynamics backend.
    #[arg(long, value_parser = |s: &str| s.parse::<BackendKind>())]
    backend: Option<BackendKind>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Print a Markdown table.
    #[arg(long)]
    markdown: bool,
    /// Draw Figs. 9 (tracking and estimation errors) and 10 (control inputs) of the comparison
    /// into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
}

pub(crate) fn compare(args: &CompareArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    let out = quadsim_experiments::compare::compare(&scenario, &args.controllers)?;
    if let Some(dir) = &args.plots {
        let series: Vec<_> = out
            .controllers
            .iter()
            .map(|e| quadsim_plot::FlightSeries::from_recording(&e.controller, &e.recording, &[]))
            .collect();
        let files = quadsim_plot::write_comparison_figures(dir, &series)
            .with_context(|| format!("drawing the figures into {}", dir.display()))?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out).context("encoding the comparison")?
        );
        return Ok(());
    }
    print_table(&out, args.markdown);
    Ok(())
}

fn print_table(out: &Comparison, markdown: bool) {
    println!(
        "world {}   backend {}   (definitions: docs/reproducing-the-paper.md)",
        out.world, out.backend
    );
    for e in &out.controllers {
        println!("{:<10} {}", e.controller, e.outcome);
    }
    println!();
    let table = metrics_table(out);
    if markdown {
        print!("{}", table.markdown());
    } else {
        print!("{}", table.aligned());
    }
}

/// One row per metric and axis, one column per controller, and the paper's two columns on a
/// paper world.
fn metrics_table(out: &Comparison) -> TextTable {
    let mut header = vec!["metric".to_string(), "axis".to_string()];
    header.extend(out.controllers.iter().map(|e| e.controller.clone()));
    if out.paper_world {
        header.push("paper: proposed".into());
        header.push("paper: CSMC [43]".into());
    }
    let rows = table3::ROWS
        .iter()
        .map(|r| {
            let digits = r.digits;
            let mut row = vec![r.metric.to_string(), r.axis.to_string()];
            row.extend(
                out.controllers
                    .iter()
                    .map(|e| format!("{:.digits$}", (r.value)(&e.metrics))),
            );
            if out.paper_world {
                let [a, b] = r.paper.map_or(["—".to_string(), "—".to_string()], |p| {
                    p.map(|v| v.to_string())
                });
                row.extend([a, b]);
            }
            row
        })
        .collect();
    TextTable {
        header,
        rows,
        label_columns: 2,
    }
}
