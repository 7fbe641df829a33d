//! A world file's `[[sensors]]` and `[estimator]` read straight into the parameter structs, and
//! the errors of every crate below located at the key and line of the world file.

use quadsim_sensors::{ImuParams, PositionSensorParams};
use quadsim_world::{Scenario, WorldError};

const HEAD: &str = r#"[vehicle]
urdf = "paper_quad.urdf"

[run]
duration_s = 1.0

[trajectory]
type = "hover"
position = [0.0, 0.0, 1.0]
"#;

fn parse_text(text: &str) -> Result<Scenario, WorldError> {
    // A folder per call: the tests run in parallel.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("quadsim-world-keys-{}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("paper_quad.urdf"), quadsim_model::PAPER_QUAD_URDF).unwrap();
    Scenario::parse(text, &dir.join("w.toml"))
}

fn parse(tail: &str) -> Result<Scenario, WorldError> {
    parse_text(&format!("{HEAD}{tail}"))
}

const GEOMETRIC: &str = "\n[controller]\ntype = \"geometric\"\n";

/// The error's text, which must name `key` and the line that starts with `at`.
fn refused(tail: &str, key: &str, at: &str) -> String {
    refused_text(&format!("{HEAD}{tail}"), key, at)
}

fn refused_text(text: &str, key: &str, at: &str) -> String {
    let line = 1 + text
        .lines()
        .position(|l| l.starts_with(at))
        .expect("the line is written");
    let e = parse_text(text).expect_err("refused").to_string();
    assert!(e.contains(&format!("w.toml:{line}")), "line {line}: {e}");
    assert!(e.contains(key), "{key}: {e}");
    e
}

#[test]
fn a_sensor_entry_is_its_parts_figures_under_the_keys_given() {
    let s = parse(&format!(
        "{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\ngyroscope = {{ noise_density = 1e-4 }}\n\n\
         [[sensors]]\ntype = \"position\"\nclass = \"rtk_gnss\"\nsigma_m = 0.1\n\n\
         [estimator]\ncovariance_rate_hz = 50.0\nseed = 7\n"
    ))
    .unwrap();
    let sensing = s.config().stack.sensing.as_ref().unwrap();
    let imu = sensing.sensors.imu;
    let adis = ImuParams::ADIS16448;
    assert_eq!(imu.gyroscope.noise_density, 1e-4);
    assert_eq!(imu.gyroscope.range, adis.gyroscope.range);
    assert_eq!(
        imu.gyroscope.bias_random_walk,
        adis.gyroscope.bias_random_walk
    );
    assert_eq!(imu.accelerometer, adis.accelerometer);
    let p = sensing.sensors.position.unwrap();
    let rtk = PositionSensorParams::RTK_GNSS;
    assert_eq!(p.sigma_horizontal_m, 0.1);
    // The vertical σ keeps the class's ratio to the horizontal one.
    assert!(
        (p.sigma_vertical_m - 0.1 * rtk.sigma_vertical_m / rtk.sigma_horizontal_m).abs() < 1e-12
    );
    assert_eq!(
        (p.rate_hz, p.latency_s, p.velocity),
        (rtk.rate_hz, rtk.latency_s, true)
    );
    assert_eq!(p.sigma_attitude_rad, None);
    assert_eq!(sensing.ekf.covariance_rate_hz, 50.0);
    assert_eq!(
        sensing.ekf.rates_cutoff_hz, 40.0,
        "a key left out keeps its default"
    );
    assert_eq!(sensing.sensors.seed, 7, "estimator.seed seeds the suite");
}

#[test]
fn unknown_keys_are_refused_at_their_line_even_inside_an_inline_table() {
    refused(
        &format!(
            "{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\ngyroscope = {{ noise_density = 1e-4, rnage = 3 }}\n"
        ),
        "unknown field `rnage`",
        "gyroscope",
    );
    refused(
        &format!(
            "{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\n\n[estimator]\ntype = \"ekf\"\ncovarience_rate_hz = 5\n"
        ),
        "unknown field `covarience_rate_hz`",
        "covarience",
    );
}

#[test]
fn every_crates_range_error_is_located_at_the_world_files_key() {
    // quadsim-sensors
    refused(
        &format!(
            "{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\n\n[[sensors]]\ntype = \"barometer\"\nrate_hz = -5\n"
        ),
        "sensors[1].rate_hz = -5: allowed: a finite number > 0 (Hz)",
        "rate_hz",
    );
    refused(
        &format!("{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\naccelerometer = {{ range = 0 }}\n"),
        "sensors[0].accelerometer.range = 0",
        "accelerometer",
    );
    refused(
        &format!(
            "{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\n\n[[sensors]]\ntype = \"position\"\nclass = \"gnss\"\nsigma_attitude_rad = 0.1\n"
        ),
        "sensors[1].sigma_attitude_rad",
        "sigma_attitude_rad",
    );
    // quadsim-estimation
    refused(
        &format!(
            "{GEOMETRIC}\n[[sensors]]\ntype = \"imu\"\n\n[estimator]\nextra_accel_noise = -1\n"
        ),
        "estimator.extra_accel_noise = -1",
        "extra_accel",
    );
    // quadsim-control: the funnel's per-axis parameters with their index, the gains by name.
    refused(
        "\n[controller]\ntype = \"funnel\"\nepsilon = [0.5, 1.5, 0.5]\n",
        "controller.epsilon[1] = 1.5: allowed: 0 < epsilon < 1",
        "epsilon",
    );
    refused(
        "\n[controller]\ntype = \"geometric\"\nvelocity = -2.0\n",
        "controller.velocity = -2",
        "velocity",
    );
    // quadsim-sim
    refused_text(
        &format!("{HEAD}{GEOMETRIC}").replace(
            "duration_s = 1.0",
            "duration_s = 1.0\nphysics_rate_hz = 0.0",
        ),
        "run.physics_rate_hz = 0: allowed:",
        "physics_rate_hz",
    );
}
