use quadsim_core::VehicleState;

use crate::{ExternalForces, ModelBackend, RapierBackend};

/// The dynamics of a run, chosen per run (enum dispatch: no virtual call per step).
pub(crate) enum Dynamics {
    Rapier(Box<RapierBackend>),
    Model(Box<ModelBackend>),
    /// A body in a [`crate::Fleet`]'s shared rapier world: stepping only hands the forces over;
    /// the fleet steps the world and writes the new state back.
    Shared(Box<SharedBody>),
}

/// What a run in a fleet exchanges with the fleet's world every step.
pub(crate) struct SharedBody {
    pub(crate) state: VehicleState,
    pub(crate) forces: ExternalForces,
}

impl Dynamics {
    pub(crate) fn state(&self) -> VehicleState {
        match self {
            Dynamics::Rapier(b) => b.state(),
            Dynamics::Model(b) => b.state(),
            Dynamics::Shared(b) => b.state,
        }
    }

    pub(crate) fn step(&mut self, forces: &ExternalForces) {
        match self {
            Dynamics::Rapier(b) => b.step(forces),
            Dynamics::Model(b) => b.step(forces),
            Dynamics::Shared(b) => b.forces = *forces,
        }
    }
}
