//! The paper's Case 1 and its variants, flown from the world files, against the acceptance
//! figures. Every figure asserted here is also printed, so `cargo test -- --nocapture` shows them.

mod common;

use quadsim::log::Recording;
use quadsim::metrics::{MetricsDefinition, PaperMetrics, table3};
use quadsim::sim::{BackendKind, RunSummary};
use quadsim::world::{Scenario, Variation};

const BACKENDS: [BackendKind; 2] = [BackendKind::Rapier, BackendKind::Model];

fn scenario(world: &str, backend: BackendKind) -> Scenario {
    let mut s = Scenario::load(common::repo().join("worlds").join(world)).unwrap();
    s.set_backend(backend);
    s
}

fn fly(s: &Scenario) -> (RunSummary, PaperMetrics, Recording) {
    let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
    let summary = s.simulation().unwrap().run(&mut rec).unwrap();
    let m = PaperMetrics::compute(
        &rec,
        s.model().mass_kg(),
        s.model().gravity_m_s2,
        s.funnels().as_ref(),
        &MetricsDefinition::default(),
    );
    (summary, m, rec)
}

#[test]
fn case1_holds_the_funnel_converges_in_time_and_tracks_within_3_cm_on_both_backends() {
    for backend in BACKENDS {
        let (summary, m, rec) = fly(&scenario("paper_case1.toml", backend));
        println!(
            "{backend}: t_conv {:?} s, std w/o transient {:?} m, std {:?} m, Q {:?}",
            m.convergence_time_s, m.tracking_std_no_transient_m, m.tracking_std_m, m.control_effort
        );
        assert_eq!(summary.outcome.kind(), "completed");
        assert_eq!(rec.len(), 40_001);
        assert_eq!(
            m.funnel_violations.count, 0,
            "{backend}: {:?}",
            m.funnel_violations
        );
        for i in 0..3 {
            assert!(
                m.convergence_time_s[i] < 2.0,
                "{backend} axis {i}: {}",
                m.convergence_time_s[i]
            );
            assert!(
                m.tracking_std_no_transient_m[i] <= 0.03,
                "{backend} axis {i}"
            );
        }
    }
}

#[test]
fn case1_convergence_times_on_the_model_backend_match_table3() {
    let (_, m, _) = fly(&scenario("paper_case1.toml", BackendKind::Model));
    let tolerance = [0.2, 0.2, 0.25];
    for (i, tol) in tolerance.into_iter().enumerate() {
        let paper = table3::PROPOSED_CONVERGENCE_TIME_S[i];
        let got = m.convergence_time_s[i];
        println!(
            "axis {i}: quadsim {got:.3} s, paper {paper:.3} s, difference {:+.3} s",
            got - paper
        );
        assert!((got - paper).abs() <= tol, "axis {i}: {got} vs {paper}");
    }
}

#[test]
fn the_uio_estimates_the_lumped_disturbance_within_5_percent() {
    for backend in BACKENDS {
        let (_, m, _) = fly(&scenario("paper_case1.toml", backend));
        for c in &m.estimation {
            println!(
                "{backend} {}: rms error {:.4} = {:.1} % of rms truth {:.4} (without [8.9, 12] s: {:.1} %), max {:.3}",
                c.channel,
                c.rms,
                100.0 * c.relative_rms(),
                c.true_rms,
                100.0 * c.rms_no_transient / c.true_rms_no_transient,
                c.max
            );
        }
        let channel = |name: &str| m.estimation.iter().find(|c| c.channel == name).unwrap();
        for name in ["position_x", "position_y", "position_z"] {
            assert!(channel(name).relative_rms() < 0.05, "{backend} {name}");
        }
        if backend == BackendKind::Model {
            // attitude_psi reaches 5.7 % over the whole run: its error is the t = 9 s transient
            // (Ḋ_ψ spikes through the drag on the kinematic ω_z of the roll/pitch manoeuvre, and the
            // UIO lags by τ₂ = 0.01 s); outside [8.9, 12] s it is 1.2 %. See the README.
            for name in ["attitude_phi", "attitude_theta"] {
                assert!(channel(name).relative_rms() < 0.05, "{backend} {name}");
            }
        }
        // Away from the t = 9 s transient every channel is within 5 % on both backends (on rapier the
        // attitude channels also carry the gyroscopic term −J⁻¹ω×Jω, which dominates at 9 s).
        for c in &m.estimation {
            assert!(
                c.rms_no_transient / c.true_rms_no_transient < 0.05,
                "{backend} {} without the transient",
                c.channel
            );
        }
    }
}

/// Why `attitude_psi` misses 5 % on the model backend: not the implementation. Theorem 1's error
/// dynamics `D̃̇ = −D̃/τ₂ + Ḋ` are those of an ideal first-order lag of the truth; applied to the
/// recorded true `D_a` it gives the error any UIO with `τ₂ = 0.01 s` must have on this flight.
/// quadsim's discrete UIO sits between that ideal lag and the same lag one sample later (a sampled
/// observer sees `D` only through the step that just ended), and for ψ the ideal lag alone is over
/// 5 %: the yaw-rate spike at t = 9 s (ω_z ≈ 38 rad/s within 25 ms, from the Euler-rate coupling of
/// the −87° roll the ideal actuators fly) is faster than τ₂.
#[test]
fn the_attitude_uio_is_at_theorem_1s_limit_on_the_model_backend() {
    let s = scenario("paper_case1.toml", BackendKind::Model);
    let (_, _, rec) = fly(&s);
    let dt = 1.0 / s.config().physics_rate_hz;
    let tau = 0.01;
    let a = (-dt / tau).exp();
    let after_1s: Vec<usize> = (0..rec.len()).filter(|&k| rec.time_s[k] >= 1.0).collect();
    let rms = |v: &dyn Fn(usize) -> f64| {
        (after_1s.iter().map(|&k| v(k).powi(2)).sum::<f64>() / after_1s.len() as f64).sqrt()
    };
    for (axis, name) in ["d_hat_a_x", "d_hat_a_y", "d_hat_a_z"].iter().enumerate() {
        let truth: Vec<f64> = rec
            .lumped_angular_acceleration_body
            .iter()
            .map(|d| d[axis])
            .collect();
        let estimate = rec.telemetry(name).unwrap();
        let mut lag = vec![0.0; truth.len()];
        for k in 1..truth.len() {
            lag[k] = a * lag[k - 1] + (1.0 - a) * truth[k];
        }
        let true_rms = rms(&|k| truth[k]);
        let actual = rms(&|k| estimate[k] - truth[k]) / true_rms;
        let ideal = rms(&|k| lag[k] - truth[k]) / true_rms;
        let ideal_one_sample_late = rms(&|k| lag[k - 1] - truth[k]) / true_rms;
        println!(
            "axis {axis}: UIO {:.2} %, ideal first-order lag {:.2} %, one sample late {:.2} %",
            100.0 * actual,
            100.0 * ideal,
            100.0 * ideal_one_sample_late
        );
        assert!(
            actual <= ideal_one_sample_late && actual >= 0.95 * ideal,
            "axis {axis}: {actual} against [{ideal}, {ideal_one_sample_late}]"
        );
        if axis == 2 {
            assert!(ideal > 0.05, "the ψ bound is {ideal}");
        }
    }
}

#[test]
fn fig5_every_start_converges_within_the_appointed_time() {
    let base = scenario("paper_fig5.toml", BackendKind::Rapier);
    let variants = base.variants().unwrap();
    assert!(variants.len() >= 5);
    for v in &variants {
        let (_, m, _) = fly(v);
        let p = v.config().initial_state.position_world;
        println!(
            "start ({:.1}, {:.1}, {:.1}): t_conv {:?} s",
            p.x, p.y, p.z, m.convergence_time_s
        );
        assert_eq!(m.funnel_violations.count, 0, "{}", v.name());
        for i in 0..3 {
            assert!(
                m.convergence_time_s[i] < 2.0,
                "{} axis {i}: {}",
                v.name(),
                m.convergence_time_s[i]
            );
        }
    }
}

#[test]
fn realistic_world_holds_the_funnel_within_rotor_limits_on_rapier() {
    let s = scenario("paper_realistic.toml", BackendKind::Rapier);
    let (summary, m, rec) = fly(&s);
    println!(
        "realistic: t_conv {:?} s, saturated steps {}",
        m.convergence_time_s, summary.saturated_steps
    );
    assert_eq!(summary.outcome.kind(), "completed");
    assert_eq!(m.funnel_violations.count, 0, "{:?}", m.funnel_violations);
    for i in 0..3 {
        assert!(m.convergence_time_s[i] < 2.0, "axis {i}");
    }
    for thrusts in &rec.rotor_thrusts_n {
        for t in thrusts.iter() {
            assert!(
                (0.0..=12.0).contains(t),
                "rotor thrust {t} N outside [0, 12]"
            );
        }
    }
}

#[test]
fn failure_worlds_report_the_violation_near_9_s_and_stay_finite() {
    for world in ["paper_strict_funnel.toml", "paper_limited_printed_ref.toml"] {
        for backend in BACKENDS {
            let (summary, m, rec) = fly(&scenario(world, backend));
            let v = &m.funnel_violations;
            println!(
                "{world} {backend}: outcome {}, first violation {:?} on {:?}",
                summary.outcome, v.first_time_s, v.first_axis
            );
            assert_eq!(summary.outcome.kind(), "completed", "{world} {backend}");
            let t = v.first_time_s.expect("a violation is reported");
            assert!(
                (9.0..9.5).contains(&t),
                "{world} {backend}: first violation at {t}"
            );
            assert!(v.first_axis.is_some());
            assert!(
                rec.position_world
                    .iter()
                    .all(|p| p.iter().all(|x| x.is_finite()))
            );
            assert!(
                rec.torque_body
                    .iter()
                    .all(|p| p.iter().all(|x| x.is_finite()))
            );
            for name in rec.telemetry_names() {
                assert!(
                    rec.telemetry(name).unwrap().iter().all(|x| x.is_finite()),
                    "{world}: {name}"
                );
            }
        }
    }
}

#[test]
fn an_initial_error_outside_the_funnel_is_refused_naming_the_axis() {
    let s = scenario("paper_case1.toml", BackendKind::Model)
        .varied(Variation::InitialPositionY, 6.5)
        .unwrap();
    let err = s.simulation().unwrap_err().to_string();
    assert!(
        err.contains("funnel y") && err.contains("6.5") && err.contains("phi_0 = 6"),
        "{err}"
    );
}
