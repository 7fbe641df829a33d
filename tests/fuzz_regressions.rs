//! Replays the inputs the fuzzers (`fuzz/`, see its `run.sh`) found crashes or hangs with, through
//! the very functions the fuzz targets call (`quadsim::fuzzing`), and the repository's own world
//! and vehicle files, which seed the fuzzers. Each must be handled (accepted or refused with an
//! error) without a panic, within a few seconds.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

/// Generous: each input takes milliseconds in a test build; a hang found by the fuzzer took
/// many seconds.
const PER_INPUT: Duration = Duration::from_secs(5);

fn replay(dir: &Path, exercise: fn(&[u8])) -> usize {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    entries.sort();
    for path in &entries {
        let bytes = std::fs::read(path).unwrap();
        let started = Instant::now();
        exercise(&bytes);
        let took = started.elapsed();
        assert!(took < PER_INPUT, "{}: {took:?}", path.display());
    }
    entries.len()
}

#[test]
fn world_file_crash_inputs_are_handled() {
    let n = replay(
        &common::repo().join("tests/data/fuzz/world_file"),
        quadsim::fuzzing::world_file,
    );
    assert!(n >= 1);
}

#[test]
fn urdf_crash_inputs_are_handled() {
    let n = replay(
        &common::repo().join("tests/data/fuzz/urdf"),
        quadsim::fuzzing::urdf,
    );
    assert!(n >= 1);
}

#[test]
fn the_fuzzers_seed_files_are_handled() {
    let repo = common::repo();
    assert!(
        replay(&repo.join("worlds"), |b| {
            if std::str::from_utf8(b).is_ok_and(|t| t.contains("[vehicle]")) {
                quadsim::fuzzing::world_file(b)
            }
        }) >= 10
    );
    assert!(
        replay(
            &repo.join("tests/data/bad/world"),
            quadsim::fuzzing::world_file
        ) >= 20
    );
    assert!(replay(&repo.join("tests/data/bad/urdf"), quadsim::fuzzing::urdf) >= 15);
    assert!(
        replay(&repo.join("models/gym-pybullet-drones"), |b| {
            if std::str::from_utf8(b).is_ok_and(|t| t.contains("<robot")) {
                quadsim::fuzzing::urdf(b)
            }
        }) >= 3
    );
}
