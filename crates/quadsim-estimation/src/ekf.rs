//! [`Ekf`]: the error-state extended Kalman filter.

mod covariance;
mod nominal;
mod params;

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};
use quadsim_core::{Estimate, Measurement, OutOfRange, SplitMix64, VehicleState};
use quadsim_sensors::{ImuReading, PositionReading, SensorReadings, SensorSuiteParams};

use crate::ring::Ring;
use crate::{Estimator, EstimatorError};
use covariance::{BA, BB, BG, Covariance, N, P, TH, V};
use nominal::Nominal;
pub use params::EkfParams;

/// An error-state EKF on 16 states: position, velocity, attitude (error as a small rotation in
/// the world frame), gyroscope bias, accelerometer bias, barometer bias.
///
/// - **Propagation**: every IMU sample moves the nominal state (`ṗ = v`, `v̇ = R (f − b_a) + g`,
///   `Ṙ = R [ω − b_g]×`); the covariance follows at [`EkfParams::covariance_rate_hz`] with the
///   mean specific force of the interval, process noise from the IMU's white-noise densities and
///   bias random walks (and the barometer's drift).
/// - **Updates**: position and (GNSS) velocity, attitude (motion capture), barometric altitude
///   (`z + b_baro`) and the magnetic field in the body frame (`Rᵀ m`), each with the noise its
///   sensor is configured with; the correction is injected into the nominal state and the error
///   reset.
/// - **Delays**: the filter runs `L` physics steps behind the present (`L` the latest latency
///   among the sensors, in whole IMU samples); a measurement is fused when the filter reaches the
///   time it was taken, and the state is carried to the present by the IMU samples since,
///   re-integrated after every correction (a few a second; between them the present state
///   advances by one sample a step).
///
/// Fixed memory: the IMU samples and measurements in flight wait in rings sized at construction.
#[derive(Debug, Clone)]
pub struct Ekf {
    setup: Setup,
    horizon: Horizon,
    queues: Queues,
    // The present.
    output: Nominal,
    output_step: u64,
    step: u64,
    rates_body: Vector3<f64>,
    rates_alpha: f64,
    estimate: Estimate,
    rng: SplitMix64,
}

/// What the filter was built with, and what it derived from that once.
#[derive(Debug, Clone)]
struct Setup {
    params: EkfParams,
    sensors: SensorSuiteParams,
    dt_s: f64,
    lag_steps: u64,
    q_per_s: SVector<f64, N>,
    p0: SVector<f64, N>,
    cov_every: u32,
}

/// The filter at its horizon, `lag_steps` behind the present.
#[derive(Debug, Clone)]
struct Horizon {
    nominal: Nominal,
    covariance: Covariance,
    step: u64,
    /// The IMU samples since the covariance last moved.
    pending: PendingImu,
}

/// The IMU samples the covariance has not yet been propagated over.
#[derive(Debug, Clone, Copy)]
struct PendingImu {
    dt_s: f64,
    force_sum: Vector3<f64>,
    samples: u32,
}

impl PendingImu {
    const NONE: PendingImu = PendingImu {
        dt_s: 0.0,
        force_sum: Vector3::new(0.0, 0.0, 0.0),
        samples: 0,
    };
}

/// What waits for the filter to reach the time it was taken.
#[derive(Debug, Clone)]
struct Queues {
    imu: Ring<(u64, ImuReading)>,
    positions: Ring<(u64, PositionReading)>,
    barometer: Ring<(u64, f64)>,
    magnetometer: Ring<(u64, Vector3<f64>)>,
}

impl Queues {
    fn dropped(&self) -> u64 {
        self.imu.dropped()
            + self.positions.dropped()
            + self.barometer.dropped()
            + self.magnetometer.dropped()
    }

    fn clear(&mut self) {
        self.imu.clear();
        self.positions.clear();
        self.barometer.clear();
        self.magnetometer.clear();
    }
}

fn zero_imu() -> ImuReading {
    ImuReading {
        rates_body: Vector3::zeros(),
        specific_force_body: Vector3::zeros(),
    }
}

/// The process noise per second and the prior covariance's diagonal, from the sensors' noise
/// and the filter's initial uncertainty.
fn noise_and_prior(
    params: &EkfParams,
    sensors: &SensorSuiteParams,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let (g, a) = (&sensors.imu.gyroscope, &sensors.imu.accelerometer);
    let mut q = SVector::<f64, N>::zeros();
    let mut p0 = SVector::<f64, N>::zeros();
    let accel_q = a.noise_density.powi(2) + params.extra_accel_noise.powi(2);
    for i in 0..3 {
        q[V + i] = accel_q;
        q[TH + i] = g.noise_density.powi(2);
        q[BG + i] = g.bias_random_walk.powi(2);
        q[BA + i] = a.bias_random_walk.powi(2);
        p0[P + i] = params.initial_sigma_position_m.powi(2);
        p0[V + i] = params.initial_sigma_velocity_m_s.powi(2);
        p0[TH + i] = params.initial_sigma_attitude_rad.powi(2);
        p0[BG + i] = g.turn_on_bias_sigma.powi(2);
        p0[BA + i] = a.turn_on_bias_sigma.powi(2);
    }
    if let Some(b) = &sensors.barometer {
        q[BB] = b.bias_random_walk_m.powi(2);
        p0[BB] = b.turn_on_bias_sigma_m.powi(2);
    }
    (q, p0)
}

impl Ekf {
    /// A filter for the sensors of `sensors` on a simulation stepped every `dt_s`.
    pub fn new(
        params: &EkfParams,
        sensors: &SensorSuiteParams,
        dt_s: f64,
    ) -> Result<Self, EstimatorError> {
        params.validate().map_err(EstimatorError::OutOfRange)?;
        sensors.validate().map_err(EstimatorError::Sensor)?;
        OutOfRange::positive("dt_s", dt_s).map_err(EstimatorError::OutOfRange)?;
        let div = sensors.imu_divider;
        let imu_dt_s = dt_s * div as f64;
        let lag_steps = sensors.max_latency_steps(dt_s).div_ceil(div) * div;
        let imu_slots = (lag_steps / div) as usize + 2;
        let slots = |rate_hz: f64| ((lag_steps as f64 * dt_s * rate_hz).ceil() as usize) + 2;
        let cov_every =
            quadsim_core::PeriodSteps::of(params.covariance_rate_hz, imu_dt_s).nearest() as u32;

        let (q, p0) = noise_and_prior(params, sensors);
        let rates_alpha = if params.rates_cutoff_hz > 0.0 {
            let tau = 1.0 / (2.0 * std::f64::consts::PI * params.rates_cutoff_hz);
            imu_dt_s / (tau + imu_dt_s)
        } else {
            1.0
        };
        let nominal = Nominal {
            position_world: Vector3::zeros(),
            velocity_world: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            gyro_bias_body: Vector3::zeros(),
            accel_bias_body: Vector3::zeros(),
            barometer_bias_m: 0.0,
        };
        let no_position = PositionReading {
            measured_at_s: 0.0,
            position_world: Vector3::zeros(),
            velocity_world: None,
            attitude: None,
        };
        Ok(Self {
            setup: Setup {
                params: *params,
                sensors: *sensors,
                dt_s,
                lag_steps,
                q_per_s: q,
                p0,
                cov_every,
            },
            horizon: Horizon {
                nominal,
                covariance: Covariance {
                    p: SMatrix::from_diagonal(&p0),
                },
                step: 0,
                pending: PendingImu::NONE,
            },
            queues: Queues {
                imu: Ring::new(imu_slots, (0, zero_imu())),
                positions: Ring::new(
                    sensors.position.map_or(1, |p| slots(p.rate_hz)),
                    (0, no_position),
                ),
                barometer: Ring::new(sensors.barometer.map_or(1, |b| slots(b.rate_hz)), (0, 0.0)),
                magnetometer: Ring::new(
                    sensors.magnetometer.map_or(1, |m| slots(m.rate_hz)),
                    (0, Vector3::zeros()),
                ),
            },
            output: nominal,
            output_step: 0,
            step: 0,
            rates_body: Vector3::zeros(),
            rates_alpha,
            estimate: Estimate::at(Vector3::zeros()),
            rng: SplitMix64::stream(params.seed, quadsim_core::stream_ids::EKF),
        })
    }

    /// How many physics steps the filter's horizon is behind the present.
    pub fn lag_steps(&self) -> u64 {
        self.setup.lag_steps
    }

    /// Measurements and IMU samples dropped because a ring was full (0 unless the sensors
    /// deliver faster than they were declared).
    pub fn dropped(&self) -> u64 {
        self.queues.dropped()
    }

    fn normal3(&mut self, sigma: f64) -> Vector3<f64> {
        Vector3::new(self.rng.normal(), self.rng.normal(), self.rng.normal()) * sigma
    }

    /// Brings the covariance up to the filter's nominal state.
    fn flush_covariance(&mut self) {
        if self.horizon.pending.samples == 0 {
            return;
        }
        let f_mean = self.horizon.pending.force_sum / self.horizon.pending.samples as f64;
        let r = *self.horizon.nominal.attitude.to_rotation_matrix().matrix();
        self.horizon.covariance.propagate(
            &r,
            &f_mean,
            &self.setup.q_per_s,
            self.horizon.pending.dt_s,
        );
        self.horizon.pending = PendingImu::NONE;
    }

    /// The filter moves to `step` on the IMU sample that covers the interval up to it.
    fn advance_filter(&mut self, step: u64, imu: &ImuReading) {
        let dt = (step - self.horizon.step) as f64 * self.setup.dt_s;
        self.horizon.pending.force_sum += self.horizon.nominal.specific_force_body(imu);
        self.horizon.nominal.propagate(imu, dt);
        self.horizon.pending.dt_s += dt;
        self.horizon.pending.samples += 1;
        self.horizon.step = step;
        if self.horizon.pending.samples >= self.setup.cov_every {
            self.flush_covariance();
        }
    }

    fn inject(&mut self, dx: &SVector<f64, N>) {
        let n = &mut self.horizon.nominal;
        n.position_world += dx.fixed_rows::<3>(P);
        n.velocity_world += dx.fixed_rows::<3>(V);
        n.attitude =
            UnitQuaternion::from_scaled_axis(dx.fixed_rows::<3>(TH).into_owned()) * n.attitude;
        n.gyro_bias_body += dx.fixed_rows::<3>(BG);
        n.accel_bias_body += dx.fixed_rows::<3>(BA);
        n.barometer_bias_m += dx[BB];
        self.estimate.updates += 1;
    }

    fn fuse<const M: usize>(
        &mut self,
        y: SVector<f64, M>,
        h: SMatrix<f64, M, N>,
        r: SMatrix<f64, M, M>,
    ) -> Option<f64> {
        let (dx, nis) = self.horizon.covariance.update(&y, &h, &r)?;
        self.inject(&dx);
        Some(nis)
    }

    fn fuse_block(&mut self, offset: usize, y: Vector3<f64>, r: Matrix3<f64>) -> Option<f64> {
        let (dx, nis) = self.horizon.covariance.update_block(offset, &y, &r)?;
        self.inject(&dx);
        Some(nis)
    }

    fn fuse_position(&mut self, reading: &PositionReading) {
        let Some(params) = self.setup.sensors.position else {
            return;
        };
        let y = reading.position_world - self.horizon.nominal.position_world;
        let r = Matrix3::from_diagonal(&Vector3::new(
            params.sigma_horizontal_m.powi(2),
            params.sigma_horizontal_m.powi(2),
            params.sigma_vertical_m.powi(2),
        ));
        if let Some(nis) = self.fuse_block(P, y, r) {
            self.estimate.innovation_position_m = y;
            self.estimate.nis_position = nis;
        }
        if let Some(velocity) = reading.velocity_world {
            let y = velocity - self.horizon.nominal.velocity_world;
            let r = Matrix3::identity() * params.sigma_velocity_m_s.powi(2);
            if self.fuse_block(V, y, r).is_some() {
                self.estimate.innovation_velocity_m_s = y;
            }
        }
        if let (Some(attitude), Some(sigma)) = (reading.attitude, params.sigma_attitude_rad) {
            let y = (attitude * self.horizon.nominal.attitude.inverse()).scaled_axis();
            let r = Matrix3::identity() * sigma.powi(2);
            if self.fuse_block(TH, y, r).is_some() {
                self.estimate.innovation_attitude_rad = y;
            }
        }
    }

    fn fuse_barometer(&mut self, altitude_m: f64) {
        let Some(params) = self.setup.sensors.barometer else {
            return;
        };
        let y = SVector::<f64, 1>::new(
            altitude_m
                - self.horizon.nominal.position_world.z
                - self.horizon.nominal.barometer_bias_m,
        );
        let mut h = SMatrix::<f64, 1, N>::zeros();
        h[(0, P + 2)] = 1.0;
        h[(0, BB)] = 1.0;
        let r = SMatrix::<f64, 1, 1>::new(params.sigma_m.powi(2));
        if self.fuse(y, h, r).is_some() {
            self.estimate.innovation_barometer_m = y[0];
        }
    }

    fn fuse_magnetometer(&mut self, field_body: &Vector3<f64>) {
        let Some(params) = self.setup.sensors.magnetometer else {
            return;
        };
        let m = params.field_world_gauss;
        let r_t = self
            .horizon
            .nominal
            .attitude
            .to_rotation_matrix()
            .matrix()
            .transpose();
        let y = field_body - r_t * m;
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, TH)
            .copy_from(&(r_t * m.cross_matrix()));
        let period = quadsim_sensors::steps_per_sample(params.rate_hz, self.setup.dt_s) as f64
            * self.setup.dt_s;
        let r = Matrix3::identity() * params.sigma_gauss(period).powi(2);
        if self.fuse(y, h, r).is_some() {
            self.estimate.innovation_magnetometer_gauss = y;
        }
    }

    /// Fuses every waiting measurement taken at or before the filter's horizon; true when any
    /// was.
    fn fuse_due(&mut self) -> bool {
        let due = |front: Option<u64>, horizon: u64| front.is_some_and(|s| s <= horizon);
        let mut fused = false;
        while due(
            self.queues.positions.front().map(|x| x.0),
            self.horizon.step,
        ) {
            let (_, reading) = self.queues.positions.pop().expect("checked");
            self.flush_covariance();
            self.fuse_position(&reading);
            fused = true;
        }
        while due(
            self.queues.barometer.front().map(|x| x.0),
            self.horizon.step,
        ) {
            let (_, altitude) = self.queues.barometer.pop().expect("checked");
            self.flush_covariance();
            self.fuse_barometer(altitude);
            fused = true;
        }
        while due(
            self.queues.magnetometer.front().map(|x| x.0),
            self.horizon.step,
        ) {
            let (_, field) = self.queues.magnetometer.pop().expect("checked");
            self.flush_covariance();
            self.fuse_magnetometer(&field);
            fused = true;
        }
        fused
    }

    fn report(&mut self) {
        let e = &mut self.estimate;
        let n = &self.horizon.nominal;
        let p = &self.horizon.covariance.p;
        e.horizon_step = self.horizon.step;
        e.horizon_time_s = self.horizon.step as f64 * self.setup.dt_s;
        e.position_world = n.position_world;
        e.velocity_world = n.velocity_world;
        e.attitude = n.attitude;
        e.position_covariance = p.fixed_view::<3, 3>(P, P).into_owned();
        e.velocity_covariance = p.fixed_view::<3, 3>(V, V).into_owned();
        e.sigma_attitude_rad = Vector3::from_fn(|i, _| p[(TH + i, TH + i)].max(0.0).sqrt());
        e.gyro_bias_body = n.gyro_bias_body;
        e.accel_bias_body = n.accel_bias_body;
        e.barometer_bias_m = n.barometer_bias_m;
    }

    /// The present state: the filter's, carried through the IMU samples after its horizon.
    fn repropagate_output(&mut self) {
        self.output = self.horizon.nominal;
        let mut last = self.horizon.step;
        for i in 0..self.queues.imu.len() {
            let (step, imu) = *self.queues.imu.get(i).expect("in range");
            self.output
                .propagate(&imu, (step - last) as f64 * self.setup.dt_s);
            last = step;
        }
        self.output_step = last;
    }
}

impl Estimator for Ekf {
    fn name(&self) -> &str {
        "ekf"
    }

    fn reset(&mut self, initial: &VehicleState) {
        self.rng = SplitMix64::stream(self.setup.params.seed, quadsim_core::stream_ids::EKF);
        let dp = self.normal3(self.setup.params.initial_sigma_position_m);
        let dv = self.normal3(self.setup.params.initial_sigma_velocity_m_s);
        let dth = self.normal3(self.setup.params.initial_sigma_attitude_rad);
        self.horizon.nominal = Nominal {
            position_world: initial.position_world + dp,
            velocity_world: initial.velocity_world + dv,
            attitude: UnitQuaternion::from_scaled_axis(dth) * initial.attitude,
            gyro_bias_body: Vector3::zeros(),
            accel_bias_body: Vector3::zeros(),
            barometer_bias_m: 0.0,
        };
        self.horizon.covariance = Covariance {
            p: SMatrix::from_diagonal(&self.setup.p0),
        };
        self.horizon.step = 0;
        self.horizon.pending = PendingImu::NONE;
        self.queues.clear();
        self.output = self.horizon.nominal;
        self.output_step = 0;
        self.step = 0;
        self.rates_body = initial.rates_body;
        self.estimate = Estimate::at(self.horizon.nominal.position_world);
        self.report();
    }

    fn update(&mut self, readings: &SensorReadings) {
        let k = readings.step;
        self.step = k;
        if let Some(p) = readings.position {
            let measured = (p.measured_at_s / self.setup.dt_s).round() as u64;
            self.queues.positions.push((measured, p));
        }
        if let Some(b) = readings.barometer_m {
            self.queues.barometer.push((k, b));
        }
        if let Some(m) = readings.magnetometer_body_gauss {
            self.queues.magnetometer.push((k, m));
        }
        let Some(imu) = readings.imu else {
            return;
        };
        // The sample at step 0 covers the interval before the run: nothing to propagate.
        if k > 0 {
            self.queues.imu.push((k, imu));
        }
        let corrected_before = self.estimate.updates;
        let mut moved = false;
        while let Some(&(step, sample)) = self.queues.imu.front() {
            if step + self.setup.lag_steps > k {
                break;
            }
            self.queues.imu.pop();
            self.advance_filter(step, &sample);
            self.fuse_due();
            moved = true;
        }
        if moved {
            self.report();
        }
        if self.estimate.updates != corrected_before {
            self.repropagate_output();
        } else if k > self.output_step {
            self.output
                .propagate(&imu, (k - self.output_step) as f64 * self.setup.dt_s);
            self.output_step = k;
        }
        let rates = imu.rates_body - self.output.gyro_bias_body;
        self.rates_body += (rates - self.rates_body) * self.rates_alpha;
    }

    fn measurement(&self) -> Measurement {
        Measurement::new(
            self.step as f64 * self.setup.dt_s,
            VehicleState {
                position_world: self.output.position_world,
                velocity_world: self.output.velocity_world,
                attitude: self.output.attitude,
                rates_body: self.rates_body,
            },
        )
    }

    fn estimate(&self) -> &Estimate {
        &self.estimate
    }
}
