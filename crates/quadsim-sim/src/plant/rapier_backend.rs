use std::cell::Cell;

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::Primitive;
use quadsim_core::VehicleState;
use quadsim_model::VehicleModel;
use rapier3d_f64::parry::query;
use rapier3d_f64::prelude::*;

use crate::convert::{from_glam, pose_to_glam, rotation_from_glam, rotation_to_glam, to_glam};
use crate::plant::obstacle_world::Reach;
use crate::{ExternalForces, Obstacle, ObstacleGeometry, SimError};

/// The vehicle as a rapier rigid body in a rapier world.
///
/// Mass properties come from the model's `<inertial>` (colliders have zero density); the body
/// never sleeps; gyroscopic torque is on. Every step clears the forces of the previous one (rapier
/// keeps them otherwise) and applies each rotor's thrust at its hub along body +z, the rotors'
/// reaction torques, drag and the external disturbance. The vehicle's colliders and rapier's
/// continuous collision detection are switched on by the first obstacle (or the first mutable
/// access to the world): before, there is nothing to hit.
pub struct RapierBackend {
    world: PhysicsWorld,
    body: RigidBodyHandle,
    vehicle_colliders: Vec<ColliderHandle>,
    forces: BodyForces,
    /// The body's state as last read, until the world changes (the next step's forces need it).
    state_read: Cell<Option<VehicleState>>,
    /// Whether the vehicle's colliders are enabled (there are obstacles, or there may be).
    collisions_on: bool,
}

/// What turns a step's [`ExternalForces`] into rapier forces on one vehicle's body: the rotor
/// hubs, their reaction torques, mass, inertia and drag of its model.
#[derive(Debug, Clone)]
pub(crate) struct BodyForces {
    /// Rotor hub positions in the body frame (glam), cached.
    rotor_positions: Vec<Vector>,
    /// Reaction torque about body +z per newton of each rotor's thrust, m.
    reaction_per_newton: Vec<f64>,
    mass_kg: f64,
    inertia_body: nalgebra::Matrix3<f64>,
    drag: quadsim_model::Drag,
}

impl BodyForces {
    pub(crate) fn new(model: &VehicleModel) -> Self {
        Self {
            rotor_positions: model
                .rotors()
                .iter()
                .map(|r| to_glam(&r.position_body))
                .collect(),
            reaction_per_newton: model
                .rotors()
                .iter()
                .map(|r| r.spin.reaction_sign() * r.torque_per_thrust_m)
                .collect(),
            mass_kg: model.mass().mass_kg,
            inertia_body: model.mass().inertia_body,
            drag: model.drag,
        }
    }

    /// Replaces the forces `rb` holds by those of `forces`: each rotor's thrust at its hub along
    /// body +z, the rotors' reaction torques, drag at the body's current state `state` (what
    /// [`body_state`] reads off `rb`: the caller has it from the end of the previous step), the
    /// disturbance.
    pub(crate) fn apply(&self, rb: &mut RigidBody, state: &VehicleState, forces: &ExternalForces) {
        rb.reset_forces(false);
        rb.reset_torques(false);
        let pose = *rb.position();
        let body_z_world = pose.rotation * Vector::Z;
        let mut reaction_body_z = 0.0;
        for (i, thrust) in forces.rotor_thrusts_n.iter().enumerate() {
            let hub_world = pose.transform_point(self.rotor_positions[i]);
            rb.add_force_at_point(body_z_world * *thrust, hub_world, false);
            reaction_body_z += self.reaction_per_newton[i] * thrust;
        }
        let airspeed = state.velocity_world - forces.wind_world;
        let force_world = self
            .drag
            .force_world(self.mass_kg, &state.attitude, &airspeed)
            + forces.disturbance.force_world;
        let torque_body = self.drag.torque_body(&self.inertia_body, &state.rates_body)
            + forces.disturbance.torque_body
            + Vector3::new(0.0, 0.0, reaction_body_z);
        rb.add_force(to_glam(&force_world), false);
        rb.add_torque(to_glam(&(state.attitude * torque_body)), false);
    }
}

/// A vehicle's body, for replacing its forces. rapier marks it modified (every mutable access
/// does), which makes its next step re-register the body with the island manager and rebuild
/// the solver's layouts: measured in `quadsim bench`, and the upstream change that would spare
/// it is proposed in `docs/upstream/rapier.md`.
pub(crate) fn body_for_forces(
    bodies: &mut RigidBodySet,
    handle: RigidBodyHandle,
) -> &mut RigidBody {
    &mut bodies[handle]
}

/// The state of a vehicle's body (position and velocity of the centre of mass).
pub(crate) fn body_state(rb: &RigidBody) -> VehicleState {
    let attitude = rotation_from_glam(*rb.rotation());
    VehicleState {
        position_world: from_glam(rb.center_of_mass()),
        velocity_world: from_glam(rb.linvel()),
        attitude,
        rates_body: attitude.inverse_transform_vector(&from_glam(rb.angvel())),
    }
}

/// The rigid body of `model` at `initial`: mass properties from its `<inertial>`, never asleep,
/// gyroscopic torque on, CCD on (the body's flag: the world's CCD is off while there is nothing
/// to hit).
pub(crate) fn vehicle_body(model: &VehicleModel, initial: &VehicleState) -> RigidBody {
    let com = model.mass().com_body;
    let j = model.mass().inertia_body;
    let inertia = Matrix::from_cols_array(&[
        j[(0, 0)],
        j[(1, 0)],
        j[(2, 0)],
        j[(0, 1)],
        j[(1, 1)],
        j[(2, 1)],
        j[(0, 2)],
        j[(1, 2)],
        j[(2, 2)],
    ]);
    let origin_world = initial.position_world - initial.attitude * com;
    RigidBodyBuilder::dynamic()
        .pose(Pose::from_parts(
            to_glam(&origin_world),
            rotation_to_glam(&initial.attitude),
        ))
        .linvel(to_glam(&initial.velocity_world))
        .angvel(to_glam(&(initial.attitude * initial.rates_body)))
        .additional_mass_properties(MassProperties::with_inertia_matrix(
            to_glam(&com),
            model.mass().mass_kg,
            inertia,
        ))
        .can_sleep(false)
        .ccd_enabled(true)
        .gyroscopic_forces_enabled(true)
        .build()
}

impl std::fmt::Debug for RapierBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierBackend")
            .field("body", &self.body)
            .finish_non_exhaustive()
    }
}

/// A rapier collider for a vehicle's collision primitive.
pub(crate) fn collider_for(geometry: &Primitive) -> ColliderBuilder {
    let (shape, local) = crate::convert::primitive_shape(geometry);
    ColliderBuilder::new(shape).position(local)
}

/// The colliders of `model`'s collision shapes, in the body frame, of zero density (the body's
/// mass properties are the model's `<inertial>`).
pub(crate) fn vehicle_colliders(model: &VehicleModel) -> Vec<Collider> {
    model
        .collision
        .iter()
        .map(|shape| {
            let collider = collider_for(&shape.geometry).density(0.0).build();
            let local = pose_to_glam(&shape.pose_body) * *collider.position();
            ColliderBuilder::new(collider.shared_shape().clone())
                .position(local)
                .density(0.0)
                .build()
        })
        .collect()
}

/// Inserts `model`'s vehicle at `initial` into `world` with its colliders disabled, and turns
/// rapier's continuous collision detection off: until there is something to hit, rapier skips its
/// broad phase, narrow phase and swept-motion checks for the vehicle (~8 % of a step of
/// paper_case1 alone, ~9 % of a fleet's vehicle-step, by instruction count). The disabled
/// colliders stay attached: the body keeps the collider extent rapier's integration reads, so it
/// integrates bit for bit as with them enabled (tested: `crates/quadsim-sim/tests/
/// rapier_collisions.rs`, and `tests/fleet.rs` against runs alone). Returns the body and its
/// colliders' handles (to enable them when an obstacle comes).
pub(crate) fn insert_vehicle_without_collisions(
    world: &mut PhysicsWorld,
    model: &VehicleModel,
    initial: &VehicleState,
) -> (RigidBodyHandle, Vec<ColliderHandle>) {
    world.integration_parameters.max_ccd_substeps = 0;
    let body = world.insert_body(vehicle_body(model, initial));
    let colliders = vehicle_colliders(model)
        .into_iter()
        .map(|mut c| {
            c.set_enabled(false);
            world.insert_collider(c, Some(body))
        })
        .collect();
    (body, colliders)
}

impl RapierBackend {
    /// A world with gravity along −z holding the vehicle at `initial`, stepped every `dt_s`.
    pub fn new(model: &VehicleModel, initial: &VehicleState, dt_s: f64) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -model.gravity_m_s2);
        world.integration_parameters.dt = dt_s;
        // Collisions come with the first obstacle (`Self::enable_collisions`).
        let (body, vehicle_colliders) =
            insert_vehicle_without_collisions(&mut world, model, initial);
        Self {
            world,
            body,
            vehicle_colliders,
            forces: BodyForces::new(model),
            state_read: Cell::new(None),
            collisions_on: false,
        }
    }

    /// The vehicle's colliders enabled and rapier's continuous collision detection on (once
    /// there is something the vehicle may hit).
    fn enable_collisions(&mut self) {
        if self.collisions_on {
            return;
        }
        for &handle in &self.vehicle_colliders {
            self.world.colliders[handle].set_enabled(true);
        }
        self.world.integration_parameters.max_ccd_substeps =
            IntegrationParameters::default().max_ccd_substeps;
        self.collisions_on = true;
    }

    /// The vehicle's state (position and velocity of the centre of mass).
    pub fn state(&self) -> VehicleState {
        let state = self
            .state_read
            .get()
            .unwrap_or_else(|| body_state(&self.world.bodies[self.body]));
        self.state_read.set(Some(state));
        state
    }

    /// Applies `forces` (and drag from the current state) and advances the world by one step.
    pub fn step(&mut self, forces: &ExternalForces) {
        let state = self.state();
        self.forces.apply(
            body_for_forces(&mut self.world.bodies, self.body),
            &state,
            forces,
        );
        self.world.step();
        self.state_read.set(None);
    }

    /// One rapier step and nothing else: no quadsim forces are computed, and whatever user force
    /// rapier holds stays (rapier keeps forces until reset). With
    /// [`RapierBackend::hold_force_world`] this is the cost of the bare physics of a hovering body.
    pub fn step_bare(&mut self) {
        self.world.step();
        self.state_read.set(None);
    }

    /// Replaces the body's user force by `force_world` (N), which rapier then applies at every
    /// step until the next reset (for benchmarks of the bare step, e.g. with `m g` upwards).
    pub fn hold_force_world(&mut self, force_world: &Vector3<f64>) {
        let rb = body_for_forces(&mut self.world.bodies, self.body);
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(to_glam(force_world), false);
    }

    /// Adds fixed obstacles (collider user data: the obstacle's index + 1) and detects the
    /// contacts of the initial state. An error names an obstacle whose mesh parry rejects.
    pub fn add_obstacles(&mut self, obstacles: &[Obstacle]) -> Result<(), SimError> {
        if !obstacles.is_empty() {
            self.enable_collisions();
        }
        for (i, o) in obstacles.iter().enumerate() {
            let (shape, pose) = o.parry_shape()?;
            let collider = ColliderBuilder::new(shape)
                .position(pose)
                .friction(o.friction)
                .restitution(o.restitution)
                .user_data(i as u128 + 1)
                .build();
            self.world.insert_collider(collider, None);
        }
        self.world.detect_collisions(&(), &());
        Ok(())
    }

    /// Calls `f(obstacle index, contact point in the world, depth)` for every contact point between
    /// the vehicle and an obstacle whose distance is at most `max_distance_m` (0: touching or
    /// penetrating): rapier's narrow phase finds the close pairs, parry measures them.
    pub fn for_each_contact(
        &self,
        max_distance_m: f64,
        mut f: impl FnMut(usize, Vector3<f64>, f64),
    ) {
        let body_pose = *self.world.bodies[self.body].position();
        for &handle in &self.vehicle_colliders {
            for pair in self.world.narrow_phase.contact_pairs_with(handle) {
                let other = if pair.collider1 == handle {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let Some(other_collider) = self.world.colliders.get(other) else {
                    continue;
                };
                let index = other_collider.user_data;
                if index == 0 {
                    continue;
                }
                // The manifold's own distances are those rapier computed before its solver moved
                // the bodies (and are not refreshed for resting pairs), so the pair only says
                // "close"; parry measures the distance at the poses after the step.
                let vehicle = &self.world.colliders[handle];
                // The body's pose, not the collider's: rapier moves colliders to their bodies only
                // inside a step, so before the first one they still sit where they were built.
                let vehicle_pose = body_pose
                    * vehicle
                        .position_wrt_parent()
                        .copied()
                        .unwrap_or(Pose::IDENTITY);
                // The ground's pair is always in the narrow phase (a half-space's box is all
                // space): a ball around the collider well above it settles it without a query.
                let ball = vehicle.shape().compute_local_bounding_sphere();
                let reach = Reach::new(
                    from_glam(vehicle_pose.transform_point(ball.center())),
                    ball.radius(),
                );
                if reach.clear_of_halfspace(
                    other_collider.shape(),
                    other_collider.position(),
                    max_distance_m,
                ) {
                    continue;
                }
                // Obstacle first: parry 0.31 gets (support map, half-space) wrong in the other
                // order (see `obstacle_world::contact`).
                if let Ok(Some(c)) = query::contact(
                    other_collider.position(),
                    other_collider.shape(),
                    &vehicle_pose,
                    vehicle.shape(),
                    max_distance_m,
                ) && c.dist <= max_distance_m
                {
                    f(
                        (index - 1) as usize,
                        from_glam(c.point1),
                        (-c.dist).max(0.0),
                    );
                }
            }
        }
    }

    /// The rapier world, for adding obstacles or queries.
    pub fn physics_world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The rapier world, mutable (for adding colliders, say: the vehicle's colliders are
    /// enabled and continuous collision detection is on from then on).
    pub fn physics_world_mut(&mut self) -> &mut PhysicsWorld {
        self.enable_collisions();
        self.state_read.set(None);
        &mut self.world
    }

    /// The vehicle's rigid-body handle.
    pub fn body_handle(&self) -> RigidBodyHandle {
        self.body
    }

    /// Attitude of the body (convenience for tests).
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        self.state().attitude
    }
}
