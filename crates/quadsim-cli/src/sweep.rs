//! `quadsim sweep <world> --samples N --vary KEY=LO..HI …`: seeded Monte Carlo batches in
//! parallel (rayon), with deterministic shards (`--shard K/N`) and `quadsim sweep merge`.
//!
//! Sample `i` draws its values from its own generator, keyed by `seed` and `i` alone
//! (`quadsim_world::sample_values`), so a sample is the same whatever the thread count, the shard,
//! or the machine (the merged shards equal one run), and samples are independent.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use clap::{Args, Subcommand};
use quadsim_core::LogSink;
use quadsim_log::Recording;
use quadsim_sim::RunSummary;
use quadsim_world::{
    BadVariationRange, ControllerConfig, Scenario, Variation, VariationRange, WorldError,
};
use rayon::prelude::*;

use crate::Failure;

/// `quadsim sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    action: Option<SweepAction>,
    #[command(flatten)]
    run: Option<SweepRun>,
}

#[derive(Debug, Subcommand)]
enum SweepAction {
    /// Combine the CSVs of the shards of one sweep into the CSV the unsharded sweep writes.
    Merge {
        /// The shards' CSV files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// The merged CSV.
        #[arg(long, short)]
        output: PathBuf,
    },
}

/// `quadsim sweep <world> …`.
#[derive(Debug, Args)]
struct SweepRun {
    /// The world file.
    world: PathBuf,
    /// Number of samples.
    #[arg(long, default_value_t = 100)]
    samples: u64,
    /// Seed of the draws.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// `KEY=LO..HI`, uniform in [LO, HI]; KEY is one of `initial.position.x|y|z` (m),
    /// `wind.x|y|z` (m/s), `mass_scale`, `inertia_scale`, `disturbance_scale` (multipliers),
    /// `controller.tau_position_s`, `controller.appointed_time_s` (s; funnel controller).
    #[arg(long = "vary", value_name = "KEY=LO..HI")]
    vary: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only shard K of N (1-based): the samples i with i mod N = K − 1.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Write one CSV row per sample here.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Fly the samples N at a time in one shared rapier world (`Fleet`): the same rows, faster
    /// for many samples of a rapier world; N recordings are held in memory per thread.
    #[arg(long, value_name = "N")]
    fleet: Option<usize>,
}

fn parse_variation(s: &str) -> Result<VariationRange, Failure> {
    s.parse()
        .map_err(|e: BadVariationRange| Failure::bad_input(anyhow!("--vary {e}")))
}

fn parse_shard(s: &str) -> Result<(u64, u64), Failure> {
    let bad = || Failure::bad_input(anyhow!("--shard {s:?}: allowed: K/N with 1 <= K <= N"));
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (u64, u64) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// One sample's result: its draws and what the run did.
struct SampleResult {
    index: u64,
    values: Vec<f64>,
    outcome: String,
    collision: bool,
    funnel_violation_steps: u64,
    metrics: [f64; 8],
    max_error_m: f64,
}

const METRIC_NAMES: [&str; 8] = [
    "t_conv_x_s",
    "t_conv_y_s",
    "t_conv_z_s",
    "std_x_m",
    "std_y_m",
    "std_z_m",
    "q_phi",
    "q_theta",
];

/// A draw the world refuses (a start outside the funnel, say): a failed sample.
fn refused(index: u64, values: Vec<f64>, e: &WorldError) -> SampleResult {
    SampleResult {
        index,
        values,
        outcome: format!("refused: {e}"),
        collision: false,
        funnel_violation_steps: 0,
        metrics: [f64::NAN; 8],
        max_error_m: f64::NAN,
    }
}

fn flown(
    index: u64,
    values: Vec<f64>,
    s: &Scenario,
    summary: &RunSummary,
    rec: &Recording,
) -> SampleResult {
    let m = crate::run::paper_metrics(s, rec);
    SampleResult {
        index,
        values,
        outcome: summary.outcome.kind().to_string(),
        collision: matches!(summary.outcome, quadsim_sim::Outcome::Collision { .. }),
        funnel_violation_steps: m.funnel_violations.count,
        metrics: [
            m.convergence_time_s[0],
            m.convergence_time_s[1],
            m.convergence_time_s[2],
            m.tracking_std_m[0],
            m.tracking_std_m[1],
            m.tracking_std_m[2],
            m.control_effort.q_phi,
            m.control_effort.q_theta,
        ],
        max_error_m: summary.max_position_error_m,
    }
}

fn run_sample(
    base: &Scenario,
    vary: &[VariationRange],
    seed: u64,
    index: u64,
) -> Result<SampleResult, Failure> {
    let (values, s) = base.sample(vary, seed, index);
    let s = match s {
        Ok(s) => s,
        Err(e) => return Ok(refused(index, values, &e)),
    };
    let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
    let summary = match s.simulation() {
        Ok(mut sim) => sim
            .run(&mut rec)
            .with_context(|| format!("sample {index}"))?,
        Err(e) => return Ok(refused(index, values, &e)),
    };
    Ok(flown(index, values, &s, &summary, &rec))
}

/// Samples `indices` flown together in one rapier world ([`quadsim_sim::Fleet`]); the same rows
/// as [`run_sample`] gives one by one (each vehicle flies bit for bit as alone).
fn run_fleet(
    base: &Scenario,
    vary: &[VariationRange],
    seed: u64,
    indices: &[u64],
) -> Result<Vec<SampleResult>, Failure> {
    let mut results: Vec<Option<SampleResult>> = Vec::with_capacity(indices.len());
    let mut members = Vec::new();
    let mut runs = Vec::new();
    for &index in indices {
        let (values, s) = base.sample(vary, seed, index);
        let s = match s {
            Ok(s) => s,
            Err(e) => {
                results.push(Some(refused(index, values, &e)));
                continue;
            }
        };
        match s.located(s.builder().shared().build()) {
            Ok(sim) => {
                runs.push(sim);
                members.push((results.len(), index, values, s));
                results.push(None);
            }
            Err(e) => results.push(Some(refused(index, values, &e))),
        }
    }
    let mut recordings: Vec<Recording> = members
        .iter()
        .map(|(.., s)| Recording::with_capacity(s.config().total_steps() as usize + 1))
        .collect();
    let mut fleet =
        quadsim_sim::Fleet::new(runs).map_err(|e| Failure::from(anyhow!("--fleet: {e}")))?;
    let mut sinks: Vec<&mut dyn LogSink> = recordings
        .iter_mut()
        .map(|r| r as &mut dyn LogSink)
        .collect();
    let summaries = fleet
        .run_recorded(&mut sinks)
        .with_context(|| format!("samples {indices:?}"))?;
    for (((slot, index, values, s), summary), rec) in
        members.into_iter().zip(&summaries).zip(&recordings)
    {
        results[slot] = Some(flown(index, values, &s, summary, rec));
    }
    Ok(results.into_iter().flatten().collect())
}

/// The sweep's CSV: a header, then one row per sample (fields quoted where they need it, so an
/// outcome message with commas, quotes or line breaks stays one field).
fn csv_text(vary: &[VariationRange], results: &[SampleResult]) -> String {
    let mut header = vec!["sample".to_string()];
    header.extend(vary.iter().map(|v| v.variation.key().to_string()));
    header.extend(
        ["outcome", "collision", "funnel_violation_steps"]
            .iter()
            .map(|s| s.to_string()),
    );
    header.extend(METRIC_NAMES.iter().map(|s| s.to_string()));
    header.push("max_position_error_m".into());
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(&header).expect("writing to memory");
    for r in results {
        let mut row = vec![r.index.to_string()];
        row.extend(r.values.iter().map(|x| format!("{x:?}")));
        row.push(r.outcome.clone());
        row.push(r.collision.to_string());
        row.push(r.funnel_violation_steps.to_string());
        row.extend(r.metrics.iter().map(|x| format!("{x:?}")));
        row.push(format!("{:?}", r.max_error_m));
        out.write_record(&row).expect("writing to memory");
    }
    String::from_utf8(out.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

fn merge(inputs: &[PathBuf], output: &Path) -> Result<(), Failure> {
    let mut header: Option<csv::StringRecord> = None;
    let mut rows: Vec<(u64, csv::StringRecord)> = Vec::new();
    for path in inputs {
        let bad = |what: String| Failure::bad_input(anyhow!("{}: {what}", path.display()));
        let mut reader = csv::Reader::from_path(path)
            .with_context(|| format!("reading {}", path.display()))
            .map_err(Failure::bad_input)?;
        let h = reader
            .headers()
            .map_err(|e| bad(format!("not a sweep CSV: {e}")))?
            .clone();
        match &header {
            None => header = Some(h),
            Some(first) if *first != h => {
                return Err(bad(format!(
                    "its header differs from {}'s: not shards of one sweep",
                    inputs[0].display()
                )));
            }
            Some(_) => {}
        }
        for record in reader.records() {
            let record = record.map_err(|e| bad(format!("not a sweep CSV: {e}")))?;
            let index: u64 = record
                .get(0)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad("a row without a sample index".into()))?;
            rows.push((index, record));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(Failure::bad_input(anyhow!(
            "sample {} appears twice: overlapping shards",
            w[0].0
        )));
    }
    let write = || -> Result<(), csv::Error> {
        let mut out = csv::Writer::from_path(output)?;
        if let Some(h) = &header {
            out.write_record(h)?;
        }
        for (_, r) in &rows {
            out.write_record(r)?;
        }
        out.flush()?;
        Ok(())
    };
    write().with_context(|| format!("writing {}", output.display()))?;
    println!("{}", output.display());
    Ok(())
}

pub(crate) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    if let Some(SweepAction::Merge { inputs, output }) = &args.action {
        return merge(inputs, output);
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
    for v in &vary {
        // A funnel time constant without the funnel controller would refuse every sample:
        // refuse the sweep instead.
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
    let results: Vec<Option<SampleResult>> = match run.fleet {
        None => pool.install(|| {
            indices
                .par_iter()
                .map(|&i| {
                    if crate::interrupt::requested() {
                        Ok(None)
                    } else {
                        run_sample(&base, &vary, run.seed, i).map(Some)
                    }
                })
                .collect::<Result<Vec<_>, _>>()
        })?,
        Some(size) => {
            let chunks: Vec<Vec<Option<SampleResult>>> = pool.install(|| {
                indices
                    .par_chunks(size.max(1))
                    .map(|chunk| {
                        if crate::interrupt::requested() {
                            Ok(vec![None])
                        } else {
                            run_fleet(&base, &vary, run.seed, chunk)
                                .map(|r| r.into_iter().map(Some).collect())
                        }
                    })
                    .collect::<Result<Vec<_>, _>>()
            })?;
            chunks.into_iter().flatten().collect()
        }
    };
    let interrupted = results.iter().any(Option::is_none);
    let results: Vec<SampleResult> = results.into_iter().flatten().collect();
    let wall = started.elapsed().as_secs_f64();
    if let Some(path) = &run.csv {
        std::fs::write(path, csv_text(&vary, &results))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let total = results.len().max(1) as f64;
    let count = |f: &dyn Fn(&SampleResult) -> bool| results.iter().filter(|r| f(r)).count() as f64;
    println!(
        "world {}   samples {} (shard {k}/{n})   seed {}   {:.2} s wall, {} threads",
        base.name(),
        results.len(),
        run.seed,
        wall,
        pool.current_num_threads()
    );
    println!(
        "success (completed, funnel held) {:.1} %   funnel violations {:.1} %   collisions {:.1} %",
        100.0 * count(&|r| r.outcome == "completed" && r.funnel_violation_steps == 0) / total,
        100.0 * count(&|r| r.funnel_violation_steps > 0) / total,
        100.0 * count(&|r| r.collision) / total
    );
    if interrupted {
        println!(
            "interrupted: {} of {} samples done (the CSV holds those)",
            results.len(),
            indices.len()
        );
    }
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
    if interrupted {
        return Err(Failure {
            code: 130,
            error: anyhow!("interrupted (the CSV holds the completed samples)"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_outcome_with_commas_quotes_and_line_breaks_round_trips_through_the_csv_and_a_merge() {
        let vary: Vec<VariationRange> = vec!["wind.x=0..1".parse().unwrap()];
        let message = "refused: initial.position = [1, 2, 3]: \"funnel y\"\nsecond line";
        let result = |index: u64, outcome: &str| SampleResult {
            index,
            values: vec![0.25],
            outcome: outcome.into(),
            collision: false,
            funnel_violation_steps: 0,
            metrics: [f64::NAN; 8],
            max_error_m: 1.5,
        };
        let text = csv_text(&vary, &[result(0, message), result(1, "completed")]);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 2);
        assert_eq!(&rows[0][2], message);
        assert_eq!(rows[0].len(), reader.headers().unwrap().len());
        // Shards merged back: the same text, message included.
        let dir = std::env::temp_dir().join(format!("quadsim-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b, merged) = (dir.join("a.csv"), dir.join("b.csv"), dir.join("m.csv"));
        std::fs::write(&a, csv_text(&vary, &[result(1, "completed")])).unwrap();
        std::fs::write(&b, csv_text(&vary, &[result(0, message)])).unwrap();
        merge(&[a, b], &merged).unwrap();
        assert_eq!(std::fs::read_to_string(&merged).unwrap(), text);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
