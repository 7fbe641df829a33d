//! `quadsim replay <vehicle> <log.csv>`: the multi-step errors of a logged flight replayed, the
//! same as the library's, as a table or JSON; what cannot be replayed refused by name.

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

use quadsim_experiments::replay::{FlightLog, ReplayOptions, replay_multistep};

/// A flight quadsim flew (the iris of `worlds/iris_hover.toml`, its motors' lag on) for
/// `seconds`, logged at 100 Hz into `<dir>/flight.csv`: the world and the file.
fn iris_flight(
    dir: &std::path::Path,
    seconds: f64,
) -> (quadsim_world::Scenario, std::path::PathBuf) {
    std::fs::create_dir_all(dir).unwrap();
    let world = common::repo().join("worlds/iris_hover.toml");
    let mut scenario = quadsim_world::Scenario::load(&world).unwrap();
    scenario.set_duration_s(seconds);
    let mut sim = scenario.builder().build().unwrap();
    let mut recording = quadsim_log::Recording::with_capacity(1 + (seconds * 1000.0) as usize);
    sim.run(&mut recording).unwrap();
    let log = FlightLog::from_recording(&recording, scenario.model(), 10).unwrap();
    let csv = dir.join("flight.csv");
    log.write_csv(&csv).unwrap();
    (scenario, csv)
}

#[test]
fn a_logged_flight_replays_to_the_librarys_errors_and_bad_input_is_refused() {
    let dir = std::env::temp_dir().join(format!("quadsim-cli-replay-{}", std::process::id()));
    let (scenario, csv) = iris_flight(&dir, 2.0);
    let csv_arg = csv.to_string_lossy().into_owned();
    let world_arg = "worlds/iris_hover.toml";

    let json = tool::quadsim_json(&["replay", world_arg, &csv_arg, "--horizon", "20", "--json"]);
    let read = FlightLog::read_csv(&csv).unwrap();
    let library = replay_multistep(scenario.model(), &read, 20, ReplayOptions::default()).unwrap();
    assert_eq!(json["report"]["windows"], library.windows as u64);
    let h20 = &json["report"]["horizons"][19];
    assert_eq!(h20["horizon"], 20);
    assert_eq!(
        h20["position_m"].as_f64(),
        Some(library.at(20).unwrap().position_m)
    );
    // With the motors' lag, the held speeds are not the flown ones: small errors, not none.
    let p = library.at(20).unwrap().position_m;
    assert!(p > 1e-9 && p < 0.05, "{p}");

    let text = tool::quadsim_ok(&["replay", world_arg, &csv_arg, "--horizon", "20"]);
    assert!(
        text.contains("181 windows of 20 samples (0.200 s)"),
        "{text}"
    );
    let rows: Vec<&str> = text
        .lines()
        .skip(2)
        .map(|l| l.split_whitespace().next().unwrap_or(""))
        .collect();
    assert_eq!(rows, ["1", "10", "20"], "{text}");

    // The speeds two samples later than logged: two samples fewer, so two windows fewer.
    let delayed = tool::quadsim_json(&[
        "replay",
        world_arg,
        &csv_arg,
        "--horizon",
        "20",
        "--speeds-delay",
        "2",
        "--json",
    ]);
    assert_eq!(delayed["report"]["windows"], 179);
    let (code, _, stderr) = tool::quadsim(&["replay", world_arg, &csv_arg, "--horizon", "500"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("201 samples cannot hold a window of 500 steps"),
        "{stderr}"
    );
    let (code, _, stderr) = tool::quadsim(&["replay", "models/paper_quad.urdf", &csv_arg]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("a rotor without a motor model"), "{stderr}");
    let (code, _, stderr) =
        tool::quadsim(&["replay", world_arg, &csv_arg, "--physics-rate", "1234"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--physics-rate 1234 Hz"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn replay_plots_draw_the_chosen_windows_and_refuse_one_outside_the_log() {
    let dir = std::env::temp_dir().join(format!("quadsim-cli-replay-plots-{}", std::process::id()));
    let (_, csv) = iris_flight(&dir, 1.0);
    let csv_arg = csv.to_string_lossy().into_owned();
    let plots = dir.join("plots");
    let plots_arg = plots.to_string_lossy().into_owned();
    let args = [
        "replay",
        "worlds/iris_hover.toml",
        &csv_arg,
        "--horizon",
        "20",
    ];
    let (code, _, stderr) =
        tool::quadsim(&[&args[..], &["--plots", &plots_arg, "--windows", "0.1,0.5"]].concat());
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(plots.join("replay_windows.svg")).unwrap();
    // Two windows of three panels, each titled with its start.
    assert_eq!(
        svg.matches("position, from t = 0.10 s").count(),
        1,
        "{svg:.300}"
    );
    assert_eq!(svg.matches("body rates, from t = 0.50 s").count(), 1);
    assert!(plots.join("replay_windows.png").is_file());
    // 101 samples, 20 after the start: the last start is 0.8 s.
    let (code, _, stderr) =
        tool::quadsim(&[&args[..], &["--plots", &plots_arg, "--windows", "0.9"]].concat());
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--windows 0.9: allowed: a start time in [0, 0.800] s"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
