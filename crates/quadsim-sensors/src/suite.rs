//! [`SensorSuite`]: the sensors a vehicle carries, stepped together with the physics.

use nalgebra::Vector3;
use quadsim_core::{OutOfRange, SplitMix64, VehicleState};

use crate::{
    Barometer, BarometerParams, Imu, ImuParams, ImuReading, Magnetometer, MagnetometerParams,
    PositionReading, PositionSensor, PositionSensorParams,
};

/// What a vehicle carries: an IMU, and optionally a position sensor, a barometer and a
/// magnetometer, each with its own parameters and seed, plus a seed for the whole suite (mixed
/// into each sensor's, so that one number draws a new realisation of every sensor).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorSuiteParams {
    /// The IMU (sampled every `imu_divider` physics steps).
    pub imu: ImuParams,
    /// Physics steps per IMU sample (1: the physics rate).
    pub imu_divider: u64,
    /// Motion capture or GNSS.
    pub position: Option<PositionSensorParams>,
    /// A barometric altimeter.
    pub barometer: Option<BarometerParams>,
    /// A magnetometer.
    pub magnetometer: Option<MagnetometerParams>,
    /// Seed of the suite, mixed into each sensor's.
    pub seed: u64,
}

impl Default for SensorSuiteParams {
    /// The ADIS16448 IMU at the physics rate, nothing else.
    fn default() -> Self {
        Self {
            imu: ImuParams::ADIS16448,
            imu_divider: 1,
            position: None,
            barometer: None,
            magnetometer: None,
            seed: 0,
        }
    }
}

impl SensorSuiteParams {
    /// Checks every sensor's parameters.
    /// Fields are named as in this struct (`imu.gyroscope.range`, `imu_divider`).
    pub fn validate(&self) -> Result<(), OutOfRange> {
        self.imu.validate().map_err(|e| e.within("imu"))?;
        OutOfRange::check(
            "imu_divider",
            self.imu_divider,
            (1..=1000).contains(&self.imu_divider),
            "1 to 1000 physics steps per sample",
        )?;
        if let Some(p) = &self.position {
            p.validate().map_err(|e| e.within("position"))?;
        }
        if let Some(b) = &self.barometer {
            b.validate().map_err(|e| e.within("barometer"))?;
        }
        if let Some(m) = &self.magnetometer {
            m.validate().map_err(|e| e.within("magnetometer"))?;
        }
        Ok(())
    }

    /// The latest age, in physics steps of `dt_s`, at which any sensor delivers a sample: what an
    /// estimator must look back over.
    pub fn max_latency_steps(&self, dt_s: f64) -> u64 {
        self.position
            .map_or(0, |p| quadsim_core::delay_steps(p.latency_s, dt_s))
    }
}

/// Everything the sensors delivered at one physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorReadings {
    /// The physics step, counted from 0.
    pub step: u64,
    /// Its time, s.
    pub time_s: f64,
    /// An IMU sample (body frame), when one is due.
    pub imu: Option<ImuReading>,
    /// A position sample delivered now (measured `latency` earlier).
    pub position: Option<PositionReading>,
    /// Barometric altitude, m.
    pub barometer_m: Option<f64>,
    /// Magnetic field, body frame, gauss.
    pub magnetometer_body_gauss: Option<Vector3<f64>>,
}

impl SensorReadings {
    /// Nothing delivered at `step`.
    pub fn none(step: u64, time_s: f64) -> Self {
        Self {
            step,
            time_s,
            imu: None,
            position: None,
            barometer_m: None,
            magnetometer_body_gauss: None,
        }
    }
}

/// The sensors of a [`SensorSuiteParams`], fed the truth once per physics step.
#[derive(Debug, Clone)]
pub struct SensorSuite {
    params: SensorSuiteParams,
    dt_s: f64,
    step: u64,
    imu: Imu,
    position: Option<PositionSensor>,
    barometer: Option<Barometer>,
    magnetometer: Option<Magnetometer>,
}

/// `seed` of one sensor mixed with the suite's.
fn mixed(sensor_seed: u64, suite_seed: u64, kind: u64) -> u64 {
    SplitMix64::stream(suite_seed, kind).next_u64() ^ sensor_seed
}

impl SensorSuite {
    /// The sensors of `params` on a simulation stepped every `dt_s`.
    pub fn new(params: &SensorSuiteParams, dt_s: f64) -> Result<Self, OutOfRange> {
        params.validate()?;
        crate::checks::step(dt_s)?;
        let s = params.seed;
        let imu = Imu::new(
            &ImuParams {
                seed: mixed(params.imu.seed, s, quadsim_core::stream_ids::SUITE_IMU),
                ..params.imu
            },
            dt_s * params.imu_divider as f64,
        )?;
        let position = params
            .position
            .map(|p| {
                PositionSensor::new(
                    &PositionSensorParams {
                        seed: mixed(p.seed, s, quadsim_core::stream_ids::SUITE_POSITION),
                        ..p
                    },
                    dt_s,
                )
            })
            .transpose()?;
        let barometer = params
            .barometer
            .map(|b| {
                Barometer::new(
                    &BarometerParams {
                        seed: mixed(b.seed, s, quadsim_core::stream_ids::SUITE_BAROMETER),
                        ..b
                    },
                    dt_s,
                )
            })
            .transpose()?;
        let magnetometer = params
            .magnetometer
            .map(|m| {
                Magnetometer::new(
                    &MagnetometerParams {
                        seed: mixed(m.seed, s, quadsim_core::stream_ids::SUITE_MAGNETOMETER),
                        ..m
                    },
                    dt_s,
                )
            })
            .transpose()?;
        Ok(Self {
            params: *params,
            dt_s,
            step: 0,
            imu,
            position,
            barometer,
            magnetometer,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SensorSuiteParams {
        &self.params
    }

    /// The physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The IMU.
    pub fn imu(&self) -> &Imu {
        &self.imu
    }

    /// The position sensor's sample period and latency as used (whole steps), s.
    pub fn position_timing_s(&self) -> Option<(f64, f64)> {
        self.position
            .as_ref()
            .map(|p| (p.period_s(), p.latency_s()))
    }

    /// One physics step: the true state now and the true specific force (acceleration minus
    /// gravity) in the body frame, m/s²; what the sensors deliver.
    pub fn step(
        &mut self,
        truth: &VehicleState,
        specific_force_body: &Vector3<f64>,
    ) -> SensorReadings {
        let k = self.step;
        self.step += 1;
        let mut out = SensorReadings::none(k, k as f64 * self.dt_s);
        if k.is_multiple_of(self.params.imu_divider) {
            out.imu = Some(self.imu.sample(&truth.rates_body, specific_force_body));
        }
        if let Some(p) = self.position.as_mut() {
            out.position = p.step(truth);
        }
        if let Some(b) = self.barometer.as_mut() {
            out.barometer_m = b.step(truth.position_world.z);
        }
        if let Some(m) = self.magnetometer.as_mut() {
            out.magnetometer_body_gauss = m.step(&truth.attitude);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn suite(seed: u64) -> SensorSuite {
        SensorSuite::new(
            &SensorSuiteParams {
                imu_divider: 2,
                position: Some(PositionSensorParams::MOCAP),
                barometer: Some(BarometerParams::PX4_SITL),
                magnetometer: Some(MagnetometerParams::PX4_SITL),
                seed,
                ..SensorSuiteParams::default()
            },
            0.001,
        )
        .unwrap()
    }

    fn readings(seed: u64) -> Vec<SensorReadings> {
        let mut s = suite(seed);
        let truth = VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        let f = Vector3::new(0.0, 0.0, 9.81);
        (0..1000).map(|_| s.step(&truth, &f)).collect()
    }

    #[test]
    fn each_sensor_delivers_at_its_own_rate_and_the_suite_seed_redraws_all() {
        let r = readings(1);
        let count = |f: &dyn Fn(&SensorReadings) -> bool| r.iter().filter(|x| f(x)).count();
        assert_eq!(count(&|x| x.imu.is_some()), 500);
        assert_eq!(count(&|x| x.barometer_m.is_some()), 50);
        assert_eq!(count(&|x| x.magnetometer_body_gauss.is_some()), 100);
        assert_eq!(count(&|x| x.position.is_some()), 124);
        assert_eq!(r, readings(1));
        let other = readings(2);
        for (a, b) in r.iter().zip(&other) {
            if let (Some(x), Some(y)) = (a.imu, b.imu) {
                assert_ne!(x, y);
            }
            if let (Some(x), Some(y)) = (a.barometer_m, b.barometer_m) {
                assert_ne!(x, y);
            }
        }
    }

    #[test]
    fn an_imu_divider_of_zero_is_refused() {
        let p = SensorSuiteParams {
            imu_divider: 0,
            ..SensorSuiteParams::default()
        };
        assert_eq!(
            SensorSuite::new(&p, 0.001).unwrap_err().field,
            "imu_divider"
        );
    }
}
