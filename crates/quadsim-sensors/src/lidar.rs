//! [`LidarParams`]: a scanning lidar's beam pattern, mount, rate, range and noise;
//! [`LidarNoise`]: the noise it adds to a scan.

use nalgebra::Vector3;
use quadsim_core::{OutOfRange, SensorMount, SplitMix64};
use serde::{Deserialize, Serialize};

use crate::ray_noise::RayNoise;

/// Most beams a lidar may have (channels × samples).
pub const MAX_LIDAR_BEAMS: u32 = 1 << 20;

/// A lidar's parameters. Read from a file, a key left out keeps the value of
/// [`LidarParams::default`] (16 channels from −15° to +15°, 360 samples around, 10 Hz, 30 m:
/// a VLP-16's pattern at 1° of azimuth).
///
/// Beam `(c, k)` (channel `c`, sample `k`) leaves the lidar's frame at elevation
/// `vertical_fov_deg[0] + c · Δ` (channel 0 lowest; Δ spreads the channels over the field, one
/// channel sits at its middle) and azimuth `−horizontal_fov_deg / 2 + k · horizontal_fov_deg /
/// samples` from the frame's x axis (counter-clockwise; a 360° lidar starts behind it and goes
/// round; a narrower one spreads its samples edge to edge).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LidarParams {
    /// Beams stacked vertically.
    pub channels: u32,
    /// Beams per channel around the horizontal field.
    pub samples: u32,
    /// Lowest and highest elevation, degrees (within [−90, 90]).
    pub vertical_fov_deg: [f64; 2],
    /// Horizontal field, degrees (in (0, 360]).
    pub horizontal_fov_deg: f64,
    /// The lidar frame's origin in the body frame (from the centre of mass), m.
    pub xyz: [f64; 3],
    /// The lidar frame's roll, pitch, yaw in the body frame, rad (ZYX).
    pub rpy: [f64; 3],
    /// Scans per second, Hz (rounded to whole physics steps; the whole scan is taken at once).
    pub rate_hz: f64,
    /// Nearest range measured, m: nearer returns read `−∞`.
    pub min_range_m: f64,
    /// Farthest range, m: beyond it (or nothing at all) reads `+∞`.
    pub max_range_m: f64,
    /// Standard deviation of the range noise, m.
    pub noise_std_m: f64,
    /// Chance that a return is dropped (reads NaN), in [0, 1].
    pub dropout_probability: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for LidarParams {
    fn default() -> Self {
        Self {
            channels: 16,
            samples: 360,
            vertical_fov_deg: [-15.0, 15.0],
            horizontal_fov_deg: 360.0,
            xyz: [0.0; 3],
            rpy: [0.0; 3],
            rate_hz: 10.0,
            min_range_m: 0.1,
            max_range_m: 30.0,
            noise_std_m: 0.0,
            dropout_probability: 0.0,
            seed: 0,
        }
    }
}

impl LidarParams {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        OutOfRange::check("channels", self.channels, self.channels >= 1, "at least 1")?;
        OutOfRange::check("samples", self.samples, self.samples >= 1, "at least 1")?;
        OutOfRange::check(
            "samples",
            self.samples,
            self.channels as u64 * self.samples as u64 <= MAX_LIDAR_BEAMS as u64,
            format!("at most {MAX_LIDAR_BEAMS} beams in all (channels × samples)"),
        )?;
        let [lo, hi] = self.vertical_fov_deg;
        OutOfRange::check(
            "vertical_fov_deg",
            format!("{:?}", self.vertical_fov_deg),
            (-90.0..=90.0).contains(&lo) && (-90.0..=90.0).contains(&hi) && lo <= hi,
            "[lowest, highest] within [-90, 90] degrees, lowest first",
        )?;
        OutOfRange::check(
            "horizontal_fov_deg",
            self.horizontal_fov_deg,
            self.horizontal_fov_deg > 0.0 && self.horizontal_fov_deg <= 360.0,
            "more than 0 and at most 360 (degrees)",
        )?;
        crate::ray_noise::check_mount(&self.xyz, &self.rpy)?;
        crate::checks::rate("rate_hz", self.rate_hz)?;
        OutOfRange::non_negative("min_range_m", self.min_range_m)?;
        OutOfRange::check(
            "max_range_m",
            self.max_range_m,
            self.max_range_m.is_finite() && self.max_range_m > self.min_range_m,
            format!("a finite number > min_range_m ({} m)", self.min_range_m),
        )?;
        OutOfRange::non_negative("noise_std_m", self.noise_std_m)?;
        crate::ray_noise::check_probability("dropout_probability", self.dropout_probability)
    }

    /// Beams in a scan.
    pub fn beams(&self) -> usize {
        self.channels as usize * self.samples as usize
    }

    /// Whether the samples go all the way round.
    pub fn is_full_circle(&self) -> bool {
        self.horizontal_fov_deg >= 360.0
    }

    /// Elevation of channel `c`, rad.
    pub fn elevation_rad(&self, c: u32) -> f64 {
        let [lo, hi] = self.vertical_fov_deg;
        let deg = if self.channels == 1 {
            0.5 * (lo + hi)
        } else {
            lo + c as f64 * (hi - lo) / (self.channels - 1) as f64
        };
        deg.to_radians()
    }

    /// Azimuth of the first sample, rad, and the step between samples, rad.
    pub fn azimuths_rad(&self) -> (f64, f64) {
        let fov = self.horizontal_fov_deg.to_radians();
        let step = if self.is_full_circle() || self.samples == 1 {
            fov / self.samples as f64
        } else {
            fov / (self.samples - 1) as f64
        };
        let first = if self.samples == 1 && !self.is_full_circle() {
            0.0
        } else {
            -0.5 * fov
        };
        (first, step)
    }

    /// The unit direction of beam `(c, k)` in the lidar's frame.
    pub fn direction(&self, c: u32, k: u32) -> Vector3<f64> {
        let (first, step) = self.azimuths_rad();
        let azimuth = first + k as f64 * step;
        let elevation = self.elevation_rad(c);
        Vector3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        )
    }

    /// Where the lidar sits.
    pub fn mount(&self) -> SensorMount {
        SensorMount::from_xyz_rpy(self.xyz, self.rpy)
    }
}

/// The noise of a lidar: each finite range `r` becomes `r + σ · n`, or NaN with the dropout
/// probability; seeded.
#[derive(Debug, Clone)]
pub struct LidarNoise {
    noise: RayNoise,
    std_m: f64,
}

impl LidarNoise {
    /// The noise of `params`.
    pub fn new(params: &LidarParams) -> Self {
        Self {
            noise: RayNoise::new(
                SplitMix64::stream(params.seed, quadsim_core::stream_ids::LIDAR),
                params.dropout_probability,
            ),
            std_m: params.noise_std_m,
        }
    }

    /// Whether it changes anything.
    pub fn is_active(&self) -> bool {
        self.std_m > 0.0 || self.noise.drops()
    }

    /// Adds the noise to `ranges_m` in place.
    pub fn apply(&mut self, ranges_m: &mut [f32]) {
        if !self.is_active() {
            return;
        }
        let s = self.std_m;
        self.noise.apply(ranges_m, |r, n| r + s * n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pattern_spans_its_fields() {
        let p = LidarParams::default();
        p.validate().unwrap();
        assert!((p.elevation_rad(0) + 15f64.to_radians()).abs() < 1e-12);
        assert!((p.elevation_rad(15) - 15f64.to_radians()).abs() < 1e-12);
        // Round the circle: sample 0 behind, sample 180 ahead.
        assert!((p.direction(0, 0).y).abs() < 1e-12 && p.direction(0, 0).x < 0.0);
        let ahead = p.direction(7, 180);
        assert!(ahead.x > 0.99 && ahead.y.abs() < 1e-12);
        let narrow = LidarParams {
            horizontal_fov_deg: 90.0,
            samples: 3,
            channels: 1,
            vertical_fov_deg: [0.0, 0.0],
            ..p
        };
        let right = narrow.direction(0, 0);
        assert!((right.y.atan2(right.x) + 45f64.to_radians()).abs() < 1e-12);
        let left = narrow.direction(0, 2);
        assert!((left.y.atan2(left.x) - 45f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn bad_values_name_their_field() {
        let d = LidarParams::default();
        let bad = |p: LidarParams| p.validate().unwrap_err().field;
        assert_eq!(bad(LidarParams { channels: 0, ..d }), "channels");
        assert_eq!(
            bad(LidarParams {
                vertical_fov_deg: [10.0, -10.0],
                ..d
            }),
            "vertical_fov_deg"
        );
        assert_eq!(
            bad(LidarParams {
                max_range_m: 0.0,
                ..d
            }),
            "max_range_m"
        );
        assert_eq!(
            bad(LidarParams {
                noise_std_m: -1.0,
                ..d
            }),
            "noise_std_m"
        );
    }

    #[test]
    fn noise_is_seeded_and_leaves_infinities() {
        let p = LidarParams {
            noise_std_m: 0.05,
            dropout_probability: 0.1,
            seed: 3,
            ..LidarParams::default()
        };
        let scan = |p: &LidarParams| {
            let mut r = vec![5.0f32; 2000];
            r[0] = f32::INFINITY;
            LidarNoise::new(p).apply(&mut r);
            r
        };
        let (a, b) = (scan(&p), scan(&p));
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(a[0], f32::INFINITY);
        let other = scan(&LidarParams { seed: 4, ..p });
        assert!(
            a.iter()
                .zip(&other)
                .any(|(x, y)| x.to_bits() != y.to_bits())
        );
    }
}
