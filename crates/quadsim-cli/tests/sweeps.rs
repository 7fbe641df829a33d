//! Seeded sweeps: the same CSV with 1 and 2 threads, and the merged shards equal the unsharded
//! run (so a sweep spreads over a cluster with identical results).

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

use tool::quadsim_ok as quadsim;

use quadsim::world::{Scenario, VariationRange};

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sweep(csv: &std::path::Path, extra: &[&str]) -> String {
    let mut args = vec![
        "sweep",
        "worlds/hover.toml",
        "--samples",
        "6",
        "--seed",
        "42",
        "--vary",
        "initial.position.x=-1..1",
        "--vary",
        "mass_scale=0.8..1.2",
        "--vary",
        "wind.y=-2..2",
        "--csv",
        csv.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    quadsim(&args)
}

/// Row 3 is what sample 3 of seed 42 is: its values drawn by the library, the world flown with
/// them here, its outcome and largest error the CSV's to the last bit.
fn row_3_is_sample_3_of_seed_42(a: &str) {
    let ranges: Vec<VariationRange> = [
        "initial.position.x=-1..1",
        "mass_scale=0.8..1.2",
        "wind.y=-2..2",
    ]
    .iter()
    .map(|r| r.parse().unwrap())
    .collect();
    let base = Scenario::load(common::repo().join("worlds/hover.toml")).unwrap();
    let (values, sample) = base.sample(&ranges, 42, 3);
    let summary = sample
        .unwrap()
        .simulation()
        .unwrap()
        .run(&mut quadsim::core::NullSink)
        .unwrap();
    let row: Vec<&str> = a.lines().nth(4).unwrap().split(',').collect();
    assert_eq!(row[0], "3");
    for (k, v) in values.iter().enumerate() {
        assert_eq!(
            row[1 + k].parse::<f64>().unwrap().to_bits(),
            v.to_bits(),
            "{row:?}"
        );
    }
    assert_eq!(row[4], summary.outcome.kind(), "{row:?}");
    let max_error: f64 = row.last().unwrap().parse().unwrap();
    assert_eq!(
        max_error.to_bits(),
        summary.max_position_error_m.to_bits(),
        "{row:?}"
    );
}

#[test]
fn a_seeded_sweep_is_identical_on_1_and_2_threads_and_across_shards() {
    let dir = scratch("sweep");
    let one = dir.join("one.csv");
    let two = dir.join("two.csv");
    sweep(&one, &["--threads", "1"]);
    sweep(&two, &["--threads", "2"]);
    let a = std::fs::read_to_string(&one).unwrap();
    row_3_is_sample_3_of_seed_42(&a);
    assert_eq!(a, std::fs::read_to_string(&two).unwrap());
    // Flown four at a time in shared rapier worlds: the same rows.
    let fleet = dir.join("fleet.csv");
    sweep(&fleet, &["--threads", "2", "--fleet", "4"]);
    assert_eq!(a, std::fs::read_to_string(&fleet).unwrap());
    let lines: Vec<&str> = a.lines().collect();
    assert_eq!(lines.len(), 7, "a header and one row per sample");
    assert!(lines[0].starts_with("sample,initial.position.x,mass_scale,wind.y,outcome"));
    // Every sample drew different values.
    let xs: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    for (i, x) in xs.iter().enumerate() {
        assert!(!xs[i + 1..].contains(x));
    }
    let s1 = dir.join("s1.csv");
    let s2 = dir.join("s2.csv");
    sweep(&s1, &["--shard", "1/2"]);
    sweep(&s2, &["--shard", "2/2"]);
    let merged = dir.join("merged.csv");
    quadsim(&[
        "sweep",
        "merge",
        s2.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--output",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), a);
    // Another seed, another sweep.
    let other = dir.join("other.csv");
    quadsim(&[
        "sweep",
        "worlds/hover.toml",
        "--samples",
        "6",
        "--seed",
        "43",
        "--vary",
        "initial.position.x=-1..1",
        "--vary",
        "mass_scale=0.8..1.2",
        "--vary",
        "wind.y=-2..2",
        "--csv",
        other.to_str().unwrap(),
    ]);
    assert_ne!(std::fs::read_to_string(&other).unwrap(), a);
}

#[test]
fn bad_sweep_keys_are_refused_with_the_allowed_ones() {
    let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(["sweep", "worlds/hover.toml", "--vary", "gravity=1..2"])
        .current_dir(common::repo())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("unknown key") && stderr.contains("mass_scale"),
        "{stderr}"
    );
}

#[test]
fn ctrl_c_during_a_sweep_keeps_the_finished_samples_in_the_csv() {
    let dir = scratch("sweep_sigint");
    let csv = dir.join("partial.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args([
            "sweep",
            "worlds/hover.toml",
            "--samples",
            "5000",
            "--threads",
            "2",
            "--vary",
            "initial.position.x=-1..1",
            "--csv",
            csv.to_str().unwrap(),
        ])
        .current_dir(common::repo())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert!(
        Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap()
            .success()
    );
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}");
    assert!(stdout.contains("interrupted:"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert!(!rows.is_empty() && rows.len() < 5000, "{} rows", rows.len());
    let indices: Vec<u64> = rows
        .iter()
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(indices.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn a_paper_world_sweep_gives_the_same_rows_in_shared_rapier_worlds() {
    // Funnel controller, both UIOs, the paper's disturbances; x drawn in [-7, 7] m, so the starts
    // beyond the funnel's 5 m are refused, inside a fleet as alone.
    let dir = scratch("sweep_fleet");
    let run = |csv: &std::path::Path, extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "worlds/paper_case1.toml",
            "--samples",
            "5",
            "--seed",
            "7",
            "--vary",
            "initial.position.x=-7..7",
            "--vary",
            "disturbance_scale=0.5..1.5",
            "--csv",
            csv.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        quadsim(&args)
    };
    let alone = dir.join("alone.csv");
    let shared = dir.join("shared.csv");
    run(&alone, &["--threads", "1"]);
    run(&shared, &["--threads", "1", "--fleet", "5"]);
    let a = std::fs::read_to_string(&alone).unwrap();
    assert_eq!(a, std::fs::read_to_string(&shared).unwrap());
    assert!(a.contains("refused"), "{a}");
    assert!(a.contains("completed"), "{a}");
}

/// The rows of a sweep CSV (the header left out).
fn data_rows(text: &str) -> usize {
    text.lines().count().saturating_sub(1)
}

#[test]
fn a_sweep_killed_half_way_keeps_its_finished_rows_and_resume_ends_byte_identical() {
    let dir = scratch("sweep_resume");
    let (whole, killed) = (dir.join("whole.csv"), dir.join("killed.csv"));
    let args = |csv: &std::path::Path| -> Vec<String> {
        [
            "sweep",
            "worlds/hover.toml",
            "--samples",
            "40",
            "--seed",
            "5",
            "--vary",
            "initial.position.x=-1..1",
            "--threads",
            "1",
            "--csv",
            csv.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    // Killed (SIGKILL: a preempted job, an out-of-memory kill) once a few rows are in the file.
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(args(&killed))
        .current_dir(common::repo())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    loop {
        let text = std::fs::read_to_string(&killed).unwrap_or_default();
        if data_rows(&text) >= 3 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it could be killed"
        );
        assert!(started.elapsed().as_secs() < 120, "no rows after 2 minutes");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let left = std::fs::read_to_string(&killed).unwrap();
    let kept = data_rows(&left);
    assert!((3..40).contains(&kept), "{kept} rows kept of 40");
    // Resumed: only the missing samples fly, and the file is the uninterrupted sweep's.
    let mut resume = args(&killed);
    resume.push("--resume".into());
    let out = quadsim(&resume.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.contains("resumed from the CSV"), "{out}");
    quadsim(&args(&whole).iter().map(String::as_str).collect::<Vec<_>>());
    let (a, b) = (
        std::fs::read(&whole).unwrap(),
        std::fs::read(&killed).unwrap(),
    );
    assert_eq!(data_rows(&String::from_utf8_lossy(&a)), 40);
    assert!(a == b, "the resumed CSV differs from the uninterrupted one");
}
