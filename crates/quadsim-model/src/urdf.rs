//! Loading vehicles from URDF.
//!
//! The standard part (links, joints, `<inertial>`, `<collision>`) is read by `urdf-rs`; a second
//! pass over the same XML (roxmltree) checks what urdf-rs would let through silently (a missing
//! `<inertial>` reads as mass 0, non-finite numbers parse) and reads the rotors and aerodynamics,
//! which URDF has no element for:
//! - quadsim's `<quadsim>` extension ([`extension`]), or
//! - gym-pybullet-drones' `<properties>` convention with `prop0_link`… frames ([`gym`]).
//!
//! All links are welded into one rigid body (the joints of a quadrotor URDF are fixed).

pub mod extension;
pub mod gym;
mod links;

pub(crate) use links::weakest_direction_words;
mod xml;

use std::path::{Path, PathBuf};

use crate::{ModelError, VehicleModel};

/// Something in a vehicle file that quadsim could load but a user should hear about.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelWarning {
    /// The file.
    pub file: PathBuf,
    /// What was noticed.
    pub message: String,
}

impl std::fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: warning: {}", self.file.display(), self.message)
    }
}

/// A loaded vehicle and what was noticed while loading it.
#[derive(Debug, Clone)]
pub struct LoadedVehicle {
    /// The model.
    pub model: VehicleModel,
    /// Warnings (missing visual meshes, ignored elements, …).
    pub warnings: Vec<ModelWarning>,
}

/// Loads a vehicle from a URDF file.
pub fn load_urdf(path: impl AsRef<Path>) -> Result<LoadedVehicle, ModelError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let mut loaded = parse_urdf(&text, path)?;
    loaded.model.source = Some(path.to_path_buf());
    Ok(loaded)
}

/// Parses URDF text; `file` names it in messages and anchors relative mesh paths.
pub fn parse_urdf(text: &str, file: &Path) -> Result<LoadedVehicle, ModelError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        ModelError::Xml {
            file: file.to_path_buf(),
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })?;
    let ctx = xml::Context { file, doc: &doc };
    ctx.check_numbers_finite()?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| ModelError::Urdf {
        file: file.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut warnings = Vec::new();
    let body = links::weld(&ctx, &robot, &mut warnings)?;
    let root = doc.root_element();
    let (rotors, drag, (ground_effect, downwash), rotor_element) =
        if let Some(ext) = root.children().find(|n| n.has_tag_name("quadsim")) {
            let parsed = extension::parse(&ctx, ext)?;
            (
                parsed.rotors,
                parsed.drag,
                (parsed.ground_effect, parsed.downwash),
                "quadsim",
            )
        } else if let Some(props) = root.children().find(|n| n.has_tag_name("properties")) {
            let parsed = gym::parse(&ctx, props, &robot, &body)?;
            (
                parsed.rotors,
                parsed.drag,
                (parsed.ground_effect, parsed.downwash),
                "properties",
            )
        } else {
            return Err(ModelError::NoRotors {
                file: file.to_path_buf(),
            });
        };
    if rotors.is_empty() {
        return Err(ModelError::NoRotors {
            file: file.to_path_buf(),
        });
    }
    if rotors.len() > quadsim_core::MAX_ROTORS {
        return Err(ModelError::TooManyRotors {
            file: file.to_path_buf(),
            count: rotors.len(),
            max: quadsim_core::MAX_ROTORS,
        });
    }
    let name = robot.name.clone();
    match VehicleModel::new(name, body.mass, rotors.clone(), drag, body.collision) {
        Ok(mut model) => {
            model.ground_effect = ground_effect;
            model.downwash = downwash;
            Ok(LoadedVehicle { model, warnings })
        }
        Err(_) => Err(ModelError::Uncontrollable {
            file: file.to_path_buf(),
            element: rotor_element.to_string(),
            weakest: links::weakest_direction_words(&rotors, &body.mass.com_body),
        }),
    }
}
