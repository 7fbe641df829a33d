//! `quadsim compare-observers <world>`: the paper's Case 3 — UIO, SMO and RBFNN estimating the
//! position-level lumped disturbance on the same flight.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;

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

pub(crate) fn compare_observers(args: &CompareObserversArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    let out = quadsim_experiments::compare_observers::compare_observers(&scenario, args.warm_up)?;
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
