use quadsim_core::{Command, ControlInput, Controller, Measurement, VehicleParams};

/// A controller made of a closure: open-loop input sequences for tests, or quick experiments.
///
/// ```
/// use quadsim_control::FnController;
/// use quadsim_core::prelude::*;
///
/// // Hover thrust for 2 kg, a small roll torque after one second.
/// let c = FnController::new("open_loop", |input: &ControlInput<'_>| {
///     let roll = if input.measurement.time_s > 1.0 { 0.01 } else { 0.0 };
///     Command::ThrustTorque { thrust_n: 2.0 * 9.81, torque_body: Vector3::new(roll, 0.0, 0.0) }
/// });
/// # let _ = c;
/// ```
pub struct FnController<F> {
    name: String,
    f: F,
}

impl<F> FnController<F>
where
    F: FnMut(&ControlInput<'_>) -> Command + Send,
{
    /// Wraps `f` under the name `name`.
    pub fn new(name: impl Into<String>, f: F) -> Self {
        Self {
            name: name.into(),
            f,
        }
    }
}

impl<F> Controller for FnController<F>
where
    F: FnMut(&ControlInput<'_>) -> Command + Send,
{
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self, _vehicle: &VehicleParams, _initial: &Measurement) {}

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        (self.f)(input)
    }
}
