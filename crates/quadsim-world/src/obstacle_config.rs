//! `[[obstacles]]` entries as the world file writes them, chosen by `type`.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// One `[[obstacles]]` entry. Sizes are full sizes (as URDF writes them), poses are the centre
/// of the shape in the world frame (`xyz`, m) and its roll, pitch, yaw (`rpy`, rad, ZYX).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ObstacleConfig {
    /// The ground: everything below the plane `z = height_m`.
    Ground(GroundConfig),
    /// A box.
    Box(BoxConfig),
    /// A sphere.
    Sphere(SphereConfig),
    /// A cylinder along its own z axis.
    Cylinder(CylinderConfig),
    /// A capsule along its own z axis.
    Capsule(CapsuleConfig),
    /// A triangle mesh from a Wavefront OBJ or an STL file (ASCII or binary).
    Mesh(MeshConfig),
    /// A racing gate: a rectangular frame of four square bars around an opening, flown through
    /// along the gate's own x axis. Makes four boxes `<name>.top`, `.bottom`, `.left` (+y side)
    /// and `.right`.
    Gate(GateConfig),
    /// A regular grid of one shape: `count[i]` copies `spacing[i]` apart along each world axis,
    /// the first at `origin`. Names are `<name>[i,j,k]`.
    Grid(GridConfig),
    /// A seeded random scatter of one shape (a forest): centres drawn uniformly in the box
    /// `[region_min, region_max]`, at least `min_spacing_m` apart, and with every copy at least
    /// `keep_clear_m` away from the reference trajectory. Names are `<name>[k]`. The same seed
    /// gives the same course.
    Scatter(ScatterConfig),
}

/// The ground: everything below the plane `z = height_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundConfig {
    /// Name (default `"ground"`).
    #[serde(default = "ground_name")]
    pub name: String,
    /// Height of the plane, m (default 0).
    #[serde(default)]
    pub height_m: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxConfig {
    /// Unique name.
    pub name: String,
    /// Centre, world frame, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad (default 0).
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Full size along the box's x, y, z, m.
    pub size: [f64; 3],
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A sphere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereConfig {
    /// Unique name.
    pub name: String,
    /// Centre, world frame, m.
    pub xyz: [f64; 3],
    /// Radius, m.
    pub radius: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A cylinder along its own z axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderConfig {
    /// Unique name.
    pub name: String,
    /// Centre, world frame, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad (default 0: upright).
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Radius, m.
    pub radius: f64,
    /// Full length, m.
    pub length: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A capsule along its own z axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleConfig {
    /// Unique name.
    pub name: String,
    /// Centre, world frame, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad (default 0: upright).
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Radius, m.
    pub radius: f64,
    /// Length of the straight part (between the cap centres), m.
    pub length: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A triangle mesh from a Wavefront OBJ or an STL file (ASCII or binary).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshConfig {
    /// Unique name.
    pub name: String,
    /// The file, relative to the world file (`.obj` or `.stl`).
    pub file: PathBuf,
    /// Pose of the mesh's own origin, world frame, m (default 0).
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad (default 0).
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Scale applied to the file's coordinates (default 1: the file is in metres).
    #[serde(default = "one")]
    pub scale: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A racing gate: a rectangular frame of four square bars around an opening, flown through
/// along the gate's own x axis. Makes four boxes `<name>.top`, `.bottom`, `.left` (+y side)
/// and `.right`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GateConfig {
    /// Unique name (prefix of the four bars).
    pub name: String,
    /// Centre of the opening, world frame, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad (default 0: the opening faces +x).
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Width of the opening (along the gate's y), m.
    pub width: f64,
    /// Height of the opening (along the gate's z), m.
    pub height: f64,
    /// Side of the bars' square cross-section, m (default 0.1).
    #[serde(default = "default_bar")]
    pub bar: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A regular grid of one shape: `count[i]` copies `spacing[i]` apart along each world axis,
/// the first at `origin`. Names are `<name>[i,j,k]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    /// Name prefix.
    pub name: String,
    /// The shape of each copy.
    pub shape: PrimitiveConfig,
    /// Centre of the first copy, world frame, m.
    pub origin: [f64; 3],
    /// Copies along x, y, z (each ≥ 1).
    pub count: [u32; 3],
    /// Spacing along x, y, z, m.
    pub spacing: [f64; 3],
    /// Roll, pitch, yaw of every copy, rad (default 0).
    #[serde(default)]
    pub rpy: [f64; 3],
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// A seeded random scatter of one shape (a forest): centres drawn uniformly in the box
/// `[region_min, region_max]`, at least `min_spacing_m` apart, and with every copy at least
/// `keep_clear_m` away from the reference trajectory. Names are `<name>[k]`. The same seed
/// gives the same course.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScatterConfig {
    /// Name prefix.
    pub name: String,
    /// The shape of each copy.
    pub shape: PrimitiveConfig,
    /// Lower corner of the region of centres, world frame, m.
    pub region_min: [f64; 3],
    /// Upper corner (a component equal to `region_min`'s fixes that coordinate), m.
    pub region_max: [f64; 3],
    /// How many copies (1 to 10000).
    pub count: u32,
    /// Seed of the random draw.
    pub seed: u64,
    /// Smallest distance between two centres, m (default 0).
    #[serde(default)]
    pub min_spacing_m: f64,
    /// Smallest distance from a copy's surface to the reference path, m (default 0: none).
    #[serde(default)]
    pub keep_clear_m: f64,
    /// Friction coefficient (default [`DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Restitution coefficient (default [`DEFAULT_RESTITUTION`]).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
}

/// The shape of each copy of a `grid` or `scatter`, chosen by `type`: a world file's way of
/// writing a [`quadsim_core::Primitive`], the one shape type of obstacles and vehicles. It stays
/// a type of its own because the file writes full sizes and lengths (as URDF does) where the
/// primitive holds half extents, and because serde reads it; it becomes a primitive, checked, in
/// one place (the obstacle checker).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum PrimitiveConfig {
    /// A box of this full size, m.
    Box {
        /// Full size along x, y, z, m.
        size: [f64; 3],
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
        /// Full length, m.
        length: f64,
    },
    /// A capsule along z.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the straight part, m.
        length: f64,
    },
}

impl ObstacleConfig {
    /// The entry's `name`.
    pub fn name(&self) -> &str {
        match self {
            Self::Ground(c) => &c.name,
            Self::Box(c) => &c.name,
            Self::Sphere(c) => &c.name,
            Self::Cylinder(c) => &c.name,
            Self::Capsule(c) => &c.name,
            Self::Mesh(c) => &c.name,
            Self::Gate(c) => &c.name,
            Self::Grid(c) => &c.name,
            Self::Scatter(c) => &c.name,
        }
    }

    /// The entry's `(friction, restitution)` as written (`None`: the default).
    pub fn surface(&self) -> (f64, f64) {
        match self {
            Self::Ground(c) => (c.friction, c.restitution),
            Self::Box(c) => (c.friction, c.restitution),
            Self::Sphere(c) => (c.friction, c.restitution),
            Self::Cylinder(c) => (c.friction, c.restitution),
            Self::Capsule(c) => (c.friction, c.restitution),
            Self::Mesh(c) => (c.friction, c.restitution),
            Self::Gate(c) => (c.friction, c.restitution),
            Self::Grid(c) => (c.friction, c.restitution),
            Self::Scatter(c) => (c.friction, c.restitution),
        }
    }
}

/// An obstacle's friction coefficient when its entry gives none.
pub const DEFAULT_FRICTION: f64 = 0.5;
/// An obstacle's restitution coefficient when its entry gives none.
pub const DEFAULT_RESTITUTION: f64 = 0.0;

fn default_friction() -> f64 {
    DEFAULT_FRICTION
}

fn default_restitution() -> f64 {
    DEFAULT_RESTITUTION
}

fn ground_name() -> String {
    "ground".into()
}

fn one() -> f64 {
    1.0
}

fn default_bar() -> f64 {
    0.1
}

/// `[range_finder]`: ray-cast beams from the vehicle's centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeFinderConfig {
    /// Beam directions in the body frame (normalised; at most 16).
    pub directions_body: Vec<[f64; 3]>,
    /// Longest range, m (a beam that hits nothing reads this).
    pub max_range_m: f64,
    /// White noise on each beam's reading as the controller sees it, m (default 0; applied only
    /// with `[[sensors]]`).
    #[serde(default)]
    pub noise_std_m: f64,
}
