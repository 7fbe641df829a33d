//! [`fly_swarm`]: a swarm world flown to its end, logged to one MCAP file, every vehicle under
//! its name.

use std::path::Path;

use quadsim_core::{LogSink, NullSink};
use quadsim_mcap::{McapOptions, MessageTee, RunInfo, SwarmMcap};
use quadsim_sim::{SwarmContactPolicy, SwarmSummary};
use quadsim_world::SwarmWorld;
use serde::Serialize;

use crate::{ExperimentError, Hooks};

/// The swarm's log at `path`: the world's obstacles and metadata, every vehicle's run under its
/// name.
fn open_swarm_log(
    world: &SwarmWorld,
    path: &Path,
    mcap: McapOptions,
) -> Result<SwarmMcap<std::io::BufWriter<std::fs::File>>, ExperimentError> {
    crate::flight::create_run_folder(path)?;
    let vehicles: Vec<(String, RunInfo)> = world
        .vehicles()
        .iter()
        .map(|(name, scenario)| (name.clone(), crate::log_info::run_info(scenario)))
        .collect();
    let mut swarm_info = vehicles
        .first()
        .map(|(_, info)| info.clone())
        .unwrap_or_default();
    swarm_info.world_name = world.name().to_string();
    swarm_info.world_path = world.path().display().to_string();
    let distinct = |f: fn(&RunInfo) -> &str| {
        let mut names: Vec<&str> = vehicles.iter().map(|(_, i)| f(i)).collect();
        names.sort_unstable();
        names.dedup();
        names.join(",")
    };
    swarm_info.controller = distinct(|i| &i.controller);
    swarm_info.vehicle = distinct(|i| &i.vehicle);
    SwarmMcap::create(path, &swarm_info, &vehicles, mcap).map_err(|source| {
        ExperimentError::Output {
            context: format!("--out: cannot create {}", path.display()),
            source: source.into(),
        }
    })
}

/// What `quadsim run` reports of a swarm world: the world, its settings, a row per vehicle, the
/// contacts, the smallest separation, the files written.
#[derive(Debug, Clone, Serialize)]
pub struct SwarmReport {
    /// The world's name.
    pub world: String,
    /// The world file.
    pub path: String,
    /// What a contact does.
    pub on_contact: SwarmContactPolicy,
    /// Whether the vehicles' wakes acted.
    pub downwash: bool,
    /// Whether the separation certificate holds (no two vehicles can touch: `quadsim check`).
    pub separation_certified: bool,
    /// The certificate's smallest margin, its pair and time (beside the flown
    /// `smallest_separation`, whose `clearance_m` it bounds from below while it holds).
    pub certified_margin: Option<quadsim_sim::PairMargin>,
    /// The run: a row per vehicle, the contacts, the smallest separation.
    #[serde(flatten)]
    pub summary: SwarmSummary,
    /// Files written (the vehicles' logs; the front end adds its own).
    pub files: Vec<String>,
}

impl SwarmReport {
    /// Whether the run was stopped from outside (Ctrl-C).
    pub fn interrupted(&self) -> bool {
        self.summary
            .vehicles
            .iter()
            .any(|v| matches!(v.summary.outcome, quadsim_core::Outcome::Interrupted { .. }))
    }
}

/// Flies `world` to its end; with `log_dir`, the swarm is logged to `<log_dir>/run.mcap`
/// ([`quadsim_mcap::SwarmMcap`]: vehicle `<name>` under `/<name>/…` and `<name>/base_link`;
/// finished whatever happens), every message handed to `tee` too (the live view; with a log).
/// `hooks` see the run's steps and may stop it (every
/// vehicle still flying then ends `interrupted`).
///
/// # Errors
/// [`ExperimentError::World`] for a swarm that cannot be built, [`ExperimentError::Output`] for
/// a log that cannot be created (before flying), [`ExperimentError::Flight`] for a log that could
/// not be written on the way.
pub fn fly_swarm(
    world: &SwarmWorld,
    log_dir: Option<&Path>,
    mcap: McapOptions,
    tee: Option<Box<dyn MessageTee>>,
    hooks: &dyn Hooks,
) -> Result<SwarmReport, ExperimentError> {
    let mut swarm = world.swarm()?;
    let certificate = world.separation(0.01)?;
    let mut files = Vec::new();
    let log = match log_dir {
        Some(dir) => {
            let path = dir.join("run.mcap");
            files.push(path.display().to_string());
            Some(open_swarm_log(world, &path, mcap)?)
        }
        None => None,
    };
    if let (Some(log), Some(tee)) = (&log, tee) {
        log.set_tee(tee);
    }
    let mut logs: Vec<Box<dyn LogSink + '_>> = match &log {
        Some(log) => log
            .sinks()
            .into_iter()
            .map(|s| Box::new(s) as Box<dyn LogSink + '_>)
            .collect(),
        None => (0..swarm.len())
            .map(|_| Box::new(NullSink) as Box<dyn LogSink>)
            .collect(),
    };
    let started = std::time::Instant::now();
    let mut sinks: Vec<&mut dyn LogSink> = logs
        .iter_mut()
        .map(|s| {
            // The box's object shortened to the borrow's (no coercion in `collect`).
            let sink: &mut dyn LogSink = &mut **s;
            sink
        })
        .collect();
    let mut step = 0u64;
    let result = (|| {
        while swarm.running() {
            if hooks.stop_requested() {
                swarm.interrupt(&mut sinks)?;
                break;
            }
            swarm.step_recorded(&mut sinks)?;
            step += 1;
            hooks.stepped(step, swarm.time_s());
        }
        Ok::<(), quadsim_sim::SimError>(())
    })();
    let mut finished = Ok(());
    for s in sinks.iter_mut() {
        if let Err(e) = s.finish() {
            finished = Err(e);
        }
    }
    result.map_err(|e| ExperimentError::Flight {
        context: format!(
            "running {}: the run stopped at t = {:.3} s",
            world.path().display(),
            swarm.time_s()
        ),
        source: Box::new(e),
    })?;
    finished.map_err(|e| {
        ExperimentError::write(
            format!("finishing the logs of {}", world.path().display()),
            e,
        )
    })?;
    Ok(SwarmReport {
        world: world.name().to_string(),
        path: world.path().display().to_string(),
        on_contact: world.config().on_contact,
        downwash: world.config().downwash,
        separation_certified: certificate.certified(),
        certified_margin: certificate.tightest().cloned(),
        summary: swarm.summary(started.elapsed().as_secs_f64()),
        files,
    })
}
