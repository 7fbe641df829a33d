use quadsim_core::VehicleState;

use crate::{ExternalForces, ModelBackend, RapierBackend};

/// The dynamics of a run, chosen per run (enum dispatch: no virtual call per step).
pub(crate) enum Dynamics {
    Rapier(Box<RapierBackend>),
    Model(Box<ModelBackend>),
}

impl Dynamics {
    pub(crate) fn state(&self) -> VehicleState {
        match self {
            Dynamics::Rapier(b) => b.state(),
            Dynamics::Model(b) => b.state(),
        }
    }

    pub(crate) fn step(&mut self, forces: &ExternalForces) {
        match self {
            Dynamics::Rapier(b) => b.step(forces),
            Dynamics::Model(b) => b.step(forces),
        }
    }
}
