//! What a Monte Carlo sweep may vary in a world, and how a value is applied to it.

use std::sync::Arc;

use quadsim_core::SplitMix64;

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

/// A variation drawn uniformly in `[lo, hi]`: the `KEY=LO..HI` of `quadsim sweep --vary`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariationRange {
    /// What is varied.
    pub variation: Variation,
    /// Lower end.
    pub lo: f64,
    /// Upper end (`>= lo`).
    pub hi: f64,
}

/// A `KEY=LO..HI` that cannot be used, with why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BadVariationRange {
    /// No `=`, or no `..`.
    #[error("{text:?}: expected KEY=LO..HI")]
    Shape {
        /// The text as given.
        text: String,
    },
    /// The key names no variation.
    #[error("{text:?}: {source}")]
    Key {
        /// The text as given.
        text: String,
        /// The unknown key.
        source: UnknownVariation,
    },
    /// LO or HI is not a finite number, or LO > HI.
    #[error("{text:?}: allowed: finite numbers LO <= HI")]
    Range {
        /// The text as given.
        text: String,
    },
}

impl std::str::FromStr for VariationRange {
    type Err = BadVariationRange;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let shape = || BadVariationRange::Shape { text: text.into() };
        let (key, range) = text.split_once('=').ok_or_else(shape)?;
        let variation = key.parse().map_err(|source| BadVariationRange::Key {
            text: text.into(),
            source,
        })?;
        let (lo, hi) = range.split_once("..").ok_or_else(shape)?;
        let bad_range = || BadVariationRange::Range { text: text.into() };
        let lo: f64 = lo.trim().parse().map_err(|_| bad_range())?;
        let hi: f64 = hi.trim().parse().map_err(|_| bad_range())?;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(bad_range());
        }
        Ok(Self { variation, lo, hi })
    }
}

/// The values drawn for sample `index` of a sweep seeded with `seed`, one per range in order:
/// from the sample's own generator ([`SplitMix64::stream`]), so a sample's values depend on the
/// seed and its index alone (not on threads, shards or fleets), and samples are independent.
pub fn sample_values(ranges: &[VariationRange], seed: u64, index: u64) -> Vec<f64> {
    let mut rng = SplitMix64::stream(seed, index);
    ranges.iter().map(|r| rng.uniform(r.lo, r.hi)).collect()
}

impl Scenario {
    /// Sample `index` of a sweep of this world: its drawn values ([`sample_values`]) and the
    /// world with them applied, or why the world refuses them.
    pub fn sample(
        &self,
        ranges: &[VariationRange],
        seed: u64,
        index: u64,
    ) -> (Vec<f64>, Result<Scenario, WorldError>) {
        let values = sample_values(ranges, seed, index);
        let mut s = Ok(self.clone());
        for (r, &x) in ranges.iter().zip(&values) {
            s = s.and_then(|s| s.varied(r.variation, x));
        }
        (values, s)
    }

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
        let p = &mut config.plant.initial_state.position_world;
        match variation {
            Variation::InitialPositionX => p.x = value,
            Variation::InitialPositionY => p.y = value,
            Variation::InitialPositionZ => p.z = value,
            Variation::WindX => config.plant.wind_world.x = value,
            Variation::WindY => config.plant.wind_world.y = value,
            Variation::WindZ => config.plant.wind_world.z = value,
            Variation::MassScale | Variation::InertiaScale => {
                if value <= 0.0 {
                    return Err(invalid("allowed: a multiplier > 0".into()));
                }
                let mut mass = *s.model().mass();
                if variation == Variation::MassScale {
                    mass.mass_kg *= value;
                } else {
                    mass.inertia_body *= value;
                }
                // The centre of mass is kept: the mixer stays what it was.
                let model = s
                    .model()
                    .with_mass(mass)
                    .map_err(|e| invalid(e.to_string()))?;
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
mod tests;
