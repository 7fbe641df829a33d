//! What a Monte Carlo sweep may vary in a world, and how a value is applied to it.

use std::sync::Arc;

use crate::{ControllerConfig, DisturbanceConfig, Scenario, WorldError};

/// A quantity of a world that a sweep (`quadsim sweep --vary KEY=LO..HI`) draws a value for.
/// Its key (`Display`, `FromStr`) is the name used on the command line and in sweep CSVs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variation {
    /// Initial position along world x, m.
    InitialPositionX,
    /// Initial position along world y, m.
    InitialPositionY,
    /// Initial position along world z, m.
    InitialPositionZ,
    /// Constant wind along world x, m/s.
    WindX,
    /// Constant wind along world y, m/s.
    WindY,
    /// Constant wind along world z, m/s.
    WindZ,
    /// Multiplier of the vehicle's mass.
    MassScale,
    /// Multiplier of the vehicle's inertia matrix.
    InertiaScale,
    /// Multiplier of the paper's Table 1 disturbances (`paper_table1` entries).
    DisturbanceScale,
    /// The funnel controller's observer time constant `τ`, s.
    ControllerTauPositionS,
    /// The funnel controller's appointed time `T`, the same on every axis, s.
    ControllerAppointedTimeS,
}

impl Variation {
    /// Every variation, in the order of [`Self::key`]'s documentation.
    pub const ALL: [Variation; 11] = [
        Self::InitialPositionX,
        Self::InitialPositionY,
        Self::InitialPositionZ,
        Self::WindX,
        Self::WindY,
        Self::WindZ,
        Self::MassScale,
        Self::InertiaScale,
        Self::DisturbanceScale,
        Self::ControllerTauPositionS,
        Self::ControllerAppointedTimeS,
    ];

    /// The key: `initial.position.x|y|z`, `wind.x|y|z`, `mass_scale`, `inertia_scale`,
    /// `disturbance_scale`, `controller.tau_position_s`, `controller.appointed_time_s`.
    pub fn key(self) -> &'static str {
        match self {
            Self::InitialPositionX => "initial.position.x",
            Self::InitialPositionY => "initial.position.y",
            Self::InitialPositionZ => "initial.position.z",
            Self::WindX => "wind.x",
            Self::WindY => "wind.y",
            Self::WindZ => "wind.z",
            Self::MassScale => "mass_scale",
            Self::InertiaScale => "inertia_scale",
            Self::DisturbanceScale => "disturbance_scale",
            Self::ControllerTauPositionS => "controller.tau_position_s",
            Self::ControllerAppointedTimeS => "controller.appointed_time_s",
        }
    }
}

impl std::fmt::Display for Variation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// A key that names no [`Variation`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown key `{key}`; allowed: {}", Variation::ALL.map(Variation::key).join(", "))]
pub struct UnknownVariation {
    /// The key as given.
    pub key: String,
}

impl std::str::FromStr for Variation {
    type Err = UnknownVariation;

    fn from_str(key: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|v| v.key() == key)
            .ok_or_else(|| UnknownVariation { key: key.into() })
    }
}

impl Scenario {
    /// The same world with `variation` set to `value`, checked as the world itself is (a
    /// controller time constant of the funnel controller needs that controller; a start must
    /// stay inside the bounds).
    pub fn varied(&self, variation: Variation, value: f64) -> Result<Scenario, WorldError> {
        let mut s = self.clone();
        let invalid = |reason: String| WorldError::Invalid {
            path: self.path().to_path_buf(),
            line: None,
            field: variation.key().to_string(),
            value: value.to_string(),
            reason,
        };
        if !value.is_finite() {
            return Err(invalid("allowed: a finite number".into()));
        }
        let config = s.config_mut();
        let p = &mut config.initial_state.position_world;
        match variation {
            Variation::InitialPositionX => p.x = value,
            Variation::InitialPositionY => p.y = value,
            Variation::InitialPositionZ => p.z = value,
            Variation::WindX => config.wind_world.x = value,
            Variation::WindY => config.wind_world.y = value,
            Variation::WindZ => config.wind_world.z = value,
            Variation::MassScale | Variation::InertiaScale => {
                if value <= 0.0 {
                    return Err(invalid("allowed: a multiplier > 0".into()));
                }
                let mut model = (**s.model()).clone();
                if variation == Variation::MassScale {
                    model.mass.mass_kg *= value;
                } else {
                    model.mass.inertia_body *= value;
                }
                s.set_model(Arc::new(model));
            }
            Variation::DisturbanceScale => {
                for d in s.disturbance_configs_mut() {
                    if let DisturbanceConfig::PaperTable1 { scale } = d {
                        *scale *= value;
                    }
                }
            }
            Variation::ControllerTauPositionS | Variation::ControllerAppointedTimeS => {
                let ControllerConfig::Funnel(mut params) = *s.controller_config() else {
                    return Err(invalid(
                        "the world's controller is not the funnel controller".into(),
                    ));
                };
                if variation == Variation::ControllerTauPositionS {
                    params.tau_position_s = value;
                } else {
                    params.appointed_time_s = [value; 3];
                }
                s = s.with_controller(ControllerConfig::Funnel(params))?;
            }
        }
        s.config().validate().map_err(|e| invalid(e.to_string()))?;
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_parses_back_to_its_variation() {
        for v in Variation::ALL {
            assert_eq!(v.key().parse::<Variation>(), Ok(v));
        }
    }

    #[test]
    fn an_unknown_key_is_refused_with_the_list_of_keys() {
        let e = "wind.w".parse::<Variation>().unwrap_err();
        let message = e.to_string();
        assert!(message.contains("`wind.w`"), "{message}");
        for v in Variation::ALL {
            assert!(message.contains(v.key()), "{message}");
        }
    }
}
