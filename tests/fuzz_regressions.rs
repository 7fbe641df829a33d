//! Replays the inputs the fuzzers (`fuzz/`, see its `run.sh`) found crashes or hangs with, through
//! the very functions the fuzz targets call (`fuzz/harness.rs`, included here), and the repository's own world
//! and vehicle files, which seed the fuzzers. Each must be handled (accepted or refused with an
//! error) without a panic, within a few seconds.

mod common;
#[path = "../fuzz/harness.rs"]
mod harness;

use std::path::Path;
use std::time::{Duration, Instant};

/// Generous: each input takes milliseconds in a test build; a hang found by the fuzzer took
/// many seconds.
const PER_INPUT: Duration = Duration::from_secs(5);

fn replay(dir: &Path, exercise: fn(&[u8], &Path)) -> usize {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    entries.sort();
    for path in &entries {
        let bytes = std::fs::read(path).unwrap();
        let started = Instant::now();
        exercise(&bytes, &common::repo());
        let took = started.elapsed();
        assert!(took < PER_INPUT, "{}: {took:?}", path.display());
    }
    entries.len()
}

#[test]
fn world_file_crash_inputs_are_handled() {
    let n = replay(
        &common::repo().join("tests/data/fuzz/world_file"),
        harness::world_file,
    );
    assert!(n >= 1);
}

#[test]
fn urdf_crash_inputs_are_handled() {
    let n = replay(&common::repo().join("tests/data/fuzz/urdf"), harness::urdf);
    assert!(n >= 1);
}

#[test]
fn the_fuzzers_seed_files_are_handled() {
    let repo = common::repo();
    assert!(
        replay(&repo.join("worlds"), |b, repo| {
            if std::str::from_utf8(b).is_ok_and(|t| t.contains("[vehicle]")) {
                harness::world_file(b, repo)
            }
        }) >= 10
    );
    assert!(replay(&repo.join("tests/data/bad/world"), harness::world_file) >= 20);
    assert!(replay(&repo.join("tests/data/bad/urdf"), harness::urdf) >= 15);
    assert!(
        replay(&repo.join("models/gym-pybullet-drones"), |b, repo| {
            if std::str::from_utf8(b).is_ok_and(|t| t.contains("<robot")) {
                harness::urdf(b, repo)
            }
        }) >= 3
    );
}
