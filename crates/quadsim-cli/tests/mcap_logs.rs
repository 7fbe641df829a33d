//! MCAP logs: a run read back has every channel with the counts its rates give, monotonic
//! times, protobuf messages that decode into quadsim's message types and, with the schemas the
//! file carries, into their declared types (Foxglove's exactly for the standard channels); REP 105
//! frames; the metadata reproduces the world file; runs ended by NaN, collision and Ctrl-C leave
//! a readable log whose last `foxglove.Log` is the outcome; CSV export and the figures; logs cut
//! short and logs of the 0.1.0 JSON format.
//!
//! Longer than the ~450 lines a source file should be, on purpose: every file under `tests/` is
//! a binary of its own that links all of quadsim and rapier, so one concern, the logs, stays one
//! binary.

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

use tool::quadsim;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use nalgebra::Vector3;
use quadsim::control::FnController;
use quadsim::core::{Command as Cmd, ControlInput};
use quadsim::mcap::views::{LogView, SceneUpdateView, TransformsView};
use quadsim::mcap::{
    ControlMsg, DisturbanceMsg, McapLog, McapOptions, McapSink, ReferenceMsg, RunInfo, StateMsg,
    TelemetryMsg, TrackingErrorMsg, channels,
};
use quadsim::sim::{BackendKind, Simulation};

/// A fresh folder under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Flies `world` with the CLI into `dir`, returning its log.
fn run_to(world: &str, dir: &Path, extra: &[&str]) -> McapLog {
    let mut args = vec!["run", world, "--out", dir.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let (code, stdout, stderr) = quadsim(&args);
    assert_eq!(code, 0, "{world}: {stdout}\n{stderr}");
    McapLog::open(dir.join("run.mcap")).unwrap()
}

fn last_log(log: &McapLog) -> LogView {
    let logs: Vec<LogView> = log.decode(channels::LOG.topic).unwrap();
    logs.last().expect("at least the outcome").clone()
}

/// The channels of a `forest.toml` log, their message counts and encodings, and monotonic times
/// per channel; the scene's message count.
fn forest_counts_and_times(log: &McapLog) -> u64 {
    // forest.toml: 25 s, physics 1 kHz, control 500 Hz (the data rate), scene and telemetry
    // 30 Hz, a range finder, 61 obstacles.
    let data = 25_000 / 2 + 1;
    // 30 Hz rounded to whole physics steps, as every rate: every 33 steps (30.3 Hz).
    let scene = 25_000 / 33 + 1;
    let expected: &[(&str, u64)] = &[
        ("/tf", data),
        ("/vehicle/state", data),
        ("/reference", data),
        ("/tracking_error", data),
        ("/control", data),
        ("/disturbance", data),
        ("/ranges", data),
        ("/ranges/points", data),
        ("/reference/pose", scene),       // 30 Hz, like the scene
        ("/controller/telemetry", scene), // 30 Hz, like the scene
        ("/scene/vehicle", scene),
        ("/scene/world", 1),
        ("/log", 2), // the gain-condition warning and the outcome
    ];
    for (topic, count) in expected {
        let c = log
            .channels
            .get(*topic)
            .unwrap_or_else(|| panic!("{topic} missing"));
        assert_eq!(c.message_count, *count, "{topic}");
        assert_eq!(c.message_encoding, "protobuf");
        assert_eq!(c.schema_encoding, "protobuf");
    }
    assert_eq!(log.channels.len(), expected.len());
    // Monotonic log times, per channel.
    for topic in log.channels.keys() {
        let times: Vec<u64> = log.raw(topic).unwrap().iter().map(|(t, _)| *t).collect();
        assert!(times.windows(2).all(|w| w[0] <= w[1]), "{topic}");
        assert_eq!(times.len() as u64, log.channels[topic].message_count);
    }
    scene
}

#[test]
fn a_run_reads_back_with_every_channel_its_counts_monotonic_times_and_the_world_file() {
    let dir = scratch("round_trip");
    let log = run_to("worlds/forest.toml", &dir, &["--no-plots"]);
    let scene = forest_counts_and_times(&log);
    // Every message decodes into quadsim's own types.
    let states: Vec<StateMsg> = log.decode("/vehicle/state").unwrap();
    let _: Vec<ReferenceMsg> = log.decode("/reference").unwrap();
    let errors: Vec<TrackingErrorMsg> = log.decode("/tracking_error").unwrap();
    let _: Vec<ControlMsg> = log.decode("/control").unwrap();
    let _: Vec<DisturbanceMsg> = log.decode("/disturbance").unwrap();
    let telemetry: Vec<TelemetryMsg> = log.decode("/controller/telemetry").unwrap();
    assert!(
        telemetry[0]
            .values
            .iter()
            .any(|v| v.name == "funnel_bound_x_m" && v.value > 0.0),
        "{:?}",
        telemetry[0]
    );
    let tf: Vec<(u64, TransformsView)> = log.decode_timed("/tf").unwrap();
    let world: Vec<SceneUpdateView> = log.decode("/scene/world").unwrap();
    assert_eq!(
        world[0].entities.len(),
        61 + 1,
        "61 obstacles and the reference path"
    );
    assert!((states[0].position_world.z - 1.5).abs() < 1e-6);
    // The vehicle's pose (double precision) is the state's, at the record's time.
    let (t_end, last_tf) = tf.last().unwrap();
    assert_eq!(*t_end, 25_000_000_000);
    let body = &last_tf.transforms[0];
    assert_eq!(
        (body.parent_frame_id.as_str(), body.child_frame_id.as_str()),
        ("world", "base_link")
    );
    assert!((body.timestamp.as_secs_f64() - 25.0).abs() < 1e-9);
    let last_state = states.last().unwrap();
    assert!((body.translation.x as f32 - last_state.position_world.x).abs() < 1e-6);
    // The rotor frames hang under base_link, at the hubs (first message, then at 30 Hz).
    let rotors: Vec<_> = tf[0].1.transforms[1..].iter().collect();
    assert_eq!(rotors.len(), 4);
    for (i, r) in rotors.iter().enumerate() {
        assert_eq!(r.parent_frame_id, "base_link");
        assert_eq!(r.child_frame_id, format!("rotor_{i}"));
        let arm = (r.translation.x.powi(2) + r.translation.y.powi(2)).sqrt();
        assert!(arm > 0.05 && arm < 1.0, "{arm}");
    }
    let with_rotors = tf.iter().filter(|(_, m)| m.transforms.len() > 1).count() as u64;
    assert_eq!(
        with_rotors, scene,
        "at every scene tick (the first at t = 0)"
    );
    assert!(
        errors.iter().all(|e| e.bound_m.is_some()),
        "the funnel is logged"
    );
    // The metadata reproduces the world file, and says seed, backend and version.
    let meta = &log.metadata["quadsim"];
    let text = std::fs::read_to_string(common::repo().join("worlds/forest.toml")).unwrap();
    assert_eq!(meta["world_file"], text);
    assert_eq!(meta["seed"], "tree=7");
    assert_eq!(meta["backend"], "rapier");
    assert_eq!(meta["quadsim_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(log.outcome(), Some("completed"));
    assert_eq!(last_log(&log).message, "outcome: completed");
}

/// The message type a channel's schema record declares, from the file's own descriptors.
fn declared(log: &McapLog, topic: &str) -> prost_reflect::MessageDescriptor {
    let c = &log.channels[topic];
    let pool = prost_reflect::DescriptorPool::decode(&*c.schema).unwrap();
    pool.get_message_by_name(&c.schema_name)
        .unwrap_or_else(|| panic!("{topic}: {} not in its schema", c.schema_name))
}

/// Decodes `data` as `d`, refusing anything the type does not declare.
fn decode_strictly(d: &prost_reflect::MessageDescriptor, data: &[u8]) -> Result<(), String> {
    use prost_reflect::ReflectMessage;
    let m = prost_reflect::DynamicMessage::decode(d.clone(), data).map_err(|e| e.to_string())?;
    fn unknown(m: &prost_reflect::DynamicMessage) -> usize {
        m.unknown_fields().count()
            + m.fields()
                .map(|(_, v)| match v {
                    prost_reflect::Value::Message(n) => unknown(n),
                    prost_reflect::Value::List(items) => items
                        .iter()
                        .map(|i| i.as_message().map_or(0, unknown))
                        .sum(),
                    _ => 0,
                })
                .sum::<usize>()
    }
    match unknown(&m) {
        0 => {
            let _ = m.descriptor();
            Ok(())
        }
        n => Err(format!("{n} fields the type does not declare")),
    }
}

#[test]
fn every_message_decodes_into_its_declared_schema_and_the_standard_ones_are_foxgloves() {
    use foxglove::Encode;
    let dir = scratch("schemas");
    let log = run_to(
        "worlds/gates.toml",
        &dir,
        &["--no-plots", "--data-rate", "50"],
    );
    let official = |name: &str| match name {
        "foxglove.FrameTransforms" => foxglove::messages::FrameTransforms::get_schema(),
        "foxglove.SceneUpdate" => foxglove::messages::SceneUpdate::get_schema(),
        "foxglove.Log" => foxglove::messages::Log::get_schema(),
        "foxglove.PoseInFrame" => foxglove::messages::PoseInFrame::get_schema(),
        "foxglove.PointCloud" => foxglove::messages::PointCloud::get_schema(),
        _ => None,
    };
    for (topic, c) in &log.channels {
        let d = declared(&log, topic);
        let standard = ["/tf", "/log", "/reference/pose", "/ranges/points"];
        if standard.contains(&topic.as_str()) || topic.starts_with("/scene/") {
            assert!(c.schema_name.starts_with("foxglove."), "{topic}");
            let schema = official(&c.schema_name).expect("a standard schema");
            assert_eq!(
                *schema.data, *c.schema,
                "{topic}: Foxglove's own descriptors"
            );
        } else {
            assert!(c.schema_name.starts_with("quadsim."), "{topic}");
        }
        let messages = log.raw(topic).unwrap();
        assert!(!messages.is_empty(), "{topic}");
        for (i, (_, data)) in messages.iter().enumerate() {
            if let Err(e) = decode_strictly(&d, data) {
                panic!(
                    "{topic} message {i} does not decode as {}: {e}",
                    c.schema_name
                );
            }
        }
    }
    // The check does reject a message of another type: a state is no control, a log line no
    // frame transform.
    let state = &log.raw("/vehicle/state").unwrap()[0].1;
    assert!(decode_strictly(&declared(&log, "/control"), state).is_err());
    let line = &log.raw("/log").unwrap()[0].1;
    assert!(decode_strictly(&declared(&log, "/tf"), line).is_err());
}

#[test]
fn a_collision_leaves_a_finished_log_ending_with_the_outcome() {
    let dir = scratch("collision");
    let log = run_to("worlds/crash.toml", &dir, &["--no-plots"]);
    let last = last_log(&log);
    assert!(
        last.message.starts_with("outcome: collision"),
        "{}",
        last.message
    );
    assert!(last.message.contains("wall"));
    assert_eq!(last.level, 4);
    assert_eq!(last.name, "quadsim.outcome");
    assert!(log.outcome().unwrap().starts_with("collision"));
    let contact = common::crash_contact();
    assert!(
        contact.matches(log.duration_s()),
        "{}, {contact:?}",
        log.duration_s()
    );
}

#[test]
fn a_non_finite_command_leaves_a_finished_log_ending_with_the_outcome() {
    let dir = scratch("nan");
    let path = dir.join("run.mcap");
    let model = common::paper_quad();
    let mut sim = Simulation::builder(model.clone())
        .initial_state(quadsim::core::VehicleState::at_rest(Vector3::new(
            0.0, 0.0, 1.0,
        )))
        .duration_s(3.0)
        .controller(FnController::new("nan_at_1s", |i: &ControlInput<'_>| {
            Cmd::ThrustTorque {
                thrust_n: if i.measurement.time_s < 1.0 {
                    2.0 * 9.81
                } else {
                    f64::NAN
                },
                torque_body: Vector3::zeros(),
            }
        }))
        .build()
        .unwrap();
    let config = sim.config().clone();
    assert_eq!(config.plant.backend, BackendKind::Rapier);
    let info = RunInfo {
        world_name: "nan".into(),
        physics_rate_hz: config.physics_rate_hz,
        control_rate_hz: config.stack.control_rate_hz,
        duration_s: config.duration_s,
        ..RunInfo::default()
    };
    let mut sink = McapSink::create(&path, &info, McapOptions::default()).unwrap();
    let summary = sim.run(&mut sink).unwrap();
    assert_eq!(summary.outcome.kind(), "non_finite");
    drop(sink);
    let log = McapLog::open(&path).unwrap();
    let last = last_log(&log);
    assert!(
        last.message.starts_with("outcome: non_finite"),
        "{}",
        last.message
    );
    let states: Vec<StateMsg> = log.decode("/vehicle/state").unwrap();
    // Everything up to the NaN is there, and nothing non-finite.
    assert_eq!(states.len(), 1000);
    assert!(states.iter().all(|s| s.position_world.z.is_finite()));
}

/// `quadsim run tests/data/long_hover.toml --out dir --quiet --no-plots` and `extra`, started.
fn spawn_long_hover(dir: &Path, extra: &[&str]) -> std::process::Child {
    let world = common::repo().join("tests/data/long_hover.toml");
    let mut args = vec![
        "run",
        world.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
        "--no-plots",
    ];
    args.extend_from_slice(extra);
    Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(args)
        .current_dir(common::repo())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Sends SIGINT (Ctrl-C) to `child` and waits: its exit code and standard error.
fn interrupt(child: std::process::Child) -> (Option<i32>, String) {
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn ctrl_c_leaves_a_finished_log_ending_with_the_outcome() {
    let dir = scratch("sigint");
    let child = spawn_long_hover(&dir, &[]);
    // Wait until the run is under way (the log exists and has grown), then interrupt it.
    let started = Instant::now();
    let log_path = dir.join("run.mcap");
    while std::fs::metadata(&log_path).map_or(0, |m| m.len()) < 4096 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the run did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let (code, stderr) = interrupt(child);
    assert_eq!(code, Some(130), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    let log = McapLog::open(&log_path).unwrap();
    let last = last_log(&log);
    assert!(
        last.message.starts_with("outcome: interrupted"),
        "{}",
        last.message
    );
    assert!(log.duration_s() > 0.0 && log.duration_s() < 600.0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"], "interrupted");
}

/// A disk that fills up mid-run, made with a file-size limit (`ulimit -f`, SIGXFSZ ignored so
/// that writes fail with an error instead of killing the process, as ENOSPC does): the run stops
/// with an error naming the log, exit 1, no panic; the log keeps every complete chunk and reads
/// back (inspect, decode, CSV) as an unfinished log.
#[test]
fn a_full_disk_mid_run_names_the_file_and_leaves_what_was_written_readable() {
    let dir = scratch("full_disk");
    let log_path = dir.join("run.mcap");
    let limit_blocks = 4096; // 2 MiB (dash counts 512-byte blocks), Case 1 writes ~28 MB
    let script = format!(
        "trap '' XFSZ; ulimit -f {limit_blocks}; exec \"$0\" run worlds/paper_case1.toml --out \"$1\" --quiet --no-plots"
    );
    let out = Command::new("sh")
        .args([
            "-c",
            &script,
            env!("CARGO_BIN_EXE_quadsim"),
            dir.to_str().unwrap(),
        ])
        .current_dir(common::repo())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains(log_path.to_str().unwrap()), "{stderr}");
    assert!(stderr.contains("File too large"), "{stderr}");
    assert!(stderr.contains("the run stopped at t = "), "{stderr}");
    let size = std::fs::metadata(&log_path).unwrap().len();
    assert!(size <= 4096 * 1024, "{size} bytes");

    let log = McapLog::open(&log_path).unwrap();
    assert!(log.unfinished.is_some());
    assert!(
        log.metadata.contains_key("quadsim"),
        "the run's metadata survives"
    );
    let states: Vec<(u64, StateMsg)> = log.decode_timed(channels::STATE.topic).unwrap();
    assert!(states.len() > 100, "{} states recovered", states.len());
    let times: Vec<u64> = states.iter().map(|(t, _)| *t).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(
        log.channels[channels::STATE.topic].message_count,
        states.len() as u64
    );
    let (code, stdout, stderr) = quadsim(&["inspect", log_path.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("unfinished"), "{stdout}");
    let csv = dir.join("csv");
    let (code, _, stderr) = quadsim(&[
        "export",
        log_path.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let rows = std::fs::read_to_string(csv.join("vehicle_state.csv")).unwrap();
    assert_eq!(rows.lines().count(), states.len() + 1);
}

#[test]
fn inspect_lists_channels_counts_duration_and_summary() {
    let dir = scratch("inspect");
    run_to("worlds/hover.toml", &dir, &["--no-plots"]);
    let (code, stdout, stderr) = quadsim(&["inspect", dir.join("run.mcap").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("world      hover"), "{stdout}");
    assert!(stdout.contains("duration   10.000 s"), "{stdout}");
    assert!(
        stdout.contains("summary    outcome = completed"),
        "{stdout}"
    );
    // hover.toml: 10 s at a 500 Hz control rate.
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("/vehicle/state") && l.ends_with(" 5001")),
        "{stdout}"
    );
}

#[test]
fn csv_export_writes_a_header_and_one_parsable_row_per_message() {
    let dir = scratch("csv");
    let log = run_to(
        "worlds/hover.toml",
        &dir,
        &["--no-plots", "--data-rate", "100"],
    );
    let csv = dir.join("csv");
    let (code, stdout, stderr) = quadsim(&[
        "export",
        dir.join("run.mcap").to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("vehicle_state.csv"));
    let text = std::fs::read_to_string(csv.join("vehicle_state.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "log_time_s");
    assert!(header.contains(&"position_world.x") && header.contains(&"attitude.w"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(
        rows.len() as u64,
        log.channels["/vehicle/state"].message_count
    );
    assert_eq!(rows.len(), 1001);
    for row in &rows {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), header.len());
        for c in cells {
            c.parse::<f64>()
                .unwrap_or_else(|_| panic!("{c:?} in {row}"));
        }
    }
    let control = std::fs::read_to_string(csv.join("control.csv")).unwrap();
    assert!(
        control
            .lines()
            .next()
            .unwrap()
            .contains("rotor_thrusts_n.3")
    );
}

#[test]
fn plot_draws_the_six_figures_of_paper_case1_from_its_log() {
    let dir = scratch("plots");
    run_to("worlds/paper_case1.toml", &dir, &["--no-plots"]);
    let figures = dir.join("figures");
    let (code, _, stderr) = quadsim(&[
        "plot",
        dir.join("run.mcap").to_str().unwrap(),
        "--out",
        figures.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let expected: &[(&str, &[&str])] = &[
        ("fig3_trajectory_3d", &["reference", "trajectory", "Fig. 3"]),
        ("fig4_tracking_errors", &["e_x", "+B_y", "−B_z", "ż_x"]),
        ("fig5_initial_states", &["paper_case1", "e_z"]),
        ("fig6_states", &["reference x", "reference ψ", "θ"]),
        (
            "fig7_disturbances",
            &["D_px true", "D_px estimated", "D_aψ estimated"],
        ),
        ("fig8_control_inputs", &["u_T", "u_φ", "u_ψ"]),
    ];
    for (stem, names) in expected {
        let svg = std::fs::read_to_string(figures.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.len() > 20_000, "{stem}.svg is {} bytes", svg.len());
        for n in *names {
            assert!(svg.contains(n), "{stem}.svg lacks {n:?}");
        }
        let png = std::fs::read(figures.join(format!("{stem}.png"))).unwrap();
        assert!(
            png.len() > 20_000 && png.starts_with(b"\x89PNG"),
            "{stem}.png"
        );
    }
}

#[test]
fn the_run_folder_holds_the_log_the_summary_and_the_figures() {
    let dir = scratch("folder");
    let (code, stdout, stderr) = quadsim(&[
        "run",
        "worlds/hover.toml",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("run.mcap"));
    for f in [
        "run.mcap",
        "summary.json",
        "fig4_tracking_errors.svg",
        "fig8_control_inputs.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"], "completed");
    // The configuration as flown, every default written out: it reads back as the world's.
    let config: quadsim::sim::SimulationConfig =
        toml::from_str(&std::fs::read_to_string(dir.join("config.toml")).unwrap()).unwrap();
    let world = quadsim::world::Scenario::load(common::repo().join("worlds/hover.toml")).unwrap();
    assert_eq!(&config, world.config());
    assert!(summary["files"].to_string().contains("config.toml"));
}

/// What a crash or a full disk leaves: the log of a run cut at 1 %, 5 %, 20 % and 90 % of its
/// length. Every reader reads it for what it holds or refuses it with an error: no panic (a
/// panicking command exits 101).
/// `inspect`, `export --csv` and `plot` of `log` cut to its first `len` bytes: each exits 0 with
/// what it recovered, or 2 when nothing is readable, never a panic; and the library reads the cut
/// consistently (every series as long as the time).
fn read_cut(whole: &[u8], len: usize, dir: &Path, tag: &str) -> [i32; 3] {
    let cut = dir.join(format!("{tag}-{len}.mcap"));
    std::fs::write(&cut, &whole[..len]).unwrap();
    let path = cut.to_str().unwrap();
    let figures = dir.join(format!("{tag}-{len}-figures"));
    let csv = dir.join(format!("{tag}-{len}-csv"));
    let mut codes = [0; 3];
    for (i, args) in [
        vec!["inspect", path],
        vec!["export", path, "--csv", csv.to_str().unwrap()],
        vec!["plot", path, "--out", figures.to_str().unwrap()],
    ]
    .into_iter()
    .enumerate()
    {
        let (code, stdout, stderr) = quadsim(&args);
        assert!(
            (code == 0 || code == 2) && !stderr.contains("panicked"),
            "{args:?} of {tag} cut at {len} of {} bytes: exit {code}\n{stdout}\n{stderr}",
            whole.len()
        );
        codes[i] = code;
    }
    let opened = McapLog::open(&cut);
    assert_eq!(
        opened.is_ok(),
        codes[0] == 0,
        "{tag} at {len}: inspect agrees"
    );
    if let Ok(log) = opened
        && let Ok(series) = quadsim::plot::FlightSeries::from_mcap("cut", &log)
    {
        let n = series.time_s.len();
        for l in [
            series.position.len(),
            series.error.len(),
            series.thrust_n.len(),
            series.torque_nm.len(),
            series.d_position.len(),
        ] {
            assert_eq!(l, n, "{tag} at {len}");
        }
        assert!(series.bound.as_ref().is_none_or(|b| b.len() == n));
    }
    let _ = std::fs::remove_file(&cut);
    let _ = std::fs::remove_dir_all(&figures);
    let _ = std::fs::remove_dir_all(&csv);
    codes
}

/// Byte offsets to cut a file of `len` bytes at: the first bytes (magic, header), 24 spread
/// over the file, the last bytes (footer, end magic).
fn cut_offsets(len: usize) -> Vec<usize> {
    let mut at = vec![0, 1, 7, 8, 9, 30, 200, 1000];
    at.extend((1..24).map(|k| len * k / 24 + k));
    at.extend([len - 9, len - 8, len - 1]);
    at.retain(|&n| n < len);
    at.sort_unstable();
    at.dedup();
    at
}

#[test]
fn a_log_cut_short_anywhere_is_read_for_what_it_holds_never_a_panic() {
    let dir = scratch("cut");
    // A 2 s run of paper_case1 (the funnel, both observers) on the model backend.
    let world = std::fs::read_to_string(common::repo().join("worlds/paper_case1.toml"))
        .unwrap()
        .replace("duration_s = 40.0", "duration_s = 2.0")
        .replace(
            "../models/",
            &format!("{}/models/", common::repo().display()),
        );
    let world_path = dir.join("short.toml");
    std::fs::write(&world_path, world).unwrap();
    run_to(
        world_path.to_str().unwrap(),
        &dir.join("run"),
        &["--no-plots", "--backend", "model"],
    );
    let new = std::fs::read(dir.join("run/run.mcap")).unwrap();
    let old = std::fs::read(common::repo().join("tests/data/logs/hover_json_0.1.0.mcap")).unwrap();
    for (tag, whole) in [("protobuf", &new), ("json-0.1.0", &old)] {
        let offsets = cut_offsets(whole.len());
        let codes: Vec<[i32; 3]> = offsets
            .iter()
            .map(|&n| read_cut(whole, n, &dir, tag))
            .collect();
        // Nothing is readable before the header is whole; the later cuts are read and plotted.
        assert_eq!(codes[0], [2, 2, 2], "{tag}: an empty file");
        let plotted = codes.iter().filter(|c| c[2] == 0).count();
        assert!(
            plotted * 2 >= offsets.len(),
            "{tag}: {plotted} of {} cuts plotted",
            offsets.len()
        );
        assert!(codes.iter().rev().take(3).all(|c| *c == [0, 0, 0]), "{tag}");
    }
}

/// A log as quadsim 0.1.0 writes it (JSON messages with JSON Schemas; 0.2 s of `hover.toml` on
/// the model backend, data at 50 Hz), kept so that readers of later formats are checked against
/// it: `tests/data/logs/hover_json_0.1.0.mcap`.
#[test]
fn a_log_of_the_0_1_0_json_format_reads_back() {
    let path = common::repo().join("tests/data/logs/hover_json_0.1.0.mcap");
    let log = McapLog::open(&path).unwrap();
    assert_eq!(log.channels[channels::STATE.topic].message_encoding, "json");
    let states: Vec<(u64, StateMsg)> = log.decode_timed(channels::STATE.topic).unwrap();
    assert_eq!(states.len(), 11);
    assert_eq!(states[10].0, 200_000_000);
    // hover.toml starts at rest at (0.5, -0.3, 0.6).
    assert_eq!(states[0].1.position_world.to_array()[2], 0.6f32 as f64);
    assert_eq!(states[0].1.position_world.x, 0.5);
    assert_eq!(last_log(&log).message, "outcome: completed");
    assert_eq!(last_log(&log).level, 2);
    let tf: Vec<TransformsView> = log.decode(channels::TF.topic).unwrap();
    assert_eq!(tf[0].transforms[0].child_frame_id, "vehicle");
    let world: Vec<SceneUpdateView> = log.decode(channels::SCENE_WORLD.topic).unwrap();
    assert!(world[0].entities.iter().any(|e| e.id == "reference_path"));
    let series = quadsim::plot::FlightSeries::from_mcap("old", &log).unwrap();
    assert_eq!(series.time_s.len(), 11);
    assert!((series.time_s[10] - 0.2).abs() < 1e-12);
    let (code, stdout, stderr) = quadsim(&["inspect", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("outcome = completed"), "{stdout}");
    // The whole old log exports and plots through the command line too.
    let dir = scratch("old_log");
    let csv = dir.join("csv");
    let (code, _, stderr) = quadsim(&[
        "export",
        path.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let state = std::fs::read_to_string(csv.join("vehicle_state.csv")).unwrap();
    assert_eq!(state.lines().count(), 1 + 11, "{state}");
    assert!(state.lines().next().unwrap().contains("position_world.x"));
    let figures = dir.join("figures");
    let (code, stdout, stderr) = quadsim(&[
        "plot",
        path.to_str().unwrap(),
        "--out",
        figures.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("fig4"), "{stdout}");
    assert!(figures.join("fig4_tracking_errors.svg").exists());
}

/// The log's writer thread changes where the file is written, not what: the same bytes as
/// written on the simulating thread, with every compression.
#[test]
fn the_writer_thread_writes_the_same_file_as_the_simulating_thread() {
    for compression in ["zstd", "lz4", "none"] {
        let dir = scratch(&format!("writer_thread_{compression}"));
        let mut files = Vec::new();
        for extra in [&[][..], &["--log-inline"][..]] {
            let out = dir.join(format!("{}", extra.len()));
            let mut args = vec!["--no-plots", "--compression", compression];
            args.extend_from_slice(extra);
            run_to("worlds/paper_case1.toml", &out, &args);
            files.push(std::fs::read(out.join("run.mcap")).unwrap());
        }
        assert!(files[0].len() > 1_000_000, "{compression}: a whole run");
        assert!(files[0] == files[1], "{compression}: the files differ");
    }
}

/// Every message path and topic of the Foxglove layouts the README ships exists in a run's log:
/// `docs/foxglove-layout.json` in `forest.toml`'s (which has every channel of a world without
/// sensors), `docs/foxglove-layout-sensors.json` in `forest_sensors.toml`'s (the same and the
/// sensor channels), `docs/foxglove-layout-vision.json` in `forest_vision.toml`'s (the depth
/// camera's image and calibration, the lidar's cloud, the optical frame),
/// `docs/foxglove-layout-swarm.json` in `swarms/formation.toml`'s (every vehicle's channels and
/// frames under its name): the topic is a channel, and the fields resolve to a number in its
/// first message (a modifier such as `.@negative` aside).
#[test]
fn the_shipped_foxglove_layouts_name_what_the_log_holds() {
    let single = ["--no-plots", "--backend", "model", "--data-rate", "20"];
    for (layout, world, args) in [
        (
            "docs/foxglove-layout.json",
            "worlds/forest.toml",
            &single[..],
        ),
        (
            "docs/foxglove-layout-sensors.json",
            "worlds/forest_sensors.toml",
            &single[..],
        ),
        (
            "docs/foxglove-layout-vision.json",
            "worlds/forest_vision.toml",
            &single[..],
        ),
        (
            "docs/foxglove-layout-swarm.json",
            "worlds/swarms/formation.toml",
            &["--data-rate", "20"][..],
        ),
    ] {
        check_layout(layout, world, args);
    }
}

fn check_layout(layout_file: &str, world: &str, args: &[&str]) {
    let dir = scratch(&format!("layout_{}", world.replace('/', "_")));
    let log = run_to(world, &dir, args);
    let text = std::fs::read_to_string(common::repo().join(layout_file)).unwrap();
    let layout: serde_json::Value = serde_json::from_str(&text).unwrap();
    let panels = layout["configById"].as_object().unwrap();
    let mut checked = 0;
    for (id, config) in panels {
        for p in config["paths"].as_array().into_iter().flatten() {
            let value = p["value"].as_str().unwrap();
            let (topic, fields) = value.split_once('.').unwrap();
            let first = &log.json(topic).unwrap_or_default();
            let (_, message) = first
                .first()
                .unwrap_or_else(|| panic!("{id}: {topic} is not in the log"));
            let mut at = message;
            for f in fields.split('.').filter(|f| !f.starts_with('@')) {
                at = at
                    .get(f)
                    .unwrap_or_else(|| panic!("{id}: {value}: no field {f} in {message}"));
            }
            assert!(at.is_number(), "{id}: {value} is {at}");
            checked += 1;
        }
        let image_mode = &config["imageMode"];
        for topic in ["topicToRender"]
            .iter()
            .filter_map(|k| config.get(*k).and_then(|t| t.as_str()))
            .chain(
                ["imageTopic", "calibrationTopic"]
                    .iter()
                    .filter_map(|k| image_mode.get(*k).and_then(|t| t.as_str())),
            )
            .chain(
                config["topics"]
                    .as_object()
                    .into_iter()
                    .flat_map(|t| t.keys().map(String::as_str)),
            )
        {
            assert!(log.channels.contains_key(topic), "{id}: {topic}");
            checked += 1;
        }
        // Every frame the layout shows or follows is one `/tf` names.
        for frame in config["transforms"]
            .as_object()
            .into_iter()
            .flat_map(|t| t.keys())
            .filter_map(|k| k.strip_prefix("frame:"))
            .chain(config.get("followTf").and_then(|f| f.as_str()))
        {
            let named = log
                .json("/tf")
                .unwrap_or_default()
                .iter()
                .take(8)
                .any(|(_, m)| {
                    m["transforms"]
                        .as_array()
                        .into_iter()
                        .flatten()
                        .any(|t| t["child_frame_id"] == frame || t["parent_frame_id"] == frame)
                });
            assert!(named, "{id}: frame {frame} is not in /tf");
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked} paths and topics");
}

/// `--live --speed 1`: the run is paced at real time (1.5 s of wall clock fly about 1.5 s, where
/// `--speed max` flies a hundred times more), and Ctrl-C ends it cleanly with the server: exit
/// 130, the log finished with the outcome, no panic.
#[test]
fn a_live_run_is_paced_and_ctrl_c_stops_it_and_its_server_cleanly() {
    let dir = scratch("live_sigint");
    let child = spawn_long_hover(&dir, &["--live", "--port", "0", "--speed", "1"]);
    std::thread::sleep(Duration::from_millis(1500));
    let (code, stderr) = interrupt(child);
    assert_eq!(code, Some(130), "{stderr}");
    assert!(stderr.contains("live view: ws://127.0.0.1:"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let log = McapLog::open(dir.join("run.mcap")).unwrap();
    assert!(log.unfinished.is_none(), "{:?}", log.unfinished);
    assert!(last_log(&log).message.starts_with("outcome: interrupted"));
    let flown = log.duration_s();
    assert!(
        flown > 0.3 && flown < 5.0,
        "{flown} s flown in 1.5 s at 1× real time"
    );
}

#[test]
fn a_sensor_world_logs_its_sensors_and_the_estimators_state_covariance_and_innovations() {
    let dir = scratch("sensor_log");
    let log = run_to("worlds/hover_sensors.toml", &dir, &["--no-plots"]);
    let estimates: Vec<(u64, quadsim::mcap::EstimatorMsg)> =
        log.decode_timed("/estimator").unwrap();
    let sensors: Vec<(u64, quadsim::mcap::SensorsMsg)> = log.decode_timed("/sensors").unwrap();
    let states: Vec<(u64, quadsim::mcap::StateMsg)> = log.decode_timed("/vehicle/state").unwrap();
    assert_eq!(estimates.len(), states.len());
    assert_eq!(sensors.len(), states.len());
    let late = estimates.len() / 2;
    let (t_ns, e) = &estimates[late];
    // The filter runs 10 ms (motion capture's latency) behind the record.
    assert!(
        (*t_ns as f64 * 1e-9 - e.horizon_time_s - 0.010).abs() < 1e-6,
        "{t_ns} {e:?}"
    );
    // Motion capture pins the position to about a millimetre; the filter knows it.
    let sigma = e.sigma_position_m.to_array();
    assert!(sigma.iter().all(|s| *s > 1e-5 && *s < 3e-3), "{sigma:?}");
    assert!(e.nis_position > 0.0);
    let innovation = e.innovation_position_m.to_array();
    assert!(innovation.iter().any(|v| *v != 0.0) && innovation.iter().all(|v| v.abs() < 0.01));
    // The sensors read the truth: the mocap position within millimetres, the accelerometer
    // about g upward while hovering.
    let (_, s) = &sensors[late];
    let (_, truth) = &states[late];
    let p = s.position_world.expect("motion capture has delivered");
    let d: f64 = (0..3)
        .map(|i| (p.to_array()[i] - truth.position_world.to_array()[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(d < 0.02, "{d}");
    assert!((s.accel_specific_force_body.z - 9.81).abs() < 0.5, "{s:?}");
    assert!(s.barometer_m.is_none() && s.velocity_world.is_none());
    // A world without sensors has neither channel.
    let plain = run_to("worlds/hover.toml", &scratch("plain_log"), &["--no-plots"]);
    assert!(plain.json("/estimator").unwrap_or_default().is_empty());
    assert!(plain.json("/sensors").unwrap_or_default().is_empty());
}

/// A world with a depth camera and a lidar logs every image and scan at the sensors' rates, as
/// `foxglove.RawImage` (`32FC1`, in the camera's optical frame) with its calibration and as a
/// `foxglove.PointCloud` in `base_link`; the first image is the camera's render of the start,
/// bit for bit (the seeded noise included).
#[test]
fn a_vision_world_logs_its_depth_images_and_lidar_scans() {
    use prost::Message;
    let dir = scratch("vision_log");
    let log = run_to(
        "worlds/forest_vision.toml",
        &dir,
        &["--no-plots", "--backend", "model", "--data-rate", "20"],
    );
    let images = log.raw("/camera/front/depth").unwrap();
    let calibrations = log.json("/camera/front/calibration").unwrap();
    let scans = log.raw("/lidar/top").unwrap();
    // The steps of 25 s (0 to 24 999; the final state has no step) that are multiples of 33
    // (30 Hz at 1 kHz, rounded) and of 100 (10 Hz).
    assert_eq!(images.len(), 24_999 / 33 + 1);
    assert_eq!(calibrations.len(), images.len());
    assert_eq!(scans.len(), 24_999 / 100 + 1);
    let first = foxglove::messages::RawImage::decode(&*images[0].1).unwrap();
    assert_eq!(first.encoding, "32FC1");
    assert_eq!((first.width, first.height, first.step), (64, 48, 256));
    assert_eq!(first.frame_id, "front_optical");
    let (_, calibration) = &calibrations[0];
    // 64 pixels over 90°: fx = 32 / tan 45°.
    let fx = calibration["K"][0].as_f64().unwrap();
    assert!((fx - 32.0).abs() < 1e-9, "{calibration}");
    assert_eq!(calibration["K"][2].as_f64(), Some(31.5));
    let scenario =
        quadsim::world::Scenario::load(common::repo().join("worlds/forest_vision.toml")).unwrap();
    let quadsim::sim::plant::RaySensorKind::DepthCamera(params) =
        scenario.config().plant.ray_sensors[0].kind
    else {
        panic!("the first sensor is the camera");
    };
    let scene =
        quadsim::sim::plant::RayScene::new(&scenario.config().plant.environment.obstacles).unwrap();
    let mut camera = quadsim::sim::plant::DepthCamera::new(&params).unwrap();
    camera.render(&scene, &scenario.config().plant.initial_state, 0.0);
    let mut image = quadsim::sim::stack::DepthImage::new(&params);
    image.read(&camera);
    let logged: Vec<f32> = first
        .data
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(logged.len(), image.depth_m().len());
    assert!(
        logged
            .iter()
            .zip(image.depth_m())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    // The ground fills the lower rows, trees some of the upper ones; far sky reads +∞.
    let finite = logged.iter().filter(|d| d.is_finite()).count();
    assert!(finite > 1000 && finite < 3072, "{finite} finite pixels");
    let cloud = foxglove::messages::PointCloud::decode(&*scans[0].1).unwrap();
    assert_eq!(cloud.frame_id, "base_link");
    assert!(
        cloud.data.len() / 12 > 1000,
        "{} returns",
        cloud.data.len() / 12
    );
}

/// `quadsim sitl ardupilot`: a firmware played over UDP (hover pulses, then full throttle) flies
/// the world for 200 frames and falls silent; the run ends `firmware_silent`, its log finished,
/// with the servo outputs the firmware sent in its telemetry and the lockstep counts in the
/// summary.
#[test]
fn sitl_ardupilot_logs_the_firmwares_flight() {
    use std::io::{BufRead, BufReader};
    use std::net::UdpSocket;
    use std::process::Stdio;

    let dir = scratch("sitl_ardupilot");
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(["sitl", "ardupilot", "worlds/ardupilot_iris.toml"])
        .args(["--listen", "127.0.0.1:0", "--silence-s", "0.5", "--out"])
        .arg(&dir)
        .current_dir(common::repo())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    let mut address: Option<String> = None;
    let mut line = String::new();
    while address.is_none() && stderr.read_line(&mut line).unwrap() > 0 {
        // "listening for ArduPilot's JSON backend on udp://127.0.0.1:PORT: start …"
        if let Some(rest) = line.split("udp://").nth(1) {
            address = rest.split(": ").next().map(str::to_string);
        }
        line.clear();
    }
    let address = address.expect("the tool says where it listens");
    let firmware = UdpSocket::bind("127.0.0.1:0").unwrap();
    firmware
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let mut datagram = Vec::new();
    let mut reply = [0u8; 1024];
    let mut reply_len = 0;
    for frame_count in 1..=200u32 {
        let pwm = if frame_count <= 100 { 1000 } else { 2000 };
        quadsim::sitl::ServoPacket {
            frame_rate_hz: 1000,
            frame_count,
            pwm_us: [pwm; 32],
            channels: 16,
        }
        .encode(&mut datagram);
        firmware.send_to(&datagram, &address).unwrap();
        reply_len = firmware.recv(&mut reply).unwrap();
    }
    let text = std::str::from_utf8(&reply[..reply_len]).unwrap();
    let last: serde_json::Value = serde_json::from_str(text).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"][0]["outcome"], "firmware_silent");
    assert_eq!(summary["link"]["frames"], 200);
    // 100 frames of 1 ms off on the ground, 100 at full throttle: it has lifted off (NED z < 0
    // above the ground's −0.056).
    let z_ned = last["position"][2].as_f64().unwrap();
    assert!(z_ned < -0.07, "{last}");
    let log = McapLog::open(dir.join("run.mcap")).unwrap();
    assert!(log.outcome().unwrap().starts_with("firmware_silent: "));
    let telemetry: Vec<TelemetryMsg> = log.decode("/controller/telemetry").unwrap();
    let pwm: Vec<f64> = telemetry
        .iter()
        .flat_map(|m| m.values.iter())
        .filter(|v| v.name == "pwm_1_us")
        .map(|v| v.value)
        .collect();
    assert!(pwm.contains(&1000.0) && pwm.contains(&2000.0), "{pwm:?}");
    assert_eq!(summary["runs"][0]["controller"], "ardupilot");
}
