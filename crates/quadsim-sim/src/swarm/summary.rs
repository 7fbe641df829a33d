//! [`SwarmSummary`]: what a swarm's run did, a row per vehicle.

use serde::Serialize;

use super::{Separation, SwarmContact};
use crate::RunSummary;

/// One vehicle's row of a swarm's summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleSummary {
    /// The vehicle's name.
    pub name: String,
    /// Its run's summary.
    #[serde(flatten)]
    pub summary: RunSummary,
}

/// What a swarm's run did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwarmSummary {
    /// A row per vehicle, in the swarm's order.
    pub vehicles: Vec<VehicleSummary>,
    /// Every contact that began, in order.
    pub contacts: Vec<SwarmContact>,
    /// The closest two vehicles came (none with one vehicle).
    pub smallest_separation: Option<Separation>,
    /// Simulated time flown, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
}
