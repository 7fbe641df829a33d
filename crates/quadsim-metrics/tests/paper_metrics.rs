//! The paper's metrics of a synthetic flight whose every figure is known in closed form or by a
//! direct computation here: convergence times, standard deviations, control effort, funnel
//! violations and estimation errors.

use nalgebra::Vector3;
use quadsim_control::FunnelBoundary;
use quadsim_core::telemetry_keys as key;
use quadsim_core::{
    AppliedInput, FlatOutput, LogSink, LumpedDisturbance, RangeVec, StepRecord, Telemetry,
    VehicleState, Wrench,
};
use quadsim_log::Recording;
use quadsim_metrics::{MetricsDefinition, PaperMetrics};

const DT_S: f64 = 0.01;
const STEPS: u64 = 2000; // 0 ..= 20 s
const MASS_KG: f64 = 2.0;
const GRAVITY: f64 = 9.81;

/// The position error of the synthetic flight at `t`: x decays as e^{-t} from 1 m; y is 2 cm
/// off during [4, 4.5) s; z sits on the reference; x jumps to 3 m during [15, 15.05) s.
fn error(t: f64) -> Vector3<f64> {
    let x = if (15.0..15.05).contains(&t) {
        3.0
    } else {
        (-t).exp()
    };
    let y = if (4.0..4.5).contains(&t) { 0.02 } else { 0.0 };
    Vector3::new(x, y, 0.0)
}

fn truth(t: f64) -> f64 {
    t.sin()
}

/// An estimate 0.1 off the truth, 0.5 off inside the transient window [8.9, 12] s.
fn estimate(t: f64) -> f64 {
    truth(t) + if (8.9..=12.0).contains(&t) { 0.5 } else { 0.1 }
}

fn time(k: u64) -> f64 {
    k as f64 * DT_S
}

fn flight() -> Recording {
    flight_of((0..=STEPS).map(time), error)
}

/// A flight sampled at `times` with position error `error(t)`, the estimate and truth above.
fn flight_of(times: impl Iterator<Item = f64>, error: impl Fn(f64) -> Vector3<f64>) -> Recording {
    let mut rec = Recording::new();
    let reference = FlatOutput::stationary(Vector3::new(1.0, 2.0, 3.0), 0.0);
    let mut applied = AppliedInput::zero(4);
    applied.torque_body = Vector3::new(1.0, -2.0, 3.0);
    applied.thrust_n = MASS_KG * GRAVITY + 0.5;
    let mut telemetry = Telemetry::new();
    for (k, t) in times.enumerate() {
        let state = VehicleState::at_rest(reference.position_world + error(t));
        let lumped = LumpedDisturbance {
            acceleration_world: Vector3::new(truth(t), 0.0, 0.0),
            ..LumpedDisturbance::default()
        };
        telemetry.clear();
        telemetry.push(key::POSITION_DISTURBANCE_ESTIMATE[0], estimate(t));
        rec.record(&StepRecord {
            step: k as u64,
            time_s: t,
            state: &state,
            reference: &reference,
            applied: &applied,
            disturbance: &Wrench::default(),
            lumped: &lumped,
            ranges_m: &RangeVec::zeros(0),
            telemetry: &telemetry,
            estimate: None,
            sensors: None,
        })
        .unwrap();
    }
    rec
}

fn funnels() -> [FunnelBoundary; 3] {
    let f = |axis| FunnelBoundary::new(axis, 2.0, 0.5, 2.0, 0.5).unwrap();
    [f('x'), f('y'), f('z')]
}

fn metrics() -> PaperMetrics {
    PaperMetrics::compute(
        &flight(),
        MASS_KG,
        GRAVITY,
        Some(&funnels()),
        &MetricsDefinition::default(),
    )
}

/// The population standard deviation of `f(t)` over the samples with `keep(t)`, two-pass.
fn std_of(f: impl Fn(f64) -> f64, keep: impl Fn(f64) -> bool) -> f64 {
    let xs: Vec<f64> = (0..=STEPS).map(time).filter(|&t| keep(t)).map(f).collect();
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn convergence_times_are_the_last_exits_from_the_settling_band_before_nine_seconds() {
    let m = metrics();
    // x: band 5 % of 1 m; e^{-t} > 0.05 until ln 20 = 2.9957 s, so the last sample is 2.99 s.
    // y: band 1 cm (the floor); 2 cm until 4.49 s. z: never out: 0. The 3 m jump at 15 s is after
    // the 9 s limit.
    assert!(close(m.convergence_time_s[0], 2.99, 1e-9), "{m:?}");
    assert!(close(m.convergence_time_s[1], 4.49, 1e-9), "{m:?}");
    assert_eq!(m.convergence_time_s[2], 0.0);
}

#[test]
fn tracking_spreads_are_taken_after_convergence_with_and_without_the_transient_window() {
    let m = metrics();
    let ex = |t: f64| error(t).x;
    let ey = |t: f64| error(t).y;
    let outside_window = |t: f64| !(8.9..=12.0).contains(&t);
    let after = |t0: f64| move |t: f64| t >= t0 - 1e-12;
    assert!(close(m.tracking_std_m[0], std_of(ex, after(2.99)), 1e-12));
    assert!(close(m.tracking_std_m[1], std_of(ey, after(4.49)), 1e-12));
    assert_eq!(m.tracking_std_m[2], 0.0);
    assert!(m.tracking_std_m[0] > 0.05, "the jump at 15 s counts");
    let ex_no_transient = std_of(ex, |t| after(2.99)(t) && outside_window(t));
    assert!(close(
        m.tracking_std_no_transient_m[0],
        ex_no_transient,
        1e-12
    ));
}

#[test]
fn control_effort_integrates_the_absolute_torques_and_the_thrust_above_the_weight() {
    let e = metrics().control_effort;
    // Constant inputs over 20 s.
    assert!(close(e.q_phi, 20.0, 1e-9), "{e:?}");
    assert!(close(e.q_theta, 40.0, 1e-9), "{e:?}");
    assert!(close(e.q_psi, 60.0, 1e-9), "{e:?}");
    assert!(close(e.q_thrust, 10.0, 1e-9), "{e:?}");
}

#[test]
fn funnel_violations_are_counted_per_record_with_the_first_time_and_axis() {
    let v = metrics().funnel_violations;
    // Only the 3 m jump leaves the funnel (B = 0.5 m after T = 2 s): 15.00 .. 15.04 s.
    assert_eq!(v.count, 5, "{v:?}");
    assert!(close(v.first_time_s.unwrap(), 15.0, 1e-9));
    assert_eq!(v.first_axis, Some('x'));
    assert_eq!(v.axes, vec!['x']);
    let none = PaperMetrics::compute(
        &flight(),
        MASS_KG,
        GRAVITY,
        None,
        &MetricsDefinition::default(),
    );
    assert_eq!(none.funnel_violations.count, 0);
}

#[test]
fn estimation_errors_are_measured_after_the_warm_up_against_the_true_lumped_disturbance() {
    let m = metrics();
    assert_eq!(m.estimation.len(), 1, "only the reported channel");
    let e = &m.estimation[0];
    assert_eq!(e.channel, "position_x");
    let late = |t: f64| t >= 1.0 - 1e-12;
    let window = |t: f64| (8.9..=12.0).contains(&t);
    let rms = |f: &dyn Fn(f64) -> f64, keep: &dyn Fn(f64) -> bool| {
        let xs: Vec<f64> = (0..=STEPS).map(time).filter(|&t| keep(t)).map(f).collect();
        (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt()
    };
    let err = |t: f64| estimate(t) - truth(t);
    assert!(close(e.rms, rms(&err, &late), 1e-12), "{e:?}");
    assert!(close(e.max, 0.5, 1e-12), "{e:?}");
    assert!(close(e.true_rms, rms(&truth, &late), 1e-12), "{e:?}");
    let quiet = |t: f64| late(t) && !window(t);
    assert!(close(e.rms_no_transient, 0.1, 1e-12), "{e:?}");
    assert!(close(e.true_rms_no_transient, rms(&truth, &quiet), 1e-12));
    assert!(close(e.relative_rms(), e.rms / e.true_rms, 0.0));
}

#[test]
fn an_empty_recording_has_no_spread_and_no_effort() {
    let m = PaperMetrics::compute(
        &Recording::new(),
        MASS_KG,
        GRAVITY,
        Some(&funnels()),
        &MetricsDefinition::default(),
    );
    assert_eq!(m.convergence_time_s, [0.0; 3]);
    assert!(m.tracking_std_m.iter().all(|s| s.is_nan()));
    assert_eq!(m.control_effort.q_phi, 0.0);
    assert_eq!(m.funnel_violations.count, 0);
    assert!(m.estimation.is_empty());
}

#[test]
fn an_error_on_the_band_is_settled_and_nine_seconds_is_not_before_nine_seconds() {
    // x starts at 2 m (band 25 %: 0.5 m, exact in binary after the reference is added and taken
    // away again) and sits exactly on the band from 2 s; it is out of the band at exactly 9 s and
    // 9.5 s, which the definition ("before 9 s") leaves out.
    let times = [0.0, 1.0, 2.0, 3.0, 9.0, 9.5];
    let rec = flight_of(times.into_iter(), |t| {
        let x = match t {
            0.0 => 2.0,
            1.0 | 9.0 | 9.5 => 1.0,
            _ => 0.5,
        };
        Vector3::new(x, 0.0, 0.0)
    });
    let def = MetricsDefinition {
        settle_fraction: 0.25,
        ..MetricsDefinition::default()
    };
    let m = PaperMetrics::compute(&rec, MASS_KG, GRAVITY, None, &def);
    assert_eq!(m.convergence_time_s[0], 1.0, "{m:?}");
}

#[test]
fn a_flight_shorter_than_the_observer_warm_up_has_no_estimation_figures() {
    // Telemetry reported, but every sample is before estimation_after_s = 1 s.
    let rec = flight_of((0..50).map(time), error);
    let m = PaperMetrics::compute(&rec, MASS_KG, GRAVITY, None, &MetricsDefinition::default());
    assert!(m.estimation.is_empty(), "{:?}", m.estimation);
}
