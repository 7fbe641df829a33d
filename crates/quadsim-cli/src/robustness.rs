//! `quadsim robustness <world> --vary sensor.position.sigma_m=V1,V2,… --controllers …`: a sensor
//! world flown by each controller at each level of one sensor parameter, over several seeds; per
//! cell the largest *true* tracking error after the appointed time and whether the true error
//! stayed inside the world's funnel. A table, JSON and a log–log figure.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::robustness::Robustness;
use quadsim_world::Scenario;

use crate::Failure;
use crate::text_table::TextTable;

/// `quadsim robustness <world>`.
#[derive(Debug, Args)]
pub struct RobustnessArgs {
    /// A world file with `[[sensors]]`.
    world: PathBuf,
    /// `KEY=V1,V2,…`: the sensor parameter and its levels. Keys: `sensor.position.sigma_m`
    /// (horizontal σ, m; the vertical keeps the world's ratio), `sensor.position.latency_s`,
    /// `sensor.position.rate_hz`.
    #[arg(long)]
    vary: String,
    /// Controllers, comma-separated: `funnel` (the world's funnel with the paper's dirty
    /// derivative), `funnel_robust` (the same with command-filter derivatives), `smc`,
    /// `geometric` (their defaults).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "funnel,funnel_robust,smc,geometric"
    )]
    controllers: Vec<String>,
    /// Seeds per cell (sensing and turbulence drawn anew for each): 0, 1, …
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=1000))]
    seeds: u64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Print a Markdown table.
    #[arg(long)]
    markdown: bool,
    /// Draw `robustness.svg` and `.png` into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
}

pub(crate) fn robustness(args: &RobustnessArgs) -> Result<(), Failure> {
    let scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    let (key, values) = quadsim_experiments::robustness::parse_vary(&args.vary)?;
    let out = quadsim_experiments::robustness::robustness(
        &scenario,
        key,
        &values,
        &args.controllers,
        args.seeds,
    )?;
    if let Some(dir) = &args.plots {
        draw(dir, &out)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out).context("encoding the table")?
        );
        return Ok(());
    }
    println!(
        "world {}: {} varied, {} seeds per cell; each cell: largest true |p − r| after T = {} s \
         (worst seed) and the seeds whose true error stayed inside the funnel",
        out.world, out.key, out.seeds, out.appointed_time_s
    );
    let table = table(&out);
    if args.markdown {
        print!("{}", table.markdown());
    } else {
        print!("{}", table.aligned());
    }
    Ok(())
}

/// The log-log figure: per controller, the largest error after T against the level.
fn draw(dir: &std::path::Path, out: &Robustness) -> Result<(), Failure> {
    let curves: Vec<quadsim_plot::RobustnessCurve> = out
        .controllers
        .iter()
        .map(|c| quadsim_plot::RobustnessCurve {
            name: c.clone(),
            points: out
                .cells
                .iter()
                .filter(|x| &x.controller == c)
                .filter_map(|x| {
                    let v = x.value?;
                    Some((
                        v,
                        x.max_error_after_appointed_time_m,
                        x.funnel_held == x.seeds,
                    ))
                })
                .collect(),
        })
        .collect();
    let title = format!(
        "{}: largest true |p − r| after T = {} s, worst of {} seeds (filled: funnel held for every seed)",
        out.world, out.appointed_time_s, out.seeds
    );
    let files = quadsim_plot::write_robustness_figure(
        dir,
        &title,
        out.key,
        "largest |p − r| after T (m)",
        &curves,
    )
    .with_context(|| format!("drawing into {}", dir.display()))?;
    for f in files {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}

/// One row per level (the true state first), one column per controller.
fn table(out: &Robustness) -> TextTable {
    let mut header = vec![out.key.to_string()];
    header.extend(out.controllers.iter().cloned());
    let levels: Vec<Option<f64>> = std::iter::once(None)
        .chain(out.values.iter().copied().map(Some))
        .collect();
    let rows = levels
        .iter()
        .map(|v| {
            let mut row = vec![v.map_or("truth (no sensors)".to_string(), |v| format!("{v}"))];
            for c in &out.controllers {
                let cell = out.cell(c, *v).expect("every cell is flown");
                let error = if cell.max_error_after_appointed_time_m.is_finite() {
                    format!("{:.3} m", cell.max_error_after_appointed_time_m)
                } else {
                    "lost".to_string()
                };
                row.push(format!("{error}, {}/{} held", cell.funnel_held, cell.seeds));
            }
            row
        })
        .collect();
    TextTable {
        header,
        rows,
        label_columns: 1,
    }
}
