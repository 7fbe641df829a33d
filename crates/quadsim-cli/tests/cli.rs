//! The `quadsim` binary end to end (`run`, `check`, `bench`): its JSON, its exit codes.

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

/// Runs the binary; `run` without `--out` gets `--no-log`, so tests leave no `runs/` folders.
fn quadsim(args: &[&str]) -> (i32, String, String) {
    let mut args: Vec<&str> = args.to_vec();
    if args.first() == Some(&"run") && !args.contains(&"--out") {
        args.push("--no-log");
    }
    tool::quadsim(&args)
}

#[test]
fn run_hover_prints_a_json_summary_on_both_backends() {
    for backend in ["rapier", "model"] {
        let (code, stdout, stderr) =
            quadsim(&["run", "worlds/hover.toml", "--json", "--backend", backend]);
        assert_eq!(code, 0, "{stderr}");
        let v: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
        assert_eq!(v["outcome"], "completed");
        assert_eq!(v["backend"], backend);
        assert_eq!(v["sim_time_s"], 10.0);
        assert_eq!(v["steps"], 10_000);
        assert!(v["wall_time_s"].as_f64().unwrap() > 0.0);
        assert!(v["final_position_error_m"].as_f64().unwrap() < 0.01);
        let max = v["max_position_error_m"].as_f64().unwrap();
        assert!(
            (max - (0.5f64 * 0.5 + 0.3 * 0.3 + 0.4 * 0.4).sqrt()).abs() < 1e-6,
            "{max}"
        );
    }
}

#[test]
fn run_prints_a_human_summary() {
    let (code, stdout, stderr) = quadsim(&["run", "worlds/hover.toml"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("outcome    completed"), "{stdout}");
    assert!(stdout.contains("position error: final"), "{stdout}");
}

fn bad(file: &str, expected: &[&str]) {
    let path = format!("tests/data/bad/world/{file}");
    let (code, stdout, stderr) = quadsim(&["run", &path]);
    assert_eq!(
        code, 2,
        "{file}: exit code; stdout {stdout} stderr {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains(file),
        "{file}: the message must name the file: {stderr}"
    );
    for part in expected {
        assert!(
            stderr.contains(part),
            "{file}: expected {part:?} in {stderr}"
        );
    }
}

#[test]
fn bad_world_files_exit_with_code_2_and_say_what_is_wrong() {
    bad(
        "unknown_key.toml",
        &["unknown_key.toml:16:1:", "unknown field `duraton`"],
    );
    bad(
        "control_rate_does_not_divide.toml",
        &["run.control_rate_hz", "does not divide"],
    );
    bad(
        "unknown_trajectory_type.toml",
        &["hoover", "hover", "paper_reference", "circle"],
    );
    bad("negative_duration.toml", &["run.duration_s", "allowed"]);
    bad(
        "missing_vehicle_file.toml",
        &["vehicle.urdf", "no_such_vehicle.urdf", "cannot read"],
    );
    bad(
        "bad_vehicle_file.toml",
        &["vehicle.urdf", "zero_mass.urdf", "allowed: > 0 kg"],
    );
    bad("wrong_type.toml", &["physics_rate_hz", "invalid type"]);
    bad("unknown_backend.toml", &["bullet", "rapier", "model"]);
}

#[test]
fn a_missing_world_file_exits_with_code_2() {
    let (code, _, stderr) = quadsim(&["run", "worlds/no_such_world.toml"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no_such_world.toml"), "{stderr}");
}

#[test]
fn run_paper_case1_reports_table3_metrics_in_json_and_text() {
    let (code, stdout, stderr) = quadsim(&[
        "run",
        "worlds/paper_case1.toml",
        "--json",
        "--backend",
        "model",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let m = &v["metrics"];
    for key in [
        "convergence_time_s",
        "tracking_std_m",
        "tracking_std_no_transient_m",
    ] {
        let a = m[key].as_array().unwrap_or_else(|| panic!("{key}"));
        assert_eq!(a.len(), 3, "{key}");
        assert!(a.iter().all(|x| x.as_f64().unwrap().is_finite()), "{key}");
    }
    for key in ["q_phi", "q_theta", "q_psi", "q_thrust"] {
        assert!(m["control_effort"][key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert_eq!(m["funnel_violations"]["count"], 0);
    assert!(m["funnel_violations"]["first_time_s"].is_null());
    assert!(
        m["funnel_violations"]["axes"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    for channel in [
        "position_x",
        "position_y",
        "position_z",
        "attitude_phi",
        "attitude_theta",
        "attitude_psi",
    ] {
        assert!(
            m["estimation_rms"][channel].as_f64().unwrap() > 0.0,
            "{channel}"
        );
    }

    // The convergence times quadsim computes agree with the paper's Table 3 (1.701, 1.675,
    // 1.412 s) within the README's "Reproducing the paper" tolerance: 0.05 s on x and y, 0.2 s
    // on z.
    let convergence: Vec<f64> = m["convergence_time_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (i, (paper, tolerance)) in [(1.701, 0.05), (1.675, 0.05), (1.412, 0.2)]
        .into_iter()
        .enumerate()
    {
        assert!(
            (convergence[i] - paper).abs() <= tolerance,
            "axis {i}: {} s against the paper's {paper} s",
            convergence[i]
        );
    }

    check_text_table(convergence[0]);
}

/// `quadsim run`'s text table shows what was computed (the JSON's numbers: `convergence_x`, x's
/// convergence time), beside the paper's.
fn check_text_table(convergence_x: f64) {
    let (code, stdout, _) = quadsim(&["run", "worlds/paper_case1.toml", "--backend", "model"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("funnel     held"), "{stdout}");
    let row = stdout
        .lines()
        .find(|l| l.starts_with("convergence time (s)"))
        .unwrap_or_else(|| panic!("no convergence row: {stdout}"));
    // Table 3's layout (quadsim_metrics::table3::ROWS, the comparison's too): the paper's
    // three decimals.
    let computed = format!("{convergence_x:.3}");
    assert!(
        row.contains(&computed) && row.contains("1.701"),
        "{row} (computed {computed})"
    );
    assert!(
        stdout.contains("convergence time: the last time before 9 s"),
        "{stdout}"
    );
}

#[test]
fn run_reports_a_funnel_violation_with_time_and_axis() {
    let (code, stdout, stderr) = quadsim(&[
        "run",
        "worlds/paper_strict_funnel.toml",
        "--backend",
        "model",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("funnel     VIOLATED: |e_y| reached B_y first at t = 9.0"),
        "{stdout}"
    );
}

#[test]
fn a_start_outside_the_funnel_exits_with_code_2_naming_the_axis() {
    let world = std::fs::read_to_string(common::repo().join("worlds/paper_case1.toml"))
        .unwrap()
        .replace("phi0_m = [5.0, 6.0, 4.0]", "phi0_m = [0.5, 0.6, 0.4]")
        .replace(
            "phi_inf_m = [0.5, 0.5, 0.5]",
            "phi_inf_m = [0.05, 0.05, 0.05]",
        )
        .replace(
            "../models/",
            &format!("{}/models/", common::repo().display()),
        );
    let dir = std::env::temp_dir().join(format!("quadsim-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("printed_funnel.toml");
    std::fs::write(&path, world).unwrap();
    let (code, _, stderr) = quadsim(&["run", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("printed_funnel.toml")
            && stderr.contains("funnel x")
            && stderr.contains("|e(0)| = 2"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn failed_gain_conditions_are_warnings_not_refusals() {
    let world = std::fs::read_to_string(common::repo().join("worlds/paper_case1.toml"))
        .unwrap()
        .replace("k4 = [10.0, 10.0, 10.0]", "k4 = [0.9, 10.0, 10.0]")
        .replace("duration_s = 40.0", "duration_s = 1.0")
        .replace(
            "../models/",
            &format!("{}/models/", common::repo().display()),
        );
    let dir = std::env::temp_dir().join(format!("quadsim-gain-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("weak_k4.toml");
    std::fs::write(&path, world).unwrap();
    let (code, _, stderr) = quadsim(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("kappa_omega") && stderr.contains("not > 0"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn check_certifies_paper_obstacles_and_exits_0() {
    let (code, stdout, stderr) = quadsim(&["check", "worlds/paper_obstacles.toml"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("certified: the tube clears every obstacle"),
        "{stdout}"
    );
    assert!(stdout.contains("pillar_west"), "{stdout}");
}

#[test]
fn check_refuses_crash_and_exits_1_naming_the_wall() {
    let (code, stdout, stderr) = quadsim(&["check", "worlds/crash.toml"]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stdout.contains("NOT certified") && stdout.contains("`wall`"),
        "{stdout}"
    );
    assert!(
        stderr.contains("not certified") && stderr.contains("wall"),
        "{stderr}"
    );
    let (code, stdout, _) = quadsim(&["check", "worlds/crash.toml", "--json"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["certified"], false);
    assert_eq!(v["report"]["first_contact"]["obstacle"], "wall");
}

#[test]
fn run_warns_before_flying_an_uncertified_world_and_reports_the_collision() {
    let (code, stdout, stderr) = quadsim(&["run", "worlds/crash.toml", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("warning: NOT certified") && stderr.contains("wall"),
        "{stderr}"
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["outcome"], "collision");
    assert_eq!(v["outcome_detail"]["obstacle"], "wall");
    assert_eq!(v["certified"], false);
    assert_eq!(v["obstacles"], 2);
}

#[test]
fn bad_obstacle_worlds_exit_with_code_2() {
    bad(
        "unknown_obstacle_type.toml",
        &[":26:", "cone", "gate", "scatter"],
    );
    bad("duplicate_obstacle_name.toml", &["already used"]);
    bad("starts_inside_obstacle.toml", &["inside obstacle boulder"]);
}

#[test]
fn an_output_folder_that_cannot_be_made_is_refused_before_flying() {
    let (code, stdout, stderr) =
        quadsim(&["run", "worlds/hover.toml", "--out", "/proc/quadsim-no"]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(
        stderr.contains("--out") && stderr.contains("/proc/quadsim-no"),
        "{stderr}"
    );
    assert!(!stdout.contains("outcome"), "nothing was flown: {stdout}");
}

/// The MCAP log's costs in `ratios`, in each compression on each backend: each ratio from its
/// rows, and the compressed files smaller than the uncompressed one.
fn check_mcap_costs(ratios: &serde_json::Value, rows: &[serde_json::Value], world: &str) {
    let mcap = ratios["mcap"].as_array().expect("mcap costs");
    assert_eq!(mcap.len(), 6, "{ratios}");
    let cost = |backend: &str, compression: &str| {
        mcap.iter()
            .find(|m| m["backend"] == backend && m["compression"] == compression)
            .unwrap_or_else(|| panic!("no MCAP cost {backend} / {compression}: {ratios}"))
    };
    let unlogged = |backend: &str| {
        rows.iter()
            .find(|r| {
                r["world"] == world
                    && r["backend"] == backend
                    && r["what"] == "closed loop, no logging"
            })
            .unwrap()["us_per_step"]
            .as_f64()
            .unwrap()
    };
    for backend in ["rapier", "model"] {
        for compression in ["none", "lz4", "zstd"] {
            let what = format!("closed loop, MCAP (control rate, {compression})");
            let logged = rows
                .iter()
                .find(|r| {
                    r["world"] == world && r["backend"] == backend && r["what"] == what.as_str()
                })
                .unwrap()["us_per_step"]
                .as_f64()
                .unwrap();
            let over = cost(backend, compression)["over_closed_loop"]
                .as_f64()
                .unwrap();
            assert!(
                (over - logged / unlogged(backend)).abs() < 1e-12,
                "{ratios}"
            );
        }
        let bytes = |c: &str| {
            cost(backend, c)["file_bytes_per_flight_s"]
                .as_f64()
                .unwrap()
        };
        assert!(bytes("none") > 0.0, "{ratios}");
        assert!(
            bytes("zstd") < bytes("none") && bytes("lz4") < bytes("none"),
            "{ratios}"
        );
    }
}

/// The ratios `quadsim bench --json` reports for `world`: the closed loop over the bare step as
/// its rows say, and the allocations per step.
fn check_ratios(report: &serde_json::Value, rows: &[serde_json::Value], world: &str, stdout: &str) {
    let ratios = report["ratios"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["world"] == world)
        .unwrap_or_else(|| panic!("no ratios for {world}: {stdout}"));
    let row_us = |what: &str| {
        rows.iter()
            .find(|r| r["world"] == world && r["backend"] == "rapier" && r["what"] == what)
            .unwrap()["us_per_step"]
            .as_f64()
            .unwrap()
    };
    let over_bare = ratios["closed_loop_over_bare_step"].as_f64().unwrap();
    let expected_ratio = row_us("closed loop, no logging") / row_us("bare rapier step");
    assert!((over_bare - expected_ratio).abs() < 1e-12, "{ratios}");
    check_mcap_costs(ratios, rows, world);
    // rapier 0.36.1 allocates in every step; quadsim adds nothing to it, but once at the
    // end of a run (the outcome's and the contact's messages: the crash ends at 1.517 s).
    // Without a warm-up, rapier's own count moves by a few over a run's first steps
    // (`tests/no_allocation_per_step.rs` counts exactly, after one).
    assert!(
        ratios["rapier_allocations_per_step"].as_f64().unwrap() >= 1.0,
        "{ratios}"
    );
    let on_model = ratios["quadsim_allocations_per_step_model"]
        .as_f64()
        .unwrap();
    let on_rapier = ratios["quadsim_allocations_per_step_rapier"]
        .as_f64()
        .unwrap();
    if world == "paper_case1" {
        assert_eq!(on_model, 0.0, "{ratios}");
        assert!(on_rapier.abs() < 0.005, "{ratios}");
    } else {
        assert!(on_model < 0.02 && on_rapier.abs() < 0.02, "{ratios}");
    }
}

/// `quadsim bench <worlds> --steps <steps> --repeat <repeat> --json`, which must succeed: its
/// report, and its output as printed.
fn bench_json(worlds: &[&str], steps: u64, repeat: u64) -> (serde_json::Value, String) {
    let (steps, repeat) = (steps.to_string(), repeat.to_string());
    let mut args = vec!["bench"];
    args.extend_from_slice(worlds);
    args.extend(["--steps", &steps, "--repeat", &repeat, "--json"]);
    let (code, stdout, stderr) = quadsim(&args);
    assert_eq!(code, 0, "{stderr}");
    let report = serde_json::from_str(&stdout).expect("a JSON object");
    (report, stdout)
}

/// `quadsim bench --json`: one row per world, backend and measurement, every figure positive and
/// finite, and the replay of the closed loop's forces (which the command checks bit for bit
/// against the recorded path, failing otherwise) present for a free flight and for one that ends
/// in a collision; allocations per step counted, none of them quadsim's on the model backend, and
/// on rapier exactly rapier's own. No timing is asserted.
#[test]
fn bench_reports_every_measurement_as_json() {
    let (report, stdout) = bench_json(&["worlds/paper_case1.toml", "worlds/crash.toml"], 2000, 2);
    assert_eq!(report["repeat"], 2);
    let rows = report["rows"].as_array().expect("rows");
    let expected = [
        ("rapier", "bare rapier step, force left untouched"),
        ("rapier", "bare rapier step"),
        ("rapier", "rapier step + forces, replaying the closed loop"),
        ("rapier", "closed loop, no logging"),
        ("rapier", "closed loop, in-memory recording"),
        ("rapier", "closed loop, MCAP (control rate, none)"),
        ("rapier", "closed loop, MCAP (control rate, lz4)"),
        ("rapier", "closed loop, MCAP (control rate, zstd)"),
        ("model", "closed loop, no logging"),
        ("model", "closed loop, in-memory recording"),
        ("model", "closed loop, MCAP (control rate, none)"),
        ("model", "closed loop, MCAP (control rate, lz4)"),
        ("model", "closed loop, MCAP (control rate, zstd)"),
    ];
    for world in ["paper_case1", "crash"] {
        for (backend, what) in expected {
            let row = rows
                .iter()
                .find(|r| r["world"] == world && r["backend"] == backend && r["what"] == what)
                .unwrap_or_else(|| panic!("no row {world} / {backend} / {what}: {stdout}"));
            let us = row["us_per_step"].as_f64().unwrap();
            let rtf = row["real_time_factor"].as_f64().unwrap();
            assert!(
                us.is_finite() && us > 0.0 && rtf.is_finite() && rtf > 0.0,
                "{row}"
            );
            assert!((rtf * us - 1000.0).abs() < 1e-6, "1 kHz worlds: {row}");
            assert!(row["steps"].as_u64().unwrap() > 0, "{row}");
            assert!(row["allocations_per_step"].as_f64().is_some(), "{row}");
        }
        check_ratios(&report, rows, world, &stdout);
    }
    assert_eq!(rows.len(), 2 * expected.len());
    // The crash world's run ends at the wall, before 2000 steps: the replay covers what was flown.
    let replay = rows
        .iter()
        .find(|r| r["world"] == "crash" && r["what"].as_str().unwrap().contains("replaying"))
        .unwrap();
    assert!(replay["steps"].as_u64().unwrap() < 2000, "{replay}");
}

/// `quadsim bench` on a world in turbulence with sensors (`paper_sensors`): the replay of the
/// closed loop's forces retraces its path (the path replayed is flown without the gusts, which
/// the bare body cannot know), and the sensor world is timed on the true state too.
#[test]
fn bench_replays_a_world_in_turbulence_and_times_its_sensors() {
    let (report, stdout) = bench_json(&["worlds/paper_sensors.toml"], 500, 1);
    let rows = report["rows"].as_array().expect("rows");
    for (backend, what) in [
        ("rapier", "rapier step + forces, replaying the closed loop"),
        (
            "model",
            "closed loop on the true state (sensors and EKF off)",
        ),
    ] {
        let row = rows
            .iter()
            .find(|r| r["backend"] == backend && r["what"] == what)
            .unwrap_or_else(|| panic!("no row {backend} / {what}: {stdout}"));
        // The replay covers the steps whose forces were recorded (one fewer than were flown).
        assert!(row["steps"].as_u64().unwrap() >= 499, "{row}");
    }
}

#[test]
fn robustness_tabulates_each_controller_at_each_noise_level_and_draws_the_figure() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness");
    let _ = std::fs::remove_dir_all(&dir);
    let (code, stdout, stderr) = quadsim(&[
        "robustness",
        "worlds/hover_sensors.toml",
        "--vary",
        "sensor.position.sigma_m=0.001,0.05",
        "--controllers",
        "funnel_robust,geometric",
        "--seeds",
        "2",
        "--json",
        "--plots",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let out: serde_json::Value = serde_json::from_str(&stdout).expect("a JSON object");
    let cells = out["cells"].as_array().unwrap();
    // Two controllers × (the truth row + two levels).
    assert_eq!(cells.len(), 6, "{stdout}");
    let cell = |c: &str, v: Option<f64>| {
        cells
            .iter()
            .find(|x| x["controller"] == c && x["value"].as_f64() == v)
            .unwrap_or_else(|| panic!("no cell {c} {v:?}: {stdout}"))
    };
    for c in ["funnel_robust", "geometric"] {
        let quiet = cell(c, Some(0.001))["max_error_after_appointed_time_m"]
            .as_f64()
            .unwrap();
        let noisy = cell(c, Some(0.05))["max_error_after_appointed_time_m"]
            .as_f64()
            .unwrap();
        // 5 cm of position noise, filtered, still moves a hover more than 1 mm does.
        assert!(noisy > quiet, "{c}: {noisy} against {quiet}");
        assert_eq!(cell(c, Some(0.001))["seeds"], 2);
    }
    assert_eq!(cell("funnel_robust", Some(0.001))["funnel_held"], 2);
    assert!(cell("geometric", None)["value"].is_null());
    for f in ["robustness.svg", "robustness.png"] {
        assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
    }
    // A key it does not know, and a world without sensors: bad input.
    let (code, _, stderr) = quadsim(&[
        "robustness",
        "worlds/hover_sensors.toml",
        "--vary",
        "sensor.imu.sigma=1",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("allowed: sensor.position.sigma_m"),
        "{stderr}"
    );
    let (code, _, stderr) = quadsim(&[
        "robustness",
        "worlds/hover.toml",
        "--vary",
        "sensor.position.sigma_m=0.01",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("[[sensors]]"), "{stderr}");
}
