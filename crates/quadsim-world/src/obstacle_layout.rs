//! Turns `[[obstacles]]` entries into the simulator's obstacles: shapes, gates, grids, scatters,
//! meshes, each checked, every name unique.

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, Vector3};
use quadsim_core::{Trajectory, euler};
use quadsim_sim::{Obstacle, ObstacleGeometry, ObstacleShape};

use crate::mesh_file::read_mesh;
use crate::obstacle_config::{ObstacleConfig, PrimitiveConfig};
use crate::{WorldError, validation::Invalid};
use quadsim_core::SplitMix64;

/// Most obstacles one entry may make.
pub const MAX_OBSTACLES_PER_ENTRY: u64 = 10_000;

/// How many candidate positions a scatter tries per obstacle before giving up.
const SCATTER_ATTEMPTS: usize = 2_000;

/// Reference samples a scatter keeps clear of (every this many seconds).
const PATH_SAMPLE_S: f64 = 0.05;

fn vector(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn pose(xyz: &[f64; 3], rpy: &[f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(vector(xyz)),
        euler::quaternion_from_rpy(&vector(rpy)),
    )
}

struct Checker<'a> {
    index: usize,
    invalid: &'a Invalid<'a>,
}

impl Checker<'_> {
    fn field(&self, key: &str) -> String {
        format!("obstacles[{}].{key}", self.index)
    }

    fn finite3(&self, key: &str, a: &[f64; 3]) -> Result<(), WorldError> {
        if a.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err((self.invalid)(
                &self.field(key),
                format!("{a:?}"),
                "allowed: finite numbers",
            ))
        }
    }

    fn positive(&self, key: &str, x: f64) -> Result<(), WorldError> {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err((self.invalid)(
                &self.field(key),
                x.to_string(),
                "allowed: a finite number > 0 (m)",
            ))
        }
    }

    fn non_negative(&self, key: &str, x: f64) -> Result<(), WorldError> {
        if x.is_finite() && x >= 0.0 {
            Ok(())
        } else {
            Err((self.invalid)(
                &self.field(key),
                x.to_string(),
                "allowed: a finite number >= 0",
            ))
        }
    }

    fn positive3(&self, key: &str, a: &[f64; 3]) -> Result<(), WorldError> {
        if a.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(())
        } else {
            Err((self.invalid)(
                &self.field(key),
                format!("{a:?}"),
                "allowed: finite numbers > 0 (m)",
            ))
        }
    }

    fn surface(
        &self,
        friction: Option<f64>,
        restitution: Option<f64>,
    ) -> Result<(f64, f64), WorldError> {
        let friction = friction.unwrap_or(0.5);
        let restitution = restitution.unwrap_or(0.0);
        self.non_negative("friction", friction)?;
        if !(0.0..=1.0).contains(&restitution) {
            return Err((self.invalid)(
                &self.field("restitution"),
                restitution.to_string(),
                "allowed: 0 to 1",
            ));
        }
        Ok((friction, restitution))
    }

    fn primitive(
        &self,
        prefix: &str,
        shape: &PrimitiveConfig,
    ) -> Result<ObstacleShape, WorldError> {
        Ok(match *shape {
            PrimitiveConfig::Box { size } => {
                self.positive3(&format!("{prefix}size"), &size)?;
                ObstacleShape::Box {
                    half_extents: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
                }
            }
            PrimitiveConfig::Sphere { radius } => {
                self.positive(&format!("{prefix}radius"), radius)?;
                ObstacleShape::Sphere { radius }
            }
            PrimitiveConfig::Cylinder { radius, length } => {
                self.positive(&format!("{prefix}radius"), radius)?;
                self.positive(&format!("{prefix}length"), length)?;
                ObstacleShape::Cylinder {
                    radius,
                    half_length: length / 2.0,
                }
            }
            PrimitiveConfig::Capsule { radius, length } => {
                self.positive(&format!("{prefix}radius"), radius)?;
                self.non_negative(&format!("{prefix}length"), length)?;
                ObstacleShape::Capsule {
                    radius,
                    half_length: length / 2.0,
                }
            }
        })
    }
}

/// Everything [`build_obstacles`] needs besides the entries.
pub(crate) struct LayoutContext<'a> {
    /// The world file's folder (mesh paths are relative to it).
    pub dir: &'a Path,
    /// The reference, for scatters' `keep_clear_m`.
    pub trajectory: &'a dyn Trajectory,
    /// The run's duration, s.
    pub duration_s: f64,
    /// Builds an error naming the world file.
    pub invalid: &'a Invalid<'a>,
}

/// Expands and checks every entry, in order.
pub(crate) fn build_obstacles(
    entries: &[ObstacleConfig],
    cx: &LayoutContext,
) -> Result<Vec<Obstacle>, WorldError> {
    let mut out: Vec<Obstacle> = Vec::new();
    let mut origin_entry: Vec<usize> = Vec::new();
    let mut path: Option<Vec<Vector3<f64>>> = None;
    for (index, entry) in entries.iter().enumerate() {
        let check = Checker {
            index,
            invalid: cx.invalid,
        };
        let before = out.len();
        expand(entry, &check, cx, &mut path, &mut out)?;
        for k in before..out.len() {
            if let Some(j) = out[..before].iter().position(|o| o.name == out[k].name) {
                return Err((cx.invalid)(
                    &check.field("name"),
                    format!("{:?}", out[k].name),
                    &format!(
                        "obstacle name `{}` is already used by obstacles[{}]; allowed: unique names",
                        out[k].name, origin_entry[j]
                    ),
                ));
            }
            origin_entry.push(index);
        }
    }
    Ok(out)
}

fn expand(
    entry: &ObstacleConfig,
    check: &Checker,
    cx: &LayoutContext,
    path: &mut Option<Vec<Vector3<f64>>>,
    out: &mut Vec<Obstacle>,
) -> Result<(), WorldError> {
    if entry.name().trim().is_empty() {
        return Err((check.invalid)(
            &check.field("name"),
            "\"\"".into(),
            "allowed: a non-empty name",
        ));
    }
    let name = entry.name().to_string();
    let mut push = |name: String,
                    pose_world: Isometry3<f64>,
                    shape: ObstacleShape,
                    (friction, restitution): (f64, f64)| {
        out.push(Obstacle {
            name,
            pose_world,
            shape,
            friction,
            restitution,
        });
    };
    match entry {
        ObstacleConfig::Ground {
            height_m,
            friction,
            restitution,
            ..
        } => {
            if !height_m.is_finite() {
                return Err((check.invalid)(
                    &check.field("height_m"),
                    height_m.to_string(),
                    "allowed: a finite number (m)",
                ));
            }
            let surface = check.surface(*friction, *restitution)?;
            push(
                name,
                pose(&[0.0, 0.0, *height_m], &[0.0; 3]),
                ObstacleShape::Ground,
                surface,
            );
        }
        ObstacleConfig::Box {
            xyz,
            rpy,
            size,
            friction,
            restitution,
            ..
        } => place(
            check,
            &mut push,
            name,
            (xyz, rpy),
            PrimitiveConfig::Box { size: *size },
            (*friction, *restitution),
        )?,
        ObstacleConfig::Sphere {
            xyz,
            radius,
            friction,
            restitution,
            ..
        } => place(
            check,
            &mut push,
            name,
            (xyz, &[0.0; 3]),
            PrimitiveConfig::Sphere { radius: *radius },
            (*friction, *restitution),
        )?,
        ObstacleConfig::Cylinder {
            xyz,
            rpy,
            radius,
            length,
            friction,
            restitution,
            ..
        } => place(
            check,
            &mut push,
            name,
            (xyz, rpy),
            PrimitiveConfig::Cylinder {
                radius: *radius,
                length: *length,
            },
            (*friction, *restitution),
        )?,
        ObstacleConfig::Capsule {
            xyz,
            rpy,
            radius,
            length,
            friction,
            restitution,
            ..
        } => place(
            check,
            &mut push,
            name,
            (xyz, rpy),
            PrimitiveConfig::Capsule {
                radius: *radius,
                length: *length,
            },
            (*friction, *restitution),
        )?,
        ObstacleConfig::Mesh {
            file,
            xyz,
            rpy,
            scale,
            friction,
            restitution,
            ..
        } => {
            check.finite3("xyz", xyz)?;
            check.finite3("rpy", rpy)?;
            check.positive("scale", *scale)?;
            let mesh_path = cx.dir.join(file);
            let mesh = read_mesh(&mesh_path).map_err(|e| {
                (check.invalid)(
                    &check.field("file"),
                    format!("{:?}", mesh_path.display().to_string()),
                    &e.to_string(),
                )
            })?;
            let vertices = mesh
                .vertices
                .iter()
                .map(|v| [v[0] * scale, v[1] * scale, v[2] * scale])
                .collect();
            let surface = check.surface(*friction, *restitution)?;
            let shape = ObstacleShape::TriMesh {
                vertices: Arc::new(vertices),
                triangles: Arc::new(mesh.triangles),
            };
            let obstacle = Obstacle {
                name,
                pose_world: pose(xyz, rpy),
                shape,
                friction: surface.0,
                restitution: surface.1,
            };
            obstacle.parry_shape().map_err(|e| {
                (check.invalid)(
                    &check.field("file"),
                    format!("{:?}", mesh_path.display().to_string()),
                    &format!("parry rejects the mesh: {e}"),
                )
            })?;
            out.push(obstacle);
        }
        ObstacleConfig::Gate {
            xyz,
            rpy,
            width,
            height,
            bar,
            friction,
            restitution,
            ..
        } => {
            check.finite3("xyz", xyz)?;
            check.finite3("rpy", rpy)?;
            check.positive("width", *width)?;
            check.positive("height", *height)?;
            check.positive("bar", *bar)?;
            let surface = check.surface(*friction, *restitution)?;
            let gate = pose(xyz, rpy);
            let (w, h, b) = (*width, *height, *bar);
            let bars = [
                ("top", [0.0, 0.0, (h + b) / 2.0], [b, w + 2.0 * b, b]),
                ("bottom", [0.0, 0.0, -(h + b) / 2.0], [b, w + 2.0 * b, b]),
                ("left", [0.0, (w + b) / 2.0, 0.0], [b, b, h]),
                ("right", [0.0, -(w + b) / 2.0, 0.0], [b, b, h]),
            ];
            for (part, offset, size) in bars {
                push(
                    format!("{name}.{part}"),
                    gate * Translation3::from(vector(&offset)),
                    ObstacleShape::Box {
                        half_extents: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
                    },
                    surface,
                );
            }
        }
        ObstacleConfig::Grid {
            shape,
            origin,
            count,
            spacing,
            rpy,
            friction,
            restitution,
            ..
        } => {
            check.finite3("origin", origin)?;
            check.finite3("spacing", spacing)?;
            check.finite3("rpy", rpy)?;
            let total: u64 = count.iter().map(|&c| u64::from(c)).product();
            if count.contains(&0) || total > MAX_OBSTACLES_PER_ENTRY {
                return Err((check.invalid)(
                    &check.field("count"),
                    format!("{count:?}"),
                    &format!("allowed: each at least 1, at most {MAX_OBSTACLES_PER_ENTRY} in all"),
                ));
            }
            let shape = check.primitive("shape.", shape)?;
            let surface = check.surface(*friction, *restitution)?;
            for i in 0..count[0] {
                for j in 0..count[1] {
                    for k in 0..count[2] {
                        let centre = [
                            origin[0] + f64::from(i) * spacing[0],
                            origin[1] + f64::from(j) * spacing[1],
                            origin[2] + f64::from(k) * spacing[2],
                        ];
                        push(
                            format!("{name}[{i},{j},{k}]"),
                            pose(&centre, rpy),
                            shape.clone(),
                            surface,
                        );
                    }
                }
            }
        }
        ObstacleConfig::Scatter {
            shape,
            region_min,
            region_max,
            count,
            seed,
            min_spacing_m,
            keep_clear_m,
            friction,
            restitution,
            ..
        } => {
            check.finite3("region_min", region_min)?;
            check.finite3("region_max", region_max)?;
            if (0..3).any(|i| region_max[i] < region_min[i]) {
                return Err((check.invalid)(
                    &check.field("region_max"),
                    format!("{region_max:?}"),
                    "allowed: each component at least region_min's",
                ));
            }
            if *count == 0 || u64::from(*count) > MAX_OBSTACLES_PER_ENTRY {
                return Err((check.invalid)(
                    &check.field("count"),
                    count.to_string(),
                    &format!("allowed: 1 to {MAX_OBSTACLES_PER_ENTRY}"),
                ));
            }
            check.non_negative("min_spacing_m", *min_spacing_m)?;
            check.non_negative("keep_clear_m", *keep_clear_m)?;
            let shape = check.primitive("shape.", shape)?;
            let surface = check.surface(*friction, *restitution)?;
            let path = path.get_or_insert_with(|| sample_path(cx.trajectory, cx.duration_s));
            let mut rng = SplitMix64::new(*seed);
            let mut centres: Vec<Vector3<f64>> = Vec::with_capacity(*count as usize);
            for k in 0..*count {
                let mut placed = false;
                for _ in 0..SCATTER_ATTEMPTS {
                    let c = Vector3::new(
                        rng.uniform(region_min[0], region_max[0]),
                        rng.uniform(region_min[1], region_max[1]),
                        rng.uniform(region_min[2], region_max[2]),
                    );
                    if centres.iter().any(|o| (o - c).norm() < *min_spacing_m) {
                        continue;
                    }
                    let candidate = Obstacle {
                        name: format!("{name}[{k}]"),
                        pose_world: Isometry3::translation(c.x, c.y, c.z),
                        shape: shape.clone(),
                        friction: surface.0,
                        restitution: surface.1,
                    };
                    if *keep_clear_m > 0.0 && too_close(&candidate, path, *keep_clear_m) {
                        continue;
                    }
                    centres.push(c);
                    out.push(candidate);
                    placed = true;
                    break;
                }
                if !placed {
                    return Err((check.invalid)(
                        &check.field("count"),
                        count.to_string(),
                        &format!(
                            "placed only {k} of {count} obstacles after {SCATTER_ATTEMPTS} tries for the next; \
                             allowed: fewer obstacles, a larger region, or smaller min_spacing_m / keep_clear_m"
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Checks and pushes one primitive obstacle at `(xyz, rpy)`.
fn place(
    check: &Checker,
    push: &mut impl FnMut(String, Isometry3<f64>, ObstacleShape, (f64, f64)),
    name: String,
    (xyz, rpy): (&[f64; 3], &[f64; 3]),
    primitive: PrimitiveConfig,
    (friction, restitution): (Option<f64>, Option<f64>),
) -> Result<(), WorldError> {
    check.finite3("xyz", xyz)?;
    check.finite3("rpy", rpy)?;
    let shape = check.primitive("", &primitive)?;
    push(
        name,
        pose(xyz, rpy),
        shape,
        check.surface(friction, restitution)?,
    );
    Ok(())
}

fn sample_path(trajectory: &dyn Trajectory, duration_s: f64) -> Vec<Vector3<f64>> {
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
