//! `ObserverTrial` scores scripted observers whose errors are known: an observer off the truth
//! by a constant, one that chatters around it, fed a synthetic flight.

use nalgebra::{Matrix3, Vector3};
use quadsim_core::{
    AppliedInput, FlatOutput, LogSink, LumpedDisturbance, Measurement, Observer, RangeVec,
    StepRecord, Telemetry, VehicleParams, VehicleState, Wrench,
};
use quadsim_metrics::ObserverTrial;

fn truth(t: f64) -> Vector3<f64> {
    Vector3::new(t.sin(), 2.0 * t.cos(), 0.5)
}

/// Estimates `truth(t) + offset`, or, chattering, `truth(t) ± offset` on alternate updates.
struct Scripted {
    name: &'static str,
    offset: Vector3<f64>,
    chatter: bool,
    updates: u64,
    resets: u64,
    last: Vector3<f64>,
    seen_dt_s: f64,
}

impl Scripted {
    fn new(name: &'static str, offset: Vector3<f64>, chatter: bool) -> Self {
        Self {
            name,
            offset,
            chatter,
            updates: 0,
            resets: 0,
            last: Vector3::zeros(),
            seen_dt_s: 0.0,
        }
    }
}

impl Observer for Scripted {
    fn name(&self) -> &str {
        self.name
    }

    fn reset(&mut self, _vehicle: &VehicleParams, _initial: &Measurement) {
        self.resets += 1;
    }

    fn update(&mut self, dt_s: f64, m: &Measurement, _applied: &AppliedInput) -> Vector3<f64> {
        self.updates += 1;
        self.seen_dt_s = dt_s;
        let sign = if self.chatter && self.updates.is_multiple_of(2) {
            -1.0
        } else {
            1.0
        };
        self.last = truth(m.time_s) + sign * self.offset;
        self.last
    }

    fn estimate(&self) -> Vector3<f64> {
        self.last
    }
}

const DT_S: f64 = 0.001;
const EVERY: u64 = 10;

/// Records 0 ..= 3000 (3 s) at 1 kHz; the trial runs every 10th, scoring after 1 s.
fn trial() -> ObserverTrial {
    let vehicle = VehicleParams::rigid_body(1.0, Matrix3::identity());
    let mut trial = ObserverTrial::new(
        vec![
            Box::new(Scripted::new("offset", Vector3::new(0.1, -0.2, 0.0), false)),
            Box::new(Scripted::new("chatter", Vector3::new(0.3, 0.0, 0.0), true)),
        ],
        vehicle,
        EVERY,
        EVERY as f64 * DT_S,
        1.0,
    );
    let state = VehicleState::at_rest(Vector3::zeros());
    let reference = FlatOutput::stationary(Vector3::zeros(), 0.0);
    let applied = AppliedInput::zero(4);
    for k in 0..=3000u64 {
        let t = k as f64 * DT_S;
        let lumped = LumpedDisturbance {
            acceleration_world: truth(t),
            ..LumpedDisturbance::default()
        };
        trial
            .record(&StepRecord {
                step: k,
                time_s: t,
                state: &state,
                reference: &reference,
                applied: &applied,
                disturbance: &Wrench::default(),
                lumped: &lumped,
                ranges_m: &RangeVec::zeros(0),
                telemetry: &Telemetry::new(),
                estimate: None,
                sensors: None,
            })
            .unwrap();
    }
    trial
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9
}

#[test]
fn a_constant_offset_is_its_own_rms_and_max_and_varies_as_the_truth_does() {
    let scores = trial().scores();
    let s = &scores[0];
    assert_eq!(s.name, "offset");
    // Updates at 10 ms from 1.00 s to 3.00 s: 201 scored.
    assert_eq!(s.samples, 201);
    assert!(
        close(s.rms_error[0], 0.1) && close(s.rms_error[1], 0.2),
        "{s:?}"
    );
    assert!(close(s.rms_error[2], 0.0), "{s:?}");
    assert!(
        close(s.max_error[0], 0.1) && close(s.max_error[1], 0.2),
        "{s:?}"
    );
    // Relative to the truth's RMS over the scored samples.
    let n = 201.0;
    let truth_rms_y = ((0..201)
        .map(|j| truth(1.0 + j as f64 * 0.01).y.powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    assert!(close(s.relative_rms[1], 0.2 / truth_rms_y), "{s:?}");
    // Total variation of the estimate: that of the truth, Σ|Δ sin t| over the scored updates.
    let tv_x: f64 = (1..201)
        .map(|j| {
            let t = 1.0 + j as f64 * 0.01;
            (t.sin() - (t - 0.01).sin()).abs()
        })
        .sum();
    assert!((s.total_variation[0] - tv_x).abs() < 1e-6, "{s:?}");
    assert!(s.update_ns >= 0.0);
}

#[test]
fn a_chattering_estimate_has_the_larger_total_variation() {
    let scores = trial().scores();
    let (offset, chatter) = (&scores[0], &scores[1]);
    assert_eq!(chatter.name, "chatter");
    assert!(close(chatter.rms_error[0], 0.3), "{chatter:?}");
    // Each of the 200 steps between scored updates swings by about 0.6.
    assert!(chatter.total_variation[0] > 100.0, "{chatter:?}");
    assert!(chatter.total_variation[0] > 50.0 * offset.total_variation[0]);
}
