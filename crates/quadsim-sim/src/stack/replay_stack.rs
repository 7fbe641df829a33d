//! [`ReplayStack`]: a flight stack that plays a logged input sequence back, open loop.

use quadsim_core::{Command, FlatOutput, Telemetry};

use super::flight_stack::{FlightStack, PlantOutput, StackCommand};

/// Plays `commands` back open loop, command `i` from physics step `i · period_steps` on (each
/// held until the next; the last held to the end): a logged flight's rotor thrusts replayed from
/// its logged state, to see how far quadsim's physics carries it. No controller, no sensors; the
/// reference stays where the replay starts.
#[derive(Debug, Clone)]
pub struct ReplayStack {
    commands: Vec<Command>,
    period_steps: u64,
    reference: FlatOutput,
    telemetry: Telemetry,
}

impl ReplayStack {
    /// Plays `commands`, one every `period_steps` physics steps (at least 1), from `start` (the
    /// reference, held).
    pub fn new(commands: Vec<Command>, period_steps: u64, start: FlatOutput) -> Self {
        Self {
            commands,
            period_steps: period_steps.max(1),
            reference: start,
            telemetry: Telemetry::default(),
        }
    }
}

impl FlightStack for ReplayStack {
    fn name(&self) -> &str {
        "replay"
    }

    fn step(&mut self, plant: &PlantOutput<'_>) -> StackCommand {
        if !plant.step.is_multiple_of(self.period_steps) {
            return StackCommand::Hold;
        }
        let i = (plant.step / self.period_steps) as usize;
        match self.commands.get(i) {
            Some(command) if command.is_finite() => StackCommand::New(*command),
            Some(_) => StackCommand::NonFinite("a replayed command"),
            None => StackCommand::Hold,
        }
    }

    fn reference(&self) -> &FlatOutput {
        &self.reference
    }

    fn reads_ranges(&self, _step: u64) -> bool {
        false
    }

    fn advance(&mut self, _time_s: f64) {}

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }
}
