//! [`compare_observers`]: the paper's Case 3 — the UIO, the sliding-mode observer and the RBF
//! network estimating the position-level lumped disturbance on the same flight.

use quadsim_control::{
    ObserverLevel, RbfnnObserver, RbfnnParams, SlidingModeObserver, SmoGains, UnknownInputObserver,
};
use quadsim_core::Observer;
use quadsim_metrics::{ObserverScore, ObserverTrial};
use quadsim_sim::BackendKind;
use quadsim_world::{ControllerConfig, Scenario};
use serde::Serialize;

use crate::ExperimentError;

/// The observers' scores on one flight.
#[derive(Debug, Clone, Serialize)]
#[non_exhaustive]
pub struct ObserverComparison {
    /// The world's name.
    pub world: String,
    /// The backend flown on.
    pub backend: BackendKind,
    /// The controller that flew (the world's own; the observers only watch).
    pub controller: String,
    /// The flight's outcome in words.
    pub outcome: String,
    /// Scoring started after this time, s.
    pub warm_up_s: f64,
    /// One score per observer: UIO, SMO, RBFNN.
    pub observers: Vec<ObserverScore>,
}

/// Flies `scenario` with its own controller while the three observers watch, and scores them
/// after `warm_up_s`.
///
/// # Errors
/// [`ExperimentError::World`] for a world that cannot be flown, [`ExperimentError::Flight`] for
/// a flight that fails.
pub fn compare_observers(
    scenario: &Scenario,
    warm_up_s: f64,
) -> Result<ObserverComparison, ExperimentError> {
    let tau = match scenario.controller_config() {
        ControllerConfig::Funnel(p) => p.tau_position_s,
        ControllerConfig::Geometric(_) | ControllerConfig::Smc(_) => 0.02,
    };
    let observers: Vec<Box<dyn Observer>> = vec![
        Box::new(UnknownInputObserver::new(ObserverLevel::Position, tau)),
        Box::new(SlidingModeObserver::new(SmoGains::default())),
        Box::new(RbfnnObserver::new(RbfnnParams::default())),
    ];
    let every = scenario
        .config()
        .control_divider()
        .map_err(|e| ExperimentError::Input {
            path: scenario.path().to_path_buf(),
            message: e.to_string(),
        })?;
    let mut trial = ObserverTrial::new(
        observers,
        scenario.model().params(),
        every,
        1.0 / scenario.config().stack.control_rate_hz,
        warm_up_s,
    );
    let mut sim = scenario.simulation()?;
    let summary = sim.run(&mut trial).map_err(|e| ExperimentError::Flight {
        context: format!("running {}", scenario.path().display()),
        source: Box::new(e),
    })?;
    Ok(ObserverComparison {
        world: scenario.name().to_string(),
        backend: scenario.config().plant.backend,
        controller: scenario.controller().name().to_string(),
        outcome: summary.outcome.to_string(),
        warm_up_s,
        observers: trial.scores(),
    })
}
