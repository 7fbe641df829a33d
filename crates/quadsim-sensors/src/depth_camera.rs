//! [`DepthCameraParams`]: a pinhole depth camera's intrinsics, mount, rate, depth limits and
//! noise; [`DepthNoise`]: the noise it adds to a rendered image.

use quadsim_core::{OutOfRange, PinholeIntrinsics, SensorMount, SplitMix64};
use serde::{Deserialize, Serialize};

use crate::ray_noise::RayNoise;

/// Largest image side, pixels.
pub const MAX_IMAGE_SIDE: u32 = 4096;

/// A depth camera's parameters. Read from a file, a key left out keeps the value of
/// [`DepthCameraParams::default`] (a 64 × 48 camera, 90° across, looking forward at 30 Hz).
///
/// The intrinsics come from `horizontal_fov_deg` (square pixels, the principal point at the
/// image's centre) unless `fx`, `fy`, `cx` or `cy` are given: each given one replaces its
/// derived value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthCameraParams {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Horizontal field of view, degrees (in (0, 180)).
    pub horizontal_fov_deg: f64,
    /// Focal length, pixels, horizontal (replaces the one of the field of view).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fx: Option<f64>,
    /// Focal length, pixels, vertical (default: `fx`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fy: Option<f64>,
    /// Principal point, column (default: the image's centre, `(width − 1) / 2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cx: Option<f64>,
    /// Principal point, row (default: `(height − 1) / 2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cy: Option<f64>,
    /// The camera frame's origin in the body frame (from the centre of mass, `base_link`), m.
    pub xyz: [f64; 3],
    /// The camera frame's roll, pitch, yaw in the body frame, rad (ZYX; 0: looking forward along
    /// the body's x axis). The optical frame (z forward, x right, y down) follows REP 103.
    pub rpy: [f64; 3],
    /// Images per second, Hz (rounded to whole physics steps).
    pub rate_hz: f64,
    /// Nearest depth the camera measures, m: nearer surfaces read `−∞`.
    pub min_depth_m: f64,
    /// Farthest depth, m: beyond it (or nothing at all) reads `+∞`.
    pub max_depth_m: f64,
    /// Standard deviation of the depth noise as a fraction of the depth (range-proportional
    /// Gaussian: σ = `noise_std_fraction` × depth).
    pub noise_std_fraction: f64,
    /// Chance that a pixel is dropped (reads NaN), in [0, 1].
    pub dropout_probability: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for DepthCameraParams {
    fn default() -> Self {
        Self {
            width: 64,
            height: 48,
            horizontal_fov_deg: 90.0,
            fx: None,
            fy: None,
            cx: None,
            cy: None,
            xyz: [0.0; 3],
            rpy: [0.0; 3],
            rate_hz: 30.0,
            min_depth_m: 0.1,
            max_depth_m: 20.0,
            noise_std_fraction: 0.0,
            dropout_probability: 0.0,
            seed: 0,
        }
    }
}

impl DepthCameraParams {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        for (field, side) in [("width", self.width), ("height", self.height)] {
            OutOfRange::check(
                field,
                side,
                (1..=MAX_IMAGE_SIDE).contains(&side),
                format!("1 to {MAX_IMAGE_SIDE} pixels"),
            )?;
        }
        OutOfRange::check(
            "horizontal_fov_deg",
            self.horizontal_fov_deg,
            self.horizontal_fov_deg > 0.0 && self.horizontal_fov_deg < 180.0,
            "more than 0 and less than 180 (degrees)",
        )?;
        for (field, f) in [("fx", self.fx), ("fy", self.fy)] {
            if let Some(f) = f {
                OutOfRange::positive(field, f)?;
            }
        }
        for (field, c) in [("cx", self.cx), ("cy", self.cy)] {
            if let Some(c) = c {
                OutOfRange::check(field, c, c.is_finite(), "a finite number (pixels)")?;
            }
        }
        crate::ray_noise::check_mount(&self.xyz, &self.rpy)?;
        crate::checks::rate("rate_hz", self.rate_hz)?;
        OutOfRange::non_negative("min_depth_m", self.min_depth_m)?;
        OutOfRange::check(
            "max_depth_m",
            self.max_depth_m,
            self.max_depth_m.is_finite() && self.max_depth_m > self.min_depth_m,
            format!("a finite number > min_depth_m ({} m)", self.min_depth_m),
        )?;
        OutOfRange::non_negative("noise_std_fraction", self.noise_std_fraction)?;
        crate::ray_noise::check_probability("dropout_probability", self.dropout_probability)
    }

    /// The intrinsics.
    pub fn intrinsics(&self) -> PinholeIntrinsics {
        let mut k = PinholeIntrinsics::from_horizontal_fov(
            self.width,
            self.height,
            self.horizontal_fov_deg.to_radians(),
        );
        if let Some(fx) = self.fx {
            k.fx = fx;
            k.fy = fx;
        }
        if let Some(fy) = self.fy {
            k.fy = fy;
        }
        if let Some(cx) = self.cx {
            k.cx = cx;
        }
        if let Some(cy) = self.cy {
            k.cy = cy;
        }
        k
    }

    /// Where the camera sits.
    pub fn mount(&self) -> SensorMount {
        SensorMount::from_xyz_rpy(self.xyz, self.rpy)
    }
}

/// The noise of a depth camera: each pixel's depth `d` (a finite one within the limits) becomes
/// `d · (1 + σ_f · n)` with `n` standard normal, or NaN with the dropout probability; the
/// seed's stream gives the same image for the same scene every time.
#[derive(Debug, Clone)]
pub struct DepthNoise {
    noise: RayNoise,
    std_fraction: f64,
}

impl DepthNoise {
    /// The noise of `params`.
    pub fn new(params: &DepthCameraParams) -> Self {
        Self {
            noise: RayNoise::new(
                SplitMix64::stream(params.seed, quadsim_core::stream_ids::DEPTH_CAMERA),
                params.dropout_probability,
            ),
            std_fraction: params.noise_std_fraction,
        }
    }

    /// Whether it changes anything.
    pub fn is_active(&self) -> bool {
        self.std_fraction > 0.0 || self.noise.drops()
    }

    /// Adds the noise to `depth_m` in place (infinite depths are left as they are).
    pub fn apply(&mut self, depth_m: &mut [f32]) {
        if !self.is_active() {
            return;
        }
        let f = self.std_fraction;
        self.noise.apply(depth_m, |d, n| d * (1.0 + f * n));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_field() {
        DepthCameraParams::default().validate().unwrap();
        let bad = |p: DepthCameraParams| p.validate().unwrap_err().field;
        let d = DepthCameraParams::default();
        assert_eq!(bad(DepthCameraParams { width: 0, ..d }), "width");
        assert_eq!(
            bad(DepthCameraParams {
                horizontal_fov_deg: 180.0,
                ..d
            }),
            "horizontal_fov_deg"
        );
        assert_eq!(
            bad(DepthCameraParams {
                max_depth_m: 0.05,
                ..d
            }),
            "max_depth_m"
        );
        assert_eq!(
            bad(DepthCameraParams {
                dropout_probability: 1.5,
                ..d
            }),
            "dropout_probability"
        );
        assert_eq!(
            bad(DepthCameraParams {
                fx: Some(-1.0),
                ..d
            }),
            "fx"
        );
        assert_eq!(
            bad(DepthCameraParams {
                xyz: [f64::NAN, 0.0, 0.0],
                ..d
            }),
            "xyz"
        );
    }

    #[test]
    fn given_intrinsics_replace_the_derived_ones() {
        let d = DepthCameraParams::default();
        assert!((d.intrinsics().fx - 32.0).abs() < 1e-12);
        let k = DepthCameraParams {
            fx: Some(50.0),
            cy: Some(20.0),
            ..d
        }
        .intrinsics();
        assert_eq!((k.fx, k.fy, k.cx, k.cy), (50.0, 50.0, 31.5, 20.0));
    }
}
