//! Running the `quadsim` binary from the tool's integration tests, in the repository's root.
//! Each test file uses part of it.
#![allow(dead_code)]

use std::process::Command;

/// `quadsim <args>`: exit code, standard output, standard error.
pub fn quadsim(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(args)
        .current_dir(crate::common::repo())
        .output()
        .expect("the quadsim binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The standard output of `quadsim <args>`, which must succeed.
pub fn quadsim_ok(args: &[&str]) -> String {
    let (code, stdout, stderr) = quadsim(args);
    assert_eq!(code, 0, "{args:?}: {stderr}");
    stdout
}

/// The JSON that `quadsim <args>` prints, which must succeed.
pub fn quadsim_json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&quadsim_ok(args)).expect("JSON")
}
