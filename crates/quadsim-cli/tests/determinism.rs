//! Determinism: every world in `worlds/` flown twice gives bit-identical states, and the MCAP
//! logs of two CLI runs hold identical message payloads.

#[path = "../../../tests/common/mod.rs"]
mod common;

use quadsim::log::Recording;
use quadsim::mcap::McapLog;
use quadsim::world::Scenario;

fn bits(rec: &Recording) -> Vec<u64> {
    rec.position_world
        .iter()
        .zip(&rec.attitude)
        .flat_map(|(p, q)| {
            [p.x, p.y, p.z, q.i, q.j, q.k, q.w]
                .into_iter()
                .map(f64::to_bits)
        })
        .collect()
}

#[test]
fn every_world_flies_bit_identically_twice() {
    for entry in std::fs::read_dir(common::repo().join("worlds")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let fly = || {
            let s = Scenario::load(&path).unwrap();
            let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
            let summary = s.simulation().unwrap().run(&mut rec).unwrap();
            (summary.outcome, summary.steps, bits(&rec))
        };
        let (a, b) = (fly(), fly());
        assert_eq!(a.0, b.0, "{}", path.display());
        assert_eq!(a.1, b.1, "{}", path.display());
        assert!(a.2 == b.2, "{}: the states differ", path.display());
    }
}

#[test]
fn two_logged_runs_write_identical_message_payloads() {
    let run = |name: &str| {
        let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
        let _ = std::fs::remove_dir_all(&dir);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadsim"))
            .args([
                "run",
                "worlds/gates.toml",
                "--out",
                dir.to_str().unwrap(),
                "--no-plots",
                "--quiet",
            ])
            .current_dir(common::repo())
            .output()
            .unwrap();
        assert!(out.status.success());
        McapLog::open(dir.join("run.mcap")).unwrap()
    };
    let (a, b) = (run("determinism_a"), run("determinism_b"));
    assert_eq!(
        a.channels.keys().collect::<Vec<_>>(),
        b.channels.keys().collect::<Vec<_>>()
    );
    for topic in a.channels.keys() {
        assert!(
            a.raw(topic).unwrap() == b.raw(topic).unwrap(),
            "{topic}: payloads differ"
        );
    }
}
