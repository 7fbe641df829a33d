use crate::{
    AppliedInput, Command, FlatOutput, Measurement, SensorFrame, Telemetry, VehicleParams,
};

/// Everything a controller is given at one update.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// The control period, s (the time since the previous update).
    pub dt_s: f64,
    /// The latest measurement.
    pub measurement: &'a Measurement,
    /// The reference at the measurement's time.
    pub reference: &'a FlatOutput,
    /// What the actuators produced during the previous control period.
    pub applied: &'a AppliedInput,
}

/// A flight controller. The simulator calls [`Controller::update`] at the controller's declared rate
/// and holds the command until the next update.
///
/// ```
/// use quadsim_core::prelude::*;
///
/// /// Holds the hover thrust and no torque.
/// struct HoverThrust { thrust_n: f64 }
///
/// impl Controller for HoverThrust {
///     fn name(&self) -> &str { "hover_thrust" }
///     fn reset(&mut self, vehicle: &VehicleParams, _initial: &Measurement) {
///         self.thrust_n = vehicle.hover_thrust_n();
///     }
///     fn update(&mut self, _input: &ControlInput<'_>) -> Command {
///         Command::ThrustTorque { thrust_n: self.thrust_n, torque_body: Vector3::zeros() }
///     }
/// }
/// ```
pub trait Controller: Send {
    /// A short name for tables and logs.
    fn name(&self) -> &str;

    /// Checks, before a run starts, that the controller can fly from `initial` towards `reference`
    /// (a funnel controller refuses an initial error outside its funnel). The default accepts.
    fn check_start(
        &self,
        _vehicle: &VehicleParams,
        _initial: &Measurement,
        _reference: &FlatOutput,
    ) -> Result<(), StartRefused> {
        Ok(())
    }

    /// Prepares a new run: forget all internal state. Called once before the first update.
    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement);

    /// The one mutation point: reads the input, updates internal state, returns the command.
    fn update(&mut self, input: &ControlInput<'_>) -> Command;

    /// Reports internal signals (funnel bounds, estimates, surfaces) for logging. Read-only.
    fn telemetry(&self, _out: &mut Telemetry) {}

    /// Shown each image and scan of the vehicle's depth cameras and lidars at the physics step
    /// it is taken, before that step's update (if one is due): a controller that flies by what
    /// it sees keeps what it needs of it (the frame is borrowed for the call). Ignored by
    /// default.
    fn observe(&mut self, _frame: &SensorFrame<'_>) {}

    /// Whether [`Self::update`] reads the range finder (`input.measurement.ranges_m`). The
    /// default says yes; a controller that never looks at the ranges says no, and then the
    /// range finder's rays are not cast for it (only for the steps a log records). Answer
    /// honestly: a controller that says no and reads them anyway sees stale ranges.
    fn reads_ranges(&self) -> bool {
        true
    }
}

/// A controller's refusal to start a run, with its reason (which names the axis and the numbers).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("controller {controller} refuses to start: {reason}")]
pub struct StartRefused {
    /// The controller's name.
    pub controller: String,
    /// Why.
    pub reason: String,
}

/// Any controller, boxed: what [`Controller`]-taking builders accept (`.controller(MyPd::new())`
/// as well as an already boxed one).
impl<C: Controller + 'static> From<C> for Box<dyn Controller> {
    fn from(controller: C) -> Self {
        Box::new(controller)
    }
}
