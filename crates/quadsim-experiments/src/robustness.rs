//! [`robustness`]: a sensor world flown by each controller at each level of one sensor
//! parameter, over several seeds; per cell the largest *true* tracking error after the appointed
//! time and whether the true error stayed inside the world's funnel.

use quadsim_control::{DerivativeKind, FunnelBoundary, FunnelParams};
use quadsim_sim::{StepStatus, stack::Sensing};
use quadsim_world::{ControllerConfig, Scenario};
use rayon::prelude::*;
use serde::Serialize;

use crate::ExperimentError;

/// The controllers [`robustness`] knows.
pub const CONTROLLERS: [&str; 4] = ["funnel", "funnel_robust", "smc", "geometric"];

/// The sensor parameter varied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum PositionKey {
    /// `sensor.position.sigma_m`: the horizontal σ, m (the vertical keeps the world's ratio).
    Sigma,
    /// `sensor.position.latency_s`.
    Latency,
    /// `sensor.position.rate_hz`.
    Rate,
}

impl PositionKey {
    const ALL: [(&'static str, PositionKey); 3] = [
        ("sensor.position.sigma_m", PositionKey::Sigma),
        ("sensor.position.latency_s", PositionKey::Latency),
        ("sensor.position.rate_hz", PositionKey::Rate),
    ];

    /// The key's name, as `--vary` takes it.
    pub fn name(self) -> &'static str {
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

/// `KEY=V1,V2,…` (as `--vary` takes it) into the key and its levels.
///
/// # Errors
/// [`ExperimentError::Argument`] for an unknown key or a level that is not a finite number ≥ 0.
pub fn parse_vary(text: &str) -> Result<(PositionKey, Vec<f64>), ExperimentError> {
    let bad = |m: String| ExperimentError::argument("--vary", m);
    let (key, values) = text
        .split_once('=')
        .ok_or_else(|| bad(format!("--vary {text:?}: expected KEY=V1,V2,…")))?;
    let key = PositionKey::ALL
        .iter()
        .find(|(name, _)| *name == key)
        .map(|(_, k)| *k)
        .ok_or_else(|| {
            bad(format!(
                "--vary: unknown key `{key}`; allowed: {}",
                PositionKey::ALL.map(|(n, _)| n).join(", ")
            ))
        })?;
    let values = values
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| bad(format!("--vary: {v:?} is not a finite number ≥ 0")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if values.is_empty() {
        return Err(bad("--vary: no values".into()));
    }
    Ok((key, values))
}

/// One cell: a controller at a level, over the seeds.
#[derive(Debug, Clone, Serialize)]
#[non_exhaustive]
pub struct Cell {
    /// The controller.
    pub controller: String,
    /// The level (`None`: the row flown on the true state, sensors and EKF off).
    pub value: Option<f64>,
    /// Seeds flown.
    pub seeds: u64,
    /// Seeds whose run completed.
    pub completed: u64,
    /// Seeds whose true error stayed inside the funnel for the whole run (and completed).
    pub funnel_held: u64,
    /// Worst over the seeds of the largest `|p − r|` after the appointed time, m (∞ for a run
    /// that ended before it).
    pub max_error_after_appointed_time_m: f64,
    /// Mean over the seeds of the RMS `|p − r|` over the run, m.
    pub mean_rms_error_m: f64,
}

/// The whole table.
#[derive(Debug, Clone, Serialize)]
#[non_exhaustive]
pub struct Robustness {
    /// The world's name.
    pub world: String,
    /// The varied key.
    pub key: &'static str,
    /// Its levels.
    pub values: Vec<f64>,
    /// Seeds per cell.
    pub seeds: u64,
    /// The funnel's appointed time, s.
    pub appointed_time_s: f64,
    /// The controllers, in the order asked.
    pub controllers: Vec<String>,
    /// Every cell: per controller, the true-state row and one per level.
    pub cells: Vec<Cell>,
}

impl Robustness {
    /// The cell of `controller` at `value` (`None`: on the true state).
    pub fn cell(&self, controller: &str, value: Option<f64>) -> Option<&Cell> {
        self.cells
            .iter()
            .find(|c| c.controller == controller && c.value == value)
    }
}

/// What one seed's flight gave: completed, steps outside the funnel, largest error after T, RMS.
type Flown = (bool, u64, f64, f64);

fn controller_config(
    name: &str,
    funnel: &FunnelParams,
) -> Result<ControllerConfig, ExperimentError> {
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
            return Err(ExperimentError::argument(
                "--controllers",
                format!(
                    "--controllers: unknown controller `{other}`; allowed: {}",
                    CONTROLLERS.join(", ")
                ),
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
) -> Result<Flown, ExperimentError> {
    let sensing = sensing.map(|mut sensing| {
        sensing.sensors.seed = seed;
        sensing.ekf.seed = seed;
        sensing
    });
    let turbulence = s.config().plant.turbulence.map(|mut t| {
        t.seed = seed;
        t
    });
    let mut sim = s.located(s.builder().sensing(sensing).turbulence(turbulence).build())?;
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

/// Flies `scenario` (a world with `[[sensors]]`) with each of `controllers`, on the true state
/// and at each of `values` of `key`, `seeds` times each (sensing and turbulence seeded 0, 1, …),
/// in parallel.
///
/// # Errors
/// [`ExperimentError::Input`] for a world without sensors, [`ExperimentError::Argument`] for an
/// unknown controller or a level the sensor refuses, [`ExperimentError::World`] for a run the
/// world refuses.
pub fn robustness(
    scenario: &Scenario,
    key: PositionKey,
    values: &[f64],
    controllers: &[String],
    seeds: u64,
) -> Result<Robustness, ExperimentError> {
    let Some(base_sensing) = scenario.config().stack.sensing else {
        return Err(ExperimentError::Input {
            path: scenario.path().to_path_buf(),
            message: "robustness varies a sensor: the world needs [[sensors]]".into(),
        });
    };
    let funnel = match scenario.controller_config() {
        ControllerConfig::Funnel(p) => *p,
        _ => FunnelParams::default(),
    };
    let funnels = funnel.boundaries().expect("validated with the world");
    let t_app = funnel.appointed_time_s.iter().copied().fold(0.0, f64::max);
    let mut jobs = Vec::new();
    for name in controllers {
        let s = scenario.with_controller(controller_config(name, &funnel)?)?;
        for seed in 0..seeds {
            jobs.push((name.clone(), s.clone(), None, None, seed));
        }
        for &value in values {
            let mut sensing = base_sensing;
            key.apply(&mut sensing, value).map_err(|e| {
                ExperimentError::argument("--vary", format!("--vary {}={value}: {e}", key.name()))
            })?;
            for seed in 0..seeds {
                jobs.push((name.clone(), s.clone(), Some(value), Some(sensing), seed));
            }
        }
    }
    let flown: Vec<Result<Flown, ExperimentError>> = jobs
        .par_iter()
        .map(|(_, s, _, sensing, seed)| fly(s, *sensing, *seed, &funnels, t_app))
        .collect();
    let mut cells: Vec<Cell> = Vec::new();
    for ((name, _, value, _, _), result) in jobs.iter().zip(flown) {
        let (completed, outside, worst, rms) = result?;
        let index = match cells
            .iter()
            .position(|c| c.controller == *name && c.value == *value)
        {
            Some(i) => i,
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
                cells.len() - 1
            }
        };
        let cell = &mut cells[index];
        cell.seeds += 1;
        cell.completed += u64::from(completed);
        cell.funnel_held += u64::from(completed && outside == 0);
        cell.max_error_after_appointed_time_m = cell.max_error_after_appointed_time_m.max(worst);
        cell.mean_rms_error_m += rms / seeds as f64;
    }
    Ok(Robustness {
        world: scenario.name().to_string(),
        key: key.name(),
        values: values.to_vec(),
        seeds,
        appointed_time_s: t_app,
        controllers: controllers.to_vec(),
        cells,
    })
}
