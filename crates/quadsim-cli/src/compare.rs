//! `quadsim compare <world> --controllers funnel,smc,geometric`: the same world (same start, same
//! disturbances, same backend) flown by each controller, with the paper's Table 3 beside.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_control::{FunnelParams, GeometricGains, SmcParams};
use quadsim_log::Recording;
use quadsim_metrics::table3;
use quadsim_sim::BackendKind;
use quadsim_world::{ControllerConfig, Scenario};
use serde::Serialize;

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

#[derive(Serialize)]
struct Entry {
    controller: String,
    outcome: String,
    convergence_time_s: [f64; 3],
    tracking_std_m: [f64; 3],
    tracking_std_no_transient_m: [f64; 3],
    q_phi: f64,
    q_theta: f64,
    q_psi: f64,
    q_thrust: f64,
    funnel_violations: u64,
    wall_time_s: f64,
}

#[derive(Serialize)]
struct Output<'a> {
    world: &'a str,
    backend: BackendKind,
    paper_world: bool,
    controllers: Vec<Entry>,
}

fn config_for(name: &str, scenario: &Scenario) -> Result<ControllerConfig, Failure> {
    let own = scenario.controller_config();
    Ok(match (name, own) {
        ("funnel", ControllerConfig::Funnel(_))
        | ("smc", ControllerConfig::Smc(_))
        | ("geometric", ControllerConfig::Geometric(_)) => own.clone(),
        ("funnel", _) => ControllerConfig::Funnel(FunnelParams::default()),
        ("smc", _) => ControllerConfig::Smc(SmcParams::default()),
        ("geometric", _) => ControllerConfig::Geometric(GeometricGains::default()),
        (other, _) => {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "--controllers: unknown controller `{other}`; allowed: funnel, smc, geometric"
            )));
        }
    })
}

pub(crate) fn compare(args: &CompareArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    let mut entries = Vec::new();
    let mut series = Vec::new();
    for name in &args.controllers {
        let s = scenario
            .with_controller(config_for(name, &scenario)?)
            .map_err(Failure::bad_input)?;
        let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
        let summary = s
            .simulation()
            .map_err(Failure::bad_input)?
            .run(&mut rec)
            .with_context(|| format!("flying {} with {name}", s.path().display()))?;
        let m = crate::run::paper_metrics(&s, &rec);
        if args.plots.is_some() {
            series.push(quadsim_plot::FlightSeries::from_recording(name, &rec, &[]));
        }
        entries.push(Entry {
            controller: name.clone(),
            outcome: summary.outcome.to_string(),
            convergence_time_s: m.convergence_time_s,
            tracking_std_m: m.tracking_std_m,
            tracking_std_no_transient_m: m.tracking_std_no_transient_m,
            q_phi: m.control_effort.q_phi,
            q_theta: m.control_effort.q_theta,
            q_psi: m.control_effort.q_psi,
            q_thrust: m.control_effort.q_thrust,
            funnel_violations: m.funnel_violations.count,
            wall_time_s: summary.wall_time_s,
        });
    }
    if let Some(dir) = &args.plots {
        let files = quadsim_plot::write_comparison_figures(dir, &series)
            .with_context(|| format!("drawing the figures into {}", dir.display()))?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
    }
    let out = Output {
        world: scenario.name(),
        backend: scenario.config().backend,
        paper_world: scenario.is_paper_world(),
        controllers: entries,
    };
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

fn print_table(out: &Output<'_>, markdown: bool) {
    println!(
        "world {}   backend {}   (definitions: `quadsim run --help` and the README)",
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
fn metrics_table(out: &Output<'_>) -> TextTable {
    let mut header = vec!["metric".to_string(), "axis".to_string()];
    header.extend(out.controllers.iter().map(|e| e.controller.clone()));
    if out.paper_world {
        header.push("paper: proposed".into());
        header.push("paper: CSMC [43]".into());
    }
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut add = |metric: &str,
                   axis: &str,
                   value: &dyn Fn(&Entry) -> f64,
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
    let violations = |e: &Entry| e.funnel_violations as f64;
    add("funnel violations (steps)", "", &violations, None, 0);
    TextTable {
        header,
        rows,
        label_columns: 2,
    }
}
