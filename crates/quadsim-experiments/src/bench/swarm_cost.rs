//! What contacts cost many vehicles in one world: a swarm of N vehicles of a world (each hovering
//! at its place of a 2.5 m grid, every collider live, the ground) against the contact-free fleet
//! of the same vehicles, µs per vehicle-step, for each N.

use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Obstacle, ObstacleShape, VehicleState};
use quadsim_sim::{Fleet, SimulationBuilder, Swarm};
use quadsim_world::Scenario;
use serde::Serialize;

use super::AllocationCounter;
use super::timing::{Timed, timed, world_error};
use crate::ExperimentError;

/// One swarm size's figures.
#[derive(Debug, Clone, Serialize)]
pub struct SwarmCost {
    /// Vehicles in the world.
    pub vehicles: usize,
    /// Steps of the whole swarm timed.
    pub steps: u64,
    /// The swarm (contacts on): µs per vehicle-step, the fastest of the repeats.
    pub contacts_on_us_per_vehicle_step: f64,
    /// The contact-free fleet of the same vehicles: µs per vehicle-step.
    pub fleet_us_per_vehicle_step: f64,
    /// Heap allocations per swarm step (rapier's included); `None` when not counted.
    pub allocations_per_step: Option<f64>,
}

/// Vehicle `k` of `n` of `scenario`: its run hovering at its place of a square grid 2.5 m apart,
/// 2 m up, without a fly-away box, long enough not to end while timed.
pub fn grid_vehicle(scenario: &Scenario, k: usize, n: usize) -> SimulationBuilder {
    let side = (n as f64).sqrt().ceil() as usize;
    let place = Vector3::new(2.5 * (k % side) as f64, 2.5 * (k / side) as f64, 2.0);
    scenario
        .builder()
        .initial_state(VehicleState::at_rest(place))
        .trajectory(FlatOutput::stationary(place, 0.0))
        .bounds(None)
        .obstacles([])
        .duration_s(1.0e5)
}

/// A swarm of `n` grid vehicles of `scenario` over the ground.
pub fn grid_swarm(scenario: &Scenario, n: usize) -> Result<Swarm, quadsim_sim::SimError> {
    let ground = Obstacle {
        name: "ground".into(),
        pose_world: nalgebra::Isometry3::identity(),
        shape: ObstacleShape::Ground,
        friction: 0.5,
        restitution: 0.0,
    };
    let mut builder = Swarm::builder().obstacles([ground]);
    for k in 0..n {
        builder = builder.vehicle(format!("v{k}"), grid_vehicle(scenario, k, n));
    }
    builder.build()
}

/// The contact-free fleet of the same `n` grid vehicles.
pub fn grid_fleet(scenario: &Scenario, n: usize) -> Result<Fleet, quadsim_sim::SimError> {
    let runs = (0..n)
        .map(|k| grid_vehicle(scenario, k, n).shared().build())
        .collect::<Result<Vec<_>, _>>()?;
    Fleet::new(runs)
}

/// Measures the swarm and the fleet of `scenario`'s vehicle for each size of `sizes`, each
/// over `steps` steps (fewer for the largest: at most 2·10⁶ vehicle-steps), `repeat` times
/// interleaved, the fastest kept.
pub fn swarm_costs(
    count: AllocationCounter,
    scenario: &Scenario,
    sizes: &[usize],
    steps: u64,
    repeat: u64,
) -> Result<Vec<SwarmCost>, ExperimentError> {
    let mut out = Vec::with_capacity(sizes.len());
    for &n in sizes {
        let steps = steps.min((2_000_000 / n.max(1)) as u64).max(10);
        let mut swarm = grid_swarm(scenario, n).map_err(|e| world_error(scenario, e))?;
        let mut fleet = grid_fleet(scenario, n).map_err(|e| world_error(scenario, e))?;
        let per = |t: Timed| t.1 * 1e6 / (t.0.max(1) as f64 * n as f64);
        let (mut best_swarm, mut best_fleet, mut allocations) =
            (f64::INFINITY, f64::INFINITY, None);
        for _ in 0..repeat {
            let flight = |e| world_error(scenario, e);
            let s = timed(count, || swarm.step().map(|_| true).map_err(flight), steps)?;
            let f = timed(count, || fleet.step().map(|_| true).map_err(flight), steps)?;
            best_swarm = best_swarm.min(per(s));
            best_fleet = best_fleet.min(per(f));
            allocations = s.2.map(|a| a as f64 / s.0.max(1) as f64);
        }
        out.push(SwarmCost {
            vehicles: n,
            steps,
            contacts_on_us_per_vehicle_step: best_swarm,
            fleet_us_per_vehicle_step: best_fleet,
            allocations_per_step: allocations,
        });
    }
    Ok(out)
}
