//! What the vehicle reads of its cameras and lidars: the plant's true images and scans
//! ([`crate::plant::DepthCamera`], [`crate::plant::Lidar`]) with each sensor's noise, the one place it is
//! added ([`DepthImage`], [`LidarScan`], the run's set of them [`RayReadouts`]).

use quadsim_core::{DepthImageFrame, PointCloudFrame, SensorFrame};
use quadsim_sensors::{DepthCameraParams, DepthNoise, LidarNoise, LidarParams};

use crate::plant::vision::{Rendered, Vision};
use crate::{DepthCamera, Lidar, RayFrames};

/// A depth camera's image as the vehicle reads it: the plant's true depth in f32 with the
/// camera's noise (dropouts as NaN). Its buffer is allocated at construction: a read allocates
/// nothing.
///
/// ```
/// use nalgebra::Vector3;
/// use quadsim_core::{Obstacle, ObstacleShape, VehicleState};
/// use quadsim_sensors::DepthCameraParams;
/// use quadsim_sim::{plant::DepthCamera, stack::DepthImage, plant::RayScene};
///
/// let ground = Obstacle {
///     name: "ground".into(),
///     pose_world: nalgebra::Isometry3::identity(),
///     shape: ObstacleShape::Ground,
///     friction: 0.5,
///     restitution: 0.0,
/// };
/// let scene = RayScene::new(&[ground])?;
/// // Looking straight down from 2 m, with 1 % depth noise.
/// let params = DepthCameraParams {
///     rpy: [0.0, std::f64::consts::FRAC_PI_2, 0.0],
///     noise_std_fraction: 0.01,
///     ..Default::default()
/// };
/// let mut camera = DepthCamera::new(&params)?;
/// camera.render(&scene, &VehicleState::at_rest(Vector3::new(0.0, 0.0, 2.0)), 0.0);
/// let mut image = DepthImage::new(&params);
/// image.read(&camera);
/// assert!(image.depth_m().iter().all(|d| (d - 2.0).abs() < 0.2));
/// assert!(image.depth_m().iter().any(|&d| d != 2.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct DepthImage {
    noise: DepthNoise,
    depth_m: Vec<f32>,
    time_s: f64,
}

impl DepthImage {
    /// The image of a camera of `params` (no image read yet: every pixel `+∞`).
    pub fn new(params: &DepthCameraParams) -> Self {
        Self {
            noise: DepthNoise::new(params),
            depth_m: vec![f32::INFINITY; params.intrinsics().pixels()],
            time_s: 0.0,
        }
    }

    /// Reads `camera`'s latest true image: its depth in f32, then the noise (one draw of the
    /// camera's seeded stream per pixel, in order).
    pub fn read(&mut self, camera: &DepthCamera) {
        for (out, &exact) in self.depth_m.iter_mut().zip(camera.exact_depth_m()) {
            *out = exact as f32;
        }
        self.noise.apply(&mut self.depth_m);
        self.time_s = camera.time_s();
    }

    /// The image: depth per pixel (f32, m), row-major from the top-left pixel; `+∞` beyond the
    /// maximum depth, `−∞` nearer than the minimum, NaN where a pixel dropped out.
    pub fn depth_m(&self) -> &[f32] {
        &self.depth_m
    }

    /// When it was taken, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The image, borrowed for a log or a controller, with `camera`'s intrinsics and mount.
    pub fn frame<'a>(&'a self, name: &'a str, camera: &'a DepthCamera) -> DepthImageFrame<'a> {
        DepthImageFrame {
            name,
            time_s: self.time_s,
            intrinsics: camera.intrinsics(),
            mount: camera.mount(),
            depth_m: &self.depth_m,
        }
    }
}

/// A lidar's scan as the vehicle reads it: the plant's true ranges with the lidar's noise
/// (dropouts as NaN), and its returns as a point cloud in the body frame. Its buffers are
/// allocated at construction: a read allocates nothing.
#[derive(Debug, Clone)]
pub struct LidarScan {
    noise: LidarNoise,
    ranges_m: Vec<f32>,
    points_body: Vec<[f32; 3]>,
    time_s: f64,
}

impl LidarScan {
    /// The scan of a lidar of `params` (none read yet: every range `+∞`, no returns).
    pub fn new(params: &LidarParams) -> Self {
        Self {
            noise: LidarNoise::new(params),
            ranges_m: vec![f32::INFINITY; params.beams()],
            points_body: Vec::with_capacity(params.beams()),
            time_s: 0.0,
        }
    }

    /// Reads `lidar`'s latest true scan: its ranges, the noise (one draw of the lidar's seeded
    /// stream per return, in order), then the returns that are left.
    pub fn read(&mut self, lidar: &Lidar) {
        self.ranges_m.copy_from_slice(lidar.ranges_m());
        self.noise.apply(&mut self.ranges_m);
        self.points_body.clear();
        for (beam, &r) in self.ranges_m.iter().enumerate() {
            if r.is_finite() {
                self.points_body.push(lidar.point_body(beam, r));
            }
        }
        self.time_s = lidar.time_s();
    }

    /// The ranges, m, channel-major (`c · samples + k`): `+∞` where nothing is within the
    /// maximum range, `−∞` nearer than the minimum, NaN where the return dropped out.
    pub fn ranges_m(&self) -> &[f32] {
        &self.ranges_m
    }

    /// The returns, body frame, m (beams that returned nothing are left out).
    pub fn points_body(&self) -> &[[f32; 3]] {
        &self.points_body
    }

    /// When it was taken, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The scan, borrowed for a log or a controller, with `lidar`'s mount.
    pub fn frame<'a>(&'a self, name: &'a str, lidar: &'a Lidar) -> PointCloudFrame<'a> {
        PointCloudFrame {
            name,
            time_s: self.time_s,
            mount: lidar.mount(),
            points_body: &self.points_body,
        }
    }
}

/// One sensor's reading.
#[derive(Debug, Clone)]
enum Readout {
    Depth(DepthImage),
    Scan(LidarScan),
}

/// What the vehicle reads of the run's cameras and lidars, one reading per sensor in the plant's
/// order: each read at the physics step its sensor rendered (step 0 at construction).
///
/// Every [`crate::stack::FlightStack`] that flies a vehicle with cameras or lidars keeps one, so that its
/// runs' logs hold the images as read ([`crate::stack::FlightStack::ray_readouts`]): quadsim's own
/// stack builds it with the run; another keeps an `Option<RayReadouts>` and hands it every step's
/// frames ([`Self::update`]).
#[derive(Debug, Clone)]
pub struct RayReadouts {
    readouts: Vec<Readout>,
    /// The physics step of the latest read, per sensor.
    read_at: Vec<Option<u64>>,
}

impl RayReadouts {
    /// The readings of `vision`'s sensors, the images and scans of step 0 read.
    pub(crate) fn new(vision: &Vision) -> Self {
        let readouts = vision
            .renders()
            .map(|(_, r)| match r {
                Rendered::Camera(c) => Readout::Depth(DepthImage::new(c.params())),
                Rendered::Lidar(l) => Readout::Scan(LidarScan::new(l.params())),
            })
            .collect::<Vec<_>>();
        let mut out = Self {
            read_at: vec![None; readouts.len()],
            readouts,
        };
        out.read(vision, 0);
        out
    }

    /// Reads the images and scans of `frames` into `readouts`, built at the first frames of a
    /// run with cameras or lidars (its buffers allocated then, once); each frame is read once.
    pub fn update(readouts: &mut Option<Self>, frames: &RayFrames<'_>) {
        let Some(vision) = frames.vision() else {
            return;
        };
        readouts
            .get_or_insert_with(|| Self::new(vision))
            .read(vision, frames.step());
    }

    /// Reads each sensor `vision` rendered at physics step `step` (once per step).
    pub(crate) fn read(&mut self, vision: &Vision, step: u64) {
        for (i, (at, rendered)) in vision.renders().enumerate() {
            if at != Some(step) || self.read_at[i] == Some(step) {
                continue;
            }
            match (&mut self.readouts[i], rendered) {
                (Readout::Depth(image), Rendered::Camera(c)) => image.read(c),
                (Readout::Scan(scan), Rendered::Lidar(l)) => scan.read(l),
                _ => unreachable!("readouts are built from the same sensors in the same order"),
            }
            self.read_at[i] = Some(step);
        }
    }

    /// The images and scans read at `step`, with `vision`'s names, intrinsics and mounts.
    pub(crate) fn frames_at<'a>(
        &'a self,
        vision: &'a Vision,
        step: u64,
    ) -> impl Iterator<Item = SensorFrame<'a>> + 'a {
        self.readouts
            .iter()
            .zip(&self.read_at)
            .zip(vision.named_renders())
            .filter(move |((_, at), _)| **at == Some(step))
            .map(
                |((readout, _), (name, rendered))| match (readout, rendered) {
                    (Readout::Depth(image), Rendered::Camera(c)) => {
                        SensorFrame::Depth(image.frame(name, c))
                    }
                    (Readout::Scan(scan), Rendered::Lidar(l)) => {
                        SensorFrame::Cloud(scan.frame(name, l))
                    }
                    _ => unreachable!("readouts are built from the same sensors in the same order"),
                },
            )
    }

    /// The image read of the camera at index `i` of the plant's sensors.
    pub(crate) fn image(&self, i: usize) -> Option<&DepthImage> {
        match self.readouts.get(i)? {
            Readout::Depth(image) => Some(image),
            Readout::Scan(_) => None,
        }
    }

    /// The scan read of the lidar at index `i` of the plant's sensors.
    pub(crate) fn scan(&self, i: usize) -> Option<&LidarScan> {
        match self.readouts.get(i)? {
            Readout::Scan(scan) => Some(scan),
            Readout::Depth(_) => None,
        }
    }
}
