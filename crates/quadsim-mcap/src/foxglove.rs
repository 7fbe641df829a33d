//! Foxglove's well-known message types used by quadsim, as JSON (field names and layout exactly as
//! the schemas in `schemas/foxglove/` define them). Borrowed (`Cow`) fields let the sink write
//! them without allocating; read back, they are owned.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

/// `time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, Default)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, 0 to 999 999 999.
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds.
    pub fn from_nanos(ns: u64) -> Self {
        Self {
            sec: (ns / 1_000_000_000) as u32,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }

    /// As nanoseconds.
    pub fn as_nanos(&self) -> u64 {
        u64::from(self.sec) * 1_000_000_000 + u64::from(self.nsec)
    }

    /// As seconds.
    pub fn as_secs_f64(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nsec) * 1e-9
    }
}

/// `duration`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds.
    pub nsec: u32,
}

/// `foxglove.Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<nalgebra::Vector3<f64>> for Vector3 {
    fn from(v: nalgebra::Vector3<f64>) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl From<[f64; 3]> for Vector3 {
    fn from(v: [f64; 3]) -> Self {
        Self {
            x: v[0],
            y: v[1],
            z: v[2],
        }
    }
}

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Self {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl From<nalgebra::UnitQuaternion<f64>> for Quaternion {
    fn from(q: nalgebra::UnitQuaternion<f64>) -> Self {
        Self {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }
    }
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Pose {
    /// Position.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl From<nalgebra::Isometry3<f64>> for Pose {
    fn from(p: nalgebra::Isometry3<f64>) -> Self {
        Self {
            position: p.translation.vector.into(),
            orientation: p.rotation.into(),
        }
    }
}

/// `foxglove.Color`, components in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha.
    pub a: f64,
}

/// `foxglove.FrameTransform`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameTransform<'a> {
    /// Time.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: Cow<'a, str>,
    /// Child frame.
    pub child_frame_id: Cow<'a, str>,
    /// Child origin in the parent frame.
    pub translation: Vector3,
    /// Child orientation in the parent frame.
    pub rotation: Quaternion,
}

/// `foxglove.CubePrimitive`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CubePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Full size along x, y, z.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.SpherePrimitive` (an ellipsoid of the given diameters).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpherePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Diameters along x, y, z.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive` (along its z axis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CylinderPrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Diameters along x, y and the height along z.
    pub size: Vector3,
    /// Scale of the bottom face.
    pub bottom_scale: f64,
    /// Scale of the top face.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.LinePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinePrimitive<'a> {
    /// 0: strip, 1: loop, 2: list.
    #[serde(rename = "type")]
    pub line_type: u8,
    /// Origin of the points.
    pub pose: Pose,
    /// Thickness.
    pub thickness: f64,
    /// Thickness in pixels rather than metres.
    pub scale_invariant: bool,
    /// Points.
    pub points: Cow<'a, [Vector3]>,
    /// Colour.
    pub color: Color,
    /// Per-point colours (empty: `color`).
    pub colors: Cow<'a, [Color]>,
    /// Indices into `points` (empty: all in order).
    pub indices: Cow<'a, [u32]>,
}

/// `foxglove.TriangleListPrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TriangleListPrimitive<'a> {
    /// Origin of the points.
    pub pose: Pose,
    /// Vertices, three per triangle unless `indices` says otherwise.
    pub points: Cow<'a, [Vector3]>,
    /// Colour.
    pub color: Color,
    /// Per-vertex colours (empty: `color`).
    pub colors: Cow<'a, [Color]>,
    /// Indices into `points`.
    pub indices: Cow<'a, [u32]>,
}

/// `foxglove.KeyValuePair`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KeyValuePair<'a> {
    /// Key.
    pub key: Cow<'a, str>,
    /// Value.
    pub value: Cow<'a, str>,
}

/// `foxglove.SceneEntity`, with the primitives quadsim uses (arrows, texts and models stay empty).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEntity<'a> {
    /// Time.
    pub timestamp: Time,
    /// Frame the entity lives in.
    pub frame_id: Cow<'a, str>,
    /// Identifier (an update with the same id replaces the entity).
    pub id: Cow<'a, str>,
    /// Zero: until replaced.
    pub lifetime: Duration,
    /// Whether the entity moves with its frame.
    pub frame_locked: bool,
    /// Key-value metadata.
    pub metadata: Cow<'a, [KeyValuePair<'a>]>,
    /// Arrows (unused).
    pub arrows: Cow<'a, [serde_json::Value]>,
    /// Boxes.
    pub cubes: Cow<'a, [CubePrimitive]>,
    /// Spheres.
    pub spheres: Cow<'a, [SpherePrimitive]>,
    /// Cylinders.
    pub cylinders: Cow<'a, [CylinderPrimitive]>,
    /// Lines.
    pub lines: Cow<'a, [LinePrimitive<'a>]>,
    /// Triangle lists.
    pub triangles: Cow<'a, [TriangleListPrimitive<'a>]>,
    /// Texts (unused).
    pub texts: Cow<'a, [serde_json::Value]>,
    /// Models (unused).
    pub models: Cow<'a, [serde_json::Value]>,
}

impl<'a> SceneEntity<'a> {
    /// An entity with no primitives.
    pub fn empty(timestamp: Time, frame_id: &'a str, id: &'a str) -> Self {
        Self {
            timestamp,
            frame_id: Cow::Borrowed(frame_id),
            id: Cow::Borrowed(id),
            lifetime: Duration::default(),
            frame_locked: false,
            metadata: Cow::Borrowed(&[]),
            arrows: Cow::Borrowed(&[]),
            cubes: Cow::Borrowed(&[]),
            spheres: Cow::Borrowed(&[]),
            cylinders: Cow::Borrowed(&[]),
            lines: Cow::Borrowed(&[]),
            triangles: Cow::Borrowed(&[]),
            texts: Cow::Borrowed(&[]),
            models: Cow::Borrowed(&[]),
        }
    }
}

/// `foxglove.SceneEntityDeletion` (never sent by quadsim; here to read any update).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEntityDeletion<'a> {
    /// Time.
    pub timestamp: Time,
    /// 0: matching id, 1: all.
    #[serde(rename = "type")]
    pub deletion_type: u8,
    /// The id.
    pub id: Cow<'a, str>,
}

/// `foxglove.SceneUpdate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneUpdate<'a> {
    /// Deletions.
    pub deletions: Cow<'a, [SceneEntityDeletion<'a>]>,
    /// Entities to add or replace.
    pub entities: Cow<'a, [SceneEntity<'a>]>,
}

/// `foxglove.Log`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Log<'a> {
    /// Time.
    pub timestamp: Time,
    /// 1 debug, 2 info, 3 warning, 4 error, 5 fatal.
    pub level: u8,
    /// The message.
    pub message: Cow<'a, str>,
    /// `quadsim.<kind>`: `quadsim.outcome`, `quadsim.contact`, `quadsim.funnel_violation`,
    /// `quadsim.warning`.
    pub name: Cow<'a, str>,
    /// Empty (no source file).
    pub file: Cow<'a, str>,
    /// 0.
    pub line: u32,
}
