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
    use nalgebra::Vector3;

    #[test]
    fn a_range_parses_and_bad_ones_say_why() {
        let r: VariationRange = "wind.x=-1..2.5".parse().unwrap();
        assert_eq!(
            r,
            VariationRange {
                variation: Variation::WindX,
                lo: -1.0,
                hi: 2.5
            }
        );
        for (text, says) in [
            ("wind.x", "expected KEY=LO..HI"),
            ("wind.x=1", "expected KEY=LO..HI"),
            ("wind.w=0..1", "unknown key `wind.w`"),
            ("wind.x=2..1", "LO <= HI"),
            ("wind.x=a..1", "LO <= HI"),
            ("wind.x=0..inf", "LO <= HI"),
        ] {
            let e = text.parse::<VariationRange>().unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    /// What is wrong with the draws of `draw(seed, index, keys)` as independent uniform samples
    /// on [0, 1), if anything: for seeds 0, 1 and 42 and 3 to 5 keys, over 4 096 samples, a value
    /// drawn in two samples, a mean off by more than 4.5 standard errors, or a correlation
    /// between two keys, or between one key in consecutive samples, above 4.5 / √n.
    fn independence_violation(draw: impl Fn(u64, u64, usize) -> Vec<f64>) -> Option<String> {
        let n = 4096usize;
        let limit = 4.5 / (n as f64).sqrt();
        let correlation = |a: &[f64], b: &[f64]| {
            let (ma, mb) = (mean(a), mean(b));
            let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
            let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
            let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
            cov / (va * vb).sqrt()
        };
        for seed in [0, 1, 42] {
            for keys in 3..=5 {
                let samples: Vec<Vec<f64>> = (0..n as u64).map(|i| draw(seed, i, keys)).collect();
                let mut seen = std::collections::HashMap::new();
                for (i, values) in samples.iter().enumerate() {
                    for v in values {
                        if let Some(j) = seen.insert(v.to_bits(), i)
                            && j != i
                        {
                            return Some(format!(
                                "seed {seed}, {keys} keys: samples {j} and {i} both drew {v}"
                            ));
                        }
                    }
                }
                let column = |k: usize| samples.iter().map(|s| s[k]).collect::<Vec<_>>();
                for k in 0..keys {
                    let c = column(k);
                    let m = mean(&c);
                    if (m - 0.5).abs() > 4.5 * (1.0 / 12.0 / n as f64).sqrt() {
                        return Some(format!("seed {seed}, {keys} keys: key {k} has mean {m}"));
                    }
                    let lag = correlation(&c[..n - 1], &c[1..]);
                    if lag.abs() > limit {
                        return Some(format!(
                            "seed {seed}, {keys} keys: key {k} correlates {lag} with itself one sample on"
                        ));
                    }
                    for l in k + 1..keys {
                        let r = correlation(&c, &column(l));
                        if r.abs() > limit {
                            return Some(format!(
                                "seed {seed}, {keys} keys: keys {k} and {l} correlate {r}"
                            ));
                        }
                    }
                }
            }
        }
        None
    }

    fn mean(x: &[f64]) -> f64 {
        x.iter().sum::<f64>() / x.len() as f64
    }

    fn unit_ranges(keys: usize) -> Vec<VariationRange> {
        Variation::ALL[..keys]
            .iter()
            .map(|&variation| VariationRange {
                variation,
                lo: 0.0,
                hi: 1.0,
            })
            .collect()
    }

    #[test]
    fn the_samples_of_a_sweep_are_independent() {
        let violation =
            independence_violation(|seed, i, keys| sample_values(&unit_ranges(keys), seed, i));
        assert_eq!(violation, None);
    }

    /// The check above can fail: the seeding quadsim used before (`seed ^ i·γ`, with γ
    /// SplitMix64's own increment) made sample 1's first draw sample 0's second.
    #[test]
    fn the_independence_check_catches_streams_that_are_shifted_copies() {
        let old = |seed: u64, i: u64, keys: usize| {
            let mut rng = SplitMix64::new(seed ^ i.wrapping_mul(0x9e37_79b9_7f4a_7c15));
            (0..keys).map(|_| rng.uniform(0.0, 1.0)).collect()
        };
        let violation = independence_violation(old).expect("the old seeding is caught");
        println!("the old seeding: {violation}");
        assert!(violation.contains("both drew"), "{violation}");
    }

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

    /// A funnel-controller world with a Table 1 disturbance, written beside the paper's URDF.
    fn funnel_world() -> Scenario {
        let dir = std::env::temp_dir().join(format!("quadsim-varied-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("paper_quad.urdf"), quadsim_model::PAPER_QUAD_URDF).unwrap();
        let world = r#"
            [vehicle]
            urdf = "paper_quad.urdf"
            [initial]
            position = [0.5, -0.3, 0.6]
            [run]
            duration_s = 5.0
            [trajectory]
            type = "hover"
            position = [0.0, 0.0, 1.0]
            [controller]
            type = "funnel"
            [[disturbances]]
            type = "paper_table1"
            scale = 2.0
        "#;
        Scenario::parse(world, &dir.join("w.toml")).unwrap()
    }

    #[test]
    fn every_variation_changes_what_it_names_and_nothing_else() {
        let base = funnel_world();
        let v = |variation, value| base.varied(variation, value).unwrap();
        let p = |s: &Scenario| s.config().initial_state.position_world;
        let w = |s: &Scenario| s.config().wind_world;
        let p0 = p(&base);
        assert_eq!(
            p(&v(Variation::InitialPositionX, 0.7)),
            Vector3::new(0.7, p0.y, p0.z)
        );
        assert_eq!(
            p(&v(Variation::InitialPositionY, 0.7)),
            Vector3::new(p0.x, 0.7, p0.z)
        );
        assert_eq!(
            p(&v(Variation::InitialPositionZ, 0.7)),
            Vector3::new(p0.x, p0.y, 0.7)
        );
        assert_eq!(w(&v(Variation::WindX, 3.0)), Vector3::new(3.0, 0.0, 0.0));
        assert_eq!(w(&v(Variation::WindY, 3.0)), Vector3::new(0.0, 3.0, 0.0));
        assert_eq!(w(&v(Variation::WindZ, 3.0)), Vector3::new(0.0, 0.0, 3.0));
        let m0 = base.model().mass;
        let heavy = v(Variation::MassScale, 1.5);
        assert_eq!(heavy.model().mass.mass_kg, m0.mass_kg * 1.5);
        assert_eq!(heavy.model().mass.inertia_body, m0.inertia_body);
        let stiff = v(Variation::InertiaScale, 1.5);
        assert_eq!(stiff.model().mass.mass_kg, m0.mass_kg);
        assert_eq!(stiff.model().mass.inertia_body, m0.inertia_body * 1.5);
        let mut gusty = v(Variation::DisturbanceScale, 3.0);
        assert!(matches!(
            &*gusty.disturbance_configs_mut(),
            [DisturbanceConfig::PaperTable1 { scale }] if *scale == 6.0
        ));
        let funnel = |s: &Scenario| match s.controller_config() {
            ControllerConfig::Funnel(f) => *f,
            other => panic!("{other:?}"),
        };
        let tau = v(Variation::ControllerTauPositionS, 0.05);
        assert_eq!(funnel(&tau).tau_position_s, 0.05);
        assert_eq!(
            funnel(&tau).appointed_time_s,
            funnel(&base).appointed_time_s
        );
        let late = v(Variation::ControllerAppointedTimeS, 3.0);
        assert_eq!(funnel(&late).appointed_time_s, [3.0; 3]);
        assert_eq!(funnel(&late).tau_position_s, funnel(&base).tau_position_s);
        assert_eq!(late.funnels().unwrap()[1].appointed_time_s(), 3.0);
    }

    #[test]
    fn a_variation_out_of_range_is_refused_naming_its_key() {
        let base = funnel_world();
        for (variation, value) in [
            (Variation::MassScale, 0.0),
            (Variation::InertiaScale, -1.0),
            (Variation::WindX, f64::NAN),
            (Variation::ControllerAppointedTimeS, -1.0),
        ] {
            match base.varied(variation, value) {
                Err(WorldError::Invalid { field, .. }) => {
                    assert!(
                        field.contains(variation.key()) || field.starts_with("controller."),
                        "{field}"
                    )
                }
                other => panic!("{variation} = {value}: {other:?}"),
            }
        }
        assert_eq!(Variation::MassScale.to_string(), "mass_scale");
    }
}
