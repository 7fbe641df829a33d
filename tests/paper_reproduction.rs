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
            // Over the whole run on model (1), the attitude channels too: attitude_psi is the
            // closest (4.5 %; 1.2 % outside [8.9, 12] s), its error the t = 9 s transient (Ḋ_ψ
            // spikes through the drag on the kinematic ω_z of the roll/pitch manoeuvre, and the
            // UIO lags by τ₂ = 0.01 s). It was 5.7 % while the position UIO's known input was
            // first order (see `case1_transient_at_1_ms_agrees_with_a_converged_0_1_ms_run`).
            for name in ["attitude_phi", "attitude_theta", "attitude_psi"] {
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

/// How close the attitude UIO is to what any observer with its `τ₂` can do. Theorem 1's error
/// dynamics `D̃̇ = −D̃/τ₂ + Ḋ` are those of an ideal first-order lag of the truth; applied to the
/// recorded true `D_a` it gives the error any UIO with `τ₂ = 0.01 s` must have on this flight.
/// quadsim's discrete UIO sits between that ideal lag and the same lag one sample later (a sampled
/// observer sees `D` only through the step that just ended). For ψ the ideal lag is 4.3 %: the
/// yaw-rate spike at t = 9 s (|ω_z| ≈ 30 rad/s within 25 ms, from the Euler-rate coupling of the
/// roll-through the ideal actuators fly) is faster than τ₂. (While the position UIO's known input
/// was first order the spike reached 39 rad/s and the ideal lag alone was 5.4 %.)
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
    }
}

#[test]
fn fig5_every_start_converges_within_the_appointed_time() {
    let base = scenario("paper_fig5.toml", BackendKind::Rapier);
    let variants = base.variants().unwrap();
    assert!(variants.len() >= 5);
    for v in &variants {
        let (_, m, _) = fly(v);
        let p = v.config().plant.initial_state.position_world;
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

/// The `t = 9 s` transient of Case 1 on model (1) at the paper world's 1 ms step against a
/// converged reference at 0.1 ms (physics and control): the yaw-rate spike `|ω_z|` and the true
/// `D_ψ` it drives agree within 5 %. They did not while the position UIO paired the applied
/// thrust with the attitude at the end of its period only (first order): `D̂_p,z` erred by
/// ~0.9 m/s² through the roll, the `α_z2 + g ≥ 0.1 g` guard fired 42 times against the
/// reference's 32 per millisecond of flight (now 31), and `|ω_z|` peaked at 39 rad/s against
/// the reference's ~30.
#[test]
fn case1_transient_at_1_ms_agrees_with_a_converged_0_1_ms_run() {
    let path = common::repo().join("worlds").join("paper_case1.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let at = |rate_hz: f64| {
        let world = text
            .replace(
                "physics_rate_hz = 1000.0",
                &format!("physics_rate_hz = {rate_hz:.1}"),
            )
            .replace(
                "control_rate_hz = 1000.0",
                &format!("control_rate_hz = {rate_hz:.1}"),
            );
        let mut s = Scenario::parse(&world, &path).unwrap();
        assert_eq!(s.config().physics_rate_hz, rate_hz);
        s.set_backend(BackendKind::Model);
        s.set_duration_s(12.0);
        let (_, _, rec) = fly(&s);
        let window: Vec<usize> = (0..rec.len())
            .filter(|&k| (8.9..=12.0).contains(&rec.time_s[k]))
            .collect();
        let peak_rate = window
            .iter()
            .map(|&k| rec.rates_body[k].z.abs())
            .fold(0.0, f64::max);
        let peak_d_psi = window
            .iter()
            .map(|&k| rec.lumped_angular_acceleration_body[k].z.abs())
            .fold(0.0, f64::max);
        // The `α_z2 + g ≥ 0.1 g` guard's clamps per millisecond of flight.
        let clamps = rec
            .telemetry("guard_clamps")
            .map_or(0.0, |c| c[c.len() - 1]);
        (peak_rate, peak_d_psi, clamps * 1000.0 / rate_hz)
    };
    let (rate_1ms, d_psi_1ms, clamps_1ms) = at(1000.0);
    let (rate_ref, d_psi_ref, clamps_ref) = at(10000.0);
    println!(
        "|ω_z| peak {rate_1ms:.2} rad/s at 1 ms, {rate_ref:.2} at 0.1 ms; \
         |D_ψ| peak {d_psi_1ms:.2} rad/s² at 1 ms, {d_psi_ref:.2} at 0.1 ms; \
         guard clamps per ms {clamps_1ms:.1} at 1 ms, {clamps_ref:.1} at 0.1 ms"
    );
    assert!(
        (rate_1ms / rate_ref - 1.0).abs() < 0.05,
        "|ω_z| peak {rate_1ms} against {rate_ref}"
    );
    assert!(
        (d_psi_1ms / d_psi_ref - 1.0).abs() < 0.05,
        "|D_ψ| peak {d_psi_1ms} against {d_psi_ref}"
    );
    assert!(
        (clamps_1ms / clamps_ref - 1.0).abs() < 0.1,
        "guard clamps per ms {clamps_1ms} against {clamps_ref}"
    );
}
