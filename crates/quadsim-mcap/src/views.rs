//! What the readers take from Foxglove's standard channels, read from either format (protobuf
//! through [`crate::McapLog::decode`], or the JSON of quadsim 0.1.0): only the fields they use;
//! the rest of each message is ignored.

use serde::Deserialize;

/// `time` / `google.protobuf.Timestamp`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default, Deserialize)]
pub struct Time {
    /// Whole seconds.
    #[serde(default)]
    pub sec: i64,
    /// Nanoseconds, 0 to 999 999 999.
    #[serde(default)]
    pub nsec: i64,
}

impl Time {
    /// As seconds.
    pub fn as_secs_f64(&self) -> f64 {
        self.sec as f64 + self.nsec as f64 * 1e-9
    }
}

/// A vector or a point (`x`, `y`, `z`), double precision.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
pub struct Xyz {
    /// x.
    #[serde(default, deserialize_with = "crate::messages::number64")]
    pub x: f64,
    /// y.
    #[serde(default, deserialize_with = "crate::messages::number64")]
    pub y: f64,
    /// z.
    #[serde(default, deserialize_with = "crate::messages::number64")]
    pub z: f64,
}

/// A quaternion (`x`, `y`, `z`, `w`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct Xyzw {
    /// x.
    #[serde(default)]
    pub x: f64,
    /// y.
    #[serde(default)]
    pub y: f64,
    /// z.
    #[serde(default)]
    pub z: f64,
    /// w.
    #[serde(default = "one")]
    pub w: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for Xyzw {
    fn default() -> Self {
        Self {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// A pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
pub struct PoseView {
    /// Position.
    #[serde(default, deserialize_with = "or_default")]
    pub position: Xyz,
    /// Orientation.
    #[serde(default, deserialize_with = "or_default")]
    pub orientation: Xyzw,
}

/// A box, sphere or cylinder: its pose and full size.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
pub struct PrimitiveView {
    /// Centre and orientation.
    #[serde(default, deserialize_with = "or_default")]
    pub pose: PoseView,
    /// Full size along x, y, z.
    #[serde(default, deserialize_with = "or_default")]
    pub size: Xyz,
}

/// A triangle list: its pose and vertices.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct TrianglesView {
    /// Origin of the points.
    #[serde(default, deserialize_with = "or_default")]
    pub pose: PoseView,
    /// Vertices.
    #[serde(default)]
    pub points: Vec<Xyz>,
}

/// A `foxglove.SceneEntity`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct SceneEntityView {
    /// Identifier.
    #[serde(default)]
    pub id: String,
    /// Frame.
    #[serde(default)]
    pub frame_id: String,
    /// Boxes.
    #[serde(default)]
    pub cubes: Vec<PrimitiveView>,
    /// Spheres.
    #[serde(default)]
    pub spheres: Vec<PrimitiveView>,
    /// Cylinders.
    #[serde(default)]
    pub cylinders: Vec<PrimitiveView>,
    /// Triangle lists.
    #[serde(default)]
    pub triangles: Vec<TrianglesView>,
}

/// A `foxglove.SceneUpdate`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct SceneUpdateView {
    /// Entities.
    #[serde(default)]
    pub entities: Vec<SceneEntityView>,
}

/// A `foxglove.Log`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct LogView {
    /// Time.
    #[serde(default, deserialize_with = "or_default")]
    pub timestamp: Time,
    /// 1 debug, 2 info, 3 warning, 4 error, 5 fatal.
    #[serde(default)]
    pub level: i32,
    /// The message.
    #[serde(default)]
    pub message: String,
    /// `quadsim.<kind>`: `quadsim.outcome`, `quadsim.contact`, `quadsim.funnel_violation`,
    /// `quadsim.warning`.
    #[serde(default)]
    pub name: String,
}

/// One `foxglove.FrameTransform`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct TransformView {
    /// Time.
    #[serde(default, deserialize_with = "or_default")]
    pub timestamp: Time,
    /// Parent frame.
    #[serde(default)]
    pub parent_frame_id: String,
    /// Child frame.
    #[serde(default)]
    pub child_frame_id: String,
    /// Child origin in the parent frame.
    #[serde(default, deserialize_with = "or_default")]
    pub translation: Xyz,
    /// Child orientation in the parent frame.
    #[serde(default, deserialize_with = "or_default")]
    pub rotation: Xyzw,
}

/// `/tf`: a `foxglove.FrameTransforms` (its list), or the single `foxglove.FrameTransform` of
/// quadsim 0.1.0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TransformsView {
    /// The transforms.
    pub transforms: Vec<TransformView>,
}

impl<'de> Deserialize<'de> for TransformsView {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Either {
            Many { transforms: Vec<TransformView> },
            One(TransformView),
        }
        Ok(match Either::deserialize(d)? {
            Either::Many { transforms } => Self { transforms },
            Either::One(t) => Self {
                transforms: vec![t],
            },
        })
    }
}

/// `null` (an absent protobuf message) read as the default.
fn or_default<'de, D: serde::Deserializer<'de>, T: Deserialize<'de> + Default>(
    d: D,
) -> Result<T, D::Error> {
    Ok(Option::<T>::deserialize(d)?.unwrap_or_default())
}
