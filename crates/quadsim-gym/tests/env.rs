//! Environments of the repository's worlds: determinism under seeds, a vector of N equal to N
//! single environments bit for bit (autoreset included), and a zero residual flying the world's
//! own controller exactly.

use std::sync::Arc;

use quadsim_core::NullSink;
use quadsim_gym::{ActionKind, Env, EnvOptions, StepResult, VecEnv};
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;

fn world(name: &str) -> Arc<Scenario> {
    let path = format!("{}/../../worlds/{name}", env!("CARGO_MANIFEST_DIR"));
    Arc::new(Scenario::load(path).unwrap())
}

fn short(name: &str, duration_s: f64) -> Arc<Scenario> {
    let mut s = (*world(name)).clone();
    s.set_duration_s(duration_s);
    Arc::new(s)
}

/// Observations of `steps` steps with a fixed action pattern, from a reset with `seed`.
fn rollout(env: &mut Env, seed: u64, steps: usize) -> Vec<f64> {
    let mut obs = vec![0.0; env.observation_len()];
    env.reset(Some(seed), &mut obs).unwrap();
    let mut all = obs.clone();
    for k in 0..steps {
        let action: Vec<f64> = (0..env.action_len())
            .map(|i| 0.05 * ((k + i) as f64).sin())
            .collect();
        let r = env.step(&action, &mut obs).unwrap();
        all.extend_from_slice(&obs);
        all.push(r.reward);
        if r.terminated || r.truncated {
            break;
        }
    }
    all
}

#[test]
fn the_same_seed_gives_the_same_episode_and_another_seed_another_start() {
    let s = world("hover.toml");
    let mut env = Env::new(s, EnvOptions::default()).unwrap();
    let a = rollout(&mut env, 7, 50);
    let b = rollout(&mut env, 7, 50);
    assert_eq!(a, b);
    let c = rollout(&mut env, 8, 50);
    assert_ne!(a[..3], c[..3], "another seed, another initial offset");
    // Offsets from the world's own start stay within the spread.
    let still = EnvOptions {
        initial_spread_m: 0.0,
        ..EnvOptions::default()
    };
    let mut exact = Env::new(world("hover.toml"), still).unwrap();
    let origin = rollout(&mut exact, 7, 0);
    assert!((0..3).all(|i| (a[i] - origin[i]).abs() <= 0.1 + 1e-12));
    assert!((0..3).any(|i| (a[i] - origin[i]).abs() > 1e-6));
}

#[test]
fn a_vector_of_n_equals_n_single_environments_bit_for_bit_through_autoreset() {
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        vector_equals_singles(backend);
    }
}

fn vector_equals_singles(backend: BackendKind) {
    // Short episodes, so that every environment is reset by autoreset within the rollout.
    let s = short("hover.toml", 0.05);
    let options = EnvOptions {
        action: ActionKind::RotorThrusts,
        backend: Some(backend),
        ..EnvOptions::default()
    };
    let n = 5;
    let mut vec_env = VecEnv::new(Arc::clone(&s), options, n).unwrap();
    assert_eq!(vec_env.shares_worlds(), backend == BackendKind::Rapier);
    let obs_len = vec_env.observation_len();
    let act_len = vec_env.action_len();
    let mut obs = vec![0.0; n * obs_len];
    vec_env.reset(Some(100), &mut obs).unwrap();
    let mut singles: Vec<Env> = (0..n)
        .map(|_| Env::new(Arc::clone(&s), options).unwrap())
        .collect();
    let mut single_obs = vec![vec![0.0; obs_len]; n];
    for (i, env) in singles.iter_mut().enumerate() {
        env.reset(Some(100 + i as u64), &mut single_obs[i]).unwrap();
        assert_eq!(&obs[i * obs_len..(i + 1) * obs_len], &single_obs[i][..]);
    }
    let mut results = vec![StepResult::after_reset(); n];
    let mut ended = vec![false; n];
    let mut resets = 0;
    for k in 0..120 {
        let actions: Vec<f64> = (0..n * act_len)
            .map(|j| 0.3 * ((k * 7 + j) as f64).cos())
            .collect();
        vec_env.step(&actions, &mut obs, &mut results).unwrap();
        for i in 0..n {
            let row = &obs[i * obs_len..(i + 1) * obs_len];
            if ended[i] {
                // Autoreset: the single environment is reset, its draws continuing.
                singles[i].reset(None, &mut single_obs[i]).unwrap();
                assert_eq!(results[i].reward, 0.0);
                resets += 1;
                ended[i] = false;
            } else {
                let action = &actions[i * act_len..(i + 1) * act_len];
                let r = singles[i].step(action, &mut single_obs[i]).unwrap();
                assert_eq!(r, results[i], "{backend} env {i} step {k}");
                ended[i] = r.terminated || r.truncated;
            }
            assert_eq!(row, &single_obs[i][..], "{backend} env {i} step {k}");
        }
    }
    assert!(resets >= n, "every environment was autoreset ({resets})");
}

#[test]
fn a_zero_residual_flies_the_worlds_controller_exactly() {
    let s = short("paper_case1.toml", 2.0);
    let options = EnvOptions {
        action: ActionKind::Residual,
        initial_spread_m: 0.0,
        ..EnvOptions::default()
    };
    let mut env = Env::new(Arc::clone(&s), options).unwrap();
    let mut obs = vec![0.0; env.observation_len()];
    env.reset(Some(0), &mut obs).unwrap();
    let mut last = StepResult::after_reset();
    let mut steps = 0;
    while !(last.terminated || last.truncated) {
        last = env.step(&[0.0; 4], &mut obs).unwrap();
        steps += 1;
        assert_eq!(last.cost, 0.0, "the funnel controller keeps the funnel");
        assert!(last.funnel_margin_m.iter().all(|m| *m > 0.0));
    }
    assert_eq!(steps, 2000);
    let mut sim = s.simulation().unwrap();
    sim.run(&mut NullSink).unwrap();
    assert_eq!(env.simulation().state(), sim.state(), "bit for bit");
    assert!(matches!(
        env.step(&[0.0; 4], &mut obs),
        Err(quadsim_gym::EnvError::Ended(_))
    ));
}

#[test]
fn a_step_before_the_first_reset_is_refused_single_and_vector() {
    let s = short("hover.toml", 0.5);
    let mut env = Env::new(Arc::clone(&s), EnvOptions::default()).unwrap();
    let mut obs = vec![0.0; env.observation_len()];
    let e = env.step(&[0.0; 4], &mut obs).unwrap_err();
    assert!(matches!(e, quadsim_gym::EnvError::NotReset), "{e}");
    assert!(e.to_string().contains("reset first"), "{e}");
    env.reset(Some(1), &mut obs).unwrap();
    env.step(&[0.0; 4], &mut obs).unwrap();

    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let options = EnvOptions {
            backend: Some(backend),
            ..EnvOptions::default()
        };
        let mut v = VecEnv::new(Arc::clone(&s), options, 3).unwrap();
        let mut obs = vec![0.0; 3 * v.observation_len()];
        let mut results = vec![StepResult::after_reset(); 3];
        let e = v.step(&[0.0; 12], &mut obs, &mut results).unwrap_err();
        assert!(
            matches!(e, quadsim_gym::EnvError::NotReset),
            "{backend}: {e}"
        );
        v.reset(Some(1), &mut obs).unwrap();
        v.step(&[0.0; 12], &mut obs, &mut results).unwrap();
    }
}

#[test]
fn a_nan_action_ends_the_episode_non_finite_with_a_finite_reward_single_and_vector() {
    let s = short("hover.toml", 0.5);
    let mut env = Env::new(Arc::clone(&s), EnvOptions::default()).unwrap();
    let mut obs = vec![0.0; env.observation_len()];
    env.reset(Some(1), &mut obs).unwrap();
    let mut last = StepResult::after_reset();
    for _ in 0..10 {
        last = env.step(&[f64::NAN; 4], &mut obs).unwrap();
        assert!(last.reward.is_finite(), "{last:?}");
        if last.terminated {
            break;
        }
    }
    assert!(last.terminated, "{last:?}");
    assert_eq!(last.outcome.as_ref().map(|o| o.kind()), Some("non_finite"));
    assert!(
        last.reward <= -EnvOptions::default().reward.crash,
        "{last:?}"
    );

    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let options = EnvOptions {
            backend: Some(backend),
            ..EnvOptions::default()
        };
        let mut v = VecEnv::new(Arc::clone(&s), options, 2).unwrap();
        let mut obs = vec![0.0; 2 * v.observation_len()];
        let mut results = vec![StepResult::after_reset(); 2];
        v.reset(Some(1), &mut obs).unwrap();
        let mut actions = vec![0.0; 8];
        actions[..4].fill(f64::NAN);
        let mut ended = false;
        for _ in 0..10 {
            v.step(&actions, &mut obs, &mut results).unwrap();
            assert!(
                results.iter().all(|r| r.reward.is_finite()),
                "{backend}: {results:?}"
            );
            if results[0].terminated {
                ended = true;
                break;
            }
        }
        assert!(ended, "{backend}: {results:?}");
        assert!(
            !results[1].terminated,
            "{backend}: the other environment flies on"
        );
    }
}
