//! One scenario flown to its end, logged and recorded.

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use quadsim_core::{EventLevel, LogEvent, LogSink, Tee};
use quadsim_log::Recording;
use quadsim_mcap::{McapOptions, McapSink};
use quadsim_metrics::{MetricsDefinition, PaperMetrics};
use quadsim_sim::StepStatus;
use quadsim_world::Scenario;

use super::live::LiveRun;
use crate::Failure;
use crate::progress::Progress;

/// The paper's metrics of a recorded run of `scenario`, with the documented definitions.
pub(crate) fn paper_metrics(scenario: &Scenario, recording: &Recording) -> PaperMetrics {
    PaperMetrics::compute(
        recording,
        scenario.model().mass_kg(),
        scenario.model().gravity_m_s2,
        scenario.funnels().as_ref(),
        &MetricsDefinition::default(),
    )
}

/// One flown scenario: its summary, metrics, recording and contacts.
pub(crate) struct Flight {
    /// The controller's name.
    pub(crate) controller: String,
    /// The simulation's summary.
    pub(crate) summary: quadsim_sim::RunSummary,
    /// The paper's metrics.
    pub(crate) metrics: PaperMetrics,
    /// Every contact with an obstacle.
    pub(crate) contacts: Vec<quadsim_sim::Contact>,
    /// The run, step by step.
    pub(crate) recording: Recording,
}

/// Flies `scenario`, recording in memory and, with `log`, into an MCAP file; hands `warnings` to
/// the log first. The log is finished whatever happens: completion, any outcome, an error, Ctrl-C.
pub(crate) fn fly(
    scenario: &Scenario,
    log: Option<(&Path, McapOptions)>,
    warnings: &[String],
    quiet: bool,
) -> Result<Flight, Failure> {
    fly_with(scenario, None, log, warnings, quiet, None)
}

/// [`fly`] with `controller` instead of the world's own (when given), and with `live` served to
/// the Foxglove app (the log's messages, paced).
pub(crate) fn fly_with(
    scenario: &Scenario,
    controller: Option<Box<dyn quadsim_core::Controller>>,
    log: Option<(&Path, McapOptions)>,
    warnings: &[String],
    quiet: bool,
    live: Option<&mut LiveRun>,
) -> Result<Flight, Failure> {
    let mut sim = match controller {
        Some(c) => scenario.simulation_with(c),
        None => scenario.simulation(),
    }
    .map_err(Failure::bad_input)?;
    let controller_name = sim.controller_name().to_string();
    let mut recording = Recording::with_capacity(scenario.config().total_steps() as usize + 1);
    let mut mcap = match log {
        Some((path, options)) => Some(open_log(scenario, path, options)?),
        None => None,
    };
    let pace = match (live, mcap.as_mut()) {
        (Some(live), Some(sink)) => {
            sink.set_tee(live.view.tee());
            Some(&live.pace)
        }
        _ => None,
    };
    let mut sink = Tee(&mut recording, mcap);
    let started = Instant::now();
    let result = (|| -> Result<(), quadsim_sim::SimError> {
        for w in warnings {
            sink.event(&LogEvent {
                time_s: 0.0,
                level: EventLevel::Warning,
                kind: "warning",
                message: w,
            })?;
        }
        let mut progress = Progress::new(scenario.name(), scenario.config().duration_s, quiet);
        let mut step = 0u64;
        loop {
            if crate::interrupt::requested() {
                sim.interrupt(&mut sink)?;
                break;
            }
            if let StepStatus::Finished(_) = sim.step_recorded(&mut sink)? {
                break;
            }
            step += 1;
            progress.update(step, sim.time_s());
            if let Some(pace) = pace {
                pace.wait(sim.time_s());
            }
        }
        progress.finish();
        Ok(())
    })();
    let finished = sink.finish();
    if let Err(e) = result {
        // A log that cannot be written (a full disk) stops the run where it failed; the log
        // keeps every complete chunk written before, and `quadsim inspect` reads it back.
        let stopped = format!(
            "running {}: the run stopped at t = {:.3} s",
            scenario.path().display(),
            sim.time_s()
        );
        let context = match log {
            Some((path, _)) if matches!(e, quadsim_sim::SimError::Log(_)) => format!(
                "{stopped}; what was written stays readable (`quadsim inspect {}`)",
                path.display()
            ),
            _ => stopped,
        };
        return Err(anyhow::Error::new(e).context(context).into());
    }
    finished.with_context(|| format!("finishing the log of {}", scenario.path().display()))?;
    let summary = sim.summary(started.elapsed().as_secs_f64());
    let metrics = paper_metrics(scenario, &recording);
    Ok(Flight {
        controller: controller_name,
        summary,
        metrics,
        contacts: sim.contacts().to_vec(),
        recording,
    })
}

/// Creates the MCAP log of `scenario` at `path`; an output folder that cannot be written is bad
/// input, refused before flying.
fn open_log(
    scenario: &Scenario,
    path: &Path,
    options: McapOptions,
) -> Result<McapSink<std::io::BufWriter<std::fs::File>>, Failure> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .with_context(|| {
                format!(
                    "--out: cannot create the run folder {}; allowed: a writable folder",
                    dir.display()
                )
            })
            .map_err(Failure::bad_input)?;
    }
    McapSink::create(path, &crate::log_setup::run_info(scenario), options)
        .with_context(|| format!("--out: cannot create {}", path.display()))
        .map_err(Failure::bad_input)
}
