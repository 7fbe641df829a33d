//! A ray against a solid cylinder in closed form.
//!
//! parry casts rays on cylinders with GJK (an iterative support-map search, about 1 µs a cast);
//! the forest's trees made that half the closed-loop step. The cylinder is the intersection of an
//! infinite round column and a slab, so the ray's parameter interval inside it is the intersection
//! of a quadratic's root interval and a linear one: a handful of flops.

use rapier3d_f64::parry::query::Ray;
use rapier3d_f64::parry::shape::Cylinder;
use rapier3d_f64::prelude::SharedShape;

/// A bounded obstacle's shape as a ray meets it, in its own frame: the one place a cast chooses
/// the closed-form cylinder over parry's general cast (the range finder's beams through
/// [`crate::plant::ObstacleWorld`] and the cameras' and lidars' rays through [`crate::plant::RayScene`] alike).
#[derive(Clone)]
pub(crate) enum SolidSurface {
    /// parry's cylinder (axis local y), in closed form.
    Cylinder(Cylinder),
    /// Anything else, by parry's ray cast.
    Shape(SharedShape),
}

impl SolidSurface {
    /// The surface of `shape`.
    pub(crate) fn of(shape: &SharedShape) -> Self {
        match shape.as_cylinder() {
            Some(c) => Self::Cylinder(*c),
            None => Self::Shape(shape.clone()),
        }
    }

    /// Time of impact of `ray` (in the shape's local frame) within `max_toi`, solid: 0 from
    /// inside, `None` when it misses.
    #[inline]
    pub(crate) fn cast_local(&self, ray: &Ray, max_toi: f64) -> Option<f64> {
        match self {
            Self::Cylinder(c) => c.toi(ray, max_toi),
            Self::Shape(s) => s.toi(ray, max_toi),
        }
    }
}

/// A solid shape's ray test in its own frame: what a loop over many rays is generic over, so
/// that it tests one kind of shape in straight code (the kind chosen once, outside the loop).
pub(crate) trait LocalCast {
    /// Time of impact of `ray` within `max_toi`, solid (0 from inside).
    fn toi(&self, ray: &Ray, max_toi: f64) -> Option<f64>;
}

impl LocalCast for Cylinder {
    #[inline]
    fn toi(&self, ray: &Ray, max_toi: f64) -> Option<f64> {
        cast_local_ray_on_cylinder(self, ray, max_toi)
    }
}

impl LocalCast for SharedShape {
    #[inline]
    fn toi(&self, ray: &Ray, max_toi: f64) -> Option<f64> {
        self.cast_local_ray(ray, max_toi, true)
    }
}

/// Time of impact of `ray` (in the cylinder's local frame, where its axis is local y) on the solid
/// cylinder: the smallest `t ∈ [0, max_toi]` with `origin + t·dir` inside or on it; 0 when the ray
/// starts inside. `None` when it misses within `max_toi`. Same contract as parry's
/// `cast_local_ray(…, solid = true)`.
pub(crate) fn cast_local_ray_on_cylinder(
    cylinder: &Cylinder,
    ray: &Ray,
    max_toi: f64,
) -> Option<f64> {
    let (o, d) = (ray.origin, ray.dir);
    let r = cylinder.radius;
    let h = cylinder.half_height;
    // The column x² + z² ≤ r²: a t² + 2 b t + c ≤ 0.
    let a = d.x * d.x + d.z * d.z;
    let b = o.x * d.x + o.z * d.z;
    let c = o.x * o.x + o.z * o.z - r * r;
    let (mut t_in, mut t_out) = if a <= f64::EPSILON * f64::EPSILON {
        // Parallel to the axis: inside the column for every t, or for none.
        if c > 0.0 {
            return None;
        }
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        let discriminant = b * b - a * c;
        if discriminant < 0.0 {
            return None;
        }
        // The numerically stable pair of roots (no cancellation between −b and √Δ).
        let q = -(b + b.signum() * discriminant.sqrt());
        if q == 0.0 {
            // b = 0 and Δ = 0: a tangent through the axis's closest point at t = 0 (c = 0).
            (0.0, 0.0)
        } else {
            let (t1, t2) = (q / a, c / q);
            (t1.min(t2), t1.max(t2))
        }
    };
    // The slab |y| ≤ h.
    if d.y.abs() <= f64::EPSILON {
        if o.y.abs() > h {
            return None;
        }
    } else {
        let (t1, t2) = ((-h - o.y) / d.y, (h - o.y) / d.y);
        t_in = t_in.max(t1.min(t2));
        t_out = t_out.min(t1.max(t2));
    }
    if t_in > t_out || t_out < 0.0 {
        return None;
    }
    let toi = t_in.max(0.0);
    (toi <= max_toi).then_some(toi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rapier3d_f64::parry::math::Vector;
    use rapier3d_f64::parry::query::RayCast;

    fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
        Ray::new(
            Vector::new(o[0], o[1], o[2]),
            Vector::new(d[0], d[1], d[2]).normalize(),
        )
    }

    #[test]
    fn hits_the_side_the_cap_and_nothing_beyond_range() {
        let c = Cylinder::new(2.0, 0.5);
        let side = ray([-3.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        assert!((cast_local_ray_on_cylinder(&c, &side, 10.0).unwrap() - 2.5).abs() < 1e-12);
        assert_eq!(cast_local_ray_on_cylinder(&c, &side, 2.4), None);
        let cap = ray([0.1, 5.0, 0.0], [0.0, -1.0, 0.0]);
        assert!((cast_local_ray_on_cylinder(&c, &cap, 10.0).unwrap() - 3.0).abs() < 1e-12);
        let inside = ray([0.0, 0.0, 0.2], [0.3, 0.4, 0.5]);
        assert_eq!(cast_local_ray_on_cylinder(&c, &inside, 10.0), Some(0.0));
        let away = ray([-3.0, 0.0, 0.0], [-1.0, 0.0, 0.0]);
        assert_eq!(cast_local_ray_on_cylinder(&c, &away, 10.0), None);
        let above = ray([-3.0, 2.5, 0.0], [1.0, 0.0, 0.0]);
        assert_eq!(cast_local_ray_on_cylinder(&c, &above, 10.0), None);
    }

    proptest! {
        /// Agrees with parry's GJK cast (to its tolerance) on hit or miss and time of impact.
        #[test]
        fn agrees_with_parry(
            o in prop::array::uniform3(-6.0..6.0f64),
            d in prop::array::uniform3(-1.0..1.0f64),
            half_height in 0.1..4.0f64,
            radius in 0.05..2.0f64,
        ) {
            prop_assume!(d.iter().map(|x| x * x).sum::<f64>() > 1e-4);
            let c = Cylinder::new(half_height, radius);
            let r = ray(o, d);
            let ours = cast_local_ray_on_cylinder(&c, &r, 20.0);
            let parry = c.cast_local_ray(&r, 20.0, true);
            match (ours, parry) {
                (Some(a), Some(b)) => prop_assert!((a - b).abs() < 1e-6, "{a} vs {b}"),
                (None, None) => {}
                // Grazing rays: GJK and the closed form may disagree on a hit of zero length.
                (Some(a), None) | (None, Some(a)) => {
                    let p = r.point_at(a);
                    let rim = (p.x.hypot(p.z) - radius).abs().min((p.y.abs() - half_height).abs());
                    prop_assert!(rim < 1e-6, "{ours:?} vs {parry:?}");
                }
            }
        }
    }
}
