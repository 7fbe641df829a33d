//! `sensor_msgs`: the IMU.

use serde::{Deserialize, Serialize};

use super::geometry_msgs::{Quaternion, Vector3};
use super::std_msgs::Header;
use super::{Covariance3, ros_message};

/// `sensor_msgs/Imu`: orientation, angular velocity and linear acceleration in the IMU's frame;
/// the acceleration is the specific force (REP 145: `+g` up at rest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp and the IMU's frame.
    pub header: Header,
    /// The orientation (the frame's, in the world).
    pub orientation: Quaternion,
    /// Its covariance (`-1` first: unknown).
    pub orientation_covariance: Covariance3,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3,
    /// Its covariance.
    pub angular_velocity_covariance: Covariance3,
    /// Specific force, m/s².
    pub linear_acceleration: Vector3,
    /// Its covariance.
    pub linear_acceleration_covariance: Covariance3,
}

ros_message!(Imu, "sensor_msgs", "Imu");

/// `uint8[]` written as one block (CDR's `sequence<octet>`), not byte by byte.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Bytes(#[serde(with = "serde_bytes")] pub Vec<u8>);

/// `sensor_msgs/Image`: the depth camera's image, `32FC1` (depth along the optical axis, m,
/// little-endian `f32`; as REP 117 says, `+inf` where nothing is within range and NaN where a
/// pixel dropped out), in the camera's optical frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Image {
    /// Stamp and the optical frame.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// `32FC1`.
    pub encoding: String,
    /// 0: little-endian.
    pub is_bigendian: u8,
    /// Bytes per row.
    pub step: u32,
    /// The pixels, row by row from the top.
    pub data: Bytes,
}

/// `sensor_msgs/RegionOfInterest`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RegionOfInterest {
    /// Left.
    pub x_offset: u32,
    /// Top.
    pub y_offset: u32,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Whether to rectify.
    pub do_rectify: bool,
}

/// `sensor_msgs/CameraInfo`: the pinhole intrinsics of the depth camera (no distortion).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraInfo {
    /// Stamp and the optical frame.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// `plumb_bob`.
    pub distortion_model: String,
    /// Distortion coefficients (five zeros).
    pub d: Vec<f64>,
    /// The camera matrix, row-major.
    pub k: Covariance3,
    /// Rectification (identity).
    pub r: Covariance3,
    /// Projection, row-major 3 × 4.
    pub p: Projection,
    /// Binning.
    pub binning_x: u32,
    /// Binning.
    pub binning_y: u32,
    /// The whole image.
    pub roi: RegionOfInterest,
}

/// A 3 × 4 projection matrix, row-major (`float64[12]`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Projection(pub [f64; 12]);

/// `sensor_msgs/PointField`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointField {
    /// `x`, `y`, `z`.
    pub name: String,
    /// Byte offset in a point.
    pub offset: u32,
    /// 7: `FLOAT32`.
    pub datatype: u8,
    /// Elements.
    pub count: u32,
}

/// `sensor_msgs/PointCloud2`: the lidar's returns, `x, y, z` as `f32`, in `base_link`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointCloud2 {
    /// Stamp and frame.
    pub header: Header,
    /// 1: unordered.
    pub height: u32,
    /// Points.
    pub width: u32,
    /// The fields of a point.
    pub fields: Vec<PointField>,
    /// Little-endian.
    pub is_bigendian: bool,
    /// Bytes per point (12).
    pub point_step: u32,
    /// Bytes per row.
    pub row_step: u32,
    /// The points.
    pub data: Bytes,
    /// No invalid points (beams that returned nothing are left out).
    pub is_dense: bool,
}

ros_message!(Image, "sensor_msgs", "Image");
ros_message!(CameraInfo, "sensor_msgs", "CameraInfo");
ros_message!(PointCloud2, "sensor_msgs", "PointCloud2");

/// `sensor_msgs/Range`: one beam of the range finder, along the x axis of its frame
/// (`range_<i>`); `+inf` when nothing is within its range (REP 117).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Stamp and the beam's frame.
    pub header: Header,
    /// `ULTRASOUND` 0, `INFRARED` 1 (quadsim: 1, a ray).
    pub radiation_type: u8,
    /// The beam's width, rad (0: a ray).
    pub field_of_view: f32,
    /// Shortest range, m.
    pub min_range: f32,
    /// Longest range, m.
    pub max_range: f32,
    /// The reading, m.
    pub range: f32,
    /// Its variance, m² (0: the truth).
    pub variance: f32,
}

ros_message!(Range, "sensor_msgs", "Range");
