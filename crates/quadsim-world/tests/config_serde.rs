//! A run's configuration is serde-direct: every world's resolved `SimulationConfig` (its plant,
//! stack and monitor parts) written as TOML reads back equal and flies the same run bit for bit;
//! an empty table is the defaults; an unknown key is refused by name.

use quadsim_core::NullSink;
use quadsim_sim::SimulationConfig;
use quadsim_world::Scenario;

fn worlds() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds");
    let mut out: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    out.sort();
    assert!(out.len() >= 20, "{} worlds in {}", out.len(), dir.display());
    out
}

#[test]
fn every_worlds_configuration_reads_back_from_its_toml_equal() {
    for path in worlds() {
        let scenario = Scenario::load(&path).unwrap();
        let config = scenario.config();
        let text = toml::to_string(config).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let back: SimulationConfig =
            toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
        assert_eq!(&back, config, "{}", path.display());
    }
}

#[test]
fn a_configuration_read_back_flies_the_same_run_bit_for_bit() {
    let path = worlds()
        .into_iter()
        .find(|p| p.ends_with("forest_vision.toml"))
        .unwrap();
    let scenario = Scenario::load(&path).unwrap();
    let mut config = scenario.config().clone();
    config.duration_s = 2.0;
    let back: SimulationConfig = toml::from_str(&toml::to_string(&config).unwrap()).unwrap();
    let fly = |c: SimulationConfig| {
        let mut sim = scenario
            .located(scenario.builder().with_config(c).build())
            .unwrap();
        let summary = sim.run(&mut NullSink).unwrap();
        let image = sim.depth_image("front").unwrap().depth_m().to_vec();
        (*sim.state(), summary.outcome, sim.time_s(), image)
    };
    let (a, b) = (fly(config), fly(back));
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    assert_eq!(a.2, b.2);
    assert!(
        a.3.iter()
            .zip(&b.3)
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
}

#[test]
fn an_empty_table_is_the_defaults_and_an_unknown_key_is_refused_by_name() {
    let empty: SimulationConfig = toml::from_str("").unwrap();
    assert_eq!(empty, SimulationConfig::default());
    let some: SimulationConfig =
        toml::from_str("duration_s = 3.0\n[stack]\ncontrol_rate_hz = 500.0\n").unwrap();
    assert_eq!(some.duration_s, 3.0);
    assert_eq!(some.stack.control_rate_hz, 500.0);
    assert_eq!(some.plant, SimulationConfig::default().plant);
    let err = toml::from_str::<SimulationConfig>("[plant]\nwind = [1.0, 0.0, 0.0]\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("wind"), "{err}");
    assert!(
        err.contains("wind_world"),
        "the allowed keys are listed: {err}"
    );
}
