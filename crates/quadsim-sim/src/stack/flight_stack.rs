//! [`FlightStack`]: everything between the plant's truth and the command the plant gets — what
//! the controller sees and does. quadsim's own is [`crate::stack::OnboardStack`] (sensors, measurement
//! faults, estimator, range-finder noise, trajectory, controller); an autopilot in the loop
//! (software-in-the-loop firmware) is another implementation, and the plant does not change.

use quadsim_core::{
    AppliedInput, Command, Estimate, FlatOutput, RangeVec, SensorRecord, Telemetry, VehicleState,
};

use crate::EstimationSummary;

/// What the plant hands the flight stack at the start of every physics step: the truth, which a
/// stack passes through its sensors (or, without sensors, to its controller as it is).
#[derive(Debug, Clone, Copy)]
pub struct PlantOutput<'a> {
    /// The physics step that starts now (0 at the start of the run).
    pub step: u64,
    /// Its time, s.
    pub time_s: f64,
    /// The true state.
    pub state: &'a VehicleState,
    /// The range finder's true readings, m.
    pub ranges_m: &'a RangeVec,
    /// The input the rotors applied over the previous step.
    pub applied: &'a AppliedInput,
    /// The true images and scans the cameras and lidars took at this step (a stack's sensors
    /// add their noise: [`crate::stack::RayReadouts`]).
    pub frames: crate::RayFrames<'a>,
}

/// What a flight stack makes of a physics step.
#[derive(Debug, Clone, PartialEq)]
pub enum StackCommand {
    /// Nothing new: the plant holds the last command.
    Hold,
    /// A new command, held by the plant until the next.
    New(Command),
    /// The stack's command was not finite (what, in words): the run ends `non_finite` and nothing
    /// of this step is recorded.
    NonFinite(&'static str),
    /// The stack ends the run now with this outcome (an autopilot in the loop that went silent
    /// or restarted): the state of the step's start is recorded, with the last command held.
    End(quadsim_core::Outcome),
}

/// Everything the controller sees and does, stepped with the physics. [`crate::Simulation`]
/// calls [`FlightStack::step`] at the start of every physics step and
/// [`FlightStack::advance`] after it.
pub trait FlightStack: Send {
    /// The stack's name in tables and logs (the controller's).
    fn name(&self) -> &str;

    /// The physics step that starts with `plant`: sensors sample the truth and, when a control
    /// period is due, the controller makes a command.
    fn step(&mut self, plant: &PlantOutput<'_>) -> StackCommand;

    /// The reference the vehicle should be at now.
    fn reference(&self) -> &FlatOutput;

    /// Whether [`Self::step`] of physics step `step` reads the range finder (the simulation
    /// casts the rays only for a step whose readings someone reads). `true` unless the stack
    /// says otherwise.
    fn reads_ranges(&self, step: u64) -> bool {
        let _ = step;
        true
    }

    /// The physics has advanced to `time_s`: the reference moves on.
    fn advance(&mut self, time_s: f64);

    /// Brings [`Self::telemetry`] up to date: a stack may fill its telemetry only when it is
    /// asked for (most steps of most runs nobody reads it). Called before every read.
    fn refresh_telemetry(&mut self) {}

    /// The controller's telemetry as of the last [`Self::refresh_telemetry`].
    fn telemetry(&self) -> &Telemetry;

    /// The estimator's latest report (stacks with an estimator).
    fn estimate(&self) -> Option<&Estimate> {
        None
    }

    /// The state the estimator gives the controller now (stacks with an estimator).
    fn estimated_state(&self) -> Option<VehicleState> {
        None
    }

    /// The sensors' latest readings (stacks with sensors).
    fn sensors(&self) -> Option<&SensorRecord> {
        None
    }

    /// How well the estimator did so far (stacks with an estimator).
    fn estimation(&self) -> Option<EstimationSummary> {
        None
    }

    /// The cameras' and lidars' images and scans as the stack's sensors read them, noise
    /// included (stacks that read them): what the monitor records and a controller is shown.
    fn ray_readouts(&self) -> Option<&crate::RayReadouts> {
        None
    }
}
