//! Welding a URDF's links into one rigid body: mass properties and collision shapes.

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Vector3};
use roxmltree::Node;

use super::ModelWarning;
use super::xml::{Context, urdf_pose};
use crate::{CollisionShape, MassProperties, Mixer, ModelError, Rotor};
use quadsim_core::Primitive;

/// The vehicle as one rigid body, in the root link's frame.
pub(crate) struct WeldedBody {
    pub mass: MassProperties,
    pub collision: Vec<CollisionShape>,
    /// Pose of each link's frame in the root link's frame.
    pub link_poses: HashMap<String, Isometry3<f64>>,
}

fn link_node<'a, 'input>(ctx: &Context<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    ctx.doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(name))
}

fn urdf_error(ctx: &Context, message: String) -> ModelError {
    ModelError::Urdf {
        file: ctx.file.to_path_buf(),
        message,
    }
}

/// The tree's one root link (the one that is no joint's child).
fn root_link<'r>(
    ctx: &Context,
    robot: &'r urdf_rs::Robot,
) -> Result<&'r urdf_rs::Link, ModelError> {
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&urdf_rs::Link> = robot
        .links
        .iter()
        .filter(|l| !children.contains(&l.name.as_str()))
        .collect();
    match roots.as_slice() {
        [root] => Ok(*root),
        [] => Err(urdf_error(
            ctx,
            "no root <link> (every link is a joint's child)".into(),
        )),
        many => {
            let names: Vec<&str> = many.iter().map(|l| l.name.as_str()).collect();
            Err(urdf_error(
                ctx,
                format!("several root links {names:?}; allowed: one tree with one root link"),
            ))
        }
    }
}

/// Every link's pose in the root link's frame, walking the joint tree; a joint that is not
/// fixed is welded, with a warning.
fn link_poses(
    ctx: &Context,
    robot: &urdf_rs::Robot,
    root: &urdf_rs::Link,
    warnings: &mut Vec<ModelWarning>,
) -> HashMap<String, Isometry3<f64>> {
    let mut link_poses = HashMap::new();
    link_poses.insert(root.name.clone(), Isometry3::identity());
    let mut frontier = vec![root.name.clone()];
    while let Some(parent) = frontier.pop() {
        let parent_pose = link_poses[&parent];
        for joint in robot.joints.iter().filter(|j| j.parent.link == parent) {
            if !matches!(joint.joint_type, urdf_rs::JointType::Fixed) {
                warnings.push(ModelWarning {
                    file: ctx.file.to_path_buf(),
                    message: format!(
                        "<joint name=\"{}\"> is not fixed; quadsim welds every link into one rigid body",
                        joint.name
                    ),
                });
            }
            if link_poses
                .insert(
                    joint.child.link.clone(),
                    parent_pose * urdf_pose(&joint.origin),
                )
                .is_none()
            {
                frontier.push(joint.child.link.clone());
            }
        }
    }
    link_poses
}

pub(crate) fn weld(
    ctx: &Context,
    robot: &urdf_rs::Robot,
    warnings: &mut Vec<ModelWarning>,
) -> Result<WeldedBody, ModelError> {
    let root = root_link(ctx, robot)?;
    let link_poses = link_poses(ctx, robot, root, warnings);

    let mut mass = MassProperties::zero();
    let mut collision = Vec::new();
    for link in &robot.links {
        let Some(pose) = link_poses.get(&link.name) else {
            continue;
        };
        let node = link_node(ctx, &link.name);
        let inertial_node = node.and_then(|n| n.children().find(|c| c.has_tag_name("inertial")));
        let is_root = link.name == root.name;
        match inertial_node {
            None if is_root => {
                return Err(ModelError::MissingInertial {
                    file: ctx.file.to_path_buf(),
                    line: node.map(|n| ctx.line(n)).unwrap_or(0),
                    link: link.name.clone(),
                });
            }
            None => {}
            Some(inertial) => {
                let link_mass = check_inertial(ctx, &link.name, inertial, &link.inertial, is_root)?;
                mass = mass.combined(&link_mass.transformed(pose));
            }
        }
        for c in &link.collision {
            if let Some(shape) = collision_shape(ctx, &link.name, node, c, pose, warnings)? {
                collision.push(shape);
            }
        }
        for v in &link.visual {
            if let urdf_rs::Geometry::Mesh { filename, .. } = &v.geometry {
                warn_if_mesh_missing(ctx, &link.name, filename, warnings);
            }
        }
    }
    Ok(WeldedBody {
        mass,
        collision,
        link_poses,
    })
}

fn check_inertial(
    ctx: &Context,
    link: &str,
    inertial: Node,
    data: &urdf_rs::Inertial,
    is_root: bool,
) -> Result<MassProperties, ModelError> {
    let mass_node = inertial.children().find(|c| c.has_tag_name("mass"));
    let m = data.mass.value;
    let allowed = if is_root { "> 0 kg" } else { ">= 0 kg" };
    if !(m > 0.0 || (!is_root && m == 0.0)) {
        let node = mass_node.unwrap_or(inertial);
        return Err(ModelError::OutOfRange {
            file: ctx.file.to_path_buf(),
            line: ctx.line(node),
            element: format!("link name=\"{link}\"><inertial><mass"),
            attribute: "value".into(),
            value: node.attribute("value").unwrap_or_default().to_string(),
            allowed: allowed.into(),
        });
    }
    let i = &data.inertia;
    let inertia_frame = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let origin = urdf_pose(&data.origin);
    let props = MassProperties {
        mass_kg: m,
        com_body: Vector3::zeros(),
        inertia_body: inertia_frame,
    }
    .transformed(&origin);
    if m > 0.0 {
        let moments = props.principal_moments();
        let line = inertial
            .children()
            .find(|c| c.has_tag_name("inertia"))
            .map(|n| ctx.line(n))
            .unwrap_or_else(|| ctx.line(inertial));
        let scale = moments.amax().max(f64::MIN_POSITIVE);
        let problem = if moments[0] <= 1e-12 * scale || moments[0] <= 0.0 {
            Some("are not all positive (the tensor is not positive definite)")
        } else if moments[2] > (moments[0] + moments[1]) * (1.0 + 1e-9) {
            Some("break the triangle inequality (the largest exceeds the sum of the other two)")
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(ModelError::InvalidInertia {
                file: ctx.file.to_path_buf(),
                line,
                link: link.to_string(),
                moments: [moments[0], moments[1], moments[2]],
                problem,
            });
        }
    }
    Ok(props)
}

fn collision_shape(
    ctx: &Context,
    link: &str,
    link_node: Option<Node>,
    c: &urdf_rs::Collision,
    link_pose: &Isometry3<f64>,
    warnings: &mut Vec<ModelWarning>,
) -> Result<Option<CollisionShape>, ModelError> {
    let geometry_node = link_node
        .into_iter()
        .flat_map(|n| n.descendants())
        .find(|n| n.has_tag_name("geometry") && n.ancestors().any(|a| a.has_tag_name("collision")));
    let positive = |value: f64, attribute: &str| -> Result<f64, ModelError> {
        if value > 0.0 {
            Ok(value)
        } else {
            Err(ModelError::OutOfRange {
                file: ctx.file.to_path_buf(),
                line: geometry_node.map(|n| ctx.line(n)).unwrap_or(0),
                element: format!("link name=\"{link}\"><collision><geometry"),
                attribute: attribute.into(),
                value: value.to_string(),
                allowed: "> 0 m".into(),
            })
        }
    };
    let geometry = match &c.geometry {
        urdf_rs::Geometry::Box { size } => Primitive::Box {
            half_extents: [
                positive(size[0], "size")? / 2.0,
                positive(size[1], "size")? / 2.0,
                positive(size[2], "size")? / 2.0,
            ],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Primitive::Cylinder {
            radius: positive(*radius, "radius")?,
            half_length: positive(*length, "length")? / 2.0,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Primitive::Capsule {
            radius: positive(*radius, "radius")?,
            half_length: positive(*length, "length")? / 2.0,
        },
        urdf_rs::Geometry::Sphere { radius } => Primitive::Sphere {
            radius: positive(*radius, "radius")?,
        },
        urdf_rs::Geometry::Mesh { filename, .. } => {
            warnings.push(ModelWarning {
                file: ctx.file.to_path_buf(),
                message: format!(
                    "<link name=\"{link}\"> collision mesh \"{filename}\" is not used; give the \
                     vehicle a box, cylinder, capsule or sphere collision"
                ),
            });
            return Ok(None);
        }
    };
    Ok(Some(CollisionShape {
        pose_body: link_pose * urdf_pose(&c.origin),
        geometry,
    }))
}

fn warn_if_mesh_missing(
    ctx: &Context,
    link: &str,
    filename: &str,
    warnings: &mut Vec<ModelWarning>,
) {
    if filename.contains("://") {
        return; // package:// and file:// URIs are resolved by other tools
    }
    let dir = ctx
        .file
        .parent()
        .unwrap_or_else(|| std::path::Path::new("."));
    if !dir.join(filename).exists() {
        warnings.push(ModelWarning {
            file: ctx.file.to_path_buf(),
            message: format!(
                "<link name=\"{link}\"> visual mesh \"{filename}\" not found (only used for display)"
            ),
        });
    }
}

/// The wrench component the rotors cannot produce, for an error message.
pub(crate) fn weakest_direction_words(rotors: &[Rotor], com_body: &Vector3<f64>) -> String {
    Mixer::weakest_axis(rotors, com_body).to_string()
}
