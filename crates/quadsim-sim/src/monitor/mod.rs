//! [`Monitor`]: what watches a run — the tracking statistics, saturation, the non-finite,
//! collision and fly-away checks, the outcome — and the only part of it that writes to a
//! [`LogSink`].

pub(crate) mod run_summary;

use quadsim_core::{EventLevel, FlatOutput, LogEvent, LogSink, Outcome, StepRecord, VehicleState};

use crate::plant::Plant;
use crate::stack::flight_stack::FlightStack;
use crate::{Bounds, RunSummary, SimError};

/// Running statistics of `|p − r|`.
#[derive(Debug, Clone, Copy, Default)]
struct ErrorStats {
    max_m: f64,
    sum_squares: f64,
    count: u64,
    last_m: f64,
}

impl ErrorStats {
    fn add(&mut self, error_m: f64) {
        self.max_m = self.max_m.max(error_m);
        self.sum_squares += error_m * error_m;
        self.count += 1;
        self.last_m = error_m;
    }
}

/// The checks and the bookkeeping of one run.
pub(crate) struct Monitor {
    stats: ErrorStats,
    saturated_steps: u64,
    outcome: Option<Outcome>,
    /// Contacts already handed to a sink as events.
    contacts_reported: usize,
    total_steps: u64,
    bounds: Option<Bounds>,
}

impl Monitor {
    /// A monitor of a run of `total_steps` steps kept inside `bounds`, starting at `state` with
    /// the reference `reference`.
    pub(crate) fn new(
        total_steps: u64,
        bounds: Option<Bounds>,
        state: &VehicleState,
        reference: &FlatOutput,
    ) -> Self {
        let mut stats = ErrorStats::default();
        stats.add((state.position_world - reference.position_world).norm());
        Self {
            stats,
            saturated_steps: 0,
            outcome: None,
            contacts_reported: 0,
            total_steps,
            bounds,
        }
    }

    /// The outcome, once the run has ended.
    pub(crate) fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// Ends the run with `outcome`.
    pub(crate) fn finish(&mut self, outcome: Outcome) -> Outcome {
        self.outcome = Some(outcome.clone());
        outcome
    }

    /// Counts a step whose command saturated a rotor.
    pub(crate) fn saturated(&mut self, saturated: bool) {
        self.saturated_steps += u64::from(saturated);
    }

    /// After the physics reached step `step` at `t_s` with the plant in `state` and the
    /// reference at `reference`: the error statistics (a non-finite state ends the run and is
    /// not counted).
    pub(crate) fn check_state(
        &mut self,
        t_s: f64,
        state: &VehicleState,
        reference: &FlatOutput,
    ) -> Option<Outcome> {
        if !state.is_finite() {
            // A non-finite state is never handed to a sink: what is logged stays readable.
            return Some(self.finish(Outcome::NonFinite {
                time_s: t_s,
                what: "vehicle state",
            }));
        }
        self.stats
            .add((state.position_world - reference.position_world).norm());
        None
    }

    /// After the plant settled at step `step` (`t_s`): a collision it reported, a fly-away, or the
    /// end of the run.
    pub(crate) fn check_end(
        &mut self,
        step: u64,
        t_s: f64,
        state: &VehicleState,
        collision: Option<Outcome>,
    ) -> Option<Outcome> {
        if let Some(outcome) = collision {
            return Some(self.finish(outcome));
        }
        if let Some(bounds) = &self.bounds
            && !bounds.contains(&state.position_world)
        {
            let p = state.position_world;
            return Some(self.finish(Outcome::FlyAway {
                time_s: t_s,
                position_world: [p.x, p.y, p.z],
            }));
        }
        (step >= self.total_steps).then(|| self.finish(Outcome::Completed))
    }

    /// Hands `sink` the record of step `step` at `t_s`: nothing (and nothing of it is computed:
    /// the controller's telemetry, the true lumped disturbance) for a sink that takes no records.
    pub(crate) fn record(
        &self,
        sink: &mut dyn LogSink,
        step: u64,
        t_s: f64,
        plant: &mut Plant,
        stack: &mut dyn FlightStack,
    ) -> Result<(), SimError> {
        if !sink.takes_records() {
            return Ok(());
        }
        plant.refresh_ranges();
        let lumped = plant.lumped();
        stack.refresh_telemetry();
        sink.record(&StepRecord {
            step,
            time_s: t_s,
            state: plant.state(),
            reference: stack.reference(),
            applied: plant.applied(),
            disturbance: plant.disturbance(),
            lumped: &lumped,
            ranges_m: plant.refreshed_ranges_m(),
            telemetry: stack.telemetry(),
            estimate: stack.estimate(),
            sensors: stack.sensors(),
        })?;
        Ok(())
    }

    /// Writes the images and scans the stack's sensors read at this step.
    pub(crate) fn record_ray_frames<'a>(
        &self,
        frames: impl Iterator<Item = quadsim_core::SensorFrame<'a>>,
        sink: &mut dyn LogSink,
    ) -> Result<(), SimError> {
        for frame in frames {
            match frame {
                quadsim_core::SensorFrame::Depth(image) => sink.depth_image(&image)?,
                quadsim_core::SensorFrame::Cloud(cloud) => sink.point_cloud(&cloud)?,
            }
        }
        Ok(())
    }

    /// Hands `sink` each contact that began since the last call and, once the run has ended, its
    /// outcome (at `t_s`).
    pub(crate) fn report_events(
        &mut self,
        sink: &mut dyn LogSink,
        t_s: f64,
        plant: &Plant,
    ) -> Result<(), SimError> {
        let contacts = plant.contacts();
        for c in &contacts[self.contacts_reported..] {
            let message = format!(
                "contact with {} at t = {:.3} s at ({:.2}, {:.2}, {:.2}) m, depth {:.4} m",
                c.obstacle,
                c.time_s,
                c.point_world[0],
                c.point_world[1],
                c.point_world[2],
                c.depth_m
            );
            sink.event(&LogEvent {
                time_s: c.time_s,
                level: EventLevel::Warning,
                kind: "contact",
                message: &message,
            })?;
        }
        self.contacts_reported = contacts.len();
        if let Some(outcome) = &self.outcome {
            sink.outcome(outcome)?;
            let message = format!("outcome: {outcome}");
            sink.event(&LogEvent {
                time_s: t_s,
                level: if outcome.is_completed() {
                    EventLevel::Info
                } else {
                    EventLevel::Error
                },
                kind: "outcome",
                message: &message,
            })?;
        }
        Ok(())
    }

    /// The summary of the run so far, ended at step `steps` (`t_s`) with the plant at `state`.
    pub(crate) fn summary(
        &self,
        steps: u64,
        t_s: f64,
        state: &VehicleState,
        stack: &dyn FlightStack,
        wall_time_s: f64,
    ) -> RunSummary {
        let p = state.position_world;
        let s = &self.stats;
        RunSummary {
            outcome: self.outcome.clone().unwrap_or(Outcome::Completed),
            sim_time_s: t_s,
            steps,
            wall_time_s,
            final_position_error_m: s.last_m,
            max_position_error_m: s.max_m,
            rms_position_error_m: (s.sum_squares / s.count.max(1) as f64).sqrt(),
            saturated_steps: self.saturated_steps,
            final_position_world: [p.x, p.y, p.z],
            estimation: stack.estimation(),
        }
    }
}
