//! [`Swarm`]: many vehicles in one rapier world, touching each other and the obstacles, each with
//! its own flight stack; what a contact does is the swarm's policy.

mod builder;
mod contacts;
mod separation;
mod summary;

pub use builder::SwarmBuilder;
pub use contacts::{Party, SwarmContact, SwarmContactPolicy};
pub use separation::Separation;
pub use summary::{SwarmSummary, VehicleSummary};

use nalgebra::Vector3;
use quadsim_core::{LogSink, NullSink, Outcome};
use quadsim_model::Downwash;
use rapier3d_f64::prelude::*;

use std::sync::Arc;

use crate::fleet::Sinks;
use crate::plant::rapier_backend::{BodyForces, body_for_forces, body_state};
use crate::plant::vision::{Item, MovingBodies};
use crate::{SimError, Simulation, StepStatus};
use contacts::{ContactWatch, Owner};
use separation::SeparationWatch;

/// Vehicles flying together in one rapier world. Each is a [`Simulation`] of its own (its
/// controller, trajectory, sensors, faults, checks and log), its rigid body and colliders in the
/// swarm's world: vehicles collide with each other and with the obstacles (rapier's contact
/// response), and every contact that begins is found there and named by both parties
/// ([`SwarmContact`]). What happens then is the swarm's [`SwarmContactPolicy`]: the whole run
/// ends, the vehicles in the contact drop out, or everything flies on.
///
/// With [`SwarmBuilder::downwash`], a vehicle's wake pushes down the vehicles below it
/// ([`quadsim_model::Downwash`]). The run reports the smallest separation between two vehicles
/// ([`Separation`]).
///
/// ```
/// use nalgebra::Vector3;
/// use quadsim_core::VehicleState;
/// use quadsim_sim::{Simulation, Swarm};
///
/// let vehicle = |x: f64| {
///     Simulation::builder(quadsim_model::paper_quadrotor())
///         .controller(quadsim_control::GeometricController::default())
///         .initial_state(VehicleState::at_rest(Vector3::new(x, 0.0, 1.0)))
///         .duration_s(0.5)
/// };
/// let mut swarm = Swarm::builder()
///     .vehicle("left", vehicle(-1.0))
///     .vehicle("right", vehicle(1.0))
///     .build()?;
/// let summary = swarm.run()?;
/// assert!(summary.vehicles.iter().all(|v| v.summary.outcome.is_completed()));
/// assert!(summary.contacts.is_empty());
/// assert!((summary.smallest_separation.unwrap().distance_m - 2.0).abs() < 0.01);
/// # Ok::<(), quadsim_sim::SimError>(())
/// ```
pub struct Swarm {
    world: PhysicsWorld,
    vehicles: Vec<SwarmVehicle>,
    obstacle_names: Vec<String>,
    on_contact: SwarmContactPolicy,
    contacts: ContactWatch,
    /// Every contact that began, in order.
    contacts_began: Vec<SwarmContact>,
    separation: SeparationWatch,
    /// Scratch, one per vehicle: centres of mass, m; downwash forces, N.
    positions_world: Vec<Vector3<f64>>,
    downwash_world: Vec<Vector3<f64>>,
    /// The vehicles' shapes at their current poses, for the sensors of the others (when any
    /// vehicle casts rays).
    moving: Option<Arc<MovingBodies>>,
    step: u64,
}

/// One vehicle of a swarm: its run and its body in the swarm's world.
struct SwarmVehicle {
    name: String,
    sim: Simulation,
    body: RigidBodyHandle,
    colliders: Vec<ColliderHandle>,
    forces: BodyForces,
    /// Its wake's model, when the swarm has downwash on.
    downwash: Option<Downwash>,
    /// Its bounding radius about the centre of mass, m.
    radius_m: f64,
    running: bool,
}

impl std::fmt::Debug for Swarm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Swarm")
            .field("vehicles", &self.names().collect::<Vec<_>>())
            .field("on_contact", &self.on_contact)
            .finish_non_exhaustive()
    }
}

impl Swarm {
    /// A builder without vehicles.
    pub fn builder() -> SwarmBuilder {
        SwarmBuilder::new()
    }

    /// The vehicles' names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.vehicles.iter().map(|v| v.name.as_str())
    }

    /// Vehicle `i`'s run.
    pub fn vehicle(&self, i: usize) -> &Simulation {
        &self.vehicles[i].sim
    }

    /// Number of vehicles.
    pub fn len(&self) -> usize {
        self.vehicles.len()
    }

    /// Whether the swarm has no vehicles (never: the builder refuses it).
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty()
    }

    /// Whether any vehicle still flies.
    pub fn running(&self) -> bool {
        self.vehicles.iter().any(|v| v.running)
    }

    /// Every contact that began so far.
    pub fn contacts(&self) -> &[SwarmContact] {
        &self.contacts_began
    }

    /// The closest two vehicles came so far.
    pub fn smallest_separation(&self) -> Option<Separation> {
        self.separation
            .best()
            .map(|(distance_m, time_s, i, j)| Separation {
                distance_m,
                clearance_m: distance_m - self.vehicles[i].radius_m - self.vehicles[j].radius_m,
                time_s,
                vehicles: [self.vehicles[i].name.clone(), self.vehicles[j].name.clone()],
            })
    }

    /// One physics step of every vehicle still flying, unrecorded.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_into(&mut NullSink)
    }

    /// One physics step of every vehicle still flying, vehicle `i` recorded into `sinks[i]`.
    pub fn step_recorded(&mut self, sinks: &mut [&mut dyn LogSink]) -> Result<(), SimError> {
        assert_eq!(sinks.len(), self.vehicles.len(), "one sink per vehicle");
        self.step_into(sinks)
    }

    fn step_into<S: Sinks + ?Sized>(&mut self, sinks: &mut S) -> Result<(), SimError> {
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if v.running && v.sim.begin_shared_step(sinks.sink(i))?.is_some() {
                v.running = false;
            }
        }
        // A vehicle that ended here leaves the world before it steps (rapier would keep
        // applying its last forces).
        self.retire_ended();
        self.read_positions();
        self.evaluate_downwash();
        let first_step = self.step == 0;
        for (v, downwash) in self.vehicles.iter_mut().zip(&self.downwash_world) {
            if !v.running {
                continue;
            }
            let shared = v
                .sim
                .plant_mut()
                .shared_body()
                .expect("swarm vehicles are shared");
            let rb = body_for_forces(&mut self.world.bodies, v.body);
            // The body's state as rapier holds it at the first step (placed by its origin, not
            // its centre: not quite the initial state the run was given), as a run alone.
            let state = if first_step {
                body_state(rb)
            } else {
                shared.state
            };
            let mut forces = shared.forces;
            forces.disturbance.force_world += downwash;
            v.forces.apply(rb, &state, &forces);
        }
        self.world.step();
        self.step += 1;
        self.place_moving();
        for (i, v) in self.vehicles.iter_mut().enumerate() {
            if !v.running {
                continue;
            }
            let state = body_state(&self.world.bodies[v.body]);
            v.sim
                .plant_mut()
                .shared_body()
                .expect("swarm vehicles are shared")
                .state = state;
            if v.sim.end_shared_step(sinks.sink(i))? != StepStatus::Running {
                v.running = false;
            }
        }
        self.answer_contacts(sinks)?;
        self.read_positions();
        let time_s = self.time_s();
        let vehicles = &self.vehicles;
        self.separation
            .observe(time_s, &self.positions_world, |i| vehicles[i].running);
        self.retire_ended();
        Ok(())
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.world.integration_parameters.dt
    }

    /// The flying vehicles' shapes where they are now, for the others' sensors.
    pub(crate) fn place_moving(&mut self) {
        let Some(moving) = &self.moving else {
            return;
        };
        moving.update(|items| {
            for (i, v) in self.vehicles.iter().enumerate().filter(|(_, v)| v.running) {
                for &c in &v.colliders {
                    let collider = &self.world.colliders[c];
                    let pose = contacts::pose_now(&self.world, collider);
                    items.push((i, Item::of(collider.shared_shape(), &pose)));
                }
            }
        });
    }

    /// Every vehicle whose plant casts rays sees the others from now on (its images of `t = 0`
    /// taken again with them in view).
    pub(crate) fn let_vehicles_see(&mut self) {
        let Some(bodies) = &self.moving else {
            return;
        };
        for (own, v) in self.vehicles.iter_mut().enumerate() {
            if v.sim.plant_mut().casts_rays() {
                v.sim
                    .plant_mut()
                    .see_others(crate::plant::vision::Sighting {
                        bodies: Arc::clone(bodies),
                        own,
                    });
            }
        }
    }

    /// Every vehicle's centre of mass as its run holds it.
    fn read_positions(&mut self) {
        for (v, p) in self
            .vehicles
            .iter_mut()
            .zip(self.positions_world.iter_mut())
        {
            *p = v
                .sim
                .plant_mut()
                .shared_body()
                .expect("swarm vehicles are shared")
                .state
                .position_world;
        }
    }

    /// The push down each flying vehicle gets from the wakes of the flying vehicles above it.
    fn evaluate_downwash(&mut self) {
        if self.vehicles.iter().all(|v| v.downwash.is_none()) {
            return;
        }
        for (i, f) in self.downwash_world.iter_mut().enumerate() {
            *f = Vector3::zeros();
            if !self.vehicles[i].running {
                continue;
            }
            for (j, upper) in self.vehicles.iter().enumerate() {
                if let (true, true, Some(wake)) = (i != j, upper.running, &upper.downwash) {
                    *f += wake.force_world(&self.positions_world[j], &self.positions_world[i]);
                }
            }
        }
    }

    /// The contacts that began in the last step, recorded and answered by the policy.
    fn answer_contacts<S: Sinks + ?Sized>(&mut self, sinks: &mut S) -> Result<(), SimError> {
        self.contacts.check(&self.world);
        let time_s = self.time_s();
        let mut stop: Option<String> = None;
        for &(i, other, p, depth_m) in self.contacts.began() {
            if !self.vehicles[i].running && matches!(other, Owner::Obstacle(_)) {
                continue;
            }
            let point_world = [p.x, p.y, p.z];
            let party = match other {
                Owner::Vehicle(j) => Party::Vehicle(self.vehicles[j].name.clone()),
                Owner::Obstacle(k) => Party::Obstacle(self.obstacle_names[k].clone()),
            };
            let contact = SwarmContact {
                time_s,
                vehicle: self.vehicles[i].name.clone(),
                other: party,
                point_world,
                depth_m,
            };
            if self.on_contact != SwarmContactPolicy::Continue {
                stop.get_or_insert_with(|| format!("{} and {}", contact.vehicle, contact.other));
                let (first, second) = contact_outcomes(&contact, &self.vehicles[i].name);
                self.vehicles[i].sim.end_with(first, sinks.sink(i))?;
                if let (Owner::Vehicle(j), Some(second)) = (other, second) {
                    self.vehicles[j].sim.end_with(second, sinks.sink(j))?;
                }
            }
            self.contacts_began.push(contact);
        }
        if let (Some(contact), SwarmContactPolicy::Stop) = (stop, self.on_contact) {
            for (i, v) in self.vehicles.iter_mut().enumerate() {
                let outcome = Outcome::SwarmStopped {
                    time_s,
                    contact: contact.clone(),
                };
                v.sim.end_with(outcome, sinks.sink(i))?;
            }
        }
        Ok(())
    }

    /// Vehicles whose run has ended leave the world's work (and its contacts).
    fn retire_ended(&mut self) {
        for v in &mut self.vehicles {
            if v.running && v.sim.outcome().is_some() {
                v.running = false;
            }
            if !v.running && self.world.bodies[v.body].is_enabled() {
                self.world.bodies[v.body].set_enabled(false);
                for &c in &v.colliders {
                    self.world.colliders[c].set_enabled(false);
                }
            }
        }
    }

    /// Ends every vehicle still flying with [`Outcome::Interrupted`] (Ctrl-C), recording its
    /// state into `sinks[i]`; the sinks are left to be finished.
    pub fn interrupt(&mut self, sinks: &mut [&mut dyn LogSink]) -> Result<(), SimError> {
        assert_eq!(sinks.len(), self.vehicles.len(), "one sink per vehicle");
        for (v, sink) in self.vehicles.iter_mut().zip(sinks.iter_mut()) {
            if v.running {
                v.sim.interrupt(&mut **sink)?;
                v.running = false;
            }
        }
        Ok(())
    }

    /// Flies every vehicle to its end, recording vehicle `i` into `sinks[i]`, and finishes the
    /// sinks whatever happens.
    pub fn run_recorded(
        &mut self,
        sinks: &mut [&mut dyn LogSink],
    ) -> Result<SwarmSummary, SimError> {
        assert_eq!(sinks.len(), self.vehicles.len(), "one sink per vehicle");
        let wall = crate::fleet::fly_recorded(self, sinks, Self::running, |s, k| s.step_into(k))?;
        Ok(self.summary(wall))
    }

    /// Flies every vehicle to its end, unrecorded.
    pub fn run(&mut self) -> Result<SwarmSummary, SimError> {
        let started = std::time::Instant::now();
        while self.running() {
            self.step()?;
        }
        Ok(self.summary(started.elapsed().as_secs_f64()))
    }

    /// The summary so far (wall time: the swarm's, shared).
    pub fn summary(&self, wall_time_s: f64) -> SwarmSummary {
        SwarmSummary {
            vehicles: self
                .vehicles
                .iter()
                .map(|v| VehicleSummary {
                    name: v.name.clone(),
                    summary: v.sim.summary(wall_time_s),
                })
                .collect(),
            contacts: self.contacts_began.clone(),
            smallest_separation: self.smallest_separation(),
            sim_time_s: self.time_s(),
            wall_time_s,
        }
    }

    /// Vehicle `i`'s body state in the swarm's world (for tests and tools).
    pub fn body_state(&self, i: usize) -> quadsim_core::VehicleState {
        body_state(&self.world.bodies[self.vehicles[i].body])
    }
}

/// The outcomes of a contact: the vehicle's, and for a pair of vehicles the other's.
fn contact_outcomes(contact: &SwarmContact, vehicle: &str) -> (Outcome, Option<Outcome>) {
    match &contact.other {
        Party::Obstacle(name) => (
            Outcome::Collision {
                time_s: contact.time_s,
                obstacle: name.clone(),
                point_world: contact.point_world,
            },
            None,
        ),
        Party::Vehicle(other) => (
            Outcome::VehicleCollision {
                time_s: contact.time_s,
                other_vehicle: other.clone(),
                point_world: contact.point_world,
            },
            Some(Outcome::VehicleCollision {
                time_s: contact.time_s,
                other_vehicle: vehicle.to_string(),
                point_world: contact.point_world,
            }),
        ),
    }
}
