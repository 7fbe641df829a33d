//! Obstacles as parry shapes, for geometric queries outside rapier's world: the model backend's
//! contacts and range readings, and the clearance certificate.

use nalgebra::Vector3;
use rapier3d_f64::math::Vector;
use rapier3d_f64::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d_f64::parry::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use rapier3d_f64::parry::query::{self, Ray};
use rapier3d_f64::parry::shape::Shape;
use rapier3d_f64::prelude::{Pose, SharedShape};

use crate::Obstacle;
use crate::convert::{from_glam, to_glam};
use crate::plant::ray_cylinder::SolidSurface;
use crate::{ObstacleGeometry, SimError};

/// Obstacles as parry shapes in world poses.
#[derive(Clone)]
pub struct ObstacleWorld {
    entries: Vec<(SharedShape, Pose)>,
    /// Each entry's shape as a ray meets it.
    surfaces: Vec<SolidSurface>,
    aabbs: Vec<Aabb>,
    /// The bounded obstacles' boxes in a tree, for the range finder's rays (leaf `k` is entry
    /// `bounded[k]`).
    bvh: Bvh,
    bounded: Vec<usize>,
    /// Obstacles without a finite box (the ground's half-space): cast one by one.
    unbounded: Vec<usize>,
    /// Every obstacle's index, in order.
    all: Vec<usize>,
}

/// How many obstacles near a shape [`ObstacleWorld::for_each_contact`] sorts on the stack
/// (beyond that it looks at all of them).
const NEAR_CAPACITY: usize = 32;

/// A ball known to hold a shape (a vehicle and all its parts), world frame: the broad phase of
/// [`ObstacleWorld::for_each_contact`]. Its radius is widened by a margin over the rounding of
/// the shapes' own boxes and distances, so that it never rules out a contact the narrow phase
/// would find.
#[derive(Debug, Clone, Copy)]
pub struct Reach {
    center_world: Vector3<f64>,
    radius_m: f64,
}

impl Reach {
    /// The ball at `center_world` of radius `radius_m` (widened by the margin).
    pub fn new(center_world: Vector3<f64>, radius_m: f64) -> Self {
        Self {
            center_world,
            radius_m: radius_m * (1.0 + 1e-9) + 1e-9,
        }
    }

    /// The ball's box.
    fn aabb(&self) -> Aabb {
        let r = Vector3::repeat(self.radius_m);
        Aabb::new(
            to_glam(&(self.center_world - r)),
            to_glam(&(self.center_world + r)),
        )
    }

    /// Whether `shape` at `pose` is a half-space the ball is further than `max_distance_m`
    /// above (a half-space's box is all space: no box test rules it out).
    pub(crate) fn clear_of_halfspace(
        &self,
        shape: &dyn Shape,
        pose: &Pose,
        max_distance_m: f64,
    ) -> bool {
        let Some(half) = shape.as_halfspace() else {
            return false;
        };
        let normal = from_glam(pose.rotation * half.normal);
        let above = normal.dot(&(self.center_world - from_glam(pose.translation)));
        above - self.radius_m > max_distance_m + 1e-9
    }
}

/// Where a ray from `origin` with component-wise inverse direction `inverse` enters `aabb`
/// (from `t = 0` on), `+∞` when it misses it or enters beyond `max_t`. The box is widened by
/// 10⁻⁹ m against the rounding of the slabs (a shape touching its box's face and grazed there is
/// never skipped); an axis the ray is parallel to and starts on a face of (`0 × ∞`, NaN) sets no
/// bound.
fn slab_entry(aabb: &Aabb, origin: Vector, inverse: Vector, max_t: f64) -> f64 {
    let widen = Vector::splat(1e-9);
    let t1 = (aabb.mins - widen - origin) * inverse;
    let t2 = (aabb.maxs + widen - origin) * inverse;
    let mut t_in = 0.0f64;
    let mut t_out = max_t;
    for a in 0..3 {
        let (lo, hi) = (t1[a].min(t2[a]), t1[a].max(t2[a]));
        if lo > t_in {
            t_in = lo;
        }
        if hi < t_out {
            t_out = hi;
        }
    }
    if t_in <= t_out { t_in } else { f64::INFINITY }
}

/// Boxes wider than this (m) are left out of the ray tree: a half-space's box spans ±10³⁰⁰, which
/// would swamp the tree's surface-area heuristic.
const UNBOUNDED_EXTENT_M: f64 = 1.0e9;

impl std::fmt::Debug for ObstacleWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObstacleWorld")
            .field("obstacles", &self.entries.len())
            .finish()
    }
}

impl ObstacleWorld {
    /// Builds the shapes; an error names the obstacle whose mesh parry rejects.
    pub fn new(obstacles: &[Obstacle]) -> Result<Self, SimError> {
        let entries = obstacles
            .iter()
            .map(ObstacleGeometry::parry_shape)
            .collect::<Result<Vec<_>, _>>()?;
        let aabbs: Vec<Aabb> = entries.iter().map(|(s, p)| s.compute_aabb(p)).collect();
        let (bounded, unbounded): (Vec<usize>, Vec<usize>) = (0..aabbs.len()).partition(|&i| {
            let extents = aabbs[i].extents();
            extents.is_finite() && extents.max_element() < UNBOUNDED_EXTENT_M
        });
        let leaves: Vec<Aabb> = bounded.iter().map(|&i| aabbs[i]).collect();
        let aabbs_len = aabbs.len();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        Ok(Self {
            surfaces: entries.iter().map(|(s, _)| SolidSurface::of(s)).collect(),
            entries,
            aabbs,
            bvh,
            bounded,
            unbounded,
            all: (0..aabbs_len).collect(),
        })
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True without obstacles.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The obstacles' shapes and world poses, in order.
    pub(crate) fn shapes(&self) -> impl Iterator<Item = (&SharedShape, &Pose)> {
        self.entries.iter().map(|(s, p)| (s, p))
    }

    /// Calls `f(obstacle index, contact point (world), depth)` for every obstacle within
    /// `max_distance_m` of `shape` at `pose` (0: touching or penetrating; depth ≥ 0), in the
    /// obstacles' order. `reach` is a box known to hold the shape at its pose (a bound for a
    /// whole vehicle, say): an obstacle whose box is too far from it is not looked at further,
    /// and one whose box holds it (the ground's spans all space) needs no box of the shape;
    /// neither changes what is found.
    pub fn for_each_contact(
        &self,
        shape: &SharedShape,
        pose: &Pose,
        reach: &Reach,
        max_distance_m: f64,
        mut f: impl FnMut(usize, Vector3<f64>, f64),
    ) {
        let reach_box = reach.aabb();
        // The obstacles that can be near, in their order: the tree's boxes that meet the reach's
        // box widened by `max_distance_m` (every box within that distance does) and the
        // unbounded ones; all of them when more than the buffer holds.
        let mut near = [0usize; NEAR_CAPACITY];
        let mut count = 0;
        let widened = reach_box.loosened(max_distance_m * (1.0 + 1e-9) + 1e-9);
        for leaf in self.bvh.intersect_aabb(&widened) {
            if count == NEAR_CAPACITY {
                count = usize::MAX;
                break;
            }
            near[count] = self.bounded[leaf as usize];
            count += 1;
        }
        for &i in &self.unbounded {
            if count >= NEAR_CAPACITY {
                count = usize::MAX;
                break;
            }
            near[count] = i;
            count += 1;
        }
        let candidates: &[usize] = if count == usize::MAX {
            &self.all
        } else {
            near[..count].sort_unstable();
            &near[..count]
        };
        let mut shape_aabb: Option<Aabb> = None;
        for &i in candidates {
            let (s, p) = &self.entries[i];
            // Broad phase: boxes further apart than `max_distance_m` cannot be in contact. The
            // shape's box lies inside `reach`'s, so it is at least as far as that one is.
            if self.boxes_further_than(i, &reach_box, max_distance_m)
                || reach.clear_of_halfspace(s.as_ref(), p, max_distance_m)
            {
                continue;
            }
            let reach = &reach_box;
            let b = &self.aabbs[i];
            let holds_reach = b.mins.cmple(reach.mins).all() && reach.maxs.cmple(b.maxs).all();
            if !holds_reach {
                let aabb = shape_aabb.get_or_insert_with(|| shape.compute_aabb(pose));
                if self.boxes_further_than(i, aabb, max_distance_m) {
                    continue;
                }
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

    /// `self.aabb_distance(i, aabb) > max_distance_m`, answered by one axis's gap alone when it
    /// is twice as wide (most obstacles of a course, most steps), by the distance otherwise.
    fn boxes_further_than(&self, i: usize, aabb: &Aabb, max_distance_m: f64) -> bool {
        let b = &self.aabbs[i];
        let gaps = (aabb.mins - b.maxs).max(b.mins - aabb.maxs);
        if gaps.max_element() > 2.0 * max_distance_m {
            return true;
        }
        self.aabb_distance(i, aabb) > max_distance_m
    }

    /// Length along the ray from `origin_world` in `direction_world` (unit) to the nearest
    /// obstacle, capped at `max_range_m`. Cylinders are cast in closed form
    /// (`ray_cylinder.rs`), the other shapes by parry.
    pub fn cast_ray(
        &self,
        origin_world: &Vector3<f64>,
        direction_world: &Vector3<f64>,
        max_range_m: f64,
    ) -> f64 {
        let ray = Ray::new(to_glam(origin_world), to_glam(direction_world));
        let mut best = max_range_m;
        for &i in &self.unbounded {
            if let Some(toi) = self.cast_ray_on(i, &ray, best) {
                best = best.min(toi);
            }
        }
        // Depth first through the tree, each box tested by its slabs with the ray's inverse
        // direction computed once (parry's own cast, nearest first, tests each box by a general
        // ray cast: more per box than the order saves among a few dozen obstacles), skipping the
        // boxes entered beyond the best hit so far.
        let inverse = ray.dir.recip();
        self.bvh.traverse(|node| {
            if slab_entry(&node.aabb(), ray.origin, inverse, best) >= best {
                return TraversalAction::Prune;
            }
            if let Some(leaf) = node.leaf_data()
                && let Some(toi) = self.cast_ray_on(self.bounded[leaf as usize], &ray, best)
            {
                best = best.min(toi);
            }
            TraversalAction::Continue
        });
        best
    }

    /// Time of impact of `ray` on obstacle `i` within `max_toi` (solid: 0 from inside).
    fn cast_ray_on(&self, i: usize, ray: &Ray, max_toi: f64) -> Option<f64> {
        let (_, pose) = &self.entries[i];
        self.surfaces[i].cast_local(&ray.inverse_transform_by(pose), max_toi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    use proptest::prelude::*;
    use quadsim_core::{ObstacleShape, Primitive};

    /// The ground and a grid of tilted cylinders, boxes and capsules.
    fn course() -> Vec<Obstacle> {
        let mut obstacles = vec![Obstacle {
            name: "ground".into(),
            pose_world: Isometry3::identity(),
            shape: ObstacleShape::Ground,
            friction: 0.5,
            restitution: 0.0,
        }];
        for k in 0..40 {
            let (x, y) = ((k % 8) as f64 * 2.0 - 7.0, (k / 8) as f64 * 2.5 - 5.0);
            let shape = match k % 4 {
                0 | 1 => ObstacleShape::Primitive(Primitive::Cylinder {
                    radius: 0.2 + 0.05 * (k % 3) as f64,
                    half_length: 1.0 + 0.5 * (k % 5) as f64,
                }),
                2 => ObstacleShape::Primitive(Primitive::Box {
                    half_extents: [0.3, 0.4, 0.8],
                }),
                _ => ObstacleShape::Primitive(Primitive::Capsule {
                    radius: 0.3,
                    half_length: 0.6,
                }),
            };
            let tilt = UnitQuaternion::from_euler_angles(0.1 * (k % 3) as f64, 0.2, 0.3 * k as f64);
            obstacles.push(Obstacle {
                name: format!("o{k}"),
                pose_world: Isometry3::from_parts(Translation3::new(x, y, 1.5), tilt),
                shape,
                friction: 0.5,
                restitution: 0.0,
            });
        }
        obstacles
    }

    proptest! {
        /// The broad phase (the tree's candidates, the half-space settled by the ball, the whole
        /// scan when more than the buffer are near) finds exactly the contacts, in the same
        /// order, of parry's query on every obstacle; small balls meet a few obstacles, large
        /// ones more than the buffer holds.
        #[test]
        fn contacts_match_a_brute_force_query(
            c in prop::array::uniform3(-9.0..9.0f64),
            radius in prop_oneof![0.05..1.0f64, 3.0..8.0f64],
        ) {
            let center = Vector3::new(c[0], c[1], c[2].abs() * 0.4 + 0.05);
            let world = ObstacleWorld::new(&course()).unwrap();
            let ball = SharedShape::ball(radius);
            let pose = Pose::from_translation(to_glam(&center));
            let max = 0.01;
            let mut ours = Vec::new();
            world.for_each_contact(&ball, &pose, &Reach::new(center, radius), max, |i, p, d| {
                ours.push((i, p, d));
            });
            let mut brute = Vec::new();
            for (i, (s, p)) in world.entries.iter().enumerate() {
                if let Ok(Some(c)) = query::contact(p, s.as_ref(), &pose, ball.as_ref(), max)
                    && c.dist <= max
                {
                    brute.push((i, from_glam(c.point1), (-c.dist).max(0.0)));
                }
            }
            prop_assert_eq!(ours, brute);
        }

        /// The depth-first cast with slab tests gives, bit for bit, the length parry's own
        /// nearest-first traversal of the same tree gives (what `cast_ray` did before), for any
        /// origin, direction (some along the axes, whose inverse is infinite) and range.
        #[test]
        fn the_depth_first_cast_equals_the_nearest_first_one(
            o in prop::array::uniform3(-9.0..9.0f64),
            d in prop::array::uniform3(-1.0..1.0f64),
            axis in 0..5usize,
            max_range in 0.5..20.0f64,
        ) {
            let origin = Vector3::new(o[0], o[1], o[2].abs() * 0.4 + 0.05);
            let direction = match axis {
                0..=2 => {
                    let mut e = Vector3::zeros();
                    e[axis] = if d[0] < 0.0 { -1.0 } else { 1.0 };
                    e
                }
                // Mostly level, as beams among the obstacles are.
                _ => Vector3::new(d[0], d[1], 0.2 * d[2])
                    .try_normalize(1e-3)
                    .unwrap_or_else(Vector3::x),
            };
            let world = ObstacleWorld::new(&course()).unwrap();
            let ours = world.cast_ray(&origin, &direction, max_range);
            let ray = Ray::new(to_glam(&origin), to_glam(&direction));
            let mut nearest_first = max_range;
            for &i in &world.unbounded {
                if let Some(toi) = world.cast_ray_on(i, &ray, nearest_first) {
                    nearest_first = nearest_first.min(toi);
                }
            }
            if let Some((_, toi)) = world.bvh.cast_ray(&ray, nearest_first, |leaf, best| {
                world.cast_ray_on(world.bounded[leaf as usize], &ray, best)
            }) {
                nearest_first = nearest_first.min(toi);
            }
            prop_assert_eq!(ours.to_bits(), nearest_first.to_bits(), "{} vs {}", ours, nearest_first);
        }

        /// The tree and the closed-form cylinders give the nearest hit of a brute-force parry cast
        /// over every obstacle.
        #[test]
        fn rays_match_a_brute_force_cast(
            o in prop::array::uniform3(-9.0..9.0f64),
            d in prop::array::uniform3(-1.0..1.0f64),
        ) {
            let direction = Vector3::from(d);
            prop_assume!(direction.norm() > 1e-3);
            let direction = direction.normalize();
            let origin = Vector3::new(o[0], o[1], o[2].abs() * 0.4 + 0.05);
            let world = ObstacleWorld::new(&course()).unwrap();
            let ours = world.cast_ray(&origin, &direction, 15.0);
            let ray = Ray::new(to_glam(&origin), to_glam(&direction));
            let brute = world
                .entries
                .iter()
                .filter_map(|(s, p)| s.cast_ray(p, &ray, 15.0, true))
                .fold(15.0, f64::min);
            prop_assert!((ours - brute).abs() < 1e-6, "{ours} vs {brute}");
        }
    }
}
