//! [`RayScene`]: a world's obstacles prepared for every ray the plant casts, built once per run
//! — the range finder's beams one by one through the obstacles' bounding-volume tree
//! ([`RayScene::cast_beam`]), the cameras' and lidars' rays obstacle by obstacle: each with a
//! bounding ball (to find the pixels or beams that can see it) and the cheapest exact ray test
//! its shape has (a plane, the closed-form cylinder, parry's cast for the rest).

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::parry::bounding_volume::BoundingVolume;
use rapier3d_f64::parry::query::Ray;

use crate::convert::{from_glam, rotation_from_glam, to_glam};
use crate::plant::ray_cylinder::{LocalCast, SolidSurface};
use crate::{Obstacle, ObstacleWorld, SimError};

/// What a ray meets in an obstacle's own frame.
#[derive(Clone)]
enum Surface {
    /// A half-space `{x : n·x ≤ offset}` (world frame): the ground.
    HalfSpace {
        normal_world: Vector3<f64>,
        offset_m: f64,
    },
    /// A bounded shape: the closed-form cylinder or parry's cast.
    Solid(SolidSurface),
}

/// One obstacle, ready for rays.
#[derive(Clone)]
pub(crate) struct Item {
    surface: Surface,
    /// The rotation from the obstacle's local frame to the world frame.
    rotation_world: Matrix3<f64>,
    translation_world: Vector3<f64>,
    /// A ball that holds it (infinite for a half-space).
    pub(crate) center_world: Vector3<f64>,
    pub(crate) radius_m: f64,
    /// The corners of a box that holds it (its local bounding box, world frame; the ball's
    /// centre eight times for a half-space).
    pub(crate) corners_world: [Vector3<f64>; 8],
}

/// The obstacles of a world for every ray the plant casts: built once per run (by the plant,
/// from its obstacles), read by the range finder at every step it is read and by every camera
/// and lidar at every frame.
#[derive(Clone)]
pub struct RayScene {
    /// The obstacles' parry shapes and their bounding-volume tree: single beams.
    world: ObstacleWorld,
    /// The same obstacles, each ready for a sensor's bundle of rays.
    items: Vec<Item>,
}

impl std::fmt::Debug for RayScene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RayScene")
            .field("obstacles", &self.items.len())
            .finish()
    }
}

/// A sensor's pose seen from one obstacle: where rays start in its frame and how a direction of
/// the sensor's frame turns into it.
pub(crate) struct LocalRays<'a> {
    item: &'a Item,
    /// Sensor frame → obstacle frame.
    rotation: Matrix3<f64>,
    origin_local: Vector3<f64>,
    /// For a half-space: the normal in the sensor frame and the origin's height over the plane
    /// (≤ 0: inside).
    plane: (Vector3<f64>, f64),
}

impl LocalRays<'_> {
    /// Time of impact along `direction_sensor` (unit) within `max_toi` (0 from inside).
    #[inline]
    pub(crate) fn toi(&self, direction_sensor: &Vector3<f64>, max_toi: f64) -> Option<f64> {
        match &self.item.surface {
            Surface::HalfSpace { .. } => {
                let (normal_sensor, height) = self.plane;
                if height <= 0.0 {
                    return Some(0.0);
                }
                let along = normal_sensor.dot(direction_sensor);
                if along >= 0.0 {
                    return None;
                }
                let toi = -height / along;
                (toi <= max_toi).then_some(toi)
            }
            Surface::Solid(solid) => {
                let d = self.rotation * direction_sensor;
                let ray = Ray::new(to_glam(&self.origin_local), to_glam(&d));
                solid.cast_local(&ray, max_toi)
            }
        }
    }
}

impl LocalRays<'_> {
    /// For each `i` in `indices` of the sensor's `directions` (any length: the time of impact
    /// is in units of it), lowers `best[i]` to the time of impact when the ray meets the
    /// obstacle sooner. One loop per kind of surface, so that the test inside it is straight
    /// code.
    #[inline]
    pub(crate) fn lower(
        &self,
        directions: &[Vector3<f64>],
        best: &mut [f64],
        indices: std::ops::RangeInclusive<usize>,
    ) {
        let directions = &directions[indices.clone()];
        let best = &mut best[indices];
        match &self.item.surface {
            Surface::HalfSpace { .. } => {
                let (n, height) = self.plane;
                if height <= 0.0 {
                    best.fill(0.0);
                    return;
                }
                for (d, b) in directions.iter().zip(best.iter_mut()) {
                    let along = n.x * d.x + n.y * d.y + n.z * d.z;
                    // Rays going up or along never meet the ground; NaN-free: `along < 0`.
                    if along < 0.0 {
                        let t = -height / along;
                        if t < *b {
                            *b = t;
                        }
                    }
                }
            }
            Surface::Solid(SolidSurface::Cylinder(c)) => self.lower_solid(c, directions, best),
            Surface::Solid(SolidSurface::Shape(s)) => self.lower_solid(s, directions, best),
        }
    }

    /// `lower` on a bounded shape: one loop of `cast`'s straight code.
    #[inline]
    fn lower_solid<C: LocalCast>(&self, cast: &C, directions: &[Vector3<f64>], best: &mut [f64]) {
        let origin = to_glam(&self.origin_local);
        for (d, b) in directions.iter().zip(best.iter_mut()) {
            let local = self.rotation * d;
            let ray = Ray::new(origin, to_glam(&local));
            if let Some(t) = cast.toi(&ray, *b) {
                *b = t.min(*b);
            }
        }
    }
}

impl Item {
    /// `shape` at `pose` (world frame), ready for rays.
    pub(crate) fn of(
        shape: &rapier3d_f64::prelude::SharedShape,
        pose: &rapier3d_f64::prelude::Pose,
    ) -> Self {
        let rotation_world = *rotation_from_glam(pose.rotation)
            .to_rotation_matrix()
            .matrix();
        let translation_world = from_glam(pose.translation);
        let corners_world = if shape.as_halfspace().is_some() {
            [translation_world; 8]
        } else {
            let local = shape.compute_local_aabb();
            // Widened a little over the rounding of the box and of the rays.
            let margin = 1e-9 * (1.0 + local.extents().max_element());
            local
                .loosened(margin)
                .vertices()
                .map(|v| rotation_world * from_glam(v) + translation_world)
        };
        let (surface, center_world, radius_m) = if let Some(h) = shape.as_halfspace() {
            let normal_world = rotation_world * from_glam(h.normal);
            (
                Surface::HalfSpace {
                    normal_world,
                    offset_m: normal_world.dot(&translation_world),
                },
                translation_world,
                f64::INFINITY,
            )
        } else {
            let ball = shape.compute_bounding_sphere(pose);
            // Widened a little over the rounding of the ball and of the rays.
            let radius = ball.radius() * (1.0 + 1e-9) + 1e-9;
            (
                Surface::Solid(SolidSurface::of(shape)),
                from_glam(ball.center()),
                radius,
            )
        };
        Item {
            surface,
            rotation_world,
            translation_world,
            center_world,
            radius_m,
            corners_world,
        }
    }

    /// Whether it is unbounded (a half-space: every ray may meet it).
    pub(crate) fn is_unbounded(&self) -> bool {
        !self.radius_m.is_finite()
    }

    /// The rays of a sensor at `origin_world` whose frame turns into the world's by
    /// `rotation_world_sensor`.
    pub(crate) fn rays_from(
        &self,
        origin_world: &Vector3<f64>,
        rotation_world_sensor: &Matrix3<f64>,
    ) -> LocalRays<'_> {
        let to_local = self.rotation_world.transpose();
        let plane = match &self.surface {
            Surface::HalfSpace {
                normal_world,
                offset_m,
            } => (
                rotation_world_sensor.transpose() * normal_world,
                normal_world.dot(origin_world) - offset_m,
            ),
            _ => (Vector3::zeros(), 0.0),
        };
        LocalRays {
            item: self,
            rotation: to_local * rotation_world_sensor,
            origin_local: to_local * (origin_world - self.translation_world),
            plane,
        }
    }
}

impl RayScene {
    /// The scene of `obstacles`; an error names an obstacle whose mesh parry rejects.
    pub fn new(obstacles: &[Obstacle]) -> Result<Self, SimError> {
        Ok(Self::of_world(ObstacleWorld::new(obstacles)?))
    }

    /// The scene of the obstacles of `world` (its shapes, not built again).
    pub(crate) fn of_world(world: ObstacleWorld) -> Self {
        let items = world
            .shapes()
            .map(|(shape, pose)| Item::of(shape, pose))
            .collect();
        Self { world, items }
    }

    /// The length along the beam from `origin_world` in `direction_world` (unit) to the nearest
    /// obstacle, `max_range_m` when nothing is nearer: the range finder's reading, through the
    /// obstacles' bounding-volume tree.
    pub fn cast_beam(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        max_range_m: f64,
    ) -> f64 {
        self.world
            .cast_ray(origin_world, direction_world, max_range_m)
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True without obstacles.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub(crate) fn items(&self) -> &[Item] {
        &self.items
    }

    /// Length along one ray from `origin_world` in `direction_world` (unit) to the nearest
    /// obstacle, `None` when nothing is within `max_toi`: every obstacle tested (the sensors
    /// test only those their pixels or beams can see; this is their reference).
    pub fn cast(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        max_toi: f64,
    ) -> Option<f64> {
        let identity = Matrix3::identity();
        let mut best: Option<f64> = None;
        for item in &self.items {
            let limit = best.unwrap_or(max_toi);
            if let Some(t) = item
                .rays_from(origin_world, &identity)
                .toi(direction_world, limit)
            {
                best = Some(best.map_or(t, |b| b.min(t)));
            }
        }
        best
    }
}

/// Bodies that move, seen by every sensor besides the scene's fixed obstacles: a swarm's vehicles
/// at their current poses, each item with the index of the vehicle it belongs to. The swarm
/// writes them once per step; each vehicle's sensors read them, leaving out their own.
#[derive(Debug, Default)]
pub(crate) struct MovingBodies {
    items: std::sync::RwLock<Vec<(usize, Item)>>,
}

impl std::fmt::Debug for Item {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Item")
            .field("center_world", &self.center_world)
            .field("radius_m", &self.radius_m)
            .finish_non_exhaustive()
    }
}

impl MovingBodies {
    /// Replaces the items by what `fill` pushes into the (cleared) list.
    pub(crate) fn update(&self, fill: impl FnOnce(&mut Vec<(usize, Item)>)) {
        let mut items = self.items.write().unwrap_or_else(|e| e.into_inner());
        items.clear();
        fill(&mut items);
    }
}

/// What one vehicle's sensors see of the moving bodies: all but its own.
#[derive(Debug, Clone)]
pub(crate) struct Sighting {
    pub(crate) bodies: std::sync::Arc<MovingBodies>,
    /// The index of the vehicle that looks.
    pub(crate) own: usize,
}

impl Sighting {
    /// The moving bodies now (every vehicle's: leave out [`Self::own`]'s).
    pub(crate) fn read(&self) -> std::sync::RwLockReadGuard<'_, Vec<(usize, Item)>> {
        self.bodies.items.read().unwrap_or_else(|e| e.into_inner())
    }
}

/// The items a sensor of vehicle `own` sees among `moving`: the other vehicles'.
pub(crate) fn others(moving: &[(usize, Item)], own: usize) -> impl Iterator<Item = &Item> {
    moving
        .iter()
        .filter(move |(o, _)| *o != own)
        .map(|(_, i)| i)
}
