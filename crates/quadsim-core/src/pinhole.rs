use nalgebra::Vector3;

/// A pinhole camera's intrinsics in OpenCV's (and ROS's, and Foxglove's) convention: pixel
/// `(u, v)` (column, row; the centre of the top-left pixel is `(0, 0)`) sees along the optical
/// frame's direction `((u − cx) / fx, (v − cy) / fy, 1)`; no distortion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeIntrinsics {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Focal length in pixels, horizontal.
    pub fx: f64,
    /// Focal length in pixels, vertical.
    pub fy: f64,
    /// Principal point, column.
    pub cx: f64,
    /// Principal point, row.
    pub cy: f64,
}

impl PinholeIntrinsics {
    /// A `width × height` camera of horizontal field of view `horizontal_fov_rad`, square pixels,
    /// the principal point at the image's centre (`((width − 1) / 2, (height − 1) / 2)`).
    pub fn from_horizontal_fov(width: u32, height: u32, horizontal_fov_rad: f64) -> Self {
        let fx = 0.5 * width as f64 / (0.5 * horizontal_fov_rad).tan();
        Self {
            width,
            height,
            fx,
            fy: fx,
            cx: 0.5 * (width as f64 - 1.0),
            cy: 0.5 * (height as f64 - 1.0),
        }
    }

    /// Pixels in the image.
    pub fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The direction pixel `(u, v)` sees along, optical frame, with unit depth (z = 1): its
    /// length is the range per metre of depth.
    pub fn ray_optical(&self, u: f64, v: f64) -> Vector3<f64> {
        Vector3::new((u - self.cx) / self.fx, (v - self.cy) / self.fy, 1.0)
    }

    /// The camera matrix `K`, row-major (Foxglove's `CameraCalibration.K`).
    pub fn k(&self) -> [f64; 9] {
        [
            self.fx, 0.0, self.cx, //
            0.0, self.fy, self.cy, //
            0.0, 0.0, 1.0,
        ]
    }

    /// The projection matrix `P` of a monocular camera, row-major (`[K | 0]`).
    pub fn p(&self) -> [f64; 12] {
        [
            self.fx, 0.0, self.cx, 0.0, //
            0.0, self.fy, self.cy, 0.0, //
            0.0, 0.0, 1.0, 0.0,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_edge_pixels_see_half_the_field_of_view_out() {
        let k = PinholeIntrinsics::from_horizontal_fov(64, 48, 90f64.to_radians());
        assert!((k.fx - 32.0).abs() < 1e-12);
        // The left edge of the image (u = −0.5) is 45° out.
        let edge = k.ray_optical(-0.5, k.cy);
        assert!((edge.x.atan2(edge.z) + 45f64.to_radians()).abs() < 1e-12);
        assert_eq!(k.ray_optical(k.cx, k.cy), Vector3::z());
        assert_eq!(k.pixels(), 3072);
    }
}
