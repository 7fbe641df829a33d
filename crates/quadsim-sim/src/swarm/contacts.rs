//! A swarm's contacts: who touches whom (vehicle–vehicle, vehicle–obstacle), found in the swarm's
//! one rapier world.

use nalgebra::Vector3;
use rapier3d_f64::parry::query;
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

use crate::convert::from_glam;
use crate::plant::obstacle_world::Reach;

/// Contacts closer than this at `t = 0` are "resting" (standing on the ground before take-off), m.
pub(crate) const RESTING_CONTACT_M: f64 = 0.01;

/// Shapes closer than this are touching, m (as for one vehicle: rapier's speculative contacts
/// stop a body at a surface rather than in it).
pub(crate) const TOUCHING_M: f64 = 0.001;

/// What a swarm does when a vehicle touches another vehicle or an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SwarmContactPolicy {
    /// The first contact ends the whole run: the vehicles in it with
    /// [`quadsim_core::Outcome::Collision`] or [`quadsim_core::Outcome::VehicleCollision`], every
    /// other with [`quadsim_core::Outcome::SwarmStopped`].
    #[default]
    Stop,
    /// The vehicles in a contact end there (their outcome names the other party) and leave the
    /// world; the others fly on.
    DropOut,
    /// Contacts are physical (rapier's contact response) and recorded; every vehicle flies on.
    Continue,
}

impl std::fmt::Display for SwarmContactPolicy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Stop => "stop",
            Self::DropOut => "drop_out",
            Self::Continue => "continue",
        })
    }
}

/// The other party of a contact.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", content = "name", rename_all = "snake_case")]
pub enum Party {
    /// Another vehicle of the swarm, by name.
    Vehicle(String),
    /// An obstacle, by name.
    Obstacle(String),
}

impl std::fmt::Display for Party {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Party::Vehicle(name) => write!(f, "vehicle {name}"),
            Party::Obstacle(name) => write!(f, "obstacle {name}"),
        }
    }
}

/// One contact that began in a swarm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwarmContact {
    /// When it began, s.
    pub time_s: f64,
    /// The vehicle (of a vehicle–vehicle pair: the one listed first in the swarm).
    pub vehicle: String,
    /// What it touched.
    pub other: Party,
    /// A contact point, world frame, m.
    pub point_world: [f64; 3],
    /// Penetration depth at that point, m (≥ 0).
    pub depth_m: f64,
}

/// Who a collider of the swarm's world belongs to (its user data).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Owner {
    Obstacle(usize),
    Vehicle(usize),
}

const VEHICLE_TAG: u128 = 1 << 64;
const OBSTACLE_TAG: u128 = 2 << 64;

impl Owner {
    pub(crate) fn user_data(self) -> u128 {
        match self {
            Owner::Vehicle(i) => VEHICLE_TAG | i as u128,
            Owner::Obstacle(i) => OBSTACLE_TAG | i as u128,
        }
    }

    fn of(user_data: u128) -> Option<Self> {
        let index = (user_data & u64::MAX as u128) as usize;
        match user_data & !(u64::MAX as u128) {
            VEHICLE_TAG => Some(Owner::Vehicle(index)),
            OBSTACLE_TAG => Some(Owner::Obstacle(index)),
            _ => None,
        }
    }
}

/// A touching pair: vehicle `vehicle` and `other`, a point, the depth.
pub(crate) type Touch = (usize, Owner, Vector3<f64>, f64);

/// A collider's pose now: its body's pose times its place on it (rapier moves colliders to their
/// bodies only inside a step).
pub(crate) fn pose_now(world: &PhysicsWorld, collider: &Collider) -> Pose {
    match collider.parent() {
        Some(body) => {
            *world.bodies[body].position()
                * collider
                    .position_wrt_parent()
                    .copied()
                    .unwrap_or(Pose::IDENTITY)
        }
        None => *collider.position(),
    }
}

/// Calls `f(vehicle, other, point, distance)` (distance < 0: penetrating) for every pair of the world's narrow phase (vehicle–
/// vehicle, vehicle–obstacle) whose shapes are at most `max_distance_m` apart (at most the world's
/// prediction distance, 2 cm: the narrow phase holds every pair closer than that). A vehicle–
/// vehicle pair is reported once, by its lower index.
pub(crate) fn visit_touches(
    world: &PhysicsWorld,
    max_distance_m: f64,
    mut f: impl FnMut(usize, Owner, Vector3<f64>, f64),
) {
    for pair in world.narrow_phase.contact_pairs() {
        let (Some(c1), Some(c2)) = (
            world.colliders.get(pair.collider1),
            world.colliders.get(pair.collider2),
        ) else {
            continue;
        };
        if !(c1.is_enabled() && c2.is_enabled()) {
            continue;
        }
        let (Some(o1), Some(o2)) = (Owner::of(c1.user_data), Owner::of(c2.user_data)) else {
            continue;
        };
        // Obstacle first (parry 0.31 gets (support map, half-space) wrong in the other order),
        // then the lower vehicle index first.
        let (first, second, vehicle, other) = match (o1, o2) {
            (Owner::Obstacle(_), Owner::Obstacle(_)) => continue,
            (Owner::Vehicle(i), Owner::Vehicle(j)) if i == j => continue,
            (Owner::Vehicle(i), Owner::Vehicle(j)) if i < j => (c1, c2, i, o2),
            (Owner::Vehicle(_), Owner::Vehicle(j)) => (c2, c1, j, o1),
            (Owner::Obstacle(_), Owner::Vehicle(i)) => (c1, c2, i, o1),
            (Owner::Vehicle(i), Owner::Obstacle(_)) => (c2, c1, i, o2),
        };
        let (pose1, pose2) = (pose_now(world, first), pose_now(world, second));
        if let Owner::Obstacle(_) = other {
            // The ground's pair is always in the narrow phase (a half-space's box is all space):
            // a ball around the vehicle's collider well above it settles it without a query.
            let ball = second.shape().compute_local_bounding_sphere();
            let reach = Reach::new(
                from_glam(pose2.transform_point(ball.center())),
                ball.radius(),
            );
            if reach.clear_of_halfspace(first.shape(), &pose1, max_distance_m) {
                continue;
            }
        }
        if let Ok(Some(c)) = query::contact(
            &pose1,
            first.shape(),
            &pose2,
            second.shape(),
            max_distance_m,
        ) && c.dist <= max_distance_m
        {
            f(vehicle, other, from_glam(c.point1), c.dist);
        }
    }
}

/// Pushes `touch` unless its pair is already in `touches` (a pair of vehicles with several
/// colliders touches at several points: the first is kept).
pub(crate) fn push_pair(touches: &mut Vec<Touch>, touch: Touch) {
    if !touches
        .iter()
        .any(|(v, o, _, _)| *v == touch.0 && *o == touch.1)
    {
        touches.push(touch);
    }
}

/// The contacts of a swarm's run: the resting ones of the start (exempt until they separate),
/// the touching pairs of the last step, every contact that began.
#[derive(Debug, Clone)]
pub(crate) struct ContactWatch {
    exempt: Vec<(usize, Owner)>,
    near: Vec<(usize, Owner)>,
    touching: Vec<Touch>,
    touching_before: Vec<Touch>,
    /// The pairs that began touching in the last step (not exempt).
    began: Vec<Touch>,
}

impl ContactWatch {
    /// The watch of `world` at the start: resting contacts (≤ 1 cm, the ground a vehicle stands
    /// on) are exempt until they separate; `Err` with the first pair of vehicles that touch and
    /// the deepest vehicle deeper than 1 cm in an obstacle.
    pub(crate) fn start(world: &PhysicsWorld) -> Result<Self, StartContact> {
        let mut exempt = Vec::new();
        let mut refused: Option<StartContact> = None;
        visit_touches(world, RESTING_CONTACT_M, |vehicle, other, _, distance| {
            let depth = (-distance).max(0.0);
            let bad = match other {
                Owner::Vehicle(j) if distance <= TOUCHING_M => {
                    Some(StartContact::Vehicles(vehicle, j, depth))
                }
                Owner::Vehicle(_) => None,
                Owner::Obstacle(k) if depth > RESTING_CONTACT_M => {
                    Some(StartContact::Obstacle(vehicle, k, depth))
                }
                Owner::Obstacle(_) => {
                    if !exempt.contains(&(vehicle, other)) {
                        exempt.push((vehicle, other));
                    }
                    None
                }
            };
            if refused.is_none() {
                refused = bad;
            }
        });
        if let Some(refused) = refused {
            return Err(refused);
        }
        Ok(Self {
            exempt,
            near: Vec::with_capacity(16),
            touching: Vec::with_capacity(16),
            touching_before: Vec::with_capacity(16),
            began: Vec::with_capacity(16),
        })
    }

    /// Looks at `world` after a step: the pairs that began touching (exempt ones left out) are
    /// then [`Self::began`].
    pub(crate) fn check(&mut self, world: &PhysicsWorld) {
        if !self.exempt.is_empty() {
            let mut near = std::mem::take(&mut self.near);
            near.clear();
            visit_touches(world, RESTING_CONTACT_M, |v, o, _, _| {
                if !near.contains(&(v, o)) {
                    near.push((v, o));
                }
            });
            self.exempt.retain(|pair| near.contains(pair));
            self.near = near;
        }
        std::mem::swap(&mut self.touching, &mut self.touching_before);
        let mut touching = std::mem::take(&mut self.touching);
        touching.clear();
        visit_touches(world, TOUCHING_M, |v, o, p, distance| {
            push_pair(&mut touching, (v, o, p, (-distance).max(0.0)));
        });
        self.began.clear();
        for &(v, o, p, d) in &touching {
            let before = self
                .touching_before
                .iter()
                .any(|(v0, o0, _, _)| *v0 == v && *o0 == o);
            if !before && !self.exempt.contains(&(v, o)) {
                self.began.push((v, o, p, d));
            }
        }
        self.touching = touching;
    }

    /// The pairs that began touching in the last step checked.
    pub(crate) fn began(&self) -> &[Touch] {
        &self.began
    }
}

/// Why a swarm cannot start: vehicles `.0` and `.1` touch (depth m), or vehicle `.0` is deeper
/// than a resting contact in obstacle `.1`.
#[derive(Debug, Clone, Copy)]
pub(crate) enum StartContact {
    Vehicles(usize, usize, f64),
    Obstacle(usize, usize, f64),
}
