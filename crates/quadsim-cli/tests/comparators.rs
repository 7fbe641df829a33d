//! The paper's comparators. Case 2 (`quadsim compare`): the funnel controller against the
//! continuous terminal sliding-mode controller with sliding-mode observers (and the geometric
//! baseline); the paper's claim: the SMC's roll/pitch effort is an order of magnitude larger.
//! Case 3 (`quadsim compare-observers`): the UIO, the sliding-mode observer and the RBF network
//! estimating the position-level lumped disturbance on the same flight; the paper's claim: the UIO
//! estimate is smooth while the SMO chatters.

#[path = "../../../tests/common/mod.rs"]
mod common;
mod tool;

use tool::quadsim_json;

use std::process::Command;

fn compare(world: &str, backend: &str) -> serde_json::Value {
    quadsim_json(&["compare-observers", world, "--backend", backend, "--json"])
}

#[test]
fn compare_gives_one_json_entry_per_controller() {
    let v = quadsim_json(&[
        "compare",
        "worlds/hover.toml",
        "--controllers",
        "geometric,funnel",
        "--json",
    ]);
    let names: Vec<&str> = v["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["controller"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["geometric", "funnel"]);
    assert_eq!(v["paper_world"], false);
}

#[test]
fn on_case1_the_smc_spends_at_least_five_times_the_funnel_controllers_roll_pitch_effort() {
    let v = quadsim_json(&[
        "compare",
        "worlds/paper_case1.toml",
        "--backend",
        "model",
        "--controllers",
        "funnel,smc,geometric",
        "--json",
    ]);
    assert_eq!(v["paper_world"], true);
    let entry = |name: &str| {
        v["controllers"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["controller"] == name)
            .unwrap()
            .clone()
    };
    let (funnel, smc) = (entry("funnel"), entry("smc"));
    let q = |e: &serde_json::Value, k: &str| e["control_effort"][k].as_f64().unwrap();
    println!(
        "Q_phi funnel {:.2} smc {:.2}; Q_theta funnel {:.2} smc {:.2}; convergence smc {}",
        q(&funnel, "q_phi"),
        q(&smc, "q_phi"),
        q(&funnel, "q_theta"),
        q(&smc, "q_theta"),
        smc["convergence_time_s"]
    );
    for e in [&funnel, &smc] {
        assert_eq!(e["outcome"], "completed");
    }
    assert!(q(&smc, "q_phi") >= 5.0 * q(&funnel, "q_phi"));
    assert!(q(&smc, "q_theta") >= 5.0 * q(&funnel, "q_theta"));
    // Both converge; the SMC more slowly on y and z (as in the paper).
    for i in 0..3 {
        let t = smc["convergence_time_s"][i].as_f64().unwrap();
        assert!(t < 3.0, "SMC axis {i}: {t} s");
    }
}

#[test]
fn the_comparison_draws_figs_9_and_10_and_prints_a_markdown_table() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("compare_plots");
    let _ = std::fs::remove_dir_all(&dir);
    quadsim_json(&[
        "compare",
        "worlds/paper_case1.toml",
        "--backend",
        "model",
        "--controllers",
        "funnel,smc",
        "--json",
        "--plots",
        dir.to_str().unwrap(),
    ]);
    for (stem, names) in [
        (
            "fig9_comparison_errors",
            ["funnel observer", "smc observer"],
        ),
        ("fig10_comparison_inputs", ["funnel", "smc"]),
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.len() > 20_000, "{stem}");
        for n in names {
            assert!(svg.contains(n), "{stem} lacks {n}");
        }
        assert!(dir.join(format!("{stem}.png")).exists());
    }
    let markdown = Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args([
            "compare",
            "worlds/paper_case1.toml",
            "--backend",
            "model",
            "--controllers",
            "funnel,smc",
            "--markdown",
        ])
        .current_dir(common::repo())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&markdown.stdout);
    assert!(
        text.contains("| metric | axis | funnel | smc | paper: proposed | paper: CSMC [43] |"),
        "{text}"
    );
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
