//! [`DepthCamera`]: a pinhole depth camera rendered by ray casting, obstacle by obstacle over the
//! pixels its bounding ball covers.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{OutOfRange, PinholeIntrinsics, SensorMount, VehicleState};
use quadsim_sensors::DepthCameraParams;

use super::scene::RayScene;

/// A depth camera fixed to the vehicle, as the plant renders it: the true metric depth along the
/// optical axis per pixel (REP 118), cast against a [`RayScene`] from the vehicle's true pose.
/// The image the vehicle reads, with the camera's noise, is the stack's
/// ([`crate::stack::DepthImage`]).
///
/// Every buffer is allocated here, at construction: a render allocates nothing. A render tests
/// each obstacle only on the pixels inside the projection of its bounding ball (the ground, a
/// half-space, on every pixel), so its cost is the pixels the obstacles cover, not pixels ×
/// obstacles.
///
/// ```
/// use nalgebra::Vector3;
/// use quadsim_core::{Obstacle, ObstacleShape, VehicleState};
/// use quadsim_sensors::DepthCameraParams;
/// use quadsim_sim::{plant::DepthCamera, plant::RayScene};
///
/// let ground = Obstacle {
///     name: "ground".into(),
///     pose_world: nalgebra::Isometry3::identity(),
///     shape: ObstacleShape::Ground,
///     friction: 0.5,
///     restitution: 0.0,
/// };
/// let scene = RayScene::new(&[ground])?;
/// // Looking straight down from 2 m.
/// let params = DepthCameraParams { rpy: [0.0, std::f64::consts::FRAC_PI_2, 0.0], ..Default::default() };
/// let mut camera = DepthCamera::new(&params)?;
/// camera.render(&scene, &VehicleState::at_rest(Vector3::new(0.0, 0.0, 2.0)), 0.0);
/// assert!(camera.exact_depth_m().iter().all(|d| (d - 2.0).abs() < 1e-9));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct DepthCamera {
    params: DepthCameraParams,
    intrinsics: PinholeIntrinsics,
    mount: SensorMount,
    /// Optical frame → body frame.
    optical_body: UnitQuaternion<f64>,
    /// Each pixel's direction with unit depth (z = 1), optical frame, row-major: a time of
    /// impact along it is the depth.
    directions: Vec<Vector3<f64>>,
    /// The longest ray's length at the maximum depth, m.
    longest_toi: f64,
    /// The nearest depth found so far per pixel.
    best_depth: Vec<f64>,
    exact_depth_m: Vec<f64>,
    time_s: f64,
    frames: u64,
}

impl DepthCamera {
    /// A camera of `params` (checked).
    pub fn new(params: &DepthCameraParams) -> Result<Self, OutOfRange> {
        params.validate()?;
        let intrinsics = params.intrinsics();
        let mount = params.mount();
        let n = intrinsics.pixels();
        let mut directions = Vec::with_capacity(n);
        for v in 0..intrinsics.height {
            for u in 0..intrinsics.width {
                directions.push(intrinsics.ray_optical(u as f64, v as f64));
            }
        }
        let longest_toi = directions
            .iter()
            .map(|d| params.max_depth_m * d.norm())
            .fold(0.0, f64::max);
        Ok(Self {
            params: *params,
            intrinsics,
            optical_body: mount.optical_rotation_body(),
            mount,
            directions,
            best_depth: vec![params.max_depth_m; n],
            longest_toi,
            exact_depth_m: vec![f64::INFINITY; n],
            time_s: 0.0,
            frames: 0,
        })
    }

    /// Renders the image the camera takes at `time_s` with the vehicle in `state` (position of
    /// the centre of mass and attitude).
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
        let moving: Moving<'_> = (
            moving.as_deref().map_or(&[], |m| m.as_slice()),
            sighting.map_or(usize::MAX, |s| s.own),
        );
        let origin_world = state.position_world + state.attitude * self.mount.position_body;
        let rotation = *(state.attitude * self.optical_body)
            .to_rotation_matrix()
            .matrix();
        let max = self.params.max_depth_m;
        self.best_depth.fill(max);
        let (w, h) = (
            self.intrinsics.width as usize,
            self.intrinsics.height as usize,
        );
        let view = View {
            intrinsics: &self.intrinsics,
            longest_toi: self.longest_toi,
            origin_world: &origin_world,
            rotation: &rotation,
        };
        let threads = if self.directions.len() >= PARALLEL_PIXELS {
            std::thread::available_parallelism().map_or(1, |n| n.get().min(h))
        } else {
            1
        };
        if threads <= 1 {
            view.cast_rows(scene, moving, 0..h, &self.directions, &mut self.best_depth);
        } else {
            // Bands of whole rows, one per core: each pixel's depth is the same sequence of
            // tests as on one thread, so the image is the same bit for bit.
            let band_rows = h.div_ceil(threads);
            std::thread::scope(|s| {
                for (k, (directions, best)) in self
                    .directions
                    .chunks(band_rows * w)
                    .zip(self.best_depth.chunks_mut(band_rows * w))
                    .enumerate()
                {
                    let rows = k * band_rows..(k * band_rows + best.len() / w);
                    let view = &view;
                    s.spawn(move || view.cast_rows(scene, moving, rows, directions, best));
                }
            });
        }
        let min = self.params.min_depth_m;
        for (exact, &d) in self.exact_depth_m.iter_mut().zip(&self.best_depth) {
            *exact = if d >= max {
                f64::INFINITY
            } else if d < min {
                f64::NEG_INFINITY
            } else {
                d
            };
        }
        self.time_s = time_s;
        self.frames += 1;
    }

    /// The latest image as cast: the geometry's exact depth per pixel (f64, m), row-major from
    /// the top-left pixel; `+∞` beyond the maximum depth, `−∞` nearer than the minimum.
    pub fn exact_depth_m(&self) -> &[f64] {
        &self.exact_depth_m
    }

    /// The camera's parameters.
    pub fn params(&self) -> &DepthCameraParams {
        &self.params
    }

    /// Its intrinsics.
    pub fn intrinsics(&self) -> &PinholeIntrinsics {
        &self.intrinsics
    }

    /// Where it sits.
    pub fn mount(&self) -> &SensorMount {
        &self.mount
    }

    /// When the latest image was taken, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Images rendered so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }
}

/// Images of at least this many pixels are cast in bands of rows, one per core (a thread costs
/// tens of µs to start: a 64 × 48 image, about 70 µs on one core, does not pay for it).
const PARALLEL_PIXELS: usize = 320 * 240;

/// The moving bodies of a swarm and the index of the vehicle that looks (its own are left out).
type Moving<'a> = (&'a [(usize, super::scene::Item)], usize);

/// Where a camera looks from, for one image.
struct View<'a> {
    intrinsics: &'a PinholeIntrinsics,
    longest_toi: f64,
    origin_world: &'a Vector3<f64>,
    /// Optical frame → world frame.
    rotation: &'a nalgebra::Matrix3<f64>,
}

impl View<'_> {
    /// Lowers `best` (the nearest depths of the image's rows `rows`, whose directions are
    /// `directions`) obstacle by obstacle, on the pixels each one's box projects to.
    fn cast_rows(
        &self,
        scene: &RayScene,
        (moving, own): Moving<'_>,
        rows: std::ops::Range<usize>,
        directions: &[Vector3<f64>],
        best: &mut [f64],
    ) {
        let (w, h) = (
            self.intrinsics.width as usize,
            self.intrinsics.height as usize,
        );
        let first = rows.start;
        for item in scene
            .items()
            .iter()
            .chain(super::scene::others(moving, own))
        {
            let rect = if item.is_unbounded() {
                Some((0, w - 1, 0, h - 1))
            } else {
                self.pixel_rect(item)
            };
            let Some((u0, u1, v0, v1)) = rect else {
                continue;
            };
            let (v0, v1) = (v0.max(rows.start), v1.min(rows.end - 1));
            if v0 > v1 {
                continue;
            }
            let rays = item.rays_from(self.origin_world, self.rotation);
            if (u0, u1) == (0, w - 1) {
                rays.lower(directions, best, (v0 - first) * w..=(v1 - first) * w + u1);
            } else {
                for v in v0..=v1 {
                    let row = (v - first) * w;
                    rays.lower(directions, best, row + u0..=row + u1);
                }
            }
        }
    }

    /// The pixels (columns `u0..=u1`, rows `v0..=v1`) whose rays can meet `item` seen from
    /// `origin_world` with the optical frame turned by `rotation` (optical → world): none when
    /// its ball is behind the camera or beyond every ray's reach, else the bounds of the
    /// projection of its box — of the part of the box in front of the camera when it reaches
    /// behind (its corners there replaced by the points where its edges cross the plane
    /// `z = ε`, ε = 1 µm).
    fn pixel_rect(&self, item: &super::scene::Item) -> Option<(usize, usize, usize, usize)> {
        let (origin_world, rotation) = (self.origin_world, self.rotation);
        const EPSILON_M: f64 = 1e-6;
        let to_optical = rotation.transpose();
        let center = to_optical * (item.center_world - origin_world);
        let radius = item.radius_m;
        if center.z + radius <= 0.0 || center.norm() - radius > self.longest_toi {
            return None;
        }
        let corners = item.corners_world.map(|c| to_optical * (c - origin_world));
        let k = self.intrinsics;
        let (mut u_lo, mut u_hi, mut v_lo, mut v_hi) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let mut take = |p: &Vector3<f64>| {
            let (u, v) = (k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy);
            u_lo = u_lo.min(u);
            u_hi = u_hi.max(u);
            v_lo = v_lo.min(v);
            v_hi = v_hi.max(v);
        };
        let mut any_in_front = false;
        for c in corners.iter().filter(|c| c.z > EPSILON_M) {
            any_in_front = true;
            take(c);
        }
        if !any_in_front {
            return None;
        }
        if corners.iter().any(|c| c.z <= EPSILON_M) {
            // The box's part in front is the hull of its corners there and of the points where
            // its edges cross the plane; every pair of corners is tried (a segment between two
            // corners lies in the box, so the extra points only widen the bounds a little).
            for a in 0..8 {
                for b in a + 1..8 {
                    let (p, q) = (corners[a], corners[b]);
                    if (p.z > EPSILON_M) != (q.z > EPSILON_M) {
                        let t = (EPSILON_M - p.z) / (q.z - p.z);
                        let mut x = p + (q - p) * t;
                        x.z = EPSILON_M;
                        take(&x);
                    }
                }
            }
        }
        let (w, h) = (k.width as usize, k.height as usize);
        let span = |lo: f64, hi: f64, n: usize| -> Option<(usize, usize)> {
            let (p0, p1) = ((lo - 1e-6).ceil(), (hi + 1e-6).floor());
            if p1 < 0.0 || p0 > (n - 1) as f64 || p0 > p1 {
                return None;
            }
            Some((p0.max(0.0) as usize, p1.min((n - 1) as f64) as usize))
        };
        let (u0, u1) = span(u_lo, u_hi, w)?;
        let (v0, v1) = span(v_lo, v_hi, h)?;
        Some((u0, u1, v0, v1))
    }
}
