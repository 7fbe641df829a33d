//! Seeded Monte Carlo sweeps of a world ([`sweep`]), in parallel (rayon), with deterministic
//! shards ([`Shard`]), each finished sample's row written to the CSV as it completes, and
//! resumable: a sweep killed half-way is finished by the same call with `resume`, and its CSV is
//! then byte for byte that of an uninterrupted sweep.
//!
//! Sample `i` draws its values from its own generator, keyed by `seed` and `i` alone
//! (`quadsim_world::sample_values`), so a sample is the same whatever the thread count, the shard,
//! or the machine (the merged shards equal one run), and samples are independent.

mod csv_table;
mod sample;

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use quadsim_world::{ControllerConfig, Scenario, Variation, VariationRange};
use rayon::prelude::*;

pub use csv_table::{csv_text, merge, merge_texts, resumable};
pub use sample::{METRIC_NAMES, SampleResult};

use crate::{ExperimentError, Hooks};

/// Shard `k` of `n` (1-based): the samples `i` with `i mod n = k − 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    k: u64,
    n: u64,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Shard `k` of `n`.
    ///
    /// # Errors
    /// [`ExperimentError::Argument`] unless `1 <= k <= n`.
    pub fn new(k: u64, n: u64) -> Result<Self, ExperimentError> {
        if k == 0 || n == 0 || k > n {
            return Err(ExperimentError::argument(
                "--shard",
                format!("shard {k}/{n}: allowed: K/N with 1 <= K <= N"),
            ));
        }
        Ok(Self { k, n })
    }

    /// `(k, n)`.
    pub fn parts(self) -> (u64, u64) {
        (self.k, self.n)
    }

    /// The samples of a sweep of `samples` that this shard flies, in order.
    pub fn indices(self, samples: u64) -> impl Iterator<Item = u64> {
        (0..samples).filter(move |i| i % self.n == self.k - 1)
    }
}

impl std::str::FromStr for Shard {
    type Err = ExperimentError;

    /// `K/N`, as `--shard` takes it.
    fn from_str(s: &str) -> Result<Self, ExperimentError> {
        let bad = || {
            ExperimentError::argument(
                "--shard",
                format!("--shard {s:?}: allowed: K/N with 1 <= K <= N"),
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (u64, u64) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
        Shard::new(k, n).map_err(|_| bad())
    }
}

/// What a sweep flies.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The world.
    pub world: PathBuf,
    /// The number of samples of the whole sweep.
    pub samples: u64,
    /// The seed of the draws.
    pub seed: u64,
    /// The varied keys and their ranges.
    pub vary: Vec<VariationRange>,
    /// The part of the sweep flown here.
    pub shard: Shard,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Fly the samples this many at a time in one shared rapier world (`Fleet`): the same rows.
    pub fleet: Option<usize>,
}

impl SweepPlan {
    /// A plan of `samples` samples of `world` over `vary` (`KEY=LO..HI` each), seed 1, the whole
    /// sweep on all cores, one by one.
    ///
    /// # Errors
    /// [`ExperimentError::Argument`] for a `vary` text that is not `KEY=LO..HI` of a known key.
    pub fn new(
        world: impl Into<PathBuf>,
        samples: u64,
        vary: &[impl AsRef<str>],
    ) -> Result<Self, ExperimentError> {
        let vary = vary
            .iter()
            .map(|s| {
                s.as_ref()
                    .parse::<VariationRange>()
                    .map_err(|e| ExperimentError::argument("--vary", format!("--vary {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            world: world.into(),
            samples,
            seed: 1,
            vary,
            shard: Shard::ALL,
            threads: None,
            fleet: None,
        })
    }
}

/// What a sweep did.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    /// The world's name.
    pub world: String,
    /// Every row of the shard done so far, in sample order: those resumed from the CSV and
    /// those flown now.
    pub rows: Vec<SampleResult>,
    /// Rows taken from the CSV without flying.
    pub resumed: usize,
    /// Samples of the shard.
    pub planned: usize,
    /// Whether a stop was asked before every sample was flown.
    pub interrupted: bool,
    /// Worker threads used.
    pub threads: usize,
}

/// Flies the sweep `plan`. With `csv`, each finished sample's row is appended to that file as it
/// completes (and flushed), carrying its sample index; when the sweep ends (also when a stop is
/// asked), the file is rewritten in sample order. With `resume`, the rows the CSV already holds
/// are kept and their samples not flown again (a row cut short by a killed sweep is flown
/// again), so a sweep killed and resumed writes the same bytes as one never stopped; without
/// it, the file is started anew.
///
/// # Errors
/// [`ExperimentError::World`] for a world that cannot be loaded, [`ExperimentError::Argument`]
/// for keys the world cannot vary, [`ExperimentError::Input`] for a CSV to resume that is not
/// this sweep's, [`ExperimentError::Output`] when the CSV cannot be created,
/// [`ExperimentError::Flight`] when a sample's flight fails.
pub fn sweep(
    plan: &SweepPlan,
    csv: Option<&Path>,
    resume: bool,
    hooks: &dyn Hooks,
) -> Result<SweepOutcome, ExperimentError> {
    let base = Scenario::load(&plan.world)?;
    check_plan(&base, plan)?;
    let planned: Vec<u64> = plan.shard.indices(plan.samples).collect();
    let mut rows = match csv {
        Some(path) if resume && path.exists() => csv_table::read_rows(path, &plan.vary)?,
        _ => Vec::new(),
    };
    let wanted: BTreeSet<u64> = planned.iter().copied().collect();
    let mut done = BTreeSet::new();
    for r in &rows {
        if !wanted.contains(&r.index) || !done.insert(r.index) {
            return Err(ExperimentError::Input {
                path: csv.expect("rows come from the CSV").to_path_buf(),
                message: format!(
                    "sample {} is not one of this sweep's to fly (or appears twice): \
                     allowed: the CSV of the same world, --samples, --shard and --vary",
                    r.index
                ),
            });
        }
    }
    rows.sort_by_key(|r| r.index);
    let resumed = rows.len();
    let todo: Vec<u64> = planned
        .iter()
        .copied()
        .filter(|i| !done.contains(i))
        .collect();
    let writer = match csv {
        Some(path) => Some(Mutex::new(RowWriter::create(path, &plan.vary, &rows)?)),
        None => None,
    };
    let pool = pool(plan.threads)?;
    let on_row = |r: &SampleResult| match &writer {
        Some(w) => w.lock().expect("a row writer never panics").append(r),
        None => Ok(()),
    };
    let flown = pool.install(|| fly_all(&base, plan, &todo, hooks, &on_row))?;
    let interrupted = flown.iter().any(Option::is_none);
    rows.extend(flown.into_iter().flatten());
    rows.sort_by_key(|r| r.index);
    if let (Some(path), Some(writer)) = (csv, writer) {
        drop(writer);
        std::fs::write(path, csv_text(&plan.vary, &rows))
            .map_err(|e| ExperimentError::write(format!("writing {}", path.display()), e))?;
    }
    Ok(SweepOutcome {
        world: base.name().to_string(),
        rows,
        resumed,
        planned: planned.len(),
        interrupted,
        threads: pool.current_num_threads(),
    })
}

/// The CSV text of the samples of `plan` not in `skip`, flown without a file (what
/// [`sweep`] writes when nothing is skipped).
///
/// # Errors
/// As [`sweep`].
pub fn sweep_csv(plan: &SweepPlan, skip: &[u64]) -> Result<String, ExperimentError> {
    let base = Scenario::load(&plan.world)?;
    check_plan(&base, plan)?;
    let todo: Vec<u64> = plan
        .shard
        .indices(plan.samples)
        .filter(|i| !skip.contains(i))
        .collect();
    let pool = pool(plan.threads)?;
    let rows = pool.install(|| fly_all(&base, plan, &todo, &crate::NoHooks, &|_| Ok(())))?;
    let rows: Vec<SampleResult> = rows.into_iter().flatten().collect();
    Ok(csv_text(&plan.vary, &rows))
}

/// Keys the world cannot vary, or a fleet of a world that cannot share one rapier world, refuse
/// the sweep instead of every sample.
fn check_plan(base: &Scenario, plan: &SweepPlan) -> Result<(), ExperimentError> {
    for v in &plan.vary {
        let funnel_key = matches!(
            v.variation,
            Variation::ControllerTauPositionS | Variation::ControllerAppointedTimeS
        );
        if funnel_key && !matches!(base.controller_config(), ControllerConfig::Funnel(_)) {
            return Err(ExperimentError::argument(
                "--vary",
                format!(
                    "--vary {}: the world's controller is not the funnel controller",
                    v.variation
                ),
            ));
        }
    }
    if plan.fleet.is_some() {
        // The draws cannot change what makes a world shareable: check it once.
        base.config().check_shareable().map_err(|e| {
            ExperimentError::argument(
                "--fleet",
                format!(
                    "--fleet: {}: {e} (or leave out --fleet)",
                    base.path().display()
                ),
            )
        })?;
    }
    Ok(())
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, ExperimentError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        builder = builder.num_threads(t.max(1));
    }
    builder
        .build()
        .map_err(|e| ExperimentError::write("starting the thread pool", e))
}

/// Flies the samples `indices` on the current rayon pool, one by one or `plan.fleet` at a time,
/// handing each finished row to `on_row`; a sample skipped after a stop is `None`.
fn fly_all(
    base: &Scenario,
    plan: &SweepPlan,
    indices: &[u64],
    hooks: &dyn Hooks,
    on_row: &(dyn Fn(&SampleResult) -> Result<(), ExperimentError> + Sync),
) -> Result<Vec<Option<SampleResult>>, ExperimentError> {
    match plan.fleet {
        None => indices
            .par_iter()
            .map(|&i| {
                if hooks.stop_requested() {
                    return Ok(None);
                }
                let r = sample::run_sample(base, &plan.vary, plan.seed, i)?;
                on_row(&r)?;
                Ok(Some(r))
            })
            .collect(),
        Some(size) => {
            let chunks = indices
                .par_chunks(size.max(1))
                .map(|chunk| {
                    if hooks.stop_requested() {
                        return Ok(vec![None]);
                    }
                    let rows = sample::run_fleet(base, &plan.vary, plan.seed, chunk)?;
                    for r in &rows {
                        on_row(r)?;
                    }
                    Ok(rows.into_iter().map(Some).collect())
                })
                .collect::<Result<Vec<Vec<_>>, ExperimentError>>()?;
            Ok(chunks.into_iter().flatten().collect())
        }
    }
}

/// The CSV being written: each row appended whole and flushed, so a killed sweep leaves every
/// finished row readable.
struct RowWriter {
    file: File,
    path: PathBuf,
    line: Vec<u8>,
}

impl RowWriter {
    /// Starts `path` anew with the header and the `rows` kept from before.
    fn create(
        path: &Path,
        vary: &[VariationRange],
        rows: &[SampleResult],
    ) -> Result<Self, ExperimentError> {
        let mut file = File::create(path).map_err(|e| ExperimentError::Output {
            context: format!(
                "--csv: cannot create {}; allowed: a writable file",
                path.display()
            ),
            source: e.into(),
        })?;
        file.write_all(csv_text(vary, rows).as_bytes())
            .and_then(|()| file.flush())
            .map_err(|e| ExperimentError::write(format!("writing {}", path.display()), e))?;
        Ok(Self {
            file,
            path: path.to_path_buf(),
            line: Vec::new(),
        })
    }

    fn append(&mut self, r: &SampleResult) -> Result<(), ExperimentError> {
        let mut w = csv::Writer::from_writer(std::mem::take(&mut self.line));
        w.write_record(csv_table::row(r))
            .expect("writing to memory");
        self.line = w.into_inner().expect("writing to memory");
        let written = self
            .file
            .write_all(&self.line)
            .and_then(|()| self.file.flush());
        self.line.clear();
        written.map_err(|e| ExperimentError::write(format!("writing {}", self.path.display()), e))
    }
}
