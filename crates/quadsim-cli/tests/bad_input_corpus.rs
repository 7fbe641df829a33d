//! The bad-input corpus: every file under `tests/data/bad/` is a different mistake. The CLI must
//! refuse each with exit code 2 and a message naming the file (and, for worlds, the line or key),
//! never a panic.

#[path = "../../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn run(world: &Path) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(["run", world.to_str().unwrap(), "--no-log", "--quiet"])
        .current_dir(common::repo())
        .output()
        .expect("the quadsim binary runs");
    (
        out.status.code().unwrap_or(-1),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(common::repo().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

#[test]
fn every_bad_input_is_refused_with_code_2_naming_the_file_and_never_panics() {
    let worlds = files("tests/data/bad/world", "toml");
    let urdfs = files("tests/data/bad/urdf", "urdf");
    assert!(
        worlds.len() + urdfs.len() >= 40,
        "{} bad inputs",
        worlds.len() + urdfs.len()
    );
    for w in &worlds {
        let name = w.file_name().unwrap().to_str().unwrap();
        let (code, out) = run(w);
        assert_eq!(code, 2, "{name}: {out}");
        assert!(!out.contains("panicked"), "{name}: {out}");
        assert!(
            out.contains(name),
            "{name}: the message must name the file: {out}"
        );
        // The line (`file.toml:12`) or, for a file that cannot be read at all, the reason.
        assert!(
            out.contains(&format!("{name}:")),
            "{name}: the message must point into the file: {out}"
        );
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_urdf_worlds");
    std::fs::create_dir_all(&dir).unwrap();
    for u in &urdfs {
        let name = u.file_name().unwrap().to_str().unwrap();
        let world = dir.join(name.replace(".urdf", ".toml"));
        std::fs::write(
            &world,
            format!(
                "[vehicle]\nurdf = {:?}\n[run]\nduration_s = 1.0\n[trajectory]\ntype = \"hover\"\nposition = [0.0, 0.0, 1.0]\n[controller]\ntype = \"geometric\"\n",
                u.to_str().unwrap()
            ),
        )
        .unwrap();
        let (code, out) = run(&world);
        assert_eq!(code, 2, "{name}: {out}");
        assert!(!out.contains("panicked"), "{name}: {out}");
        assert!(
            out.contains(name),
            "{name}: the message must name the URDF: {out}"
        );
        assert!(out.contains("vehicle.urdf"), "{name}: and the key: {out}");
    }
}

#[test]
fn a_world_that_is_a_folder_or_missing_is_refused() {
    let (code, out) = run(&common::repo().join("tests/data"));
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("cannot read the world file"), "{out}");
}
