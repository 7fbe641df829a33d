//! Turns `[[obstacles]]` entries into the simulator's obstacles: shapes, gates, grids, scatters,
//! meshes, each checked, every name unique.

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_core::Trajectory;
use quadsim_core::{Obstacle, ObstacleShape};
use quadsim_sim::plant::ObstacleGeometry;

use crate::mesh_file::read_mesh;
use crate::obstacle_check::{Checker, pose};
use crate::obstacle_config::{MeshConfig, ObstacleConfig, PrimitiveConfig};
use crate::obstacle_patterns::{obstacle, sample_path};
use crate::{WorldError, validation::Invalid};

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

/// Checks one entry and pushes the obstacles it makes.
fn expand(
    entry: &ObstacleConfig,
    check: &Checker,
    cx: &LayoutContext,
    path: &mut Option<Vec<Vector3<f64>>>,
    out: &mut Vec<Obstacle>,
) -> Result<(), WorldError> {
    if entry.name().trim().is_empty() {
        return Err(check.refuse("name", "\"\"".into(), "allowed: a non-empty name"));
    }
    let name = entry.name().to_string();
    let (friction, restitution) = entry.surface();
    let surface = (friction, restitution);
    let made = match entry {
        ObstacleConfig::Ground(g) => ground(check, name, g.height_m, surface)?,
        ObstacleConfig::Box(b) => {
            let shape = PrimitiveConfig::Box { size: b.size };
            place(check, name, (&b.xyz, &b.rpy), shape, surface)?
        }
        ObstacleConfig::Sphere(b) => {
            let shape = PrimitiveConfig::Sphere { radius: b.radius };
            place(check, name, (&b.xyz, &[0.0; 3]), shape, surface)?
        }
        ObstacleConfig::Cylinder(c) => {
            let shape = PrimitiveConfig::Cylinder {
                radius: c.radius,
                length: c.length,
            };
            place(check, name, (&c.xyz, &c.rpy), shape, surface)?
        }
        ObstacleConfig::Capsule(c) => {
            let shape = PrimitiveConfig::Capsule {
                radius: c.radius,
                length: c.length,
            };
            place(check, name, (&c.xyz, &c.rpy), shape, surface)?
        }
        ObstacleConfig::Mesh(m) => mesh(check, cx, name, m)?,
        ObstacleConfig::Gate(g) => {
            let surface = check.surface(friction, restitution)?;
            return g.expand(check, &name, surface, out);
        }
        ObstacleConfig::Grid(g) => {
            let surface = check.surface(friction, restitution)?;
            return g.expand(check, &name, surface, out);
        }
        ObstacleConfig::Scatter(sc) => {
            let surface = check.surface(friction, restitution)?;
            let path = path.get_or_insert_with(|| sample_path(cx.trajectory, cx.duration_s));
            return sc.expand(check, &name, surface, path, out);
        }
    };
    out.push(made);
    Ok(())
}

/// The ground plane at `height_m`.
fn ground(
    check: &Checker,
    name: String,
    height_m: f64,
    (friction, restitution): (f64, f64),
) -> Result<Obstacle, WorldError> {
    if !height_m.is_finite() {
        return Err(check.refuse(
            "height_m",
            height_m.to_string(),
            "allowed: a finite number (m)",
        ));
    }
    let surface = check.surface(friction, restitution)?;
    let plane = pose(&[0.0, 0.0, height_m], &[0.0; 3]);
    Ok(obstacle(name, plane, ObstacleShape::Ground, surface))
}

/// Checks one primitive obstacle at `(xyz, rpy)`.
fn place(
    check: &Checker,
    name: String,
    (xyz, rpy): (&[f64; 3], &[f64; 3]),
    primitive: PrimitiveConfig,
    (friction, restitution): (f64, f64),
) -> Result<Obstacle, WorldError> {
    check.finite3("xyz", xyz)?;
    check.finite3("rpy", rpy)?;
    let shape = check.primitive("", &primitive)?;
    let surface = check.surface(friction, restitution)?;
    Ok(obstacle(name, pose(xyz, rpy), shape, surface))
}

/// Reads, scales and checks a mesh obstacle (its file relative to the world file's folder).
fn mesh(
    check: &Checker,
    cx: &LayoutContext,
    name: String,
    m: &MeshConfig,
) -> Result<Obstacle, WorldError> {
    let (xyz, rpy, scale) = (&m.xyz, &m.rpy, m.scale);
    check.finite3("xyz", xyz)?;
    check.finite3("rpy", rpy)?;
    check.positive("scale", scale)?;
    let mesh_path = cx.dir.join(&m.file);
    let shown = format!("{:?}", mesh_path.display().to_string());
    let mesh =
        read_mesh(&mesh_path).map_err(|e| check.refuse("file", shown.clone(), &e.to_string()))?;
    let vertices = mesh
        .vertices
        .iter()
        .map(|v| [v[0] * scale, v[1] * scale, v[2] * scale])
        .collect();
    let surface = check.surface(m.friction, m.restitution)?;
    let shape = ObstacleShape::TriMesh {
        vertices: Arc::new(vertices),
        triangles: Arc::new(mesh.triangles),
    };
    let made = obstacle(name, pose(xyz, rpy), shape, surface);
    made.parry_shape()
        .map_err(|e| check.refuse("file", shown, &format!("parry rejects the mesh: {e}")))?;
    Ok(made)
}
