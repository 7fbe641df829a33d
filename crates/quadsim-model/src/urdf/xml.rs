//! Attribute reading with file and line context.

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use roxmltree::{Document, Node};

use crate::ModelError;

/// Attributes whose values are numbers (or lists of numbers) in URDF and quadsim's extension.
const NUMERIC_ATTRIBUTES: &[&str] = &[
    "xyz",
    "rpy",
    "value",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "radius",
    "length",
    "size",
    "scale",
    "linear",
    "angular",
    "torque_per_thrust",
    "min_thrust",
    "max_thrust",
    "time_constant",
    "motor_constant",
    "time_constant_up",
    "time_constant_down",
    "max_rot_velocity",
    "arm",
    "kf",
    "km",
    "thrust2weight",
    "drag_coeff_xy",
    "drag_coeff_z",
    "max_speed_kmh",
    "prop_radius",
];

pub(crate) struct Context<'a, 'input> {
    pub file: &'a Path,
    pub doc: &'a Document<'input>,
}

impl Context<'_, '_> {
    pub fn line(&self, node: Node) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    /// `<tag name="…">` for messages.
    pub fn describe(&self, node: Node) -> String {
        match node.attribute("name") {
            Some(name) => format!("{} name=\"{}\"", node.tag_name().name(), name),
            None => node.tag_name().name().to_string(),
        }
    }

    /// Rejects NaN and infinities anywhere a number is expected (urdf-rs parses them happily).
    pub fn check_numbers_finite(&self) -> Result<(), ModelError> {
        for node in self.doc.descendants().filter(|n| n.is_element()) {
            for attr in node.attributes() {
                if !NUMERIC_ATTRIBUTES.contains(&attr.name()) {
                    continue;
                }
                let bad = attr
                    .value()
                    .split_whitespace()
                    .any(|tok| tok.parse::<f64>().is_ok_and(|x| !x.is_finite()));
                if bad {
                    return Err(ModelError::NonFinite {
                        file: self.file.to_path_buf(),
                        line: self.line(node),
                        element: self.describe(node),
                        attribute: attr.name().to_string(),
                        value: attr.value().to_string(),
                    });
                }
            }
        }
        Ok(())
    }

    pub fn out_of_range(
        &self,
        node: Node,
        attribute: &str,
        value: &str,
        allowed: &str,
    ) -> ModelError {
        ModelError::OutOfRange {
            file: self.file.to_path_buf(),
            line: self.line(node),
            element: self.describe(node),
            attribute: attribute.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    pub fn missing(&self, node: Node, what: &str) -> ModelError {
        ModelError::Missing {
            file: self.file.to_path_buf(),
            line: self.line(node),
            element: self.describe(node),
            what: what.to_string(),
        }
    }

    /// A numeric attribute; `Ok(None)` when absent.
    pub fn number(&self, node: Node, attribute: &str) -> Result<Option<f64>, ModelError> {
        let Some(text) = node.attribute(attribute) else {
            return Ok(None);
        };
        match text.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(self.out_of_range(node, attribute, text, "a finite number")),
        }
    }

    /// A numeric attribute within `[lo, hi]` (use infinities for open ends), or `default` when absent.
    pub fn number_in(
        &self,
        node: Node,
        attribute: &str,
        lo: f64,
        hi: f64,
        allowed: &str,
        default: Option<f64>,
    ) -> Result<f64, ModelError> {
        match self.number(node, attribute)? {
            Some(x) if x >= lo && x <= hi => Ok(x),
            Some(_) => Err(self.out_of_range(
                node,
                attribute,
                node.attribute(attribute).unwrap_or_default(),
                allowed,
            )),
            None => default.ok_or_else(|| self.missing(node, &format!("{attribute}= ({allowed})"))),
        }
    }

    /// A three-number attribute; `Ok(None)` when absent.
    pub fn vector3(&self, node: Node, attribute: &str) -> Result<Option<Vector3<f64>>, ModelError> {
        let Some(text) = node.attribute(attribute) else {
            return Ok(None);
        };
        let values: Vec<f64> = text
            .split_whitespace()
            .map(|t| t.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| self.out_of_range(node, attribute, text, "three finite numbers"))?;
        if values.len() != 3 || values.iter().any(|x| !x.is_finite()) {
            return Err(self.out_of_range(node, attribute, text, "three finite numbers"));
        }
        Ok(Some(Vector3::new(values[0], values[1], values[2])))
    }
}

/// The pose of a URDF `<origin xyz rpy>` (rpy: fixed-axis roll, pitch, yaw = ZYX Euler).
pub(crate) fn urdf_pose(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(pose.xyz[0], pose.xyz[1], pose.xyz[2]),
        UnitQuaternion::from_euler_angles(pose.rpy[0], pose.rpy[1], pose.rpy[2]),
    )
}
