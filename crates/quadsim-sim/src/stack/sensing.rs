//! [`Sensing`]: the sensors a run's vehicle carries and the estimator between them and the
//! controller; [`EstimationSummary`]: how well it estimated.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{Estimate, OutOfRange, STANDARD_GRAVITY_M_S2, SplitMix64, VehicleState};
use quadsim_estimation::{Ekf, EkfParams, Estimator};
use quadsim_sensors::{SensorSuite, SensorSuiteParams};
use serde::Serialize;

use crate::SimError;

/// What the controller flies on when it does not see the truth: the vehicle's sensors, the EKF
/// that fuses them (or an estimator of your own, [`crate::SimulationBuilder::estimator`]), and
/// the range finder's noise.
///
/// Without a `Sensing` (the paper's worlds), the controller sees the true state (the "truth
/// estimator"), plus whatever [`crate::stack::StackFaults`] inject.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensing {
    /// The sensors.
    pub sensors: SensorSuiteParams,
    /// The filter's own settings.
    pub ekf: EkfParams,
    /// White noise on each range-finder beam, m (0: exact ranges).
    pub range_noise_std_m: f64,
}

impl Sensing {
    /// Checks every parameter, naming the field as this struct does (`sensors.imu_divider`,
    /// `ekf.covariance_rate_hz`, `range_noise_std_m`).
    pub fn validate(&self) -> Result<(), OutOfRange> {
        self.sensors.validate().map_err(|e| e.within("sensors"))?;
        self.ekf.validate().map_err(|e| e.within("ekf"))?;
        OutOfRange::non_negative("range_noise_std_m", self.range_noise_std_m)
    }
}

/// How well a run's estimator did: the estimation error against the truth and its consistency
/// with the covariance it claimed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EstimationSummary {
    /// The estimator's name.
    pub estimator: &'static str,
    /// RMS of `|p̂ − p|` of what the controller saw (the present estimate), m.
    pub rms_position_error_m: f64,
    /// Largest `|p̂ − p|` of what the controller saw, m.
    pub max_position_error_m: f64,
    /// RMS of `|v̂ − v|` of what the controller saw, m/s.
    pub rms_velocity_error_m_s: f64,
    /// Mean normalised estimation error squared of the position at the filter's horizon
    /// (3 for a consistent filter), over the run after its first second (sampled every tenth
    /// physics step).
    pub mean_nees_position: f64,
    /// The same for the velocity.
    pub mean_nees_velocity: f64,
    /// Samples behind the NEES means.
    pub nees_samples: u64,
}

/// The sensing chain of a running simulation.
pub(crate) struct SensingState {
    pub(crate) range_noise_std_m: f64,
    suite: SensorSuite,
    estimator: Box<dyn Estimator>,
    estimator_name: &'static str,
    previous: Option<(Vector3<f64>, UnitQuaternion<f64>)>,
    /// The true states of the last steps, indexed by step modulo its length.
    truth: Vec<VehicleState>,
    range_rng: SplitMix64,
    dt_s: f64,
    stats: Stats,
    readings: quadsim_core::SensorRecord,
    /// What the estimator gives the controller now (taken once per step).
    seen: VehicleState,
}

#[derive(Debug, Clone, Copy, Default)]
struct Stats {
    sq_position: f64,
    sq_velocity: f64,
    max_position: f64,
    count: u64,
    nees_position: f64,
    nees_velocity: f64,
    nees_count: u64,
}

/// The NEES of `error` under `covariance` (`None` when it is singular).
fn nees(error: &Vector3<f64>, covariance: &nalgebra::Matrix3<f64>) -> Option<f64> {
    let inv = covariance.try_inverse()?;
    Some((error.transpose() * inv * error)[(0, 0)])
}

impl SensingState {
    /// The chain for `sensing` on a run stepped every `dt_s` (the EKF unless `estimator` is
    /// given), reset to `initial`.
    pub(crate) fn new(
        sensing: &Sensing,
        estimator: Option<Box<dyn Estimator>>,
        dt_s: f64,
        initial: &VehicleState,
    ) -> Result<Self, SimError> {
        sensing.validate().map_err(|e| e.within("sensing"))?;
        let suite =
            SensorSuite::new(&sensing.sensors, dt_s).map_err(|e| e.within("sensing.sensors"))?;
        let mut estimator = match estimator {
            Some(e) => e,
            None => Box::new(Ekf::new(&sensing.ekf, &sensing.sensors, dt_s)?),
        };
        estimator.reset(initial);
        let seen = estimator.measurement().state;
        let name = match estimator.name() {
            "ekf" => "ekf",
            _ => "custom",
        };
        let history = sensing.sensors.max_latency_steps(dt_s) as usize
            + sensing.sensors.imu_divider as usize
            + 2;
        Ok(Self {
            range_noise_std_m: sensing.range_noise_std_m,
            suite,
            estimator,
            estimator_name: name,
            previous: None,
            truth: vec![*initial; history],
            range_rng: SplitMix64::stream(
                sensing.sensors.seed,
                quadsim_core::stream_ids::RANGE_FINDER,
            ),
            dt_s,
            stats: Stats::default(),
            readings: quadsim_core::SensorRecord::default(),
            seen,
        })
    }

    /// One physics step at `step` with the true state `truth`: the sensors read it (the specific
    /// force from the velocity change over the step that led here), the estimator is updated,
    /// and the statistics take the estimate.
    pub(crate) fn step(&mut self, step: u64, truth: &VehicleState) {
        let slot = step as usize % self.truth.len();
        self.truth[slot] = *truth;
        let gravity = Vector3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2);
        let specific_force_body = match self.previous {
            Some((v0, q0)) => {
                q0.inverse_transform_vector(&((truth.velocity_world - v0) / self.dt_s - gravity))
            }
            // Before the first step: at rest or in steady flight, no acceleration.
            None => truth.attitude.inverse_transform_vector(&(-gravity)),
        };
        self.previous = Some((truth.velocity_world, truth.attitude));
        let readings = self.suite.step(truth, &specific_force_body);
        self.estimator.update(&readings);
        let r = &mut self.readings;
        if let Some(imu) = readings.imu {
            r.gyro_rates_body = imu.rates_body;
            r.accel_specific_force_body = imu.specific_force_body;
        }
        if let Some(p) = readings.position {
            r.position_world = Some(p.position_world);
            r.position_measured_at_s = p.measured_at_s;
            r.velocity_world = p.velocity_world;
        }
        if let Some(b) = readings.barometer_m {
            r.barometer_m = Some(b);
        }
        if let Some(m) = readings.magnetometer_body_gauss {
            r.magnetometer_body_gauss = Some(m);
        }
        self.seen = self.estimator.measurement().state;
        let seen = self.seen;
        let dp = (seen.position_world - truth.position_world).norm();
        let s = &mut self.stats;
        s.sq_position += dp * dp;
        s.sq_velocity += (seen.velocity_world - truth.velocity_world).norm_squared();
        s.max_position = s.max_position.max(dp);
        s.count += 1;
        let e = self.estimator.estimate();
        let horizon_time = e.horizon_step as f64 * self.dt_s;
        // The NEES every tenth step (two 3 × 3 inversions: a tenth of their cost per step).
        if step.is_multiple_of(10)
            && horizon_time >= 1.0
            && step - e.horizon_step < self.truth.len() as u64
        {
            let h = &self.truth[e.horizon_step as usize % self.truth.len()];
            if let (Some(np), Some(nv)) = (
                nees(
                    &(e.position_world - h.position_world),
                    &e.position_covariance,
                ),
                nees(
                    &(e.velocity_world - h.velocity_world),
                    &e.velocity_covariance,
                ),
            ) {
                s.nees_position += np;
                s.nees_velocity += nv;
                s.nees_count += 1;
            }
        }
    }

    /// What the controller sees now.
    pub(crate) fn measured_state(&self) -> VehicleState {
        self.seen
    }

    /// The sensors' latest readings.
    pub(crate) fn readings(&self) -> &quadsim_core::SensorRecord {
        &self.readings
    }

    /// The estimator's latest report.
    pub(crate) fn estimate(&self) -> &Estimate {
        self.estimator.estimate()
    }

    /// Adds the range finder's noise to `ranges_m` (each beam kept in `[0, max]`).
    pub(crate) fn noisy_ranges(&mut self, ranges_m: &mut quadsim_core::RangeVec, max_m: f64) {
        if self.range_noise_std_m == 0.0 {
            return;
        }
        for r in ranges_m.as_mut_slice().iter_mut() {
            *r = (*r + self.range_noise_std_m * self.range_rng.normal()).clamp(0.0, max_m);
        }
    }

    pub(crate) fn summary(&self) -> EstimationSummary {
        let s = &self.stats;
        let n = s.count.max(1) as f64;
        let m = s.nees_count.max(1) as f64;
        EstimationSummary {
            estimator: self.estimator_name,
            rms_position_error_m: (s.sq_position / n).sqrt(),
            max_position_error_m: s.max_position,
            rms_velocity_error_m_s: (s.sq_velocity / n).sqrt(),
            mean_nees_position: s.nees_position / m,
            mean_nees_velocity: s.nees_velocity / m,
            nees_samples: s.nees_count,
        }
    }
}
