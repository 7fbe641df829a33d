//! Tests of the sweep's draws (independence) and of the typed variations.
use super::*;
use nalgebra::Vector3;

#[test]
fn a_range_parses_and_bad_ones_say_why() {
    let r: VariationRange = "wind.x=-1..2.5".parse().unwrap();
    assert_eq!(
        r,
        VariationRange {
            variation: Variation::WindX,
            lo: -1.0,
            hi: 2.5
        }
    );
    for (text, says) in [
        ("wind.x", "expected KEY=LO..HI"),
        ("wind.x=1", "expected KEY=LO..HI"),
        ("wind.w=0..1", "unknown key `wind.w`"),
        ("wind.x=2..1", "LO <= HI"),
        ("wind.x=a..1", "LO <= HI"),
        ("wind.x=0..inf", "LO <= HI"),
    ] {
        let e = text.parse::<VariationRange>().unwrap_err().to_string();
        assert!(e.contains(says), "{text}: {e}");
    }
}

/// What is wrong with the draws of `draw(seed, index, keys)` as independent uniform samples
/// on [0, 1), if anything: for seeds 0, 1 and 42 and 3 to 5 keys, over 4 096 samples, a value
/// drawn in two samples, a mean off by more than 4.5 standard errors, or a correlation
/// between two keys, or between one key in consecutive samples, above 4.5 / √n.
fn independence_violation(draw: impl Fn(u64, u64, usize) -> Vec<f64>) -> Option<String> {
    let n = 4096usize;
    let limit = 4.5 / (n as f64).sqrt();
    let correlation = |a: &[f64], b: &[f64]| {
        let (ma, mb) = (mean(a), mean(b));
        let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
        let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
        let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
        cov / (va * vb).sqrt()
    };
    for seed in [0, 1, 42] {
        for keys in 3..=5 {
            let samples: Vec<Vec<f64>> = (0..n as u64).map(|i| draw(seed, i, keys)).collect();
            let mut seen = std::collections::HashMap::new();
            for (i, values) in samples.iter().enumerate() {
                for v in values {
                    if let Some(j) = seen.insert(v.to_bits(), i)
                        && j != i
                    {
                        return Some(format!(
                            "seed {seed}, {keys} keys: samples {j} and {i} both drew {v}"
                        ));
                    }
                }
            }
            let column = |k: usize| samples.iter().map(|s| s[k]).collect::<Vec<_>>();
            for k in 0..keys {
                let c = column(k);
                let m = mean(&c);
                if (m - 0.5).abs() > 4.5 * (1.0 / 12.0 / n as f64).sqrt() {
                    return Some(format!("seed {seed}, {keys} keys: key {k} has mean {m}"));
                }
                let lag = correlation(&c[..n - 1], &c[1..]);
                if lag.abs() > limit {
                    return Some(format!(
                        "seed {seed}, {keys} keys: key {k} correlates {lag} with itself one sample on"
                    ));
                }
                for l in k + 1..keys {
                    let r = correlation(&c, &column(l));
                    if r.abs() > limit {
                        return Some(format!(
                            "seed {seed}, {keys} keys: keys {k} and {l} correlate {r}"
                        ));
                    }
                }
            }
        }
    }
    None
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn unit_ranges(keys: usize) -> Vec<VariationRange> {
    Variation::ALL[..keys]
        .iter()
        .map(|&variation| VariationRange {
            variation,
            lo: 0.0,
            hi: 1.0,
        })
        .collect()
}

#[test]
fn the_samples_of_a_sweep_are_independent() {
    let violation =
        independence_violation(|seed, i, keys| sample_values(&unit_ranges(keys), seed, i));
    assert_eq!(violation, None);
}

/// The check above can fail: the seeding quadsim used before (`seed ^ i·γ`, with γ
/// SplitMix64's own increment) made sample 1's first draw sample 0's second.
#[test]
fn the_independence_check_catches_streams_that_are_shifted_copies() {
    let old = |seed: u64, i: u64, keys: usize| {
        let mut rng = SplitMix64::new(seed ^ i.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        (0..keys).map(|_| rng.uniform(0.0, 1.0)).collect()
    };
    let violation = independence_violation(old).expect("the old seeding is caught");
    println!("the old seeding: {violation}");
    assert!(violation.contains("both drew"), "{violation}");
}

#[test]
fn every_key_parses_back_to_its_variation() {
    for v in Variation::ALL {
        assert_eq!(v.key().parse::<Variation>(), Ok(v));
    }
}

#[test]
fn an_unknown_key_is_refused_with_the_list_of_keys() {
    let e = "wind.w".parse::<Variation>().unwrap_err();
    let message = e.to_string();
    assert!(message.contains("`wind.w`"), "{message}");
    for v in Variation::ALL {
        assert!(message.contains(v.key()), "{message}");
    }
}

/// A funnel-controller world with a Table 1 disturbance, written beside the paper's URDF.
fn funnel_world() -> Scenario {
    // One folder per call: the tests run in parallel threads of one process, and a second
    // writer truncating the URDF while the first parses it made the parse fail (seen in CI).
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("quadsim-varied-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("paper_quad.urdf"), quadsim_model::PAPER_QUAD_URDF).unwrap();
    let world = r#"
        [vehicle]
        urdf = "paper_quad.urdf"
        [initial]
        position = [0.5, -0.3, 0.6]
        [run]
        duration_s = 5.0
        [trajectory]
        type = "hover"
        position = [0.0, 0.0, 1.0]
        [controller]
        type = "funnel"
        [[disturbances]]
        type = "paper_table1"
        scale = 2.0
    "#;
    Scenario::parse(world, &dir.join("w.toml")).unwrap()
}

#[test]
fn every_variation_changes_what_it_names_and_nothing_else() {
    let base = funnel_world();
    let v = |variation, value| base.varied(variation, value).unwrap();
    let p = |s: &Scenario| s.config().plant.initial_state.position_world;
    let w = |s: &Scenario| s.config().plant.wind_world;
    let p0 = p(&base);
    assert_eq!(
        p(&v(Variation::InitialPositionX, 0.7)),
        Vector3::new(0.7, p0.y, p0.z)
    );
    assert_eq!(
        p(&v(Variation::InitialPositionY, 0.7)),
        Vector3::new(p0.x, 0.7, p0.z)
    );
    assert_eq!(
        p(&v(Variation::InitialPositionZ, 0.7)),
        Vector3::new(p0.x, p0.y, 0.7)
    );
    assert_eq!(w(&v(Variation::WindX, 3.0)), Vector3::new(3.0, 0.0, 0.0));
    assert_eq!(w(&v(Variation::WindY, 3.0)), Vector3::new(0.0, 3.0, 0.0));
    assert_eq!(w(&v(Variation::WindZ, 3.0)), Vector3::new(0.0, 0.0, 3.0));
    let m0 = *base.model().mass();
    let heavy = v(Variation::MassScale, 1.5);
    assert_eq!(heavy.model().mass().mass_kg, m0.mass_kg * 1.5);
    assert_eq!(heavy.model().mass().inertia_body, m0.inertia_body);
    let stiff = v(Variation::InertiaScale, 1.5);
    assert_eq!(stiff.model().mass().mass_kg, m0.mass_kg);
    assert_eq!(stiff.model().mass().inertia_body, m0.inertia_body * 1.5);
    let mut gusty = v(Variation::DisturbanceScale, 3.0);
    assert!(matches!(
        &*gusty.disturbance_configs_mut(),
        [DisturbanceConfig::PaperTable1 { scale }] if *scale == 6.0
    ));
    let funnel = |s: &Scenario| match s.controller_config() {
        ControllerConfig::Funnel(f) => *f,
        other => panic!("{other:?}"),
    };
    let tau = v(Variation::ControllerTauPositionS, 0.05);
    assert_eq!(funnel(&tau).tau_position_s, 0.05);
    assert_eq!(
        funnel(&tau).appointed_time_s,
        funnel(&base).appointed_time_s
    );
    let late = v(Variation::ControllerAppointedTimeS, 3.0);
    assert_eq!(funnel(&late).appointed_time_s, [3.0; 3]);
    assert_eq!(funnel(&late).tau_position_s, funnel(&base).tau_position_s);
    assert_eq!(late.funnels().unwrap()[1].appointed_time_s(), 3.0);
}

#[test]
fn a_variation_out_of_range_is_refused_naming_its_key() {
    let base = funnel_world();
    for (variation, value) in [
        (Variation::MassScale, 0.0),
        (Variation::InertiaScale, -1.0),
        (Variation::WindX, f64::NAN),
        (Variation::ControllerAppointedTimeS, -1.0),
    ] {
        match base.varied(variation, value) {
            Err(WorldError::Invalid { field, .. }) => {
                assert!(
                    field.contains(variation.key()) || field.starts_with("controller."),
                    "{field}"
                )
            }
            other => panic!("{variation} = {value}: {other:?}"),
        }
    }
    assert_eq!(Variation::MassScale.to_string(), "mass_scale");
}
