//! Obstacles as parry shapes, for geometric queries outside rapier's world: the model backend's
//! contacts and range readings, and the clearance certificate.

use nalgebra::Vector3;
use rapier3d_f64::parry::query::{self, Ray};
use rapier3d_f64::prelude::{Pose, SharedShape};

use crate::Obstacle;
use crate::convert::{from_glam, to_glam};

/// Obstacles as parry shapes in world poses.
#[derive(Clone)]
pub struct ObstacleWorld {
    entries: Vec<(SharedShape, Pose)>,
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
            .collect::<Result<_, _>>()?;
        Ok(Self { entries })
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True without obstacles.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The first obstacle (index) that `shape` at `pose` penetrates, with a contact point (world)
    /// and the depth.
    pub fn first_contact(
        &self,
        shape: &SharedShape,
        pose: &Pose,
    ) -> Option<(usize, Vector3<f64>, f64)> {
        for (i, (s, p)) in self.entries.iter().enumerate() {
            if let Ok(Some(c)) = query::contact(pose, shape.as_ref(), p, s.as_ref(), 0.0)
                && c.dist <= 0.0
            {
                return Some((i, from_glam(c.point1), -c.dist));
            }
        }
        None
    }

    /// Distance from `shape` at `pose` to obstacle `i`, m (0 when they touch or overlap; NaN where
    /// parry has no distance for the pair).
    pub fn distance(&self, i: usize, shape: &SharedShape, pose: &Pose) -> f64 {
        let (s, p) = &self.entries[i];
        query::distance(pose, shape.as_ref(), p, s.as_ref()).map_or(f64::NAN, |d| d.distance)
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
        self.entries
            .iter()
            .filter_map(|(s, p)| s.cast_ray(p, &ray, max_range_m, true))
            .fold(max_range_m, f64::min)
    }
}
