//! The controller inside an environment's simulation: the policy's latest action, mapped to a
//! command, alone or added to the world's own controller's command.

use std::sync::{Arc, Mutex};

use quadsim_core::{Command, ControlInput, Controller, Measurement, Telemetry, VehicleParams};

use crate::{ActionKind, ActionMap};

/// The action the next control update applies, shared between the environment and its
/// controller.
pub(crate) type ActionSlot = Arc<Mutex<Vec<f64>>>;

pub(crate) struct GymController {
    pub(crate) map: ActionMap,
    pub(crate) slot: ActionSlot,
    /// The world's own controller (residual actions).
    pub(crate) inner: Option<Box<dyn Controller>>,
}

impl Controller for GymController {
    fn name(&self) -> &str {
        match self.map.kind() {
            ActionKind::Residual => "policy (residual)",
            _ => "policy",
        }
    }

    fn check_start(
        &self,
        vehicle: &VehicleParams,
        initial: &Measurement,
        reference: &quadsim_core::FlatOutput,
    ) -> Result<(), quadsim_core::StartRefused> {
        match &self.inner {
            Some(c) => c.check_start(vehicle, initial, reference),
            None => Ok(()),
        }
    }

    fn reset(&mut self, vehicle: &VehicleParams, initial: &Measurement) {
        if let Some(c) = &mut self.inner {
            c.reset(vehicle, initial);
        }
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let action = self.slot.lock().unwrap_or_else(|e| e.into_inner());
        let own = self.map.command(&action);
        drop(action);
        let Some(inner) = &mut self.inner else {
            return own;
        };
        match (inner.update(input), own) {
            (
                Command::ThrustTorque {
                    thrust_n,
                    torque_body,
                },
                Command::ThrustTorque {
                    thrust_n: dt,
                    torque_body: dtau,
                },
            ) => Command::ThrustTorque {
                thrust_n: thrust_n + dt,
                torque_body: torque_body + dtau,
            },
            // A controller commanding rotor thrusts directly takes no residual.
            (command, _) => command,
        }
    }

    fn telemetry(&self, out: &mut Telemetry) {
        if let Some(c) = &self.inner {
            c.telemetry(out);
        }
    }

    fn observe(&mut self, frame: &quadsim_core::SensorFrame<'_>) {
        if let Some(c) = &mut self.inner {
            c.observe(frame);
        }
    }
}
