//! [`Lidar`]: a scanning lidar rendered by ray casting, obstacle by obstacle over the beams its
//! bounding ball covers.

use std::f64::consts::{FRAC_PI_2, TAU};

use nalgebra::{Matrix3, Vector3};
use quadsim_core::{OutOfRange, SensorMount, VehicleState};
use quadsim_sensors::LidarParams;

use super::scene::RayScene;

/// A lidar fixed to the vehicle, as the plant renders it: a whole scan taken at once from the
/// vehicle's true pose (no motion distortion), the true range per beam. The scan the vehicle
/// reads, with the lidar's noise and its returns as a point cloud, is the stack's
/// ([`crate::stack::LidarScan`]).
///
/// Every buffer is allocated here: a scan allocates nothing.
#[derive(Debug, Clone)]
pub struct Lidar {
    params: LidarParams,
    mount: SensorMount,
    /// Lidar frame → body frame.
    rotation_body: Matrix3<f64>,
    /// Each beam's unit direction, lidar frame: channel-major (`c · samples + k`).
    directions: Vec<Vector3<f64>>,
    best_toi: Vec<f64>,
    ranges_m: Vec<f32>,
    time_s: f64,
    scans: u64,
}

impl Lidar {
    /// A lidar of `params` (checked).
    pub fn new(params: &LidarParams) -> Result<Self, OutOfRange> {
        params.validate()?;
        let mut directions = Vec::with_capacity(params.beams());
        for c in 0..params.channels {
            for k in 0..params.samples {
                directions.push(params.direction(c, k));
            }
        }
        let mount = params.mount();
        Ok(Self {
            params: *params,
            rotation_body: *mount.rotation_body.to_rotation_matrix().matrix(),
            mount,
            directions,
            best_toi: vec![params.max_range_m; params.beams()],
            ranges_m: vec![f32::INFINITY; params.beams()],
            time_s: 0.0,
            scans: 0,
        })
    }

    /// Takes the scan at `time_s` with the vehicle in `state`.
    pub fn render(&mut self, scene: &RayScene, state: &VehicleState, time_s: f64) {
        self.render_among(scene, None, state, time_s);
    }

    /// [`Self::render`] among the scene's obstacles and, with `sighting`, the other vehicles
    /// of a swarm at their current poses.
    pub(crate) fn render_among(
        &mut self,
        scene: &RayScene,
        sighting: Option<&super::scene::Sighting>,
        state: &VehicleState,
        time_s: f64,
    ) {
        let moving = sighting.map(|s| s.read());
        let moving = moving.as_deref().map_or(&[][..], |m| m.as_slice());
        let own = sighting.map_or(usize::MAX, |s| s.own);
        let origin_world = state.position_world + state.attitude * self.mount.position_body;
        let rotation = state.attitude.to_rotation_matrix().matrix() * self.rotation_body;
        let max = self.params.max_range_m;
        self.best_toi.fill(max);
        let samples = self.params.samples as usize;
        for item in scene
            .items()
            .iter()
            .chain(super::scene::others(moving, own))
        {
            let rays = item.rays_from(&origin_world, &rotation);
            if item.is_unbounded() {
                rays.lower(
                    &self.directions,
                    &mut self.best_toi,
                    0..=self.directions.len() - 1,
                );
                continue;
            }
            let to_lidar = rotation.transpose();
            let center = to_lidar * (item.center_world - origin_world);
            let corners = item.corners_world.map(|c| to_lidar * (c - origin_world));
            let Some(((c0, c1), azimuths)) = self.beam_spans(&center, item.radius_m, &corners)
            else {
                continue;
            };
            for c in c0..=c1 {
                let row = c * samples;
                for &(k0, k1) in azimuths.iter().flatten() {
                    rays.lower(&self.directions, &mut self.best_toi, row + k0..=row + k1);
                }
            }
        }
        let min = self.params.min_range_m;
        for (r, &toi) in self.ranges_m.iter_mut().zip(&self.best_toi) {
            *r = if toi >= max {
                f32::INFINITY
            } else if toi < min {
                f32::NEG_INFINITY
            } else {
                toi as f32
            };
        }
        self.time_s = time_s;
        self.scans += 1;
    }

    /// The channels and the sample intervals (up to three, for the wrap of a full circle) whose
    /// beams can meet an obstacle held by a ball at `center` (lidar frame) of `radius` and by
    /// the box of `corners` (lidar frame), widened by a beam; `None` when none can. The
    /// channels come from the ball; the azimuths from the box's corners (exact for the box, as
    /// long as its shadow on the horizontal plane leaves out the lidar), else from the ball.
    #[allow(clippy::type_complexity)]
    fn beam_spans(
        &self,
        center: &Vector3<f64>,
        radius: f64,
        corners: &[Vector3<f64>; 8],
    ) -> Option<((usize, usize), [Option<(usize, usize)>; 3])> {
        let p = &self.params;
        let (channels, samples) = (p.channels as usize, p.samples as usize);
        let all_samples = [Some((0, samples - 1)), None, None];
        let distance = center.norm();
        if distance <= radius {
            return Some(((0, channels - 1), all_samples));
        }
        if distance - radius > p.max_range_m {
            return None;
        }
        let half_angle = (radius / distance).asin();
        let elevation = (center.z / distance).asin();
        let channel_span = self.channel_span(elevation, half_angle)?;
        let (first, step) = p.azimuths_rad();
        let index = |a: f64| (a - first) / step;
        let (az0, az1) = match box_azimuths(corners) {
            Some(span) => span,
            None => {
                // A cone of half-angle α about a direction at elevation φ spans
                // asin(sin α / cos φ) of azimuth either side, while it stays clear of the poles.
                if elevation.abs() + half_angle >= FRAC_PI_2 - 1e-9 {
                    return Some((channel_span, all_samples));
                }
                let spread = (half_angle.sin() / elevation.cos()).min(1.0).asin();
                let azimuth = center.y.atan2(center.x);
                (azimuth - spread, azimuth + spread)
            }
        };
        let (k0, k1) = (index(az0).floor() - 1.0, index(az1).ceil() + 1.0);
        self.sample_spans(k0, k1).map(|spans| (channel_span, spans))
    }

    /// The channels whose beams can meet a cone of `half_angle` about `elevation` (rad),
    /// widened by a channel either side; `None` when the cone passes above or below them all.
    fn channel_span(&self, elevation: f64, half_angle: f64) -> Option<(usize, usize)> {
        let p = &self.params;
        let channels = p.channels as usize;
        let (lo, hi) = (p.elevation_rad(0), p.elevation_rad(p.channels - 1));
        let (e0, e1) = (elevation - half_angle, elevation + half_angle);
        let step_e = if channels > 1 {
            (hi - lo) / (channels - 1) as f64
        } else {
            0.0
        };
        let slack = 1e-9 + step_e;
        if e1 < lo - slack || e0 > hi + slack {
            return None;
        }
        if step_e <= 0.0 {
            return Some((0, channels - 1));
        }
        let c0 = ((e0 - lo) / step_e).floor() - 1.0;
        let c1 = ((e1 - lo) / step_e).ceil() + 1.0;
        Some((
            c0.max(0.0) as usize,
            c1.min((channels - 1) as f64).max(0.0) as usize,
        ))
    }

    /// The sample intervals covering the fractional sample indices `k0..=k1` (which may run
    /// past either end): split at the wrap of a full circle, clipped to a partial field (and
    /// its copies a turn either way); `None` when no sample of a partial field is inside.
    fn sample_spans(&self, k0: f64, k1: f64) -> Option<[Option<(usize, usize)>; 3]> {
        let p = &self.params;
        let samples = p.samples as usize;
        if p.is_full_circle() {
            if k1 - k0 + 1.0 >= samples as f64 {
                return Some([Some((0, samples - 1)), None, None]);
            }
            let (k0, k1) = (k0 as i64, k1 as i64);
            let n = samples as i64;
            let (a, b) = (k0.rem_euclid(n), k1.rem_euclid(n));
            return Some(if a <= b {
                [Some((a as usize, b as usize)), None, None]
            } else {
                [Some((a as usize, samples - 1)), Some((0, b as usize)), None]
            });
        }
        // A partial field: the interval and its copies a turn either way, each clipped to it.
        let (_, step) = p.azimuths_rad();
        let turn = TAU / step;
        let last = (samples - 1) as f64;
        let mut spans = [None; 3];
        for (slot, shift) in spans.iter_mut().zip([0.0, -turn, turn]) {
            let (a, b) = (k0 + shift, k1 + shift);
            if b >= 0.0 && a <= last {
                *slot = Some((a.max(0.0) as usize, b.min(last) as usize));
            }
        }
        if spans.iter().all(Option::is_none) {
            return None;
        }
        Some(spans)
    }

    /// The latest scan's true ranges, m, channel-major (`c · samples + k`): `+∞` where nothing
    /// is within the maximum range, `−∞` nearer than the minimum.
    pub fn ranges_m(&self) -> &[f32] {
        &self.ranges_m
    }

    /// Where beam `beam` returns at `range_m`, body frame, m.
    pub fn point_body(&self, beam: usize, range_m: f32) -> [f32; 3] {
        let p = self.mount.position_body
            + self.rotation_body * (self.directions[beam] * range_m as f64);
        [p.x as f32, p.y as f32, p.z as f32]
    }

    /// The lidar's parameters.
    pub fn params(&self) -> &LidarParams {
        &self.params
    }

    /// Where it sits.
    pub fn mount(&self) -> &SensorMount {
        &self.mount
    }

    /// Beam `i`'s unit direction, lidar frame.
    pub fn direction(&self, i: usize) -> Vector3<f64> {
        self.directions[i]
    }

    /// When the latest scan was taken, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Scans taken so far.
    pub fn scans(&self) -> u64 {
        self.scans
    }
}

/// The azimuths `[lo, hi]` (rad, `lo` in (−π, π], `hi − lo < π`) that a box of `corners` (lidar
/// frame) spans seen from the lidar: the corners' azimuths about the box's centre's. `None` when
/// its horizontal shadow may hold the lidar (the corners then spread over half a turn or more).
fn box_azimuths(corners: &[Vector3<f64>; 8]) -> Option<(f64, f64)> {
    let center = corners.iter().sum::<Vector3<f64>>() / 8.0;
    if center.x.hypot(center.y) < 1e-9 {
        return None;
    }
    let reference = center.y.atan2(center.x);
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for c in corners {
        let mut delta = c.y.atan2(c.x) - reference;
        if delta > std::f64::consts::PI {
            delta -= TAU;
        } else if delta <= -std::f64::consts::PI {
            delta += TAU;
        }
        lo = lo.min(delta);
        hi = hi.max(delta);
    }
    (hi - lo < std::f64::consts::PI - 1e-6)
        .then_some((reference + lo - 1e-9, reference + hi + 1e-9))
}
