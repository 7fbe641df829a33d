//! `quadsim robustness <world> --vary sensor.position.sigma_m=V1,V2,… --controllers …`: a sensor
//! world flown by each controller at each level of one sensor parameter, over several seeds; per
//! cell the largest *true* tracking error after the appointed time and whether the true error
//! stayed inside the world's funnel. A table, JSON and a log–log figure.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use clap::Args;
use quadsim_control::{DerivativeKind, FunnelBoundary, FunnelParams};
use quadsim_sim::{Sensing, StepStatus};
use quadsim_world::{ControllerConfig, Scenario};
use rayon::prelude::*;
use serde::Serialize;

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

/// The sensor parameter varied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
enum PositionKey {
    Sigma,
    Latency,
    Rate,
}

impl PositionKey {
    const ALL: [(&'static str, PositionKey); 3] = [
        ("sensor.position.sigma_m", PositionKey::Sigma),
        ("sensor.position.latency_s", PositionKey::Latency),
        ("sensor.position.rate_hz", PositionKey::Rate),
    ];

    fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, k)| *k == self)
            .expect("listed")
            .0
    }

    /// `sensing` with this parameter at `value`.
    fn apply(self, sensing: &mut Sensing, value: f64) -> Result<(), String> {
        let Some(p) = sensing.sensors.position.as_mut() else {
            return Err("the world has no position sensor".into());
        };
        match self {
            PositionKey::Sigma => {
                let ratio = p.sigma_vertical_m / p.sigma_horizontal_m.max(f64::MIN_POSITIVE);
                p.sigma_horizontal_m = value;
                p.sigma_vertical_m = value * ratio;
            }
            PositionKey::Latency => p.latency_s = value,
            PositionKey::Rate => p.rate_hz = value,
        }
        sensing.validate().map_err(|e| e.to_string())
    }
}

fn parse_vary(text: &str) -> Result<(PositionKey, Vec<f64>), String> {
    let (key, values) = text
        .split_once('=')
        .ok_or_else(|| format!("--vary {text:?}: expected KEY=V1,V2,…"))?;
    let key = PositionKey::ALL
        .iter()
        .find(|(name, _)| *name == key)
        .map(|(_, k)| *k)
        .ok_or_else(|| {
            format!(
                "--vary: unknown key `{key}`; allowed: {}",
                PositionKey::ALL.map(|(n, _)| n).join(", ")
            )
        })?;
    let values = values
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| format!("--vary: {v:?} is not a finite number ≥ 0"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if values.is_empty() {
        return Err("--vary: no values".into());
    }
    Ok((key, values))
}

/// One cell: a controller at a level, over the seeds.
#[derive(Debug, Clone, Serialize)]
struct Cell {
    controller: String,
    /// The level (`None`: the row flown on the true state, sensors and EKF off).
    value: Option<f64>,
    seeds: u64,
    /// Seeds whose run completed.
    completed: u64,
    /// Seeds whose true error stayed inside the funnel for the whole run (and completed).
    funnel_held: u64,
    /// Worst over the seeds of the largest `|p − r|` after the appointed time, m (∞ for a run
    /// that ended before it).
    max_error_after_appointed_time_m: f64,
    /// Mean over the seeds of the RMS `|p − r|` over the run, m.
    mean_rms_error_m: f64,
}

#[derive(Serialize)]
struct Output {
    world: String,
    key: &'static str,
    values: Vec<f64>,
    seeds: u64,
    appointed_time_s: f64,
    controllers: Vec<String>,
    cells: Vec<Cell>,
}

/// What one seed's flight gave: completed, steps outside the funnel, largest error after T, RMS.
type Flown = (bool, u64, f64, f64);

fn controller_config(name: &str, funnel: &FunnelParams) -> Result<ControllerConfig, String> {
    Ok(match name {
        "funnel" => ControllerConfig::Funnel(FunnelParams {
            derivative: DerivativeKind::Dirty,
            ..*funnel
        }),
        "funnel_robust" => ControllerConfig::Funnel(FunnelParams {
            derivative: DerivativeKind::CommandFilter,
            ..*funnel
        }),
        "smc" => ControllerConfig::Smc(Default::default()),
        "geometric" => ControllerConfig::Geometric(Default::default()),
        other => {
            return Err(format!(
                "--controllers: unknown controller `{other}`; allowed: funnel, funnel_robust, smc, geometric"
            ));
        }
    })
}

fn fly(
    s: &Scenario,
    sensing: Option<Sensing>,
    seed: u64,
    funnels: &[FunnelBoundary; 3],
    t_app: f64,
) -> Result<Flown, Failure> {
    let sensing = sensing.map(|mut sensing| {
        sensing.sensors.seed = seed;
        sensing.ekf.seed = seed;
        sensing
    });
    let turbulence = s.config().turbulence.map(|mut t| {
        t.seed = seed;
        t
    });
    let mut sim = s
        .located(s.builder().sensing(sensing).turbulence(turbulence).build())
        .map_err(Failure::bad_input)?;
    let (mut outside, mut worst, mut sum_sq, mut n) = (0u64, 0.0_f64, 0.0, 0u64);
    loop {
        let status = sim.step();
        let t = sim.time_s();
        let e = sim.state().position_world - sim.reference().position_world;
        if FunnelParams::outside(funnels, &e, t) {
            outside += 1;
        }
        if t >= t_app {
            worst = worst.max(e.norm());
        }
        sum_sq += e.norm_squared();
        n += 1;
        if status != StepStatus::Running {
            let completed = sim.outcome().is_some_and(|o| o.is_completed());
            if !completed || t < t_app {
                worst = f64::INFINITY;
            }
            return Ok((completed, outside, worst, (sum_sq / n as f64).sqrt()));
        }
    }
}

pub(crate) fn robustness(args: &RobustnessArgs) -> Result<(), Failure> {
    let scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    let (key, values) = parse_vary(&args.vary).map_err(|e| Failure::bad_input(anyhow!(e)))?;
    let Some(base_sensing) = scenario.config().sensing else {
        return Err(Failure::bad_input(anyhow!(
            "{}: robustness varies a sensor: the world needs [[sensors]]",
            args.world.display()
        )));
    };
    let funnel = match scenario.controller_config() {
        ControllerConfig::Funnel(p) => *p,
        _ => FunnelParams::default(),
    };
    let funnels = funnel.boundaries().expect("validated with the world");
    let t_app = funnel.appointed_time_s.iter().copied().fold(0.0, f64::max);
    let mut jobs = Vec::new();
    for name in &args.controllers {
        let config =
            controller_config(name, &funnel).map_err(|e| Failure::bad_input(anyhow!(e)))?;
        let s = scenario
            .with_controller(config)
            .map_err(Failure::bad_input)?;
        for seed in 0..args.seeds {
            jobs.push((name.clone(), s.clone(), None, None, seed));
        }
        for &value in &values {
            let mut sensing = base_sensing;
            key.apply(&mut sensing, value)
                .map_err(|e| Failure::bad_input(anyhow!("--vary {}={value}: {e}", key.name())))?;
            for seed in 0..args.seeds {
                jobs.push((name.clone(), s.clone(), Some(value), Some(sensing), seed));
            }
        }
    }
    let flown: Vec<Result<Flown, Failure>> = jobs
        .par_iter()
        .map(|(_, s, _, sensing, seed)| fly(s, *sensing, *seed, &funnels, t_app))
        .collect();
    let mut cells: Vec<Cell> = Vec::new();
    for ((name, _, value, _, _), result) in jobs.iter().zip(flown) {
        let (completed, outside, worst, rms) = result?;
        let cell = match cells
            .iter_mut()
            .find(|c| c.controller == *name && c.value == *value)
        {
            Some(c) => c,
            None => {
                cells.push(Cell {
                    controller: name.clone(),
                    value: *value,
                    seeds: 0,
                    completed: 0,
                    funnel_held: 0,
                    max_error_after_appointed_time_m: 0.0,
                    mean_rms_error_m: 0.0,
                });
                cells.last_mut().expect("pushed")
            }
        };
        cell.seeds += 1;
        cell.completed += u64::from(completed);
        cell.funnel_held += u64::from(completed && outside == 0);
        cell.max_error_after_appointed_time_m = cell.max_error_after_appointed_time_m.max(worst);
        cell.mean_rms_error_m += rms / args.seeds as f64;
    }
    let out = Output {
        world: scenario.name().to_string(),
        key: key.name(),
        values,
        seeds: args.seeds,
        appointed_time_s: t_app,
        controllers: args.controllers.clone(),
        cells,
    };
    if let Some(dir) = &args.plots {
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
        let files = quadsim_plot::write_robustness_figure(
            dir,
            &format!("{}: largest true |p − r| after T = {t_app} s, worst of {} seeds (filled: funnel held for every seed)", out.world, out.seeds),
            key.name(),
            "largest |p − r| after T (m)",
            &curves,
        )
        .with_context(|| format!("drawing into {}", dir.display()))?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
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
                let cell = out
                    .cells
                    .iter()
                    .find(|x| &x.controller == c && x.value == *v)
                    .expect("every cell is flown");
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
    let table = TextTable {
        header,
        rows,
        label_columns: 1,
    };
    if args.markdown {
        print!("{}", table.markdown());
    } else {
        print!("{}", table.aligned());
    }
    Ok(())
}
