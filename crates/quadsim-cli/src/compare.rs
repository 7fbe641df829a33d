//! `quadsim compare <world> --controllers funnel,smc,geometric`: the same world (same start, same
//! disturbances, same backend) flown by each controller, with the paper's Table 3 beside.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::compare::{ComparedFlight, Comparison};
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
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut add = |metric: &str,
                   axis: &str,
                   value: &dyn Fn(&ComparedFlight) -> f64,
                   paper: Option<(f64, f64)>,
                   digits: usize| {
        let mut row = vec![metric.to_string(), axis.to_string()];
        row.extend(
            out.controllers
                .iter()
                .map(|e| format!("{:.digits$}", value(e))),
        );
        if out.paper_world {
            let (a, b) = paper.map_or(("—".into(), "—".into()), |(a, b)| {
                (format!("{a}"), format!("{b}"))
            });
            row.extend([a, b]);
        }
        rows.push(row);
    };
    for (i, axis) in ["e_x", "e_y", "e_z"].into_iter().enumerate() {
        let paper = (
            table3::PROPOSED_CONVERGENCE_TIME_S[i],
            table3::CSMC_CONVERGENCE_TIME_S[i],
        );
        add(
            "convergence time (s)",
            axis,
            &|e| e.convergence_time_s[i],
            Some(paper),
            3,
        );
    }
    for (i, axis) in ["e_x", "e_y", "e_z"].into_iter().enumerate() {
        let paper = (
            table3::PROPOSED_TRACKING_STD_M[i],
            table3::CSMC_TRACKING_STD_M[i],
        );
        add(
            "tracking std (m)",
            axis,
            &|e| e.tracking_std_m[i],
            Some(paper),
            4,
        );
    }
    for (i, axis) in ["e_x", "e_y", "e_z"].into_iter().enumerate() {
        let metric = "tracking std w/o [8.9, 12] s (m)";
        add(metric, axis, &|e| e.tracking_std_no_transient_m[i], None, 4);
    }
    let q = |i: usize| {
        (
            table3::PROPOSED_CONTROL_EFFORT[i],
            table3::CSMC_CONTROL_EFFORT[i],
        )
    };
    add("∫|u| dt", "Q_phi", &|e| e.q_phi, Some(q(0)), 2);
    add("∫|u| dt", "Q_theta", &|e| e.q_theta, Some(q(1)), 2);
    add("∫|u| dt", "Q_psi", &|e| e.q_psi, Some(q(2)), 2);
    add("∫|u_T − mg| dt", "Q_T", &|e| e.q_thrust, None, 2);
    let violations = |e: &ComparedFlight| e.funnel_violations as f64;
    add("funnel violations (steps)", "", &violations, None, 0);
    TextTable {
        header,
        rows,
        label_columns: 2,
    }
}
