//! [`GroundEffect`]: the extra thrust a rotor makes close to the ground.

/// How a rotor's thrust grows near the ground, as a function of its hub's height `h` above it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroundEffect {
    /// Cheeseman and Bennett (1955), from the method of images for a rotor of radius `R` in
    /// hover: `T_IGE / T_OGE = 1 / (1 − (R / 4h)²)`, used down to `h = R/2` (ratio 4/3) and held
    /// there below it. quadsim's URDF extension: `<ground_effect rotor_radius="…"/>`.
    CheesemanBennett {
        /// Rotor radius, m.
        rotor_radius_m: f64,
    },
    /// gym-pybullet-drones' empirical form (`BaseAviary._groundEffect`): `T_IGE / T_OGE =
    /// 1 + C (R / 4h)²` with `h` held at least at `h_clip = ¼ R √(15 C / 4)` (its clip for four
    /// rotors with `MAX_THRUST = 4 kf MAX_RPM²`). Read from its `gnd_eff_coeff` and `prop_radius`.
    Empirical {
        /// `C`, `gnd_eff_coeff`.
        coefficient: f64,
        /// Rotor radius `R`, `prop_radius`, m.
        rotor_radius_m: f64,
    },
}

impl GroundEffect {
    /// The lowest height the formula is used at, m (below it the ratio is held).
    pub fn min_height_m(&self) -> f64 {
        match *self {
            Self::CheesemanBennett { rotor_radius_m } => 0.5 * rotor_radius_m,
            Self::Empirical {
                coefficient,
                rotor_radius_m,
            } => 0.25 * rotor_radius_m * (15.0 * coefficient / 4.0).sqrt(),
        }
    }

    /// Thrust in ground effect over thrust out of it, for a hub `height_m` above the ground
    /// (≥ 1; 1 far from the ground and for a non-finite height).
    pub fn thrust_ratio(&self, height_m: f64) -> f64 {
        if !height_m.is_finite() {
            return 1.0;
        }
        let h = height_m.max(self.min_height_m());
        match *self {
            Self::CheesemanBennett { rotor_radius_m } => {
                1.0 / (1.0 - (rotor_radius_m / (4.0 * h)).powi(2))
            }
            Self::Empirical {
                coefficient,
                rotor_radius_m,
            } => 1.0 + coefficient * (rotor_radius_m / (4.0 * h)).powi(2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cheeseman_bennett_matches_its_formula_and_fades_with_height() {
        let g = GroundEffect::CheesemanBennett {
            rotor_radius_m: 0.1,
        };
        for (h, want) in [
            (0.05, 4.0 / 3.0),
            (0.1, 1.0 / (1.0 - 1.0 / 16.0)),
            (0.4, 1.0 / (1.0 - 1.0 / 256.0)),
        ] {
            assert!((g.thrust_ratio(h) - want).abs() < 1e-12, "{h}");
        }
        // Held below R/2, 1 far away.
        assert_eq!(g.thrust_ratio(0.01), g.thrust_ratio(0.05));
        assert!((g.thrust_ratio(100.0) - 1.0).abs() < 1e-6);
        assert_eq!(g.thrust_ratio(f64::NAN), 1.0);
    }

    #[test]
    fn the_empirical_form_has_gym_pybullet_drones_numbers() {
        // cf2x.urdf: gnd_eff_coeff 11.36859, prop_radius 2.31348e-2.
        let g = GroundEffect::Empirical {
            coefficient: 11.36859,
            rotor_radius_m: 2.31348e-2,
        };
        let clip = 0.25 * 2.31348e-2 * (15.0_f64 * 11.36859 / 4.0).sqrt();
        assert!((g.min_height_m() - clip).abs() < 1e-15);
        let h = 0.1;
        assert!(
            (g.thrust_ratio(h) - (1.0 + 11.36859 * (2.31348e-2 / 0.4_f64).powi(2))).abs() < 1e-12
        );
        assert_eq!(g.thrust_ratio(0.0), g.thrust_ratio(clip));
    }
}
