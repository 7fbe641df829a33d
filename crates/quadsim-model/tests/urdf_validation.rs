//! Every way a vehicle file can be wrong gets an error naming the file, the element and the
//! allowed range. The bad files live in `tests/data/bad/urdf/`.

use std::path::PathBuf;

use quadsim_model::load_urdf;

/// The repository root.
fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn error_of(file: &str) -> String {
    let path = repo().join("tests/data/bad/urdf").join(file);
    match load_urdf(&path) {
        Ok(_) => panic!("{file} loaded but must not"),
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.contains(file),
                "{file}: the message must name the file: {message}"
            );
            message
        }
    }
}

fn check(file: &str, expected: &[&str]) {
    let message = error_of(file);
    println!("{message}");
    for part in expected {
        assert!(
            message.contains(part),
            "{file}: expected {part:?} in: {message}"
        );
    }
}

#[test]
fn malformed_xml_names_line_and_column() {
    check(
        "malformed_xml.urdf",
        &["malformed XML", "malformed_xml.urdf:21:3:"],
    );
}

#[test]
fn a_base_link_without_inertial_is_rejected() {
    check(
        "missing_inertial.urdf",
        &["<link name=\"base_link\"> has no <inertial>"],
    );
}

#[test]
fn mass_must_be_positive() {
    for file in ["zero_mass.urdf", "negative_mass.urdf"] {
        check(
            file,
            &[
                "<link name=\"base_link\"><inertial><mass>",
                "value=",
                "allowed: > 0 kg",
            ],
        );
    }
}

#[test]
fn non_finite_numbers_are_rejected() {
    check(
        "nan_mass.urdf",
        &["<mass>", "value=\"nan\"", "not a finite number"],
    );
    check(
        "infinite_rotor_position.urdf",
        &[
            "<rotor name=\"rotor1\">",
            "xyz=\"0 inf 0\"",
            "not a finite number",
        ],
    );
}

#[test]
fn inertia_must_be_positive_definite() {
    check(
        "inertia_not_positive_definite.urdf",
        &[
            "<link name=\"base_link\"> <inertia>",
            "not all positive",
            "allowed: all moments > 0",
        ],
    );
}

#[test]
fn inertia_must_satisfy_the_triangle_inequality() {
    check(
        "inertia_triangle_violated.urdf",
        &[
            "<link name=\"base_link\"> <inertia>",
            "triangle inequality",
            "each at most the sum",
        ],
    );
}

#[test]
fn a_vehicle_needs_rotors() {
    check("no_rotors.urdf", &["no rotors", "<quadsim>"]);
    check("empty_rotor_list.urdf", &["no rotors"]);
}

#[test]
fn rotors_must_make_independent_roll_pitch_and_yaw_torques() {
    check(
        "all_rotors_same_spin.urdf",
        &["<quadsim>", "yaw torque is not controllable", "rank 4"],
    );
    check(
        "collinear_rotors.urdf",
        &["<quadsim>", "roll torque is not controllable", "rank 4"],
    );
}

#[test]
fn rotor_attributes_are_checked() {
    check(
        "missing_spin.urdf",
        &["<rotor name=\"rotor1\">", "needs spin="],
    );
    check(
        "unknown_spin.urdf",
        &[
            "<rotor name=\"rotor1\">",
            "spin=\"clockwise\"",
            "\"ccw\" or \"cw\"",
        ],
    );
    check(
        "zero_max_thrust.urdf",
        &["max_thrust=\"0\"", "allowed: > 0 N"],
    );
    check(
        "negative_time_constant.urdf",
        &["time_constant=\"-0.02\"", "allowed: >= 0 s"],
    );
    check(
        "negative_drag.urdf",
        &["<drag>", "linear=", "allowed: three numbers >= 0"],
    );
}

#[test]
fn collision_shapes_must_have_positive_size() {
    check(
        "zero_collision_radius.urdf",
        &[
            "<link name=\"base_link\"><collision><geometry>",
            "radius",
            "allowed: > 0 m",
        ],
    );
}

#[test]
fn a_missing_file_names_the_file() {
    let e = load_urdf("tests/data/bad/urdf/does_not_exist.urdf")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("does_not_exist.urdf") && e.contains("cannot read"),
        "{e}"
    );
}

#[test]
fn the_built_in_paper_quadrotor_is_models_paper_quad_urdf() {
    let file = std::fs::read_to_string(repo().join("models/paper_quad.urdf")).unwrap();
    assert_eq!(quadsim_model::PAPER_QUAD_URDF, file);
    let mut built_in = quadsim_model::paper_quadrotor();
    let mut loaded = load_urdf(repo().join("models/paper_quad.urdf"))
        .unwrap()
        .model;
    built_in.source = None;
    loaded.source = None;
    assert_eq!(built_in, loaded);
}
