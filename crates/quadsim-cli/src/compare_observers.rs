//! `quadsim compare-observers <world>`: the paper's Case 3 — UIO, SMO and RBFNN estimating the
//! position-level lumped disturbance on the same flight.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_control::{
    ObserverLevel, RbfnnObserver, RbfnnParams, SlidingModeObserver, SmoGains, UnknownInputObserver,
};
use quadsim_core::Observer;
use quadsim_metrics::{ObserverScore, ObserverTrial};
use quadsim_sim::BackendKind;
use quadsim_world::{ControllerConfig, Scenario};
use serde::Serialize;

use crate::Failure;

/// `quadsim compare-observers <world>`.
#[derive(Debug, Args)]
pub struct CompareObserversArgs {
    /// The world file (flown with its own controller; the observers only watch).
    world: PathBuf,
    /// Override the world's dynamics backend.
    #[arg(long, value_parser = |s: &str| s.parse::<BackendKind>())]
    backend: Option<BackendKind>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Scoring starts after this time, s (the observers' start-up transients).
    #[arg(long, default_value_t = 1.0)]
    warm_up: f64,
}

#[derive(Serialize)]
struct Output<'a> {
    world: &'a str,
    backend: BackendKind,
    controller: String,
    outcome: String,
    warm_up_s: f64,
    observers: Vec<ObserverScore>,
}

pub(crate) fn compare_observers(args: &CompareObserversArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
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
        .map_err(Failure::bad_input)?;
    let mut trial = ObserverTrial::new(
        observers,
        scenario.model().params(),
        every,
        1.0 / scenario.config().control_rate_hz,
        args.warm_up,
    );
    let mut sim = scenario.simulation().map_err(Failure::bad_input)?;
    let summary = sim
        .run(&mut trial)
        .with_context(|| format!("running {}", scenario.path().display()))?;
    let out = Output {
        world: scenario.name(),
        backend: scenario.config().backend,
        controller: scenario.controller().name().to_string(),
        outcome: summary.outcome.to_string(),
        warm_up_s: args.warm_up,
        observers: trial.scores(),
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out).context("encoding the comparison")?
        );
        return Ok(());
    }
    println!(
        "world {}   backend {}   controller {}   outcome {}",
        out.world, out.backend, out.controller, out.outcome
    );
    println!(
        "position-level lumped disturbance D_p (m/s²), scored after {} s",
        out.warm_up_s
    );
    println!();
    println!(
        "{:<16} {:>26} {:>26} {:>20} {:>28} {:>10}",
        "observer",
        "rms error x/y/z",
        "max error x/y/z",
        "rel. rms x/y/z",
        "total variation x/y/z",
        "ns/update"
    );
    let three = |a: [f64; 3], p: usize| format!("{:.p$}/{:.p$}/{:.p$}", a[0], a[1], a[2]);
    for o in &out.observers {
        println!(
            "{:<16} {:>26} {:>26} {:>20} {:>28} {:>10.0}",
            o.name,
            three(o.rms_error, 4),
            three(o.max_error, 3),
            three(o.relative_rms, 3),
            three(o.total_variation, 1),
            o.update_ns
        );
    }
    Ok(())
}
