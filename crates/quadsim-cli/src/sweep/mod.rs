//! `quadsim sweep <world> --samples N --vary KEY=LO..HI …`: seeded Monte Carlo batches in
//! parallel (rayon), with deterministic shards (`--shard K/N`) and `quadsim sweep merge`.
//!
//! Sample `i` draws its values from its own generator, keyed by `seed` and `i` alone
//! (`quadsim_world::sample_values`), so a sample is the same whatever the thread count, the shard,
//! or the machine (the merged shards equal one run), and samples are independent.

mod args;
mod csv_table;
mod sample;

use anyhow::{Context, anyhow};
use quadsim_world::{ControllerConfig, Scenario, Variation, VariationRange};
use rayon::prelude::*;

pub use args::SweepArgs;

use crate::Failure;
use args::{SweepAction, SweepRun, parse_shard, parse_variation};
use sample::{METRIC_NAMES, SampleResult, run_fleet, run_sample};

pub(crate) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    if let Some(SweepAction::Merge { inputs, output }) = &args.action {
        return csv_table::merge(inputs, output);
    }
    let Some(run) = &args.run else {
        return Err(Failure::bad_input(anyhow!(
            "quadsim sweep: give a world file (or `merge`)"
        )));
    };
    let base = Scenario::load(&run.world).map_err(Failure::bad_input)?;
    let vary = run
        .vary
        .iter()
        .map(|s| parse_variation(s))
        .collect::<Result<Vec<_>, _>>()?;
    check_keys_fit(&base, &vary)?;
    let (k, n) = match &run.shard {
        Some(s) => parse_shard(s)?,
        None => (1, 1),
    };
    let indices: Vec<u64> = (0..run.samples).filter(|i| i % n == k - 1).collect();
    if run.fleet.is_some() {
        // The draws cannot change what makes a world shareable: check it once.
        base.config().check_shareable().map_err(|e| {
            Failure::bad_input(anyhow!(
                "--fleet: {}: {e} (or leave out --fleet)",
                base.path().display()
            ))
        })?;
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = run.threads {
        builder = builder.num_threads(t.max(1));
    }
    let pool = builder
        .build()
        .map_err(|e| Failure::from(anyhow!("starting the thread pool: {e}")))?;
    let started = std::time::Instant::now();
    // Ctrl-C: samples not yet started are skipped; those done are kept and written.
    crate::interrupt::install();
    let results = pool.install(|| fly_all(&base, &vary, run, &indices))?;
    let interrupted = results.iter().any(Option::is_none);
    let results: Vec<SampleResult> = results.into_iter().flatten().collect();
    let wall_s = started.elapsed().as_secs_f64();
    if let Some(path) = &run.csv {
        std::fs::write(path, csv_table::csv_text(&vary, &results))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    println!(
        "world {}   samples {} (shard {k}/{n})   seed {}   {:.2} s wall, {} threads",
        base.name(),
        results.len(),
        run.seed,
        wall_s,
        pool.current_num_threads()
    );
    print_summary(&results);
    if interrupted {
        println!(
            "interrupted: {} of {} samples done (the CSV holds those)",
            results.len(),
            indices.len()
        );
        return Err(Failure {
            code: 130,
            error: anyhow!("interrupted (the CSV holds the completed samples)"),
        });
    }
    Ok(())
}

/// The CSV `quadsim sweep <world> --samples … --seed … --vary … --shard K/N --csv` writes: one
/// row per sample of shard `(k, n)`, flown on `threads` workers (default: all cores).
pub(crate) fn sweep_csv(
    world: &std::path::Path,
    samples: u64,
    seed: u64,
    vary: &[String],
    (k, n): (u64, u64),
    threads: Option<usize>,
) -> Result<String, Failure> {
    if k == 0 || n == 0 || k > n {
        return Err(Failure::bad_input(anyhow!(
            "shard {k}/{n}: allowed: K/N with 1 <= K <= N"
        )));
    }
    let base = Scenario::load(world).map_err(Failure::bad_input)?;
    let vary = vary
        .iter()
        .map(|s| parse_variation(s))
        .collect::<Result<Vec<_>, _>>()?;
    check_keys_fit(&base, &vary)?;
    let indices: Vec<u64> = (0..samples).filter(|i| i % n == k - 1).collect();
    let run = SweepRun {
        world: world.to_path_buf(),
        samples,
        seed,
        vary: Vec::new(),
        threads,
        shard: None,
        csv: None,
        fleet: None,
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        builder = builder.num_threads(t.max(1));
    }
    let pool = builder
        .build()
        .map_err(|e| Failure::from(anyhow!("starting the thread pool: {e}")))?;
    let results = pool.install(|| fly_all(&base, &vary, &run, &indices))?;
    let results: Vec<SampleResult> = results.into_iter().flatten().collect();
    Ok(csv_table::csv_text(&vary, &results))
}

/// A funnel time constant without the funnel controller would refuse every sample: refuse the
/// sweep instead.
fn check_keys_fit(base: &Scenario, vary: &[VariationRange]) -> Result<(), Failure> {
    for v in vary {
        let funnel_key = matches!(
            v.variation,
            Variation::ControllerTauPositionS | Variation::ControllerAppointedTimeS
        );
        if funnel_key && !matches!(base.controller_config(), ControllerConfig::Funnel(_)) {
            return Err(Failure::bad_input(anyhow!(
                "--vary {}: the world's controller is not the funnel controller",
                v.variation
            )));
        }
    }
    Ok(())
}

/// Flies the samples `indices` on the current rayon pool, one by one or `--fleet` at a time; a
/// sample skipped after Ctrl-C is `None`.
fn fly_all(
    base: &Scenario,
    vary: &[VariationRange],
    run: &SweepRun,
    indices: &[u64],
) -> Result<Vec<Option<SampleResult>>, Failure> {
    match run.fleet {
        None => indices
            .par_iter()
            .map(|&i| {
                if crate::interrupt::requested() {
                    Ok(None)
                } else {
                    run_sample(base, vary, run.seed, i).map(Some)
                }
            })
            .collect(),
        Some(size) => {
            let chunks = indices
                .par_chunks(size.max(1))
                .map(|chunk| {
                    if crate::interrupt::requested() {
                        Ok(vec![None])
                    } else {
                        run_fleet(base, vary, run.seed, chunk)
                            .map(|r| r.into_iter().map(Some).collect())
                    }
                })
                .collect::<Result<Vec<Vec<_>>, Failure>>()?;
            Ok(chunks.into_iter().flatten().collect())
        }
    }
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
        percent(&|r| r.outcome == "completed" && r.funnel_violation_steps == 0),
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
