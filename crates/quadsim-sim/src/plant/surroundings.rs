//! The vehicle's surroundings during a run: contacts with obstacles and range readings.

use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_core::{RangeVec, VehicleState};
use quadsim_model::VehicleModel;
use rapier3d_f64::prelude::{Pose, SharedShape};

use crate::convert::{pose_to_glam, to_glam};
use crate::plant::dynamics::Dynamics;
use crate::plant::obstacle_world::Reach;
use crate::plant::rapier_backend::collider_for;
use crate::{CollisionPolicy, Contact, ObstacleWorld, Outcome, RayScene, SimError};

/// Contacts closer than this at `t = 0` are "resting" contacts (standing on the ground before
/// take-off), m.
const RESTING_CONTACT_M: f64 = 0.01;

/// Shapes closer than this are touching, m. rapier's speculative contacts stop a body *at* an
/// obstacle's surface (distance ≈ 0⁺) rather than in it, so "penetrating" alone would miss most
/// contacts; 1 mm is a third of what the vehicle covers in one 1 ms step at 3 m/s.
const TOUCHING_M: f64 = 0.001;

/// Contacts and range readings of one run.
///
/// **Take-off is not a collision.** An obstacle the vehicle touches (within 1 cm) at `t = 0` — the
/// ground it stands on — is exempt until the two have separated once (more than 1 cm apart); any
/// contact after that, with it or any other obstacle, is a collision. A vehicle that starts more
/// than 1 cm *inside* an obstacle is refused ([`SimError::StartsInsideObstacle`]).
pub(crate) struct Surroundings {
    names: Vec<String>,
    policy: CollisionPolicy,
    /// On the model backend: the obstacles as parry shapes and the vehicle's parts.
    geometric: Option<GeometricContacts>,
    /// The run's one ray scene, on both backends, when anything casts rays (the range finder,
    /// a camera, a lidar): the range finder's beams go through its bounding-volume tree (cheaper
    /// than rapier's query pipeline for a few beams), the cameras and lidars share it.
    rays: Option<Arc<RayScene>>,
    com_body: Vector3<f64>,
    beams: Beams,
    exempt: Vec<usize>,
    near: Vec<usize>,
    touching: Vec<(usize, Vector3<f64>, f64)>,
    touching_before: Vec<(usize, Vector3<f64>, f64)>,
    contacts: Vec<Contact>,
}

/// The range finder's beams: unit directions in the body frame, the longest range, and in a
/// swarm the other vehicles, seen at their current poses.
struct Beams {
    directions_body: Vec<Vector3<f64>>,
    max_range_m: f64,
    sighting: Option<crate::plant::vision::Sighting>,
}

impl Beams {
    /// The beams of `range_finder` (none without one), at most `MAX_RANGES`.
    fn of(range_finder: Option<&crate::RangeFinder>) -> Result<Self, SimError> {
        let (directions_body, max_range_m): (Vec<_>, _) = match range_finder {
            Some(r) => (
                r.directions_body.iter().map(|d| d.normalize()).collect(),
                r.max_range_m,
            ),
            None => (Vec::new(), 0.0),
        };
        if directions_body.len() > quadsim_core::MAX_RANGES {
            return Err(SimError::OutOfRange(quadsim_core::OutOfRange::new(
                "plant.range_finder.directions_body",
                format!("{} beams", directions_body.len()),
                format!("at most {} beams", quadsim_core::MAX_RANGES),
            )));
        }
        Ok(Self {
            directions_body,
            max_range_m,
            sighting: None,
        })
    }
}

/// The model backend's contact test: the obstacles as parry shapes, the vehicle's parts, and a
/// ball around the body-frame origin that holds every part (a box around it is the broad phase
/// that most steps end with: nothing near).
struct GeometricContacts {
    world: ObstacleWorld,
    parts: Vec<(Pose, SharedShape)>,
    /// Radius of a ball centred on the body-frame origin that holds every part, m.
    reach_m: f64,
}

impl GeometricContacts {
    fn new(world: ObstacleWorld, parts: Vec<(Pose, SharedShape)>) -> Self {
        let reach_m = parts
            .iter()
            .map(|(pose, shape)| {
                let ball = shape.compute_local_bounding_sphere();
                pose.transform_point(ball.center()).length() + ball.radius()
            })
            .fold(0.0, f64::max);
        Self {
            world,
            parts,
            reach_m,
        }
    }
}

/// The vehicle's collision shapes with their poses in the body frame (a ball of the bounding
/// radius when the URDF has none). Kept apart rather than as one parry compound: parry 0.31's
/// compound-vs-half-space contact goes through the (support map, half-space) order it gets wrong.
fn vehicle_parts(model: &VehicleModel) -> Vec<(Pose, SharedShape)> {
    let parts: Vec<(Pose, SharedShape)> = model
        .collision
        .iter()
        .map(|c| {
            let collider = collider_for(&c.geometry).build();
            (
                pose_to_glam(&c.pose_body) * *collider.position(),
                collider.shared_shape().clone(),
            )
        })
        .collect();
    if parts.is_empty() {
        vec![(
            Pose::IDENTITY,
            SharedShape::ball(model.bounding_radius_m().max(0.01)),
        )]
    } else {
        parts
    }
}

impl Surroundings {
    /// The surroundings of `plant`'s obstacles and range finder (its cameras and lidars cast at
    /// the same scene).
    pub(crate) fn new(
        plant: &crate::PlantConfig,
        model: &VehicleModel,
        dynamics: &mut Dynamics,
    ) -> Result<Self, SimError> {
        let env = &*plant.environment;
        let geometric = match dynamics {
            Dynamics::Rapier(b) => {
                b.add_obstacles(&env.obstacles)?;
                None
            }
            Dynamics::Model(_) | Dynamics::Shared(_) if env.obstacles.is_empty() => None,
            // A swarm's world holds the obstacles and detects every contact.
            Dynamics::Shared(b) if b.contacts_in_world => None,
            Dynamics::Model(_) | Dynamics::Shared(_) => Some(GeometricContacts::new(
                ObstacleWorld::new(&env.obstacles)?,
                vehicle_parts(model),
            )),
        };
        // Built once: the model backend's contact shapes are the scene's, not made again.
        let casts_rays = plant.range_finder.is_some() || !plant.ray_sensors.is_empty();
        // A swarm's vehicle casts at the other vehicles even among no obstacles.
        let in_swarm = matches!(dynamics, Dynamics::Shared(b) if b.contacts_in_world);
        let rays = match &geometric {
            _ if !casts_rays => None,
            None if in_swarm => Some(Arc::new(RayScene::new(&env.obstacles)?)),
            // A range finder among no obstacles reads its maximum: nothing to cast at.
            None if env.obstacles.is_empty() && plant.ray_sensors.is_empty() => None,
            Some(g) => Some(Arc::new(RayScene::of_world(g.world.clone()))),
            None => Some(Arc::new(RayScene::new(&env.obstacles)?)),
        };
        let beams = Beams::of(plant.range_finder.as_ref())?;
        let mut s = Self {
            names: env.obstacles.iter().map(|o| o.name.clone()).collect(),
            policy: env.on_collision,
            geometric,
            rays,
            com_body: model.mass().com_body,
            beams,
            exempt: Vec::with_capacity(8),
            near: Vec::with_capacity(8),
            touching: Vec::with_capacity(16),
            touching_before: Vec::with_capacity(16),
            contacts: Vec::with_capacity(64),
        };
        let state = dynamics.state();
        let mut exempt = Vec::new();
        let mut inside: Option<(usize, f64)> = None;
        s.visit_contacts(dynamics, &state, RESTING_CONTACT_M, |i, _, depth| {
            if !exempt.contains(&i) {
                exempt.push(i);
            }
            if depth > RESTING_CONTACT_M && inside.is_none_or(|(_, d)| depth > d) {
                inside = Some((i, depth));
            }
        });
        if let Some((i, depth_m)) = inside {
            return Err(SimError::StartsInsideObstacle {
                obstacle: s.names[i].clone(),
                depth_m,
            });
        }
        s.exempt = exempt;
        Ok(s)
    }

    /// Contacts recorded so far (with [`CollisionPolicy::Continue`], every contact that began).
    pub(crate) fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    fn visit_contacts(
        &self,
        dynamics: &Dynamics,
        state: &VehicleState,
        max_distance_m: f64,
        mut f: impl FnMut(usize, Vector3<f64>, f64),
    ) {
        match (dynamics, &self.geometric) {
            (Dynamics::Rapier(b), _) => b.for_each_contact(max_distance_m, f),
            (Dynamics::Model(_) | Dynamics::Shared(_), Some(g)) => {
                let origin = state.position_world - state.attitude * self.com_body;
                // A ball around the whole vehicle for the broad phase.
                let reach = Reach::new(origin, g.reach_m);
                let body = Pose::from_parts(
                    to_glam(&origin),
                    crate::convert::rotation_to_glam(&state.attitude),
                );
                for (part_pose, shape) in &g.parts {
                    g.world.for_each_contact(
                        shape,
                        &(body * *part_pose),
                        &reach,
                        max_distance_m,
                        &mut f,
                    );
                }
            }
            (Dynamics::Model(_) | Dynamics::Shared(_), None) => {}
        }
    }

    /// Looks at the contacts after a step at time `t_s`: the collision outcome under
    /// [`CollisionPolicy::Stop`], else `None` (contacts that began are recorded).
    pub(crate) fn check_contacts(
        &mut self,
        dynamics: &Dynamics,
        state: &VehicleState,
        t_s: f64,
    ) -> Option<Outcome> {
        if self.names.is_empty() {
            return None;
        }
        // An exempt (resting) obstacle more than 1 cm away has separated: from now on it counts.
        if !self.exempt.is_empty() {
            let mut near = std::mem::take(&mut self.near);
            near.clear();
            self.visit_contacts(dynamics, state, RESTING_CONTACT_M, |i, _, _| {
                if !near.contains(&i) {
                    near.push(i);
                }
            });
            self.exempt.retain(|i| near.contains(i));
            self.near = near;
        }
        std::mem::swap(&mut self.touching, &mut self.touching_before);
        let mut touching = std::mem::take(&mut self.touching);
        touching.clear();
        self.visit_contacts(dynamics, state, TOUCHING_M, |i, p, depth| {
            if !touching.iter().any(|(j, _, _)| *j == i) {
                touching.push((i, p, depth));
            }
        });
        let mut outcome = None;
        for &(i, p, depth) in &touching {
            let began = !self.touching_before.iter().any(|(j, _, _)| *j == i);
            if self.exempt.contains(&i) || !began {
                continue;
            }
            match self.policy {
                CollisionPolicy::Stop => {
                    outcome = Some(Outcome::Collision {
                        time_s: t_s,
                        obstacle: self.names[i].clone(),
                        point_world: [p.x, p.y, p.z],
                    });
                    break;
                }
                CollisionPolicy::Continue => self.contacts.push(Contact {
                    time_s: t_s,
                    obstacle: self.names[i].clone(),
                    point_world: [p.x, p.y, p.z],
                    depth_m: depth,
                }),
            }
        }
        self.touching = touching;
        outcome
    }

    /// Reads the range finder at `state` into `out`.
    /// The run's ray scene (`None` when nothing casts rays).
    pub(crate) fn ray_scene(&self) -> Option<&Arc<RayScene>> {
        self.rays.as_ref()
    }

    pub(crate) fn read_ranges(&self, state: &VehicleState, out: &mut RangeVec) {
        *out = RangeVec::zeros(self.beams.directions_body.len());
        let moving = self.beams.sighting.as_ref().map(|s| s.read());
        let moving = moving.as_deref().map_or(&[][..], |m| m.as_slice());
        let own = self.beams.sighting.as_ref().map_or(usize::MAX, |s| s.own);
        let identity = nalgebra::Matrix3::identity();
        for (k, d) in self.beams.directions_body.iter().enumerate() {
            let direction = state.attitude * d;
            let fixed = match &self.rays {
                Some(scene) => {
                    scene.cast_beam(&state.position_world, &direction, self.beams.max_range_m)
                }
                None => self.beams.max_range_m,
            };
            out[k] = crate::plant::vision::others(moving, own).fold(fixed, |best, item| {
                item.rays_from(&state.position_world, &identity)
                    .toi(&direction, best)
                    .map_or(best, |t| t.min(best))
            });
        }
    }

    /// Sees the other vehicles of a swarm from now on.
    pub(crate) fn see_others(&mut self, sighting: crate::plant::vision::Sighting) {
        self.beams.sighting = Some(sighting);
    }
}
