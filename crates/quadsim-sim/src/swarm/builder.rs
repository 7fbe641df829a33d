//! [`SwarmBuilder`]: named vehicles, the obstacles they share, what a contact does.

use std::sync::Arc;

use rapier3d_f64::prelude::*;

use super::contacts::{ContactWatch, Owner, StartContact, SwarmContactPolicy};
use super::separation::SeparationWatch;
use super::{Swarm, SwarmVehicle};
use crate::plant::rapier_backend::{BodyForces, vehicle_body, vehicle_colliders};
use crate::plant::vision::MovingBodies;
use crate::{Environment, Obstacle, ObstacleGeometry, SimError, SimulationBuilder};

/// Builds a [`Swarm`]: its vehicles, each a [`SimulationBuilder`] under a name of its own (its
/// controller, trajectory, initial state, sensors), the obstacles they all fly among, what a
/// contact does and whether the vehicles' wakes push down the vehicles below them.
pub struct SwarmBuilder {
    vehicles: Vec<(String, SimulationBuilder)>,
    environment: Arc<Environment>,
    on_contact: SwarmContactPolicy,
    downwash: bool,
}

impl std::fmt::Debug for SwarmBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmBuilder")
            .field(
                "vehicles",
                &self.vehicles.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            )
            .field("on_contact", &self.on_contact)
            .field("downwash", &self.downwash)
            .finish_non_exhaustive()
    }
}

impl SwarmBuilder {
    pub(crate) fn new() -> Self {
        Self {
            vehicles: Vec::new(),
            environment: Arc::new(Environment::default()),
            on_contact: SwarmContactPolicy::Stop,
            downwash: false,
        }
    }

    /// Adds a vehicle named `name` flown as `run` describes (its obstacles are replaced by the
    /// swarm's; it must use the rapier backend, and every vehicle the same physics rate and
    /// gravity).
    pub fn vehicle(mut self, name: impl Into<String>, run: SimulationBuilder) -> Self {
        self.vehicles.push((name.into(), run));
        self
    }

    /// The obstacles every vehicle flies among (none by default).
    pub fn obstacles(mut self, obstacles: impl IntoIterator<Item = Obstacle>) -> Self {
        Arc::make_mut(&mut self.environment).obstacles = obstacles.into_iter().collect();
        self
    }

    /// The obstacles as an environment shared with other runs (its collision policy is not the
    /// swarm's: see [`Self::on_contact`]).
    pub fn environment(mut self, environment: Arc<Environment>) -> Self {
        self.environment = environment;
        self
    }

    /// What a contact does ([`SwarmContactPolicy::Stop`] by default).
    pub fn on_contact(mut self, policy: SwarmContactPolicy) -> Self {
        self.on_contact = policy;
        self
    }

    /// Whether a vehicle's wake pushes down the vehicles below it (off by default), by the
    /// empirical model [`quadsim_model::Downwash`] with the upper vehicle's coefficients (every
    /// vehicle's model must declare them).
    pub fn downwash(mut self, on: bool) -> Self {
        self.downwash = on;
        self
    }

    /// Builds every vehicle's run and the shared world; refuses duplicate names, vehicles that
    /// start touching each other or inside an obstacle, and runs a swarm cannot hold.
    pub fn build(self) -> Result<Swarm, SimError> {
        if self.vehicles.is_empty() {
            return Err(SimError::BadSwarm {
                reason: "no vehicles; allowed: at least one".into(),
            });
        }
        let mut world = PhysicsWorld::new();
        let mut vehicles: Vec<SwarmVehicle> = Vec::with_capacity(self.vehicles.len());
        let mut rate: Option<(f64, f64)> = None;
        for (i, (name, run)) in self.vehicles.into_iter().enumerate() {
            if vehicles.iter().any(|v| v.name == name) {
                return Err(SimError::DuplicateVehicle { name });
            }
            let in_vehicle = |source: SimError| SimError::InVehicle {
                vehicle: name.clone(),
                source: Box::new(source),
            };
            let sim = run
                .environment(Arc::clone(&self.environment))
                .swarm_member()
                .build()
                .map_err(in_vehicle)?;
            let this = (sim.config().physics_rate_hz, sim.model().gravity_m_s2);
            let first = *rate.get_or_insert(this);
            if this != first {
                return Err(in_vehicle(SimError::BadSwarm {
                    reason: format!(
                        "physics rate {} Hz and gravity {} m/s², the first vehicle's {} Hz and {} \
                         m/s²; allowed: the same for all",
                        this.0, this.1, first.0, first.1
                    ),
                }));
            }
            let vehicle = insert_vehicle(&mut world, i, name.clone(), sim, self.downwash);
            vehicles.push(vehicle.map_err(in_vehicle)?);
        }
        let (rate_hz, gravity) = rate.expect("at least one vehicle");
        world.gravity = Vector::new(0.0, 0.0, -gravity);
        world.integration_parameters.dt = 1.0 / rate_hz;
        add_obstacles(&mut world, &self.environment.obstacles)?;
        world.detect_collisions(&(), &());
        let contacts = ContactWatch::start(&world)
            .map_err(|refused| start_refused(refused, &vehicles, &self.environment.obstacles))?;
        let n = vehicles.len();
        let sees = vehicles.iter_mut().any(|v| v.sim.plant_mut().casts_rays());
        let mut swarm = Swarm {
            world,
            obstacle_names: self
                .environment
                .obstacles
                .iter()
                .map(|o| o.name.clone())
                .collect(),
            on_contact: self.on_contact,
            contacts,
            contacts_began: Vec::new(),
            separation: SeparationWatch::new(n),
            positions_world: vec![nalgebra::Vector3::zeros(); n],
            downwash_world: vec![nalgebra::Vector3::zeros(); n],
            vehicles,
            moving: sees.then(|| Arc::new(MovingBodies::default())),
            step: 0,
        };
        // Where the vehicles start, then the first images and ranges with the others in view.
        swarm.place_moving();
        swarm.let_vehicles_see();
        Ok(swarm)
    }
}

/// Vehicle `i` (`name`, flown as `sim`) as a body of `world` with its colliders live (user data:
/// [`Owner::Vehicle`]); with `downwash`, its model must declare the coefficients.
fn insert_vehicle(
    world: &mut PhysicsWorld,
    i: usize,
    name: String,
    sim: crate::Simulation,
    downwash: bool,
) -> Result<SwarmVehicle, SimError> {
    let model = Arc::clone(sim.model());
    if downwash && model.downwash.is_none() {
        return Err(SimError::BadSwarm {
            reason: format!(
                "downwash is on but the vehicle model {} declares no downwash coefficients \
                 (gym-pybullet-drones' dw_coeff_1..3 with prop_radius, or quadsim's \
                 <downwash …/>)",
                model.name
            ),
        });
    }
    let body = world.insert_body(vehicle_body(&model, &sim.config().plant.initial_state));
    let colliders = vehicle_colliders(&model)
        .into_iter()
        .map(|mut c| {
            c.user_data = Owner::Vehicle(i).user_data();
            world.insert_collider(c, Some(body))
        })
        .collect();
    Ok(SwarmVehicle {
        name,
        forces: BodyForces::new(&model),
        downwash: if downwash { model.downwash } else { None },
        radius_m: model.bounding_radius_m(),
        sim,
        body,
        colliders,
        running: true,
    })
}

/// Why the swarm cannot start, by name.
fn start_refused(
    refused: StartContact,
    vehicles: &[SwarmVehicle],
    obstacles: &[Obstacle],
) -> SimError {
    match refused {
        StartContact::Vehicles(i, j, depth_m) => SimError::VehiclesOverlap {
            first: vehicles[i].name.clone(),
            second: vehicles[j].name.clone(),
            depth_m,
        },
        StartContact::Obstacle(i, k, depth_m) => SimError::InVehicle {
            vehicle: vehicles[i].name.clone(),
            source: Box::new(SimError::StartsInsideObstacle {
                obstacle: obstacles[k].name.clone(),
                depth_m,
            }),
        },
    }
}

/// Half the side of the box that stands for a half-space (the ground) in a swarm's world, m.
const GROUND_BOX_HALF_M: f64 = 1.0e5;

/// The obstacles as fixed colliders of `world` (user data: [`Owner::Obstacle`]). A half-space
/// (the ground) becomes a box 200 km wide whose top face is its plane: a half-space's bounding box
/// is all space, so rapier's broad phase would pair it with every vehicle at every step (a
/// narrow-phase test per vehicle-step, ~13 % of a hovering swarm's step); the box's is finite and
/// meets only the vehicles near it. Within 100 km of the ground's origin the two are the same
/// surface.
fn add_obstacles(world: &mut PhysicsWorld, obstacles: &[Obstacle]) -> Result<(), SimError> {
    for (k, o) in obstacles.iter().enumerate() {
        let (shape, pose) = o.parry_shape()?;
        let (shape, pose) = if shape.as_halfspace().is_some() {
            let l = GROUND_BOX_HALF_M;
            let below = Pose::from_translation(Vector::new(0.0, 0.0, -l));
            (SharedShape::cuboid(l, l, l), pose * below)
        } else {
            (shape, pose)
        };
        let collider = ColliderBuilder::new(shape)
            .position(pose)
            .friction(o.friction)
            .restitution(o.restitution)
            .user_data(Owner::Obstacle(k).user_data())
            .build();
        world.insert_collider(collider, None);
    }
    Ok(())
}
