//! `quadsim run` of a swarm world: a row per vehicle, the contact named by both vehicles, one
//! log with every vehicle under its name that reads back with each one's outcome; a bad vehicle table refused naming the file, the
//! vehicle and the key.

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

#[test]
fn a_swarm_world_runs_with_a_row_and_a_log_per_vehicle() {
    let out = std::env::temp_dir().join(format!("quadsim-swarm-{}", std::process::id()));
    let out_arg = out.to_string_lossy().into_owned();
    let (code, stdout, stderr) = tool::quadsim(&[
        "run",
        "worlds/swarms/cross.toml",
        "--json",
        "--out",
        &out_arg,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    assert_eq!(v["on_contact"], "drop_out");
    let rows = v["vehicles"].as_array().unwrap();
    let names: Vec<_> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["east", "north", "bystander"]);
    assert_eq!(rows[0]["outcome_detail"]["type"], "vehicle_collision");
    assert_eq!(rows[0]["outcome_detail"]["other_vehicle"], "north");
    assert_eq!(rows[1]["outcome_detail"]["other_vehicle"], "east");
    assert_eq!(rows[2]["outcome_detail"]["type"], "completed");
    assert_eq!(v["contacts"][0]["other"]["name"], "north");
    let t = v["contacts"][0]["time_s"].as_f64().unwrap();
    assert!((3.0..4.0).contains(&t), "{t}");
    // One log: each vehicle under its own name, its own frames in the shared `/tf`, ending
    // where its run did.
    let log = out.join("run.mcap");
    let log_arg = log.to_string_lossy().into_owned();
    let (code, stdout, stderr) = tool::quadsim(&["inspect", &log_arg]);
    assert_eq!(code, 0, "{stderr}");
    for (name, outcome) in [
        ("east", "vehicle_collision"),
        ("north", "vehicle_collision"),
        ("bystander", "completed"),
    ] {
        assert!(
            stdout.contains(&format!("summary    {name}: outcome = {outcome}")),
            "{name}: {stdout}"
        );
    }
    let log = quadsim::mcap::McapLog::open(&log).unwrap();
    assert_eq!(log.vehicles(), ["east", "north", "bystander"]);
    let states = |name: &str| {
        log.decode_timed::<quadsim::mcap::StateMsg>(&format!("/{name}/vehicle/state"))
            .unwrap()
    };
    let (east, bystander) = (states("east"), states("bystander"));
    let end_s = |s: &[(u64, quadsim::mcap::StateMsg)]| s.last().unwrap().0 as f64 * 1e-9;
    assert!((end_s(&east) - t).abs() < 0.01, "east ends at its contact");
    assert!(end_s(&bystander) > t + 1.0, "the bystander flies on");
    let frames: std::collections::BTreeSet<String> = log
        .json("/tf")
        .unwrap()
        .iter()
        .flat_map(|(_, m)| m["transforms"].as_array().cloned().unwrap_or_default())
        .map(|t| t["child_frame_id"].as_str().unwrap().to_string())
        .collect();
    for frame in ["east/base_link", "north/base_link", "bystander/rotor_0"] {
        assert!(frames.contains(frame), "{frame}: {frames:?}");
    }
    // Each vehicle's pose in `/tf` is the one in its own state channel.
    let first_east = log
        .json("/tf")
        .unwrap()
        .into_iter()
        .find_map(|(_, m)| {
            m["transforms"]
                .as_array()?
                .iter()
                .find(|t| t["child_frame_id"] == "east/base_link")
                .map(|t| t["translation"]["x"].as_f64().unwrap_or(0.0))
        })
        .unwrap();
    assert!((first_east - f64::from(east[0].1.position_world.x)).abs() < 1e-5);
    assert!(!log.channels.contains_key("/vehicle/state"));
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(written["vehicles"], v["vehicles"]);
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_bad_vehicle_table_is_refused_naming_the_file_the_vehicle_and_the_key() {
    let dir = std::env::temp_dir().join(format!("quadsim-bad-swarm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(common::repo().join("worlds/swarms/cross.toml"))
        .unwrap()
        .replace(
            "../../models/",
            &format!("{}/models/", common::repo().display()),
        )
        .replace("name = \"bystander\"", "name = \"bystander\"\nspeed = 3.0");
    let world = dir.join("bad.toml");
    std::fs::write(&world, text).unwrap();
    let world_arg = world.to_string_lossy().into_owned();
    let (code, _, stderr) = tool::quadsim(&["run", &world_arg, "--no-log"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("bad.toml:"), "{stderr}");
    assert!(stderr.contains("vehicles[2].speed"), "{stderr}");
    assert!(
        stderr.contains("vehicle bystander: unknown key speed"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_certifies_the_formation_and_refuses_the_tight_one_with_its_pair_and_time() {
    let (code, stdout, stderr) =
        tool::quadsim(&["check", "worlds/swarms/formation.toml", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["certified"], true);
    assert_eq!(v["vehicles"].as_array().unwrap().len(), 4);
    let pairs = v["separation"]["report"]["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 6);
    assert!(
        pairs
            .iter()
            .all(|p| p["min_margin_m"].as_f64().unwrap() > 0.5)
    );

    let (code, stdout, stderr) = tool::quadsim(&["check", "worlds/swarms/formation_tight.toml"]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stderr.contains("not certified: vehicles q0 and q1 may touch at t = 0.00 s"),
        "{stderr}"
    );
    assert!(stdout.contains("sufficient, not necessary"), "{stdout}");
}

#[test]
fn bench_measures_swarms_beside_the_contact_free_fleet() {
    let (code, stdout, stderr) = tool::quadsim(&[
        "bench",
        "worlds/hover.toml",
        "--steps",
        "200",
        "--repeat",
        "1",
        "--swarm",
        "4,9",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let rows = v["swarm"].as_array().unwrap();
    let sizes: Vec<_> = rows
        .iter()
        .map(|r| r["vehicles"].as_u64().unwrap())
        .collect();
    assert_eq!(sizes, [4, 9]);
    for r in rows {
        for key in [
            "contacts_on_us_per_vehicle_step",
            "fleet_us_per_vehicle_step",
        ] {
            let us = r[key].as_f64().unwrap();
            assert!(us.is_finite() && us > 0.0, "{key}: {r}");
        }
        // A swarm step allocates what rapier's step does, nothing of quadsim's.
        assert!(r["allocations_per_step"].as_f64().unwrap() < 8.0, "{r}");
    }
    let (code, _, stderr) = tool::quadsim(&[
        "bench",
        "worlds/hover.toml",
        "--swarm",
        "0",
        "--steps",
        "10",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--swarm 0: allowed"), "{stderr}");
}

/// The swarm's figures: its paths from above and its separation, whose smallest clearance
/// (computed by the figure from the recorded positions) is the run's own (`SeparationWatch`'s).
#[test]
fn a_swarm_run_draws_its_paths_and_its_separation_beside_the_certified_margin() {
    let out = std::env::temp_dir().join(format!("quadsim-swarm-figures-{}", std::process::id()));
    let out_arg = out.to_string_lossy().into_owned();
    let (code, _, stderr) = tool::quadsim(&[
        "run",
        "worlds/swarms/formation.toml",
        "--quiet",
        "--out",
        &out_arg,
    ]);
    assert_eq!(code, 0, "{stderr}");
    for f in [
        "swarm_paths.svg",
        "swarm_paths.png",
        "swarm_separation.svg",
        "swarm_separation.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let flown = summary["smallest_separation"]["clearance_m"]
        .as_f64()
        .unwrap();
    let svg = std::fs::read_to_string(out.join("swarm_separation.svg")).unwrap();
    let title = "smallest clearance between any two vehicles: ";
    let drawn: f64 = svg
        .split(title)
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|v| v.parse().ok())
        .expect("the clearance in the figure's title");
    assert!((drawn - flown).abs() < 6e-4, "{drawn} vs {flown}");
    assert!(
        svg.contains("certified margin"),
        "the certificate holds for formation.toml"
    );
    // `quadsim plot` of the swarm's log draws them again, from the log's channels.
    let figures = out.join("from_log");
    let log_arg = out.join("run.mcap").to_string_lossy().into_owned();
    let figures_arg = figures.to_string_lossy().into_owned();
    let (code, _, stderr) = tool::quadsim(&["plot", &log_arg, "--out", &figures_arg]);
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(figures.join("swarm_separation.svg")).unwrap();
    let from_log: f64 = svg
        .split(title)
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|v| v.parse().ok())
        .expect("the clearance in the figure's title");
    assert!((from_log - flown).abs() < 2e-3, "{from_log} vs {flown}");
    // And one vehicle's paper figures; a vehicle the swarm does not have is refused by name.
    let (code, stdout, stderr) =
        tool::quadsim(&["plot", &log_arg, "--out", &figures_arg, "--vehicle", "q2"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("fig4_tracking_errors.svg"), "{stdout}");
    let (code, _, stderr) = tool::quadsim(&["plot", &log_arg, "--vehicle", "q9"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--vehicle q9: no such vehicle; allowed: q0, q1, q2, q3"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&out).ok();
}
