//! `quadsim identify <vehicle> <log.csv>…`: two flights quadsim flew with a vehicle (the iris
//! with drag, motors instant) identify it; the vehicle file written reads back with the fitted
//! values and replays the flights better than the vehicle without drag; a hover is refused.

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

use std::path::Path;

use quadsim_experiments::replay::FlightLog;

/// The iris with drag and instant motors at `dir/iris_drag.urdf`; flies `trajectory` from
/// `initial` at 4 kHz (rapier's explicit force step is then fine enough for the drag) and writes
/// its 100 Hz log to `dir/<name>.csv`.
fn flight_log(dir: &Path, name: &str, initial: &str, trajectory: &str) -> String {
    let urdf = common::repo().join("tests/data/iris_drag_instant.urdf");
    std::fs::copy(urdf, dir.join("iris_drag.urdf")).unwrap();
    let world = format!(
        "name = \"{name}\"\n[vehicle]\nurdf = \"iris_drag.urdf\"\nactuators = \"limited\"\n[initial]\n{initial}\n\
         [run]\nduration_s = 6.0\nphysics_rate_hz = 4000.0\ncontrol_rate_hz = 100.0\n[trajectory]\n{trajectory}\n\
         [controller]\ntype = \"geometric\"\n"
    );
    let world_path = dir.join(format!("{name}.toml"));
    std::fs::write(&world_path, world).unwrap();
    let scenario = quadsim_world::Scenario::load(&world_path).unwrap();
    let csv = dir.join(format!("{name}.csv"));
    FlightLog::fly(&scenario, 40)
        .unwrap()
        .write_csv(&csv)
        .unwrap();
    csv.to_string_lossy().into_owned()
}

#[test]
fn logged_flights_identify_the_vehicle_that_flew_them() {
    let dir = std::env::temp_dir().join(format!("quadsim-cli-identify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let eight = flight_log(
        &dir,
        "eight",
        "position = [0.0, 0.0, 1.0]\nrpy = [0.0, 0.0, 0.8]",
        "type = \"lemniscate\"\ncentre = [0.0, 0.0, 1.5]\namplitude_m = 2.0\nperiod_s = 3.0",
    );
    let circle = flight_log(
        &dir,
        "circle",
        "position = [2.5, 0.5, 0.6]\nrpy = [0.1, -0.1, -1.0]",
        "type = \"circle\"\ncentre = [0.0, 0.0, 1.0]\nradius_m = 1.5\nperiod_s = 2.5",
    );
    let vehicle = dir.join("iris_drag.urdf").to_string_lossy().into_owned();
    let out = dir.join("identified.urdf");
    let out_arg = out.to_string_lossy().into_owned();
    let text = tool::quadsim_ok(&["identify", &vehicle, &eight, &circle, "--out", &out_arg]);
    assert!(
        text.contains("identified from 1200 sample intervals of 2 flight(s)"),
        "{text}"
    );
    assert!(text.contains("drag y (1/s)"), "{text}");
    let identified = quadsim_model::load_urdf(&out).unwrap().model;
    let original = quadsim_model::load_urdf(dir.join("iris_drag.urdf"))
        .unwrap()
        .model;
    let close = |what: &str, got: f64, truth: f64| {
        assert!(
            (got - truth).abs() < 0.02 * truth.abs(),
            "{what}: {got} for {truth}"
        );
    };
    assert_eq!(identified.mass_kg(), original.mass_kg());
    for i in 0..3 {
        let (a, b) = (identified.mass().inertia_body, original.mass().inertia_body);
        close("inertia", a[(i, i)], b[(i, i)]);
        close(
            "drag",
            identified.drag.linear_per_s[i],
            original.drag.linear_per_s[i],
        );
    }
    for (a, b) in identified.rotors().iter().zip(original.rotors()) {
        close(
            "k_f",
            a.motor.unwrap().thrust_constant,
            b.motor.unwrap().thrust_constant,
        );
        close(
            "torque per thrust",
            a.torque_per_thrust_m,
            b.torque_per_thrust_m,
        );
        assert_eq!((a.position_body, a.spin), (b.position_body, b.spin));
    }
    assert_eq!(identified.collision.len(), original.collision.len());
    // The identified vehicle replays the flight far better than the iris without its drag.
    let position_at_50 = |vehicle: &str| {
        let json = tool::quadsim_json(&["replay", vehicle, &circle, "--horizon", "50", "--json"]);
        json["report"]["horizons"][49]["position_m"]
            .as_f64()
            .unwrap()
    };
    let with_fit = position_at_50(&out_arg);
    let without_drag = position_at_50("models/iris.urdf");
    assert!(
        with_fit < 0.01 && with_fit * 10.0 < without_drag,
        "{with_fit} vs {without_drag}"
    );

    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_hover_cannot_identify_the_vehicle_and_is_refused() {
    let dir =
        std::env::temp_dir().join(format!("quadsim-cli-identify-hover-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hover = flight_log(
        &dir,
        "still",
        "position = [0.0, 0.0, 1.0]",
        "type = \"hover\"\nposition = [0.0, 0.0, 1.0]",
    );
    let vehicle = dir.join("iris_drag.urdf").to_string_lossy().into_owned();
    let (code, _, stderr) = tool::quadsim(&["identify", &vehicle, &hover]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("the flights cannot identify drag x: it never acts in them"),
        "{stderr}"
    );
    // One thrust constant asked for: the drag still cannot be told. A held value that is no
    // inertia is refused before any fit.
    let (code, _, stderr) = tool::quadsim(&["identify", &vehicle, &hover, "--one-thrust-constant"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("drag x: it never acts in them"), "{stderr}");
    let (code, _, stderr) = tool::quadsim(&["identify", &vehicle, &hover, "--hold", "izz=abc"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--hold izz=abc: \"abc\"; allowed: a number > 0 (kg·m²)"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
