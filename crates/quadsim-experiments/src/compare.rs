//! [`compare`]: the same world (same start, same disturbances, same backend) flown by several
//! controllers, with the paper's Table 3 metrics of each.

use quadsim_control::{FunnelParams, GeometricGains, SmcParams};
use quadsim_log::Recording;
use quadsim_metrics::PaperMetrics;
use quadsim_sim::BackendKind;
use quadsim_world::{ControllerConfig, Scenario};
use serde::Serialize;

use crate::ExperimentError;

/// The controllers [`compare`] knows.
pub const CONTROLLERS: [&str; 3] = ["funnel", "smc", "geometric"];

/// One controller's flight of the compared world.
#[derive(Debug, Clone, Serialize)]
#[non_exhaustive]
pub struct ComparedFlight {
    /// The controller (`funnel`, `smc`, `geometric`).
    pub controller: String,
    /// The outcome in words.
    pub outcome: String,
    /// The paper's metrics of the flight (its fields beside `controller` in the JSON).
    #[serde(flatten)]
    pub metrics: PaperMetrics,
    /// Wall-clock time of the flight, s.
    pub wall_time_s: f64,
    /// The flight, step by step (for figures; not serialised).
    #[serde(skip)]
    pub recording: Recording,
}

/// A world flown by several controllers.
#[derive(Debug, Clone, Serialize)]
#[non_exhaustive]
pub struct Comparison {
    /// The world's name.
    pub world: String,
    /// The backend flown on.
    pub backend: BackendKind,
    /// Whether the world is one of the paper's (its Table 3 applies).
    pub paper_world: bool,
    /// One flight per controller, in the order asked.
    pub controllers: Vec<ComparedFlight>,
}

/// The configuration of controller `name` for `scenario`: the world's own parameters for its own
/// controller, the defaults for the others.
///
/// # Errors
/// [`ExperimentError::Argument`] for a name not in [`CONTROLLERS`].
pub fn controller_config(
    name: &str,
    scenario: &Scenario,
) -> Result<ControllerConfig, ExperimentError> {
    let own = scenario.controller_config();
    Ok(match (name, own) {
        ("funnel", ControllerConfig::Funnel(_))
        | ("smc", ControllerConfig::Smc(_))
        | ("geometric", ControllerConfig::Geometric(_)) => own.clone(),
        ("funnel", _) => ControllerConfig::Funnel(FunnelParams::default()),
        ("smc", _) => ControllerConfig::Smc(SmcParams::default()),
        ("geometric", _) => ControllerConfig::Geometric(GeometricGains::default()),
        (other, _) => {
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

/// Flies `scenario` with each of `controllers`.
///
/// # Errors
/// [`ExperimentError::Argument`] for an unknown controller, [`ExperimentError::World`] for a
/// controller the world refuses, [`ExperimentError::Flight`] for a flight that fails.
pub fn compare(
    scenario: &Scenario,
    controllers: &[impl AsRef<str>],
) -> Result<Comparison, ExperimentError> {
    let mut flights = Vec::new();
    for name in controllers {
        let name = name.as_ref();
        let s = scenario.with_controller(controller_config(name, scenario)?)?;
        let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
        let summary = s
            .simulation()?
            .run(&mut rec)
            .map_err(|e| ExperimentError::Flight {
                context: format!("flying {} with {name}", s.path().display()),
                source: Box::new(e),
            })?;
        let m = crate::paper_metrics(&s, &rec);
        flights.push(ComparedFlight {
            controller: name.to_string(),
            outcome: summary.outcome.to_string(),
            metrics: m,
            wall_time_s: summary.wall_time_s,
            recording: rec,
        });
    }
    Ok(Comparison {
        world: scenario.name().to_string(),
        backend: scenario.config().plant.backend,
        paper_world: scenario.is_paper_world(),
        controllers: flights,
    })
}
