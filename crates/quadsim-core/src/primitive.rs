//! [`Primitive`]: the convex shapes that a vehicle's collision geometry and most obstacles are.

/// A convex primitive in its own frame, centred on its origin: a vehicle's collision shape (from
/// its URDF) and an obstacle's ([`crate::ObstacleShape::Primitive`]) alike. Cylinders and
/// capsules run along z, as in URDF and in world files.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Primitive {
    /// A box.
    Box {
        /// Half extents along x, y, z, m.
        half_extents: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half the length, m.
        half_length: f64,
    },
    /// A capsule along z.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the distance between the cap centres, m.
        half_length: f64,
    },
}

impl Primitive {
    /// Radius of the smallest sphere around the shape's origin that holds it, m.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Primitive::Box { half_extents: h } => (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt(),
            Primitive::Cylinder {
                radius,
                half_length,
            } => (radius * radius + half_length * half_length).sqrt(),
            Primitive::Capsule {
                radius,
                half_length,
            } => radius + half_length,
            Primitive::Sphere { radius } => radius,
        }
    }
}
