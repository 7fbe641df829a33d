//! What a ray-cast sensor hands a log: a depth image or a point cloud, borrowed.

use crate::{PinholeIntrinsics, SensorMount};

/// One depth image of a camera, borrowed from the simulation's buffer.
///
/// Depth is metric, along the optical axis (ROS REP 118), row-major from the top-left pixel:
/// `+∞` where nothing is within the camera's maximum depth, `−∞` where the surface is nearer than
/// its minimum, NaN where the camera dropped the pixel.
#[derive(Debug, Clone, Copy)]
pub struct DepthImageFrame<'a> {
    /// The camera's name (its `[[sensors]]` entry's `name`).
    pub name: &'a str,
    /// When the image was taken, s.
    pub time_s: f64,
    /// The camera's intrinsics.
    pub intrinsics: &'a PinholeIntrinsics,
    /// Where it sits on the vehicle.
    pub mount: &'a SensorMount,
    /// Depth per pixel, m.
    pub depth_m: &'a [f32],
}

/// One scan of a lidar, borrowed from the simulation's buffer.
#[derive(Debug, Clone, Copy)]
pub struct PointCloudFrame<'a> {
    /// The lidar's name.
    pub name: &'a str,
    /// When the scan was taken, s.
    pub time_s: f64,
    /// Where it sits on the vehicle.
    pub mount: &'a SensorMount,
    /// The returns, body frame, m (beams that returned nothing are left out).
    pub points_body: &'a [[f32; 3]],
}

/// An image or a scan, as the vehicle's cameras and lidars take them: what a log records and
/// what a controller that flies by sight is shown ([`crate::Controller::observe`]).
#[derive(Debug, Clone, Copy)]
pub enum SensorFrame<'a> {
    /// A depth camera's image.
    Depth(DepthImageFrame<'a>),
    /// A lidar's scan.
    Cloud(PointCloudFrame<'a>),
}
