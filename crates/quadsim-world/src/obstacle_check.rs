//! [`Checker`]: the field checks of one `[[obstacles]]` entry, with errors that name
//! `obstacles[i].key`, and the pose helpers the layouts share.

use nalgebra::{Isometry3, Translation3, Vector3};
use quadsim_core::euler;
use quadsim_core::{ObstacleShape, Primitive};

use crate::obstacle_config::PrimitiveConfig;
use crate::{WorldError, validation::Invalid};

pub(crate) fn vector(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

pub(crate) fn pose(xyz: &[f64; 3], rpy: &[f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(vector(xyz)),
        euler::quaternion_from_rpy(&vector(rpy)),
    )
}

/// Checks the fields of `obstacles[index]`, naming them in its errors.
pub(crate) struct Checker<'a> {
    /// The entry's index in `[[obstacles]]`.
    pub index: usize,
    /// Builds an error naming the world file.
    pub invalid: &'a Invalid<'a>,
}

impl Checker<'_> {
    pub(crate) fn field(&self, key: &str) -> String {
        format!("obstacles[{}].{key}", self.index)
    }

    /// The error refusing `value` of `key`.
    pub(crate) fn refuse(&self, key: &str, value: String, allowed: &str) -> WorldError {
        (self.invalid)(&self.field(key), value, allowed)
    }

    pub(crate) fn finite3(&self, key: &str, a: &[f64; 3]) -> Result<(), WorldError> {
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

    pub(crate) fn positive(&self, key: &str, x: f64) -> Result<(), WorldError> {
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

    pub(crate) fn non_negative(&self, key: &str, x: f64) -> Result<(), WorldError> {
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

    pub(crate) fn positive3(&self, key: &str, a: &[f64; 3]) -> Result<(), WorldError> {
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

    pub(crate) fn surface(
        &self,
        friction: f64,
        restitution: f64,
    ) -> Result<(f64, f64), WorldError> {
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

    pub(crate) fn primitive(
        &self,
        prefix: &str,
        shape: &PrimitiveConfig,
    ) -> Result<ObstacleShape, WorldError> {
        Ok(match *shape {
            PrimitiveConfig::Box { size } => {
                self.positive3(&format!("{prefix}size"), &size)?;
                ObstacleShape::Primitive(Primitive::Box {
                    half_extents: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
                })
            }
            PrimitiveConfig::Sphere { radius } => {
                self.positive(&format!("{prefix}radius"), radius)?;
                ObstacleShape::Primitive(Primitive::Sphere { radius })
            }
            PrimitiveConfig::Cylinder { radius, length } => {
                self.positive(&format!("{prefix}radius"), radius)?;
                self.positive(&format!("{prefix}length"), length)?;
                ObstacleShape::Primitive(Primitive::Cylinder {
                    radius,
                    half_length: length / 2.0,
                })
            }
            PrimitiveConfig::Capsule { radius, length } => {
                self.positive(&format!("{prefix}radius"), radius)?;
                self.non_negative(&format!("{prefix}length"), length)?;
                ObstacleShape::Primitive(Primitive::Capsule {
                    radius,
                    half_length: length / 2.0,
                })
            }
        })
    }
}
