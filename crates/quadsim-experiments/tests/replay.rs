//! Replay: a flight quadsim flew itself, its rotor speeds replayed open loop from its logged
//! states, comes back as it was flown (on its own backend, to rounding), and the multi-step
//! errors grow when the replaying vehicle is not the one that flew.

use std::path::{Path, PathBuf};

use quadsim_experiments::replay::{FlightLog, ReplayOptions, replay_multistep, replay_window};
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The iris (rotor-speed motors) with motors that follow their command at once, flying a circle
/// at 100 Hz from a start off it: its rotors' speeds are then constant over each control period,
/// as a replay holds them.
fn iris_world(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let urdf = std::fs::read_to_string(repo().join("models/iris.urdf"))
        .unwrap()
        .replace("time_constant_up=\"0.0125\"", "time_constant_up=\"0\"")
        .replace("time_constant_down=\"0.025\"", "time_constant_down=\"0\"");
    std::fs::write(dir.join("iris_instant.urdf"), urdf).unwrap();
    let world = r#"
name = "iris_replay"
[vehicle]
urdf = "iris_instant.urdf"
actuators = "limited"
[initial]
position = [1.6, 0.3, 0.8]
rpy = [0.0, 0.0, 0.4]
[run]
duration_s = 4.0
physics_rate_hz = 1000.0
control_rate_hz = 100.0
backend = "rapier"
[trajectory]
type = "circle"
centre = [0.0, 0.0, 1.0]
radius_m = 1.5
period_s = 4.0
[controller]
type = "geometric"
"#;
    let path = dir.join("iris_replay.toml");
    std::fs::write(&path, world).unwrap();
    path
}

fn flown(dir: &Path) -> (Scenario, FlightLog) {
    let scenario = Scenario::load(iris_world(dir)).unwrap();
    let log = FlightLog::fly(&scenario, 10).unwrap();
    (scenario, log)
}

#[test]
fn a_flight_replayed_on_its_own_backend_comes_back_as_flown() {
    let dir = std::env::temp_dir().join(format!("quadsim-replay-{}", std::process::id()));
    let (scenario, log) = flown(&dir);
    assert_eq!(log.states.len(), 401);
    assert!((log.sample_period_s - 0.01).abs() < 1e-12);
    // Through its CSV file and back: the same log.
    let csv = dir.join("flight.csv");
    log.write_csv(&csv).unwrap();
    let read = FlightLog::read_csv(&csv).unwrap();
    assert_eq!(read.states.len(), log.states.len());
    let max_diff = read
        .states
        .iter()
        .zip(&log.states)
        .map(|(a, b)| (a.position_world - b.position_world).norm())
        .fold(0.0, f64::max);
    assert!(max_diff < 1e-12, "{max_diff}");
    let model = scenario.model();
    let rapier = replay_multistep(model, &read, 50, ReplayOptions::default()).unwrap();
    assert_eq!(rapier.windows, 401 - 50);
    let end = rapier.at(50).unwrap();
    assert!(
        end.position_m < 1e-9 && end.orientation_rad < 1e-9 && end.rates_rad_s < 1e-9,
        "{end:?}"
    );
    window_of(model, &read);
    // The model backend (the paper's equations, RK4) from the same states: close, not equal.
    let options = ReplayOptions {
        backend: BackendKind::Model,
        ..ReplayOptions::default()
    };
    let model_backend = replay_multistep(model, &read, 50, options).unwrap();
    let other = model_backend.at(50).unwrap();
    assert!(other.position_m < 0.05, "{other:?}");
    // A vehicle 10 % heavier replays the same speeds into a worse prediction.
    let heavier = model
        .with_mass(quadsim_model::MassProperties {
            mass_kg: model.mass_kg() * 1.1,
            ..*model.mass()
        })
        .unwrap();
    let wrong = replay_multistep(&heavier, &read, 50, ReplayOptions::default()).unwrap();
    let wrong_end = wrong.at(50).unwrap();
    assert!(
        wrong_end.position_m > 100.0 * end.position_m.max(1e-6),
        "{wrong_end:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// One window, for figures: the logged and predicted states from sample 100, the start first in
/// both, as close as the protocol's errors above; a window running past the log refused.
fn window_of(model: &quadsim_model::VehicleModel, log: &FlightLog) {
    let (measured, predicted) =
        replay_window(model, log, 100, 50, ReplayOptions::default()).unwrap();
    assert_eq!((measured.len(), predicted.len()), (51, 51));
    assert_eq!(measured[0], log.states[100]);
    assert_eq!(predicted[0], log.states[100]);
    assert_eq!(measured[50], log.states[150]);
    let apart = measured
        .iter()
        .zip(&predicted)
        .map(|(m, p)| (m.position_world - p.position_world).norm())
        .fold(0.0, f64::max);
    assert!(apart < 1e-9, "{apart}");
    let e = replay_window(model, log, 351, 50, ReplayOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("t at most 3.500 s"), "{e}");
}

#[test]
fn a_bad_log_is_refused_with_its_line_and_column() {
    let dir = std::env::temp_dir().join(format!("quadsim-replay-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let header = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,w1,w2,w3,w4";
    let row = |t: f64, w1: &str| format!("{t},0,0,1,0,0,0,1,0,0,0,0,0,0,{w1},400,400,400");
    let cases = [
        (
            format!("{header}\n{}\n{}\n", row(0.0, "400"), row(0.01, "fast")),
            "line 3: column `w1`: \"fast\"; allowed: a finite number",
        ),
        (
            format!("{header}\n{}\n{}\n", row(0.0, "400"), row(0.01, "-1")),
            "line 3: column `w1`: -1; allowed: a rotor speed ≥ 0 rad/s",
        ),
        (
            format!(
                "{header}\n{}\n{}\n{}\n",
                row(0.0, "1"),
                row(0.01, "1"),
                row(0.03, "1")
            ),
            "line 3: t = 0.01 s after 0 s; allowed: uniform samples",
        ),
        ("t,x,y,z\n0,0,0,0\n".to_string(), "line 1: no column `vx`"),
    ];
    for (i, (text, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad{i}.csv"));
        std::fs::write(&path, text).unwrap();
        let e = FlightLog::read_csv(&path).unwrap_err().to_string();
        assert!(e.contains("bad") && e.contains(expected), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
