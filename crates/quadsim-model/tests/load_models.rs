//! The models shipped in `models/` load, with the numbers their files state.

use std::path::PathBuf;

use quadsim_model::{Spin, load_urdf};

fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

#[test]
fn paper_quad_has_table1_parameters() {
    let loaded = load_urdf(models_dir().join("paper_quad.urdf")).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let m = loaded.model;
    assert_eq!(m.mass_kg(), 2.0);
    assert_eq!(m.inertia_body()[(0, 0)], 0.16);
    assert_eq!(m.inertia_body()[(2, 2)], 0.32);
    assert_eq!(m.rotors.len(), 4);
    assert_eq!(m.rotors[0].spin, Spin::Ccw);
    assert_eq!(m.rotors[1].spin, Spin::Cw);
    assert_eq!(m.rotors[0].max_thrust_n, 12.0);
    assert_eq!(m.drag.linear_per_s.x, 0.01);
    assert_eq!(m.drag.angular_per_s.z, 0.012);
    assert!((m.max_thrust_n() / (2.0 * 9.81) - 2.446).abs() < 1e-3);
}

#[test]
fn gym_pybullet_drones_models_load_unchanged() {
    for (file, mass, spin0) in [
        ("cf2x.urdf", 0.027, Spin::Ccw),
        ("cf2p.urdf", 0.027, Spin::Ccw),
        ("racer.urdf", 0.830, Spin::Cw),
    ] {
        let loaded = load_urdf(models_dir().join("gym-pybullet-drones").join(file)).unwrap();
        let m = &loaded.model;
        assert_eq!(m.mass_kg(), mass, "{file}");
        assert_eq!(m.rotors.len(), 4, "{file}");
        assert_eq!(m.rotors[0].spin, spin0, "{file}");
        assert!(m.max_thrust_n() > 2.0 * mass * 9.81, "{file}");
        assert!(m.drag.linear_per_s.x > 0.0, "{file}");
        // The visual mesh cf2.dae is not shipped: a warning, not an error.
        assert!(
            loaded
                .warnings
                .iter()
                .any(|w| w.message.contains("cf2.dae")),
            "{file}: {:?}",
            loaded.warnings
        );
        assert_eq!(m.collision.len(), 1, "{file}");
    }
}
