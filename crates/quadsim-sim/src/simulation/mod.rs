use std::time::Instant;

use quadsim_core::{LogSink, LumpedDisturbance};

mod accessors;
pub(crate) mod construction;

use crate::monitor::Monitor;
use crate::plant::Plant;
use crate::stack::flight_stack::{FlightStack, PlantOutput, StackCommand};
use crate::{Outcome, RunSummary, SimError, SimulationConfig};

/// Whether a run goes on after a step.
#[derive(Debug, Clone, PartialEq)]
pub enum StepStatus {
    /// More steps to go.
    Running,
    /// The run has ended.
    Finished(Outcome),
}

/// One vehicle, one flight stack, flown for a fixed duration: a [`Plant`] (the true world), a
/// [`FlightStack`] (what the controller sees and does: [`crate::stack::OnboardStack`] unless the
/// builder is given another) and a monitor (the checks, the statistics, the outcome, the sink),
/// composed.
///
/// Each physics step: the flight stack gets the plant's truth and, when its control period is
/// due, makes a command (the controller sees the measurement, the reference and the input
/// applied during its previous period, never the disturbance); the plant's mixer allocates it and
/// holds it; the motors advance through their lag; the step's start is recorded; the plant's
/// dynamics step under every force; the reference moves on; the monitor checks the new state,
/// the plant settles (air, loads, contacts; the range readings are cast when read) and the
/// monitor decides whether the run goes on. The run stops early with [`Outcome::NonFinite`], [`Outcome::Collision`] or
/// [`Outcome::FlyAway`].
///
/// quadsim allocates nothing per step (rapier 0.36 does, twice: see docs/performance.md).
///
/// Built with [`Simulation::builder`]; flown to its end with [`Simulation::run`], or step by
/// step:
///
/// ```
/// use nalgebra::Vector3;
/// use quadsim_core::VehicleState;
/// use quadsim_sim::{Simulation, StepStatus};
///
/// let mut sim = Simulation::builder(quadsim_model::paper_quadrotor())
///     .controller(quadsim_control::GeometricController::default())
///     .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0)))
///     .duration_s(0.1)
///     .build()?;
/// let mut steps = 0;
/// while sim.step() == StepStatus::Running {
///     steps += 1;
/// }
/// assert_eq!(steps + 1, 100);
/// assert!((sim.time_s() - 0.1).abs() < 1e-12);
/// assert!(sim.outcome().unwrap().is_completed());
/// # Ok::<(), quadsim_sim::SimError>(())
/// ```
pub struct Simulation {
    config: SimulationConfig,
    dt_s: f64,
    step_index: u64,
    plant: Plant,
    stack: Box<dyn FlightStack>,
    monitor: Monitor,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("vehicle", &self.plant.model().name)
            .field("flight_stack", &self.stack.name())
            .field("step", &self.step_index)
            .finish_non_exhaustive()
    }
}

impl Simulation {
    fn finish(&mut self, outcome: Outcome) -> StepStatus {
        StepStatus::Finished(self.monitor.finish(outcome))
    }

    /// Advances by one physics step.
    pub fn step(&mut self) -> StepStatus {
        match self.step_recorded(&mut quadsim_core::NullSink) {
            Ok(status) => status,
            Err(_) => unreachable!("the null sink never fails"),
        }
    }

    /// Advances by one physics step and hands `sink` the record of the step's start: the state at
    /// `t_k`, the reference, the controller's telemetry of its update at `t_k` (or the held one),
    /// the input applied over `[t_k, t_k+1]`, and the disturbances acting over it. When the run ends
    /// here, the final state is recorded too (with the last input held).
    ///
    /// Events go to the sink too: each contact that begins (with `on_collision = "continue"`) and,
    /// once, the outcome, after the final record.
    pub fn step_recorded(&mut self, sink: &mut dyn LogSink) -> Result<StepStatus, SimError> {
        if let Some(outcome) = self.monitor.outcome() {
            return Ok(StepStatus::Finished(outcome.clone()));
        }
        let status = match self.before_physics(sink)? {
            Some(status) => status,
            None => {
                self.plant.step_physics();
                self.after_physics(sink)?
            }
        };
        self.report_events(sink)?;
        Ok(status)
    }

    /// Ends the run now with [`Outcome::Interrupted`] (Ctrl-C): records the current state, reports
    /// the outcome, and leaves the sink to be finished. Does nothing to a run that has ended.
    pub fn interrupt(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        let time_s = self.time_s();
        self.end_with(Outcome::Interrupted { time_s }, sink)
    }

    /// Ends the run now with `outcome` (decided outside it: a swarm's contact): records the
    /// current state and reports the outcome. Does nothing to a run that has ended.
    pub(crate) fn end_with(
        &mut self,
        outcome: Outcome,
        sink: &mut dyn LogSink,
    ) -> Result<(), SimError> {
        if self.monitor.outcome().is_some() {
            return Ok(());
        }
        self.finish(outcome);
        self.record(sink)?;
        self.report_events(sink)
    }

    fn report_events(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        let t = self.time_s();
        self.monitor.report_events(sink, t, &self.plant)
    }

    /// The first half of a step of a run in a fleet; the fleet then steps its world, writes the
    /// new state back ([`Plant::shared_body`]) and calls [`Self::end_shared_step`]. `Some` when
    /// the run has ended here (or had before).
    pub(crate) fn begin_shared_step(
        &mut self,
        sink: &mut dyn LogSink,
    ) -> Result<Option<StepStatus>, SimError> {
        if let Some(outcome) = self.monitor.outcome() {
            return Ok(Some(StepStatus::Finished(outcome.clone())));
        }
        let status = self.before_physics(sink)?;
        if status.is_some() {
            self.report_events(sink)?;
        } else {
            // A shared body only hands its forces over: the fleet steps the world.
            self.plant.step_physics();
        }
        Ok(status)
    }

    /// The second half of a step of a run in a fleet.
    pub(crate) fn end_shared_step(
        &mut self,
        sink: &mut dyn LogSink,
    ) -> Result<StepStatus, SimError> {
        let status = self.after_physics(sink)?;
        self.report_events(sink)?;
        Ok(status)
    }

    /// The plant, for a fleet to exchange a shared body's state and forces.
    pub(crate) fn plant_mut(&mut self) -> &mut Plant {
        &mut self.plant
    }

    /// The first half of a step: the flight stack, the plant's actuators, the record of the
    /// step's start. `Some` when the run ends here.
    fn before_physics(&mut self, sink: &mut dyn LogSink) -> Result<Option<StepStatus>, SimError> {
        let t = self.time_s();
        self.plant.render_vision(self.step_index, t);
        if sink.takes_records() || self.stack.reads_ranges(self.step_index) {
            self.plant.refresh_ranges();
        }
        let plant = PlantOutput {
            step: self.step_index,
            time_s: t,
            state: self.plant.state(),
            ranges_m: self.plant.refreshed_ranges_m(),
            applied: self.plant.applied(),
            frames: self.plant.frames(self.step_index),
        };
        match self.stack.step(&plant) {
            StackCommand::Hold => {}
            StackCommand::New(command) => self.plant.command(&command),
            StackCommand::NonFinite(what) => {
                // Nothing of this step is recorded: its telemetry may hold the NaN.
                return Ok(Some(self.finish(Outcome::NonFinite { time_s: t, what })));
            }
            StackCommand::End(outcome) => {
                let status = self.finish(outcome);
                self.record(sink)?;
                return Ok(Some(status));
            }
        }
        self.plant.actuate(t);
        self.monitor.saturated(self.plant.saturated());
        self.record(sink)?;
        if sink.takes_records()
            && let (Some(vision), Some(readouts)) = (self.plant.vision(), self.stack.ray_readouts())
        {
            let frames = readouts.frames_at(vision, self.step_index);
            self.monitor.record_ray_frames(frames, sink)?;
        }
        Ok(None)
    }

    /// The second half of a step, after the physics: the new state, the reference, the checks.
    fn after_physics(&mut self, sink: &mut dyn LogSink) -> Result<StepStatus, SimError> {
        self.step_index += 1;
        let t = self.time_s();
        let state = *self.plant.read_state();
        self.stack.advance(t);
        if let Some(outcome) = self.monitor.check_state(t, &state, self.stack.reference()) {
            return Ok(StepStatus::Finished(outcome));
        }
        let collision = self.plant.settle(t);
        let status = match self
            .monitor
            .check_end(self.step_index, t, self.plant.state(), collision)
        {
            Some(outcome) => StepStatus::Finished(outcome),
            None => StepStatus::Running,
        };
        if status != StepStatus::Running {
            self.record(sink)?;
        }
        Ok(status)
    }

    fn record(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        self.monitor.record(
            sink,
            self.step_index,
            self.time_s(),
            &mut self.plant,
            self.stack.as_mut(),
        )
    }

    /// Flies the run to its end, recording every step into `sink` (from the initial state to the
    /// final one), and finishes the sink whatever the outcome.
    pub fn run(&mut self, sink: &mut dyn LogSink) -> Result<RunSummary, SimError> {
        let started = Instant::now();
        let result = self.run_steps(sink);
        let finished = sink.finish();
        result?;
        finished?;
        Ok(self.summary(started.elapsed().as_secs_f64()))
    }

    fn run_steps(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        while let StepStatus::Running = self.step_recorded(sink)? {}
        Ok(())
    }

    /// The summary of the run so far.
    pub fn summary(&self, wall_time_s: f64) -> RunSummary {
        self.monitor.summary(
            self.step_index,
            self.time_s(),
            self.plant.state(),
            self.stack.as_ref(),
            wall_time_s,
        )
    }

    /// The true lumped disturbance now (computed when asked: the run itself never needs it).
    pub fn lumped_disturbance(&self) -> LumpedDisturbance {
        self.plant.lumped()
    }
}
