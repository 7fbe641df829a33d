//! Obstacles as parry shapes, for geometric queries outside rapier's world: the model backend's
//! contacts and range readings, and the clearance certificate.

use nalgebra::Vector3;
use rapier3d_f64::parry::bounding_volume::Aabb;
use rapier3d_f64::parry::query::{self, Ray, RayCast};
use rapier3d_f64::prelude::{Pose, SharedShape};

use crate::Obstacle;
use crate::convert::{from_glam, to_glam};

/// Obstacles as parry shapes in world poses.
#[derive(Clone)]
pub struct ObstacleWorld {
    entries: Vec<(SharedShape, Pose)>,
    aabbs: Vec<Aabb>,
}

impl std::fmt::Debug for ObstacleWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObstacleWorld")
            .field("obstacles", &self.entries.len())
            .finish()
    }
}

impl ObstacleWorld {
    /// Builds the shapes; an error names the obstacle whose mesh parry rejects.
    pub fn new(obstacles: &[Obstacle]) -> Result<Self, (String, String)> {
        let entries = obstacles
            .iter()
            .map(|o| o.parry_shape().map_err(|e| (o.name.clone(), e)))
            .collect::<Result<Vec<_>, _>>()?;
        let aabbs = entries.iter().map(|(s, p)| s.compute_aabb(p)).collect();
        Ok(Self { entries, aabbs })
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True without obstacles.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Calls `f(obstacle index, contact point (world), depth)` for every obstacle within
    /// `max_distance_m` of `shape` at `pose` (0: touching or penetrating; depth ≥ 0).
    pub fn for_each_contact(
        &self,
        shape: &SharedShape,
        pose: &Pose,
        max_distance_m: f64,
        mut f: impl FnMut(usize, Vector3<f64>, f64),
    ) {
        let aabb = shape.compute_aabb(pose);
        for (i, (s, p)) in self.entries.iter().enumerate() {
            // Broad phase: boxes further apart than `max_distance_m` cannot be in contact.
            if self.aabb_distance(i, &aabb) > max_distance_m {
                continue;
            }
            // Obstacle first: parry 0.31's contact(support map, half-space) returns a wrong,
            // penetrating contact for a shape far above the plane; (half-space, support map) is
            // right. `point1` is then the obstacle's surface point.
            if let Ok(Some(c)) = query::contact(p, s.as_ref(), pose, shape.as_ref(), max_distance_m)
                && c.dist <= max_distance_m
            {
                f(i, from_glam(c.point1), (-c.dist).max(0.0));
            }
        }
    }

    /// Distance from `shape` at `pose` to obstacle `i`, m (0 when they touch or overlap; NaN where
    /// parry has no distance for the pair).
    pub fn distance(&self, i: usize, shape: &SharedShape, pose: &Pose) -> f64 {
        let (s, p) = &self.entries[i];
        query::distance(p, s.as_ref(), pose, shape.as_ref()).map_or(f64::NAN, |d| d.distance)
    }

    /// A lower bound on the distance from `aabb` to obstacle `i`: the gap between their
    /// axis-aligned bounding boxes, m.
    pub fn aabb_distance(&self, i: usize, aabb: &Aabb) -> f64 {
        let b = &self.aabbs[i];
        let gap =
            |lo_a: f64, hi_a: f64, lo_b: f64, hi_b: f64| (lo_a - hi_b).max(lo_b - hi_a).max(0.0);
        let x = gap(aabb.mins.x, aabb.maxs.x, b.mins.x, b.maxs.x);
        let y = gap(aabb.mins.y, aabb.maxs.y, b.mins.y, b.maxs.y);
        let z = gap(aabb.mins.z, aabb.maxs.z, b.mins.z, b.maxs.z);
        (x * x + y * y + z * z).sqrt()
    }

    /// Length along the ray from `origin_world` in `direction_world` (unit) to the nearest
    /// obstacle, capped at `max_range_m`.
    pub fn cast_ray(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        max_range_m: f64,
    ) -> f64 {
        let ray = Ray::new(to_glam(origin_world), to_glam(direction_world));
        let mut best = max_range_m;
        for ((s, p), aabb) in self.entries.iter().zip(&self.aabbs) {
            // Broad phase: a ray that misses the box (or meets it beyond the best hit so far)
            // cannot hit the shape any nearer.
            if aabb.cast_local_ray(&ray, best, true).is_none() {
                continue;
            }
            if let Some(toi) = s.cast_ray(p, &ray, best, true) {
                best = best.min(toi);
            }
        }
        best
    }
}
