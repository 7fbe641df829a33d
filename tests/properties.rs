//! Property tests (proptest): the mixer inverts its own wrench map for random layouts; the funnel
//! boundary is monotone and continuous for random valid parameters; the funnel variable is finite
//! everywhere inside the funnel; world files serialise and parse back equal.

mod common;

use nalgebra::Vector3;
use proptest::prelude::*;
use quadsim::control::funnel::{FunnelBoundary, funnel_variable};
use quadsim::model::{Mixer, Rotor, Spin};
use quadsim::world::{Scenario, WorldFile};

fn layout(n: usize, radius: f64, phase: f64, c: f64) -> Vec<Rotor> {
    (0..n)
        .map(|k| {
            let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
            Rotor {
                name: format!("r{k}"),
                position_body: Vector3::new(radius * a.cos(), radius * a.sin(), 0.0),
                spin: if k % 2 == 0 { Spin::Ccw } else { Spin::Cw },
                torque_per_thrust_m: c,
                min_thrust_n: 0.0,
                max_thrust_n: 100.0,
                time_constant_s: 0.0,
                motor: None,
            }
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_unlimited_mixer_reproduces_the_commanded_wrench(
        n in prop::sample::select(vec![4usize, 6, 8]),
        radius in 0.05..1.5f64,
        phase in 0.0..std::f64::consts::TAU,
        c in 0.005..0.1f64,
        thrust in 0.0..80.0f64,
        tx in -2.0..2.0f64, ty in -2.0..2.0f64, tz in -0.5..0.5f64,
    ) {
        let rotors = layout(n, radius, phase, c);
        let mixer = Mixer::new(&rotors, &Vector3::zeros(), false).expect("a full-rank layout");
        let torque = Vector3::new(tx, ty, tz);
        let a = mixer.allocate(thrust, &torque);
        let (t, m) = mixer.wrench(&a.rotor_thrusts_n);
        prop_assert!((t - thrust).abs() < 1e-9 * (1.0 + thrust));
        prop_assert!((m - torque).norm() < 1e-9 * (1.0 + torque.norm()));
        prop_assert_eq!(a.rotor_thrusts_n.len(), n);
    }

    #[test]
    fn the_funnel_is_monotone_continuous_and_ends_at_phi_inf(
        phi_inf in 0.01..2.0f64,
        extra in 0.01..10.0f64,
        t_app in 0.1..10.0f64,
        eps in 0.01..0.99f64,
    ) {
        let f = FunnelBoundary::new('x', phi_inf + extra, phi_inf, t_app, eps).unwrap();
        let n = 400;
        let mut last = f.value(0.0);
        prop_assert!((last - (phi_inf + extra)).abs() < 1e-12);
        for k in 1..=n {
            let t = 1.5 * t_app * k as f64 / n as f64;
            let b = f.value(t);
            prop_assert!(b <= last + 1e-12, "not monotone at {}", t);
            prop_assert!(b >= phi_inf - 1e-12);
            last = b;
        }
        prop_assert!((f.value(t_app) - phi_inf).abs() < 1e-9);
        let h = 1e-9 * t_app;
        prop_assert!((f.value(t_app - h) - f.value(t_app + h)).abs() < 1e-6);
    }

    #[test]
    fn the_funnel_variable_is_finite_inside_the_funnel(
        b in 0.01..10.0f64,
        fraction in -0.999999..0.999999f64,
        b_dot in -10.0..0.0f64,
    ) {
        let v = funnel_variable(fraction * b, b, b_dot, 1e-3);
        prop_assert!(v.z.is_finite() && v.gamma.is_finite() && v.zeta.is_finite());
        prop_assert!(v.gamma >= 1.0 / b - 1e-12);
    }
}

#[test]
fn every_world_file_serialises_and_parses_back_equal() {
    for entry in std::fs::read_dir(common::repo().join("worlds")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let s = Scenario::load(&path).unwrap();
        let file: WorldFile = toml::from_str(s.text()).unwrap();
        let text = toml::to_string(&file).unwrap();
        let back: WorldFile =
            toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
        assert_eq!(back, file, "{}", path.display());
        // And the re-serialised world loads to the same obstacles.
        let again = Scenario::parse(&text, &path).unwrap();
        assert_eq!(again.obstacles(), s.obstacles(), "{}", path.display());
    }
}
