//! Vehicles that ship inside the crate, for examples and tests that should need no file.

use std::path::Path;

use crate::{VehicleModel, parse_urdf};

/// The URDF of the paper's quadrotor (Zhang, Shao et al. 2022, Table 2): 2 kg, rotors in
/// [0, 12] N, the paper's drag. The same file as the repository's `models/paper_quad.urdf`.
pub const PAPER_QUAD_URDF: &str = include_str!("../vehicles/paper_quad.urdf");

/// The paper's quadrotor ([`PAPER_QUAD_URDF`]), loaded.
pub fn paper_quadrotor() -> VehicleModel {
    parse_urdf(PAPER_QUAD_URDF, Path::new("paper_quad.urdf"))
        .expect("the built-in paper quadrotor is a valid URDF")
        .model
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_paper_quadrotor_weighs_two_kilograms_and_has_four_rotors() {
        let m = super::paper_quadrotor();
        assert_eq!(m.mass_kg(), 2.0);
        assert_eq!(m.rotors().len(), 4);
    }
}
