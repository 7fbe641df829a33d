//! Several position-level observers run side by side on one flight (the paper's Case 3): each is
//! fed the same measurements and applied inputs at the control rate and scored against the true
//! lumped disturbance the simulator records.

use std::time::Instant;

use nalgebra::Vector3;
use quadsim_core::{
    AppliedInput, LogError, LogSink, Measurement, Observer, StepRecord, VehicleParams,
};
use serde::Serialize;

/// How one observer did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObserverScore {
    /// The observer's name.
    pub name: String,
    /// RMS of `D̂_p − D_p` per axis after the warm-up, m/s².
    pub rms_error: [f64; 3],
    /// Largest `|D̂_p − D_p|` per axis after the warm-up, m/s².
    pub max_error: [f64; 3],
    /// RMS error over the RMS of the truth, per axis.
    pub relative_rms: [f64; 3],
    /// Total variation `Σ|D̂_k − D̂_{k−1}|` of the estimate per axis after the warm-up, m/s²
    /// (smoothness: chattering estimates have a large one).
    pub total_variation: [f64; 3],
    /// Mean wall time of one `update`, ns.
    pub update_ns: f64,
    /// Updates scored.
    pub samples: u64,
}

struct Trial {
    observer: Box<dyn Observer>,
    sum_sq: Vector3<f64>,
    max: Vector3<f64>,
    tv: Vector3<f64>,
    last: Option<Vector3<f64>>,
    nanos: u128,
    updates: u64,
}

/// A [`LogSink`] running observers on the records of a flight.
pub struct ObserverTrial {
    trials: Vec<Trial>,
    vehicle: VehicleParams,
    every: u64,
    dt_s: f64,
    warm_up_s: f64,
    previous: Option<AppliedInput>,
    truth_sq: Vector3<f64>,
    samples: u64,
}

impl std::fmt::Debug for ObserverTrial {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObserverTrial")
            .field("observers", &self.trials.len())
            .finish()
    }
}

impl ObserverTrial {
    /// Runs `observers` every `every` physics steps of `dt_s` control period each, scoring after
    /// `warm_up_s`.
    pub fn new(
        observers: Vec<Box<dyn Observer>>,
        vehicle: VehicleParams,
        every: u64,
        dt_s: f64,
        warm_up_s: f64,
    ) -> Self {
        Self {
            trials: observers
                .into_iter()
                .map(|observer| Trial {
                    observer,
                    sum_sq: Vector3::zeros(),
                    max: Vector3::zeros(),
                    tv: Vector3::zeros(),
                    last: None,
                    nanos: 0,
                    updates: 0,
                })
                .collect(),
            vehicle,
            every: every.max(1),
            dt_s,
            warm_up_s,
            previous: None,
            truth_sq: Vector3::zeros(),
            samples: 0,
        }
    }

    /// The scores so far.
    pub fn scores(&self) -> Vec<ObserverScore> {
        let n = self.samples.max(1) as f64;
        let truth_rms = (self.truth_sq / n).map(f64::sqrt);
        self.trials
            .iter()
            .map(|t| {
                let rms = (t.sum_sq / n).map(f64::sqrt);
                ObserverScore {
                    name: t.observer.name().to_string(),
                    rms_error: rms.into(),
                    max_error: t.max.into(),
                    relative_rms: [0, 1, 2].map(|i| rms[i] / truth_rms[i].max(1e-12)),
                    total_variation: t.tv.into(),
                    update_ns: t.nanos as f64 / t.updates.max(1) as f64,
                    samples: self.samples,
                }
            })
            .collect()
    }
}

impl LogSink for ObserverTrial {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        if !r.step.is_multiple_of(self.every) {
            return Ok(());
        }
        let m = Measurement {
            time_s: r.time_s,
            state: *r.state,
            ranges_m: *r.ranges_m,
        };
        let Some(previous) = self.previous.replace(*r.applied) else {
            for t in &mut self.trials {
                t.observer.reset(&self.vehicle, &m);
            }
            return Ok(());
        };
        let scored = r.time_s >= self.warm_up_s;
        let truth = r.lumped.acceleration_world;
        if scored {
            self.truth_sq += truth.component_mul(&truth);
            self.samples += 1;
        }
        for t in &mut self.trials {
            let start = Instant::now();
            let estimate = t.observer.update(self.dt_s, &m, &previous);
            t.nanos += start.elapsed().as_nanos();
            t.updates += 1;
            if scored {
                let e = estimate - truth;
                t.sum_sq += e.component_mul(&e);
                t.max = t.max.sup(&e.abs());
                if let Some(last) = t.last {
                    t.tv += (estimate - last).abs();
                }
                t.last = Some(estimate);
            }
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), LogError> {
        Ok(())
    }
}
