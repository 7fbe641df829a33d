//! [`fly`]: one scenario flown to its end, recorded in memory and, when asked, logged to MCAP.

use std::path::Path;
use std::time::Instant;

use quadsim_core::{Controller, EventLevel, LogEvent, LogSink, Tee};
use quadsim_log::Recording;
use quadsim_mcap::{McapOptions, McapSink, MessageTee};
use quadsim_metrics::{MetricsDefinition, PaperMetrics};
use quadsim_sim::{SimError, SimulationBuilder, StepStatus};
use quadsim_world::Scenario;

use crate::{ExperimentError, Hooks};

/// The paper's metrics of a recorded run of `scenario`, with the documented definitions.
pub fn paper_metrics(scenario: &Scenario, recording: &Recording) -> PaperMetrics {
    PaperMetrics::compute(
        recording,
        scenario.model().mass_kg(),
        scenario.model().gravity_m_s2,
        scenario.funnels().as_ref(),
        &MetricsDefinition::default(),
    )
}

/// One flown scenario: its summary, metrics, recording and contacts.
#[derive(Debug)]
pub struct Flight {
    /// The controller's name.
    pub controller: String,
    /// The simulation's summary.
    pub summary: quadsim_sim::RunSummary,
    /// The paper's metrics.
    pub metrics: PaperMetrics,
    /// Every contact with an obstacle.
    pub contacts: Vec<quadsim_sim::Contact>,
    /// The run, step by step.
    pub recording: Recording,
}

/// How [`fly`] flies a scenario.
#[derive(Default)]
pub struct FlightOptions<'a> {
    /// This controller instead of the world's own.
    pub controller: Option<Box<dyn Controller>>,
    /// An MCAP log at this path, with these options.
    pub log: Option<(&'a Path, McapOptions)>,
    /// Warnings handed to the log first (the world's, the preflight's).
    pub warnings: &'a [String],
    /// A copy of every logged message (the live view); only with `log`.
    pub tee: Option<Box<dyn MessageTee>>,
    /// This flight stack (an autopilot in the loop) instead of the world's controller, sensors
    /// and estimator; the world's plant, obstacles and reference stay.
    pub flight_stack: Option<Box<dyn quadsim_sim::stack::FlightStack>>,
    /// A last change to the world's builder before the run is built (a bridge that wraps the
    /// flight stack: quadsim-ros2's `Ros2Attachment::apply`).
    pub prepare: Option<Box<dyn FnOnce(SimulationBuilder) -> SimulationBuilder + 'a>>,
    /// One more sink fed every record and event beside the recording and the log (a bridge's:
    /// quadsim-ros2's `Ros2Sink`); finished with them.
    pub sink: Option<&'a mut dyn LogSink>,
}

/// Flies `scenario` as `options` say, recording in memory. The log is finished whatever
/// happens: completion, any outcome, an error, a stop asked by `hooks` (outcome `interrupted`).
///
/// # Errors
/// [`ExperimentError::World`] for a scenario that cannot be built, [`ExperimentError::Output`]
/// for a log that cannot be created (before flying), [`ExperimentError::Flight`] for a log that
/// could not be written on the way (what was written stays readable).
pub fn fly(
    scenario: &Scenario,
    options: FlightOptions<'_>,
    hooks: &dyn Hooks,
) -> Result<Flight, ExperimentError> {
    let stack_name = options.flight_stack.as_ref().map(|s| s.name().to_string());
    let builder = match (options.flight_stack, options.controller) {
        (Some(stack), _) => scenario.builder().flight_stack_boxed(stack),
        (None, Some(c)) => scenario.builder().controller(c),
        (None, None) => scenario.builder(),
    };
    let builder = match options.prepare {
        Some(prepare) => prepare(builder),
        None => builder,
    };
    let mut sim = scenario.located(builder.build())?;
    let controller = sim.controller_name().to_string();
    let mut recording = Recording::with_capacity(scenario.config().total_steps() as usize + 1);
    let mut mcap = match options.log {
        Some((path, mcap_options)) => Some(open_log(
            scenario,
            path,
            mcap_options,
            stack_name.as_deref(),
        )?),
        None => None,
    };
    if let (Some(tee), Some(sink)) = (options.tee, mcap.as_mut()) {
        sink.set_tee(tee);
    }
    let mut sink = Tee(Tee(&mut recording, mcap), options.sink);
    let started = Instant::now();
    let result = fly_steps(&mut sim, &mut sink, options.warnings, hooks);
    let finished = sink.finish();
    if let Err(e) = result {
        // A log that cannot be written (a full disk) stops the run where it failed; the log
        // keeps every complete chunk written before, and `quadsim inspect` reads it back.
        let stopped = format!(
            "running {}: the run stopped at t = {:.3} s",
            scenario.path().display(),
            sim.time_s()
        );
        let context = match options.log {
            Some((path, _)) if matches!(e, SimError::Log(_)) => format!(
                "{stopped}; what was written stays readable (`quadsim inspect {}`)",
                path.display()
            ),
            _ => stopped,
        };
        return Err(ExperimentError::Flight {
            context,
            source: Box::new(e),
        });
    }
    finished.map_err(|e| {
        ExperimentError::write(
            format!("finishing the log of {}", scenario.path().display()),
            e,
        )
    })?;
    let summary = sim.summary(started.elapsed().as_secs_f64());
    let metrics = paper_metrics(scenario, &recording);
    Ok(Flight {
        controller,
        summary,
        metrics,
        contacts: sim.contacts().to_vec(),
        recording,
    })
}

/// Creates the MCAP log of `scenario` at `path`; an output folder that cannot be written is bad
/// input, refused before flying.
/// The run's steps into `sink`, the warnings first, until it ends or `hooks` stop it.
fn fly_steps(
    sim: &mut quadsim_sim::Simulation,
    sink: &mut dyn LogSink,
    warnings: &[String],
    hooks: &dyn Hooks,
) -> Result<(), SimError> {
    for w in warnings {
        sink.event(&LogEvent {
            time_s: 0.0,
            level: EventLevel::Warning,
            kind: "warning",
            message: w,
        })?;
    }
    let mut step = 0u64;
    loop {
        if hooks.stop_requested() {
            sim.interrupt(sink)?;
            break;
        }
        if let StepStatus::Finished(_) = sim.step_recorded(sink)? {
            break;
        }
        step += 1;
        hooks.stepped(step, sim.time_s());
    }
    Ok(())
}

/// Creates the folder `path` is to be written in.
pub(crate) fn create_run_folder(path: &Path) -> Result<(), ExperimentError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|source| ExperimentError::Output {
            context: format!(
                "--out: cannot create the run folder {}; allowed: a writable folder",
                dir.display()
            ),
            source: source.into(),
        })?;
    }
    Ok(())
}

pub(crate) fn open_log(
    scenario: &Scenario,
    path: &Path,
    options: McapOptions,
    stack_name: Option<&str>,
) -> Result<McapSink<std::io::BufWriter<std::fs::File>>, ExperimentError> {
    create_run_folder(path)?;
    let mut info = crate::log_info::run_info(scenario);
    if let Some(name) = stack_name {
        // An autopilot in the loop flies, not the world's controller.
        info.controller = name.to_string();
    }
    McapSink::create(path, &info, options).map_err(|source| ExperimentError::Output {
        context: format!("--out: cannot create {}", path.display()),
        source: source.into(),
    })
}
