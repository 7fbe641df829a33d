//! The obstacle entries that make several obstacles: a gate's four bars, a grid, and a seeded
//! scatter kept clear of the reference.

use nalgebra::{Isometry3, Translation3, Vector3};
use quadsim_core::{Obstacle, ObstacleShape, Primitive};
use quadsim_core::{SplitMix64, Trajectory};
use quadsim_sim::plant::ObstacleGeometry;

use crate::WorldError;
use crate::obstacle_check::{Checker, pose, vector};
use crate::obstacle_config::{GateConfig, GridConfig, ScatterConfig};

/// Most obstacles one entry may make.
pub const MAX_OBSTACLES_PER_ENTRY: u64 = 10_000;

/// How many candidate positions a scatter tries per obstacle before giving up.
const SCATTER_ATTEMPTS: usize = 2_000;

/// Reference samples a scatter keeps clear of (every this many seconds).
const PATH_SAMPLE_S: f64 = 0.05;

impl GateConfig {
    /// Checks the gate and pushes its bars, `name.top|bottom|left|right`.
    pub(crate) fn expand(
        &self,
        check: &Checker,
        name: &str,
        surface: (f64, f64),
        out: &mut Vec<Obstacle>,
    ) -> Result<(), WorldError> {
        check.finite3("xyz", &self.xyz)?;
        check.finite3("rpy", &self.rpy)?;
        check.positive("width", self.width)?;
        check.positive("height", self.height)?;
        check.positive("bar", self.bar)?;
        let gate = pose(&self.xyz, &self.rpy);
        let (w, h, b) = (self.width, self.height, self.bar);
        let bars = [
            ("top", [0.0, 0.0, (h + b) / 2.0], [b, w + 2.0 * b, b]),
            ("bottom", [0.0, 0.0, -(h + b) / 2.0], [b, w + 2.0 * b, b]),
            ("left", [0.0, (w + b) / 2.0, 0.0], [b, b, h]),
            ("right", [0.0, -(w + b) / 2.0, 0.0], [b, b, h]),
        ];
        for (part, offset, size) in bars {
            out.push(obstacle(
                format!("{name}.{part}"),
                gate * Translation3::from(vector(&offset)),
                ObstacleShape::Primitive(Primitive::Box {
                    half_extents: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
                }),
                surface,
            ));
        }
        Ok(())
    }
}

impl GridConfig {
    /// Checks the grid and pushes its obstacles, `name[i,j,k]`.
    pub(crate) fn expand(
        &self,
        check: &Checker,
        name: &str,
        surface: (f64, f64),
        out: &mut Vec<Obstacle>,
    ) -> Result<(), WorldError> {
        check.finite3("origin", &self.origin)?;
        check.finite3("spacing", &self.spacing)?;
        check.finite3("rpy", &self.rpy)?;
        let count = &self.count;
        let total: u64 = count.iter().map(|&c| u64::from(c)).product();
        if count.contains(&0) || total > MAX_OBSTACLES_PER_ENTRY {
            return Err(check.refuse(
                "count",
                format!("{count:?}"),
                &format!("allowed: each at least 1, at most {MAX_OBSTACLES_PER_ENTRY} in all"),
            ));
        }
        let shape = check.primitive("shape.", &self.shape)?;
        let (origin, spacing) = (&self.origin, &self.spacing);
        for i in 0..count[0] {
            for j in 0..count[1] {
                for k in 0..count[2] {
                    let centre = [
                        origin[0] + f64::from(i) * spacing[0],
                        origin[1] + f64::from(j) * spacing[1],
                        origin[2] + f64::from(k) * spacing[2],
                    ];
                    out.push(obstacle(
                        format!("{name}[{i},{j},{k}]"),
                        pose(&centre, &self.rpy),
                        shape.clone(),
                        surface,
                    ));
                }
            }
        }
        Ok(())
    }
}

impl ScatterConfig {
    fn check(&self, check: &Checker) -> Result<ObstacleShape, WorldError> {
        check.finite3("region_min", &self.region_min)?;
        check.finite3("region_max", &self.region_max)?;
        if (0..3).any(|i| self.region_max[i] < self.region_min[i]) {
            return Err(check.refuse(
                "region_max",
                format!("{:?}", self.region_max),
                "allowed: each component at least region_min's",
            ));
        }
        if self.count == 0 || u64::from(self.count) > MAX_OBSTACLES_PER_ENTRY {
            return Err(check.refuse(
                "count",
                self.count.to_string(),
                &format!("allowed: 1 to {MAX_OBSTACLES_PER_ENTRY}"),
            ));
        }
        check.non_negative("min_spacing_m", self.min_spacing_m)?;
        check.non_negative("keep_clear_m", self.keep_clear_m)?;
        check.primitive("shape.", &self.shape)
    }

    /// Checks the scatter and pushes its obstacles, `name[k]`; `path` is the reference, sampled.
    pub(crate) fn expand(
        &self,
        check: &Checker,
        name: &str,
        surface: (f64, f64),
        path: &[Vector3<f64>],
        out: &mut Vec<Obstacle>,
    ) -> Result<(), WorldError> {
        let shape = self.check(check)?;
        let (lo, hi) = (&self.region_min, &self.region_max);
        let mut rng = SplitMix64::new(self.seed);
        let mut centres: Vec<Vector3<f64>> = Vec::with_capacity(self.count as usize);
        for k in 0..self.count {
            let placed = (0..SCATTER_ATTEMPTS).find_map(|_| {
                let c = Vector3::new(
                    rng.uniform(lo[0], hi[0]),
                    rng.uniform(lo[1], hi[1]),
                    rng.uniform(lo[2], hi[2]),
                );
                if centres.iter().any(|o| (o - c).norm() < self.min_spacing_m) {
                    return None;
                }
                let candidate = obstacle(
                    format!("{name}[{k}]"),
                    Isometry3::translation(c.x, c.y, c.z),
                    shape.clone(),
                    surface,
                );
                let clear =
                    self.keep_clear_m <= 0.0 || !too_close(&candidate, path, self.keep_clear_m);
                clear.then_some((c, candidate))
            });
            let Some((c, candidate)) = placed else {
                return Err(check.refuse(
                    "count",
                    self.count.to_string(),
                    &format!(
                        "placed only {k} of {} obstacles after {SCATTER_ATTEMPTS} tries for the next; \
                         allowed: fewer obstacles, a larger region, or smaller min_spacing_m / keep_clear_m",
                        self.count
                    ),
                ));
            };
            centres.push(c);
            out.push(candidate);
        }
        Ok(())
    }
}

/// An obstacle of `shape` at `pose_world` with `(friction, restitution)`.
pub(crate) fn obstacle(
    name: String,
    pose_world: Isometry3<f64>,
    shape: ObstacleShape,
    (friction, restitution): (f64, f64),
) -> Obstacle {
    Obstacle {
        name,
        pose_world,
        shape,
        friction,
        restitution,
    }
}

/// The reference's positions every [`PATH_SAMPLE_S`] over the run.
pub(crate) fn sample_path(trajectory: &dyn Trajectory, duration_s: f64) -> Vec<Vector3<f64>> {
    let n = (duration_s / PATH_SAMPLE_S).ceil() as usize;
    (0..=n)
        .map(|k| {
            trajectory
                .sample((k as f64 * PATH_SAMPLE_S).min(duration_s))
                .position_world
        })
        .collect()
}

fn too_close(obstacle: &Obstacle, path: &[Vector3<f64>], keep_clear_m: f64) -> bool {
    obstacle
        .min_distance_to_points_m(path)
        .map_or(true, |d| d < keep_clear_m)
}
