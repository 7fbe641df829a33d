//! [`fly_swarm`]: a swarm world flown to its end, logged to one MCAP file, every vehicle under
//! its name.

use std::path::Path;

use quadsim_core::{LogSink, NullSink};
use quadsim_mcap::{McapOptions, MessageTee, RunInfo, SwarmMcap};
use quadsim_sim::{SimulationBuilder, SwarmContactPolicy, SwarmSummary};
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

/// How [`fly_swarm`] flies a swarm world: its log, the live view, a bridge per vehicle.
#[derive(Default)]
pub struct SwarmFlightOptions<'a> {
    /// Write the swarm's log `run.mcap` in this folder ([`quadsim_mcap::SwarmMcap`]: vehicle
    /// `<name>` under `/<name>/…` and `<name>/base_link`; finished whatever happens).
    pub log_dir: Option<&'a Path>,
    /// How the log is written.
    pub mcap: McapOptions,
    /// A copy of every logged message (the live view); only with `log_dir`.
    pub tee: Option<Box<dyn MessageTee>>,
    /// A last change to vehicle `i`'s builder before the swarm is built (a bridge that wraps its
    /// flight stack: quadsim-ros2's `Ros2Attachment::apply`).
    pub prepare: Option<Box<dyn FnMut(usize, SimulationBuilder) -> SimulationBuilder + 'a>>,
    /// None, or one more sink per vehicle fed its records and events beside the log (a
    /// bridge's: quadsim-ros2's `Ros2Sink`); finished with it.
    pub sinks: Vec<Box<dyn LogSink + 'a>>,
}

impl std::fmt::Debug for SwarmFlightOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmFlightOptions")
            .field("log_dir", &self.log_dir)
            .field("mcap", &self.mcap)
            .field("tee", &self.tee.is_some())
            .field("prepare", &self.prepare.is_some())
            .field("sinks", &self.sinks.len())
            .finish()
    }
}

/// Each vehicle's part of `log`, or nothing.
fn log_sinks<'a>(
    log: Option<&'a SwarmMcap<std::io::BufWriter<std::fs::File>>>,
    vehicles: usize,
) -> Vec<Box<dyn LogSink + 'a>> {
    match log {
        Some(log) => log
            .sinks()
            .into_iter()
            .map(|s| Box::new(s) as Box<dyn LogSink + 'a>)
            .collect(),
        None => (0..vehicles)
            .map(|_| Box::new(NullSink) as Box<dyn LogSink + 'a>)
            .collect(),
    }
}

/// Flies `swarm` to its end into `sinks` (one per vehicle), stopping when `hooks` ask, and
/// finishes the sinks whatever happens: the flight's error first, then the sinks'.
fn fly_steps(
    swarm: &mut quadsim_sim::Swarm,
    sinks: &mut [&mut dyn LogSink],
    hooks: &dyn Hooks,
) -> (
    Result<(), quadsim_sim::SimError>,
    Result<(), quadsim_core::LogError>,
) {
    let mut step = 0u64;
    let flown = (|| {
        while swarm.running() {
            if hooks.stop_requested() {
                swarm.interrupt(sinks)?;
                break;
            }
            swarm.step_recorded(sinks)?;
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
    (flown, finished)
}

/// Flies `world` to its end as `options` say. `hooks` see the run's steps and may stop it
/// (every vehicle still flying then ends `interrupted`).
///
/// # Errors
/// [`ExperimentError::World`] for a swarm that cannot be built, [`ExperimentError::Output`] for
/// a log that cannot be created (before flying), [`ExperimentError::Flight`] for a log that could
/// not be written on the way.
pub fn fly_swarm(
    world: &SwarmWorld,
    options: SwarmFlightOptions<'_>,
    hooks: &dyn Hooks,
) -> Result<SwarmReport, ExperimentError> {
    let mut swarm = match options.prepare {
        Some(prepare) => world.swarm_with(prepare)?,
        None => world.swarm()?,
    };
    let certificate = world.separation(0.01)?;
    let mut files = Vec::new();
    let log = match options.log_dir {
        Some(dir) => {
            let path = dir.join("run.mcap");
            files.push(path.display().to_string());
            Some(open_swarm_log(world, &path, options.mcap)?)
        }
        None => None,
    };
    if let (Some(log), Some(tee)) = (&log, options.tee) {
        log.set_tee(tee);
    }
    // Each vehicle's log with its extra sink beside.
    let mut extras = options.sinks.into_iter();
    let mut boxed: Vec<Box<dyn LogSink + '_>> = log_sinks(log.as_ref(), swarm.len())
        .into_iter()
        .map(|l| Box::new(quadsim_core::Tee(l, extras.next())) as Box<dyn LogSink + '_>)
        .collect();
    let started = std::time::Instant::now();
    // The boxes' objects shortened to the borrows' (no coercion in `collect`).
    let mut sinks: Vec<&mut dyn LogSink> = boxed
        .iter_mut()
        .map(|s| {
            let sink: &mut dyn LogSink = &mut **s;
            sink
        })
        .collect();
    let (flown, finished) = fly_steps(&mut swarm, &mut sinks, hooks);
    flown.map_err(|e| ExperimentError::Flight {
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
