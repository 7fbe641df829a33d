//! Nothing changes in flight: every world of `worlds/` on both backends gives the same run report
//! (`quadsim run --json`, wall-clock fields dropped) and the same recorded states, bit for bit, as
//! the reference files in `tests/data/summaries/`.
//!
//! The references were recorded before the library was restructured (issue "A library, not an
//! application") and re-recorded since (issue "quadsim's own work per step") for: the position
//! UIO's second-order known input (every world flown by the funnel controller moved; see
//! docs/reproducing-the-paper.md); the EKF's covariance computed as a symmetric matrix and the
//! funnel controller's sines and cosines of the attitude read off its rotation matrix
//! (rounding-level: relative changes below 10⁻⁸ except where a contact amplifies them); the sensors'
//! noise drawn by the ziggurat (the three sensor worlds: another draw of the same noise; see
//! docs/performance.md). A change that is only structure or speed leaves every one of
//! them unchanged. A change meant to move numbers re-records them, and says which and by how
//! much:
//!
//! ```sh
//! QUADSIM_BLESS_SUMMARIES=1 cargo test --test summaries
//! git diff --stat tests/data/summaries
//! ```

mod common;

use std::path::Path;

use quadsim::log::Recording;
use quadsim::sim::BackendKind;
use quadsim::world::Scenario;
use quadsim_experiments::{NoHooks, Preflight, RunOptions};
use serde_json::Value;

/// Fields that measure the machine, not the flight.
const WALL_CLOCK_FIELDS: [&str; 2] = ["wall_time_s", "real_time_factor"];

/// FNV-1a over the bits of every recorded state, reference and input: any change of any step shows.
fn digest(rec: &Recording) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |x: f64| {
        for byte in x.to_bits().to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for i in 0..rec.len() {
        let (p, v, q, w) = (
            rec.position_world[i],
            rec.velocity_world[i],
            rec.attitude[i],
            rec.rates_body[i],
        );
        for x in [
            p.x, p.y, p.z, v.x, v.y, v.z, q.i, q.j, q.k, q.w, w.x, w.y, w.z,
        ] {
            feed(x);
        }
        feed(rec.thrust_n[i]);
        for x in rec.torque_body[i].iter() {
            feed(*x);
        }
        for x in rec.rotor_thrusts_n[i].iter() {
            feed(*x);
        }
    }
    format!("{hash:016x}")
}

/// What `quadsim run --json --no-log` prints for `scenario`, and the main run's recording.
fn run_report_json(scenario: &Scenario) -> (String, Recording) {
    let path = scenario.path().display();
    let preflight = Preflight::check(scenario).unwrap_or_else(|e| panic!("{path}: {e}"));
    let flown = quadsim_experiments::run(scenario, &preflight, RunOptions::default(), &NoHooks)
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    let json = serde_json::to_string(&flown.report).expect("JSON");
    (json, flown.main.recording)
}

/// The run report of `world` on `backend` without its wall-clock fields, and the digest of its
/// recording, as pretty JSON.
fn report(world: &Path, backend: BackendKind) -> String {
    let mut scenario = Scenario::load(world).unwrap_or_else(|e| panic!("{e}"));
    scenario.set_backend(backend);
    let (json, recording) = run_report_json(&scenario);
    let mut value: Value = serde_json::from_str(&json).expect("the report is JSON");
    let object = value.as_object_mut().expect("the report is an object");
    for field in WALL_CLOCK_FIELDS {
        object.remove(field);
    }
    object.insert("recording_digest".into(), Value::String(digest(&recording)));
    object.insert("recording_len".into(), Value::from(recording.len()));
    format!("{}\n", serde_json::to_string_pretty(&value).expect("JSON"))
}

#[test]
fn every_world_on_both_backends_flies_as_recorded() {
    let bless = std::env::var_os("QUADSIM_BLESS_SUMMARIES").is_some();
    let references = common::repo().join("tests/data/summaries");
    std::fs::create_dir_all(&references).unwrap();
    let mut worlds: Vec<_> = std::fs::read_dir(common::repo().join("worlds"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    worlds.sort();
    assert!(worlds.len() >= 10, "{worlds:?}");
    let mut changed = Vec::new();
    for world in &worlds {
        for backend in [BackendKind::Rapier, BackendKind::Model] {
            let name = format!(
                "{}.{backend}.json",
                world.file_stem().unwrap().to_string_lossy()
            );
            // Paths relative to the repository, as `quadsim run worlds/...` names them.
            let got = report(world, backend).replace(&format!("{}/", common::repo().display()), "");
            let path = references.join(&name);
            if bless {
                std::fs::write(&path, &got).unwrap();
                continue;
            }
            let want = std::fs::read_to_string(&path).unwrap_or_else(|e| {
                panic!(
                    "{}: {e} (record it: QUADSIM_BLESS_SUMMARIES=1)",
                    path.display()
                )
            });
            if got != want {
                let first = got
                    .lines()
                    .zip(want.lines())
                    .find(|(g, w)| g != w)
                    .map(|(g, w)| format!("now {g:?}, recorded {w:?}"))
                    .unwrap_or_else(|| "a different length".into());
                changed.push(format!("{name}: {first}"));
            }
        }
    }
    assert!(
        changed.is_empty(),
        "these runs no longer fly as recorded in tests/data/summaries: {changed:?}"
    );
}
