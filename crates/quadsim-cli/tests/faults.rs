//! Fault injection, configured in the world file: each fault flown, each ending with the expected
//! typed outcome (and, through the CLI, a finished log).

#[path = "../../../tests/common/mod.rs"]
mod common;

use quadsim::core::Outcome;
use quadsim::log::Recording;
use quadsim::mcap::McapLog;
use quadsim::mcap::views::LogView;
use quadsim::world::Scenario;

fn world(controller: &str, extra: &str) -> String {
    format!(
        r#"
[vehicle]
urdf = "../models/paper_quad.urdf"
actuators = "limited"

[initial]
position = [0.0, 0.0, 2.0]

[run]
duration_s = 6.0
control_rate_hz = 500.0

[trajectory]
type = "hover"
position = [0.0, 0.0, 2.0]

[controller]
type = "{controller}"
{}

[[obstacles]]
type = "ground"

{extra}
"#,
        if controller == "funnel" {
            "phi0_m = [0.5, 0.5, 0.5]\nphi_inf_m = [0.2, 0.2, 0.2]"
        } else {
            ""
        }
    )
}

fn fly(text: &str) -> (Outcome, Recording, Scenario) {
    let path = common::repo().join("worlds/faults_test.toml");
    let s = Scenario::parse(text, &path).unwrap_or_else(|e| panic!("{e}"));
    let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
    let summary = s.simulation().unwrap().run(&mut rec).unwrap();
    (summary.outcome, rec, s)
}

fn max_error_after(rec: &Recording, t0: f64) -> f64 {
    rec.position_error_world()
        .zip(&rec.time_s)
        .filter(|(_, t)| **t >= t0)
        .map(|(e, _)| e.norm())
        .fold(0.0, f64::max)
}

#[test]
fn a_failed_rotor_brings_the_vehicle_down_onto_the_ground() {
    let (outcome, rec, _) = fly(&world(
        "geometric",
        "[[faults]]\ntype = \"rotor_failure\"\nrotor = 0\ntime_s = 1.0",
    ));
    match outcome {
        Outcome::Collision {
            obstacle, time_s, ..
        } => {
            assert_eq!(obstacle, "ground");
            assert!(time_s > 1.0, "{time_s}");
        }
        other => panic!("expected a crash into the ground, got {other:?}"),
    }
    // Before the failure it hovered.
    let before = rec.time_s.iter().position(|t| *t >= 1.0).unwrap();
    assert!((rec.position_world[before].z - 2.0).abs() < 0.01);
}

#[test]
fn a_weakened_rotor_is_absorbed_by_the_baseline_and_breaks_the_tight_funnel() {
    let weak = "[[faults]]\ntype = \"rotor_failure\"\nrotor = 1\ntime_s = 2.0\nefficiency = 0.8";
    let (outcome, rec, _) = fly(&world("geometric", weak));
    assert_eq!(outcome, Outcome::Completed);
    // No integral action in the baseline: it holds the hover within a steady offset.
    assert!(
        max_error_after(&rec, 4.0) < 0.25,
        "{}",
        max_error_after(&rec, 4.0)
    );
    // The funnel controller with a 0.2 m funnel on limited rotors: the yaw-last mixer gives up
    // yaw to keep thrust and roll/pitch, and the funnel is violated (reported, no NaN).
    let (outcome, rec, s) = fly(&world("funnel", weak));
    let funnels = s.funnels().unwrap();
    let first_violation = rec
        .position_error_world()
        .zip(&rec.time_s)
        .find_map(|(e, t)| {
            (0..3)
                .find(|&i| e[i].abs() >= funnels[i].value(*t))
                .map(|i| (*t, i))
        });
    println!(
        "funnel controller with a weakened rotor: {outcome:?}, first violation {first_violation:?}"
    );
    // The run goes on to the end (a violation is reported, not a crash)...
    assert_eq!(outcome, Outcome::Completed);
    // ... and the funnel is broken after the fault, in altitude: with rotor 1 at 80 % on
    // rotors limited to [0, 12] N the mixer keeps roll and pitch first, and what it gives up of
    // the collective thrust lets the height sag out of the 0.2 m funnel (at 4.549 s when this
    // test was written).
    let (t, axis) = first_violation.expect("the tight funnel is violated");
    assert!(t > 4.0 && t < 5.0, "first violation at {t} s");
    assert_eq!(axis, 2, "first violation on axis {axis}");
    // The controller sees it too, at its next update (500 Hz).
    let steps = rec.telemetry("funnel_violation_steps").unwrap();
    assert!(*steps.last().unwrap() > 0.0);
    let seen = rec.time_s[steps.iter().position(|&n| n > 0.0).unwrap()];
    let period = 1.0 / s.config().stack.control_rate_hz;
    assert!(
        seen >= t && seen - t <= period + 1e-9,
        "controller {seen} s, truth {t} s"
    );
}

#[test]
fn sensor_noise_and_bias_leave_a_bounded_hover_and_are_seeded() {
    let noise = "[[faults]]\ntype = \"sensor_noise\"\nposition_std_m = 0.005\nvelocity_std_m_s = 0.01\nattitude_std_rad = 0.002\nrates_std_rad_s = 0.01\nrates_bias_walk_rad_s = 0.005\nseed = 9";
    let (outcome, rec, _) = fly(&world("geometric", noise));
    assert_eq!(outcome, Outcome::Completed);
    let e = max_error_after(&rec, 1.0);
    assert!(e > 1e-4 && e < 0.15, "max error {e}");
    let (_, again, _) = fly(&world("geometric", noise));
    assert_eq!(
        rec.position_world, again.position_world,
        "same seed, same run"
    );
    let (_, other, _) = fly(&world("geometric", &noise.replace("seed = 9", "seed = 10")));
    assert_ne!(rec.position_world, other.position_world);
    // The funnel controller differentiates its virtual controls (dirty derivatives, τ = 0.01 s)
    // and its UIOs divide by τ: the same noise makes it lose the hover; the run still ends with
    // a typed outcome and finite records.
    let (outcome, rec, _) = fly(&world("funnel", noise));
    println!("funnel controller under sensor noise: {outcome:?}");
    assert!(
        rec.position_world
            .iter()
            .all(|p| p.iter().all(|x| x.is_finite()))
    );
}

#[test]
fn a_measurement_dropout_holds_the_last_value_and_the_run_completes() {
    let (outcome, rec, _) = fly(&world(
        "geometric",
        "[[faults]]\ntype = \"dropout\"\nstart_s = 2.0\nend_s = 2.15",
    ));
    assert_eq!(outcome, Outcome::Completed);
    assert!(max_error_after(&rec, 4.0) < 0.05);
    // During the dropout the controller flies blind: the vehicle drifts a little more than in a
    // clean hover, but stays near.
    assert!(max_error_after(&rec, 2.0) < 0.5);
}

#[test]
fn a_controller_that_returns_nan_ends_non_finite_with_a_finished_log() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("faults_nan");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let world_path = common::repo().join("tests/data/faults_nan.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args([
            "run",
            world_path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
            "--no-plots",
            "--json",
        ])
        .current_dir(common::repo())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["outcome"], "non_finite");
    let log = McapLog::open(dir.join("run.mcap")).unwrap();
    let logs: Vec<LogView> = log.decode("/log").unwrap();
    assert!(
        logs.last()
            .unwrap()
            .message
            .starts_with("outcome: non_finite")
    );
    assert!(
        (log.duration_s() - 1.5).abs() < 0.01,
        "{}",
        log.duration_s()
    );
}

#[test]
fn bad_faults_are_refused_with_the_key() {
    let path = common::repo().join("worlds/faults_test.toml");
    for (extra, key) in [
        (
            "[[faults]]\ntype = \"rotor_failure\"\nrotor = 4\ntime_s = 1.0",
            "faults[0].rotor",
        ),
        (
            "[[faults]]\ntype = \"rotor_failure\"\nrotor = 0\ntime_s = 1.0\nefficiency = 1.5",
            "faults[0].efficiency",
        ),
        (
            "[[faults]]\ntype = \"dropout\"\nstart_s = 2.0\nend_s = 1.0",
            "faults[0].end_s",
        ),
        (
            "[[faults]]\ntype = \"sensor_noise\"\nposition_std_m = -1.0",
            "faults[0].position_std_m",
        ),
    ] {
        let e = Scenario::parse(&world("geometric", extra), &path)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains("allowed"), "{e}");
    }
}

/// A run that diverges never ends `completed`: `paper_realistic.toml` with 1 mm of position
/// noise loses its funnel within two seconds and, with no `[bounds]` in the file, leaves the
/// default fly-away box (the reference's extent and the start, grown by 10 m) on its way to
/// kilometres of error.
#[test]
fn a_diverging_run_without_bounds_ends_fly_away() {
    let path = common::repo().join("worlds/paper_realistic.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        !text.contains("[bounds]"),
        "the world relies on the default rule"
    );
    let noisy =
        format!("{text}\n[[faults]]\ntype = \"sensor_noise\"\nposition_std_m = 0.001\nseed = 1\n");
    let s = Scenario::parse(&noisy, &path).unwrap();
    let b = s
        .config()
        .monitor
        .bounds
        .expect("every world has a fly-away rule");
    let margin = quadsim::world::DEFAULT_FLY_AWAY_MARGIN_M;
    assert!(b.max_world.x - b.min_world.x > 2.0 * margin);
    let mut rec = Recording::new();
    let summary = s.simulation().unwrap().run(&mut rec).unwrap();
    match summary.outcome {
        Outcome::FlyAway {
            time_s,
            position_world,
        } => {
            println!("fly_away at t = {time_s:.3} s at {position_world:?}; box {b:?}");
            assert!(time_s > 1.0 && time_s < 40.0, "{time_s}");
            let p = nalgebra::Vector3::from(position_world);
            assert!(!b.contains(&p), "{p} is inside {b:?}");
            // Just outside: the step before was inside.
            let before = rec.position_world[rec.len() - 2];
            assert!(b.contains(&before), "{before}");
        }
        other => panic!("expected fly_away, got {other}"),
    }
    // The same world without the noise flies to the end.
    let clean = Scenario::parse(&text, &path).unwrap();
    let summary = clean
        .simulation()
        .unwrap()
        .run(&mut quadsim::core::NullSink)
        .unwrap();
    assert_eq!(summary.outcome, Outcome::Completed);
}

#[test]
fn the_fly_away_rule_can_be_widened_or_turned_off() {
    let path = common::repo().join("worlds/faults_test.toml");
    let box_of = |extra: &str| {
        Scenario::parse(&world("geometric", extra), &path)
            .unwrap_or_else(|e| panic!("{extra}: {e}"))
            .config()
            .monitor
            .bounds
    };
    // The hover at (0, 0, 2) m from (0, 0, 2) m: a 20 m cube by default.
    let default = box_of("").unwrap();
    assert_eq!(
        default.min_world,
        nalgebra::Vector3::new(-10.0, -10.0, -8.0)
    );
    assert_eq!(default.max_world, nalgebra::Vector3::new(10.0, 10.0, 12.0));
    let wide = box_of("[bounds]\nmargin_m = 100.0").unwrap();
    assert_eq!(wide.max_world.z, 102.0);
    assert_eq!(box_of("[bounds]\nfly_away = false"), None);
    let explicit = box_of("[bounds]\nmin = [-1.0, -1.0, 0.0]\nmax = [1.0, 1.0, 3.0]").unwrap();
    assert_eq!(explicit.max_world.z, 3.0);
    for (extra, key) in [
        ("[bounds]\nmin = [-1.0, -1.0, 0.0]", "bounds.max"),
        (
            "[bounds]\nfly_away = false\nmargin_m = 3.0",
            "bounds.fly_away",
        ),
        ("[bounds]\nmargin_m = -3.0", "bounds.margin_m"),
        (
            "[bounds]\nmin = [-1.0, -1.0, 0.0]\nmax = [1.0, 1.0, 3.0]\nmargin_m = 2.0",
            "bounds.margin_m",
        ),
    ] {
        let e = Scenario::parse(&world("geometric", extra), &path)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains("allowed"), "{extra}: {e}");
    }
}
