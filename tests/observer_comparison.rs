//! The paper's Case 3 on its Case 1 flight: the UIO, the sliding-mode observer and the RBF network
//! estimating the position-level lumped disturbance side by side (`quadsim compare-observers`).
//! The paper's qualitative claim: the UIO estimate is smooth while the SMO chatters.

mod common;

use std::process::Command;

fn compare(world: &str, backend: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args(["compare-observers", world, "--backend", backend, "--json"])
        .current_dir(common::repo())
        .output()
        .expect("the quadsim binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn compare_observers_gives_one_json_entry_per_observer() {
    let v = compare("worlds/hover.toml", "rapier");
    let names: Vec<&str> = v["observers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["uio_position", "smo_position", "rbfnn_position"]);
    for o in v["observers"].as_array().unwrap() {
        assert!(o["update_ns"].as_f64().unwrap() > 0.0);
        assert_eq!(o["rms_error"].as_array().unwrap().len(), 3);
    }
}

#[test]
fn on_case1_the_uio_is_smooth_and_accurate_and_the_smo_chatters() {
    let v = compare("worlds/paper_case1.toml", "model");
    let observer = |name: &str| {
        v["observers"]
            .as_array()
            .unwrap()
            .iter()
            .find(|o| o["name"] == name)
            .unwrap()
            .clone()
    };
    let (uio, smo, rbf) = (
        observer("uio_position"),
        observer("smo_position"),
        observer("rbfnn_position"),
    );
    let axis = |o: &serde_json::Value, key: &str, i: usize| o[key][i].as_f64().unwrap();
    for i in 0..3 {
        let (tv_uio, tv_smo) = (
            axis(&uio, "total_variation", i),
            axis(&smo, "total_variation", i),
        );
        println!(
            "axis {i}: total variation UIO {tv_uio:.1}, SMO {tv_smo:.1}, RBFNN {:.1}; relative RMS UIO {:.3}, SMO {:.3}, RBFNN {:.3}",
            axis(&rbf, "total_variation", i),
            axis(&uio, "relative_rms", i),
            axis(&smo, "relative_rms", i),
            axis(&rbf, "relative_rms", i)
        );
        assert!(tv_smo > 3.0 * tv_uio, "axis {i}: the SMO must chatter");
        assert!(
            axis(&uio, "relative_rms", i) < 0.05,
            "axis {i}: UIO within 5 %"
        );
        assert!(
            axis(&uio, "relative_rms", i) < axis(&rbf, "relative_rms", i),
            "axis {i}: the UIO beats the RBF network"
        );
    }
}
