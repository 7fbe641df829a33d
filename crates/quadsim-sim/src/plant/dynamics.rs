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

/// Whether a run has a world of its own or is a body of a shared one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sharing {
    /// Its own world (rapier) or its own integrator (model).
    Alone,
    /// A body of a [`crate::Fleet`]'s world: colliders off, obstacles met through quadsim's own
    /// obstacle world.
    Fleet,
    /// A vehicle of a [`crate::Swarm`]: colliders live in the swarm's world, which detects every
    /// contact (with obstacles and with the other vehicles).
    Swarm,
}

/// What a run in a fleet exchanges with the fleet's world every step.
pub(crate) struct SharedBody {
    pub(crate) state: VehicleState,
    pub(crate) forces: ExternalForces,
    /// Whether the shared world detects the contacts (a swarm's) rather than the run.
    pub(crate) contacts_in_world: bool,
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
