//! `quadsim sweep <world> --samples N --vary KEY=LO..HI …`: seeded Monte Carlo batches in
//! parallel ([`quadsim_experiments::sweep`]), with deterministic shards (`--shard K/N`), rows
//! written as samples finish, `--resume`, and `quadsim sweep merge`.

mod args;

use anyhow::anyhow;
use quadsim_experiments::sweep::{METRIC_NAMES, SampleResult, Shard, SweepPlan};

pub use args::SweepArgs;

use crate::Failure;
use crate::hooks::CliHooks;
use args::SweepAction;

pub(crate) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    if let Some(SweepAction::Merge { inputs, output }) = &args.action {
        quadsim_experiments::sweep::merge(inputs, output)?;
        println!("{}", output.display());
        return Ok(());
    }
    let Some(run) = &args.run else {
        return Err(Failure::bad_input(anyhow!(
            "quadsim sweep: give a world file (or `merge`)"
        )));
    };
    let mut plan = SweepPlan::new(&run.world, run.samples, &run.vary)?;
    plan.seed = run.seed;
    plan.threads = run.threads;
    plan.fleet = run.fleet;
    if let Some(s) = &run.shard {
        plan.shard = s.parse::<Shard>()?;
    }
    let (k, n) = plan.shard.parts();
    let started = std::time::Instant::now();
    // Ctrl-C: samples not yet started are skipped; those done are kept and written.
    let hooks = CliHooks::interrupt_only();
    let outcome = quadsim_experiments::sweep::sweep(&plan, run.csv.as_deref(), run.resume, &hooks)?;
    let wall_s = started.elapsed().as_secs_f64();
    let resumed = if outcome.resumed > 0 {
        format!(" ({} resumed from the CSV)", outcome.resumed)
    } else {
        String::new()
    };
    println!(
        "world {}   samples {}{resumed} (shard {k}/{n})   seed {}   {:.2} s wall, {} threads",
        outcome.world,
        outcome.rows.len(),
        plan.seed,
        wall_s,
        outcome.threads
    );
    print_summary(&outcome.rows);
    if outcome.interrupted {
        println!(
            "interrupted: {} of {} samples done (the CSV holds those; --resume flies the rest)",
            outcome.rows.len(),
            outcome.planned
        );
        return Err(Failure {
            code: 130,
            error: anyhow!("interrupted (the CSV holds the completed samples)"),
        });
    }
    Ok(())
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

/// Success, violation and collision rates, and the median and 95th percentile of each metric.
fn print_summary(results: &[SampleResult]) {
    let total = results.len().max(1) as f64;
    let percent = |f: &dyn Fn(&SampleResult) -> bool| {
        100.0 * results.iter().filter(|r| f(r)).count() as f64 / total
    };
    println!(
        "success (completed, funnel held) {:.1} %   funnel violations {:.1} %   collisions {:.1} %",
        percent(&SampleResult::succeeded),
        percent(&|r| r.funnel_violation_steps > 0),
        percent(&|r| r.collision)
    );
    println!("{:<22} {:>12} {:>12}", "metric", "median", "p95");
    for (j, name) in METRIC_NAMES.iter().enumerate() {
        let mut v: Vec<f64> = results
            .iter()
            .map(|r| r.metrics[j])
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        println!(
            "{:<22} {:>12.4} {:>12.4}",
            name,
            quantile(&v, 0.5),
            quantile(&v, 0.95)
        );
    }
}
