//! `visualization_msgs`: the world's obstacles as markers (and the few types a marker holds).

use serde::{Deserialize, Serialize};

use super::geometry_msgs::{Point, Pose, Vector3};
use super::ros_message;
use super::sensor_msgs::Bytes;
use super::std_msgs::Header;

/// `builtin_interfaces/Duration`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Duration {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds.
    pub nanosec: u32,
}

/// `std_msgs/ColorRGBA`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ColorRgba {
    /// Red, 0–1.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Opacity.
    pub a: f32,
}

/// `sensor_msgs/CompressedImage` (a marker's texture; empty here).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Stamp and frame.
    pub header: Header,
    /// `jpeg`, `png`.
    pub format: String,
    /// The image.
    pub data: Bytes,
}

/// `visualization_msgs/UVCoordinate`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct UvCoordinate {
    /// u.
    pub u: f32,
    /// v.
    pub v: f32,
}

/// `visualization_msgs/MeshFile` (a marker's embedded mesh; empty here).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MeshFile {
    /// Its name.
    pub filename: String,
    /// Its bytes.
    pub data: Bytes,
}

/// `visualization_msgs/Marker`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Stamp and frame.
    pub header: Header,
    /// Namespace (quadsim: `obstacles`).
    pub ns: String,
    /// Id within the namespace.
    pub id: i32,
    /// `CUBE` 1, `SPHERE` 2, `CYLINDER` 3, `TRIANGLE_LIST` 11, …
    #[serde(rename = "type")]
    pub kind: i32,
    /// `ADD` 0.
    pub action: i32,
    /// Pose.
    pub pose: Pose,
    /// Size (the diameters for a sphere or a cylinder).
    pub scale: Vector3,
    /// Colour.
    pub color: ColorRgba,
    /// How long it stays (0: for ever).
    pub lifetime: Duration,
    /// Whether it moves with its frame.
    pub frame_locked: bool,
    /// A list marker's points (a triangle list's vertices, three per triangle).
    pub points: Vec<Point>,
    /// Per-point colours.
    pub colors: Vec<ColorRgba>,
    /// Texture (none).
    pub texture_resource: String,
    /// Texture image (none).
    pub texture: CompressedImage,
    /// Texture coordinates (none).
    pub uv_coordinates: Vec<UvCoordinate>,
    /// Text (the obstacle's name).
    pub text: String,
    /// Mesh resource (none).
    pub mesh_resource: String,
    /// Embedded mesh (none).
    pub mesh_file: MeshFile,
    /// Mesh materials.
    pub mesh_use_embedded_materials: bool,
}

/// `visualization_msgs/MarkerArray`: on `/obstacles` (latched).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MarkerArray {
    /// The markers.
    pub markers: Vec<Marker>,
}

ros_message!(MarkerArray, "visualization_msgs", "MarkerArray");
