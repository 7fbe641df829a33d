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
    assert_eq!(m.rotors().len(), 4);
    assert_eq!(m.rotors()[0].spin, Spin::Ccw);
    assert_eq!(m.rotors()[1].spin, Spin::Cw);
    assert_eq!(m.rotors()[0].max_thrust_n, 12.0);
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
        assert_eq!(m.rotors().len(), 4, "{file}");
        assert_eq!(m.rotors()[0].spin, spin0, "{file}");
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

/// The paper's URDF with its `<rotors>` line replaced by `rotors`.
fn paper_with_rotors(rotors: &str) -> String {
    quadsim_model::PAPER_QUAD_URDF.replace(
        r#"<rotors torque_per_thrust="0.05" min_thrust="0" max_thrust="12" time_constant="0">"#,
        rotors,
    )
}

#[test]
fn rotor_speed_motors_load_in_the_rotors_convention() {
    let text = paper_with_rotors(
        r#"<rotors torque_per_thrust="0.05" motor_constant="1.2e-5" max_rot_velocity="1000" time_constant_up="0.03" time_constant_down="0.06">"#,
    );
    assert_ne!(
        text,
        quadsim_model::PAPER_QUAD_URDF,
        "the line was replaced"
    );
    let v = quadsim_model::parse_urdf(&text, std::path::Path::new("speed.urdf")).unwrap();
    for r in v.model.rotors() {
        let m = r.motor.expect("a speed model");
        assert_eq!(m.thrust_constant, 1.2e-5);
        assert_eq!((m.time_constant_up_s, m.time_constant_down_s), (0.03, 0.06));
        // The largest thrust is the largest speed's: k_f ω_max².
        assert!((r.max_thrust_n - 12.0).abs() < 1e-9, "{}", r.max_thrust_n);
        assert_eq!(r.min_thrust_n, 0.0);
    }
    // The paper's own file keeps the thrust-level model.
    let paper = quadsim_model::paper_quadrotor();
    assert!(paper.rotors().iter().all(|r| r.motor.is_none()));
    // Ideal actuators drop the speed model with the lag.
    assert!(
        v.model
            .with_ideal_actuators()
            .rotors()
            .iter()
            .all(|r| r.motor.is_none())
    );
}

#[test]
fn a_speed_model_without_its_constant_or_its_limit_is_refused_by_name() {
    for (rotors, says) in [
        (
            r#"<rotors torque_per_thrust="0.05" max_thrust="12" max_rot_velocity="1000">"#,
            "motor_constant",
        ),
        (
            r#"<rotors torque_per_thrust="0.05" motor_constant="1.2e-5">"#,
            "max_rot_velocity",
        ),
        (
            r#"<rotors torque_per_thrust="0.05" motor_constant="1.2e-5" max_rot_velocity="1000" time_constant_up="-1">"#,
            "time_constant_up",
        ),
        (
            r#"<rotors torque_per_thrust="0.05" motor_constant="0" max_rot_velocity="1000">"#,
            "motor_constant",
        ),
    ] {
        let text = paper_with_rotors(rotors);
        let e = quadsim_model::parse_urdf(&text, std::path::Path::new("bad.urdf"))
            .err()
            .unwrap_or_else(|| panic!("{rotors} loads"))
            .to_string();
        assert!(e.contains(says) && e.contains("bad.urdf"), "{rotors}: {e}");
    }
}
