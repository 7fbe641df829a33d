//! nalgebra ⇄ glam at the boundary with rapier. The rest of quadsim speaks nalgebra.

use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::SharedShape;

pub(crate) fn to_glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

pub(crate) fn from_glam(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

pub(crate) fn rotation_to_glam(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i, q.j, q.k, q.w)
}

pub(crate) fn rotation_from_glam(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(q.w, q.x, q.y, q.z))
}

pub(crate) fn pose_to_glam(p: &Isometry3<f64>) -> Pose {
    Pose::from_parts(
        to_glam(&p.translation.vector),
        rotation_to_glam(&p.rotation),
    )
}

/// The pose that turns a parry cylinder (whose axis is y) to run along z, the axis of quadsim's,
/// URDF's and the world files' cylinders. Capsules need none: parry has `capsule_z`.
fn cylinder_along_z() -> Pose {
    Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2))
}

/// A primitive as a parry shape and the pose of that shape in the primitive's frame (a
/// cylinder turned to run along z): the one conversion for the vehicle's colliders and the
/// obstacles'.
pub(crate) fn primitive_shape(primitive: &quadsim_core::Primitive) -> (SharedShape, Pose) {
    use quadsim_core::Primitive;
    match *primitive {
        Primitive::Box { half_extents: h } => {
            (SharedShape::cuboid(h[0], h[1], h[2]), Pose::IDENTITY)
        }
        Primitive::Sphere { radius } => (SharedShape::ball(radius), Pose::IDENTITY),
        Primitive::Cylinder {
            radius,
            half_length,
        } => (
            SharedShape::cylinder(half_length, radius),
            cylinder_along_z(),
        ),
        Primitive::Capsule {
            radius,
            half_length,
        } => (SharedShape::capsule_z(half_length, radius), Pose::IDENTITY),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_round_trip_and_act_alike() {
        let q = UnitQuaternion::from_euler_angles(0.4, 0.3, 0.2);
        let g = rotation_to_glam(&q);
        let v = Vector3::new(1.0, -2.0, 0.5);
        assert!((from_glam(g * to_glam(&v)) - q * v).norm() < 1e-14);
        assert!(rotation_from_glam(g).angle_to(&q) < 1e-14);
    }
}
