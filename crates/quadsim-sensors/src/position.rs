//! [`PositionSensor`]: motion capture or GNSS — position (and, for motion capture, attitude;
//! for GNSS, velocity) with white noise, a sample rate and a latency.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{OutOfRange, SplitMix64, VehicleState};
use serde::{Deserialize, Serialize};

use crate::ziggurat::normal;

/// A position sensor's parameters. Read from a file, every key but `sigma_attitude_rad` must be
/// given (a world file starts from its `class`'s figures instead): there is no one default for
/// motion capture and GNSS alike.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PositionSensorParams {
    /// Standard deviation of the position noise, horizontal (x, y), m (`sigma_m` in files
    /// written before it had this name).
    #[serde(alias = "sigma_m")]
    pub sigma_horizontal_m: f64,
    /// Standard deviation of the position noise, vertical (z), m.
    pub sigma_vertical_m: f64,
    /// Standard deviation of the velocity noise per axis, m/s (0 with `velocity` off).
    pub sigma_velocity_m_s: f64,
    /// Whether the sensor reports velocity (GNSS does, motion capture does not).
    pub velocity: bool,
    /// Standard deviation of the attitude noise about each axis, rad, for a sensor that reports
    /// attitude (motion capture does, GNSS does not: `None`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma_attitude_rad: Option<f64>,
    /// Samples per second, Hz.
    pub rate_hz: f64,
    /// Age of a sample when it is delivered, s.
    pub latency_s: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl PositionSensorParams {
    /// A motion-capture system of the 1 mm class: σ 1 mm on every axis, attitude σ 0.3°
    /// (5 mrad), 120 Hz, 10 ms latency, no velocity (the figures of a typical optical system in a
    /// lab; the "σ 1 mm class, 100–200 Hz").
    pub const MOCAP: PositionSensorParams = PositionSensorParams {
        sigma_horizontal_m: 0.001,
        sigma_vertical_m: 0.001,
        sigma_velocity_m_s: 0.0,
        velocity: false,
        sigma_attitude_rad: Some(0.005),
        rate_hz: 120.0,
        latency_s: 0.010,
        seed: 0,
    };

    /// An RTK GNSS receiver of the 2 cm class: σ 2 cm horizontal, 4 cm vertical, velocity σ
    /// 5 cm/s, 10 Hz, 100 ms latency.
    pub const RTK_GNSS: PositionSensorParams = PositionSensorParams {
        sigma_horizontal_m: 0.02,
        sigma_vertical_m: 0.04,
        sigma_velocity_m_s: 0.05,
        velocity: true,
        sigma_attitude_rad: None,
        rate_hz: 10.0,
        latency_s: 0.1,
        seed: 0,
    };

    /// A plain GNSS receiver: σ 1.5 m horizontal, 3 m vertical, velocity σ 0.1 m/s, 5 Hz, 200 ms
    /// latency.
    pub const GNSS: PositionSensorParams = PositionSensorParams {
        sigma_horizontal_m: 1.5,
        sigma_vertical_m: 3.0,
        sigma_velocity_m_s: 0.1,
        velocity: true,
        sigma_attitude_rad: None,
        rate_hz: 5.0,
        latency_s: 0.2,
        seed: 0,
    };

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        for (field, v) in [
            ("sigma_horizontal_m", self.sigma_horizontal_m),
            ("sigma_vertical_m", self.sigma_vertical_m),
            ("sigma_velocity_m_s", self.sigma_velocity_m_s),
            ("latency_s", self.latency_s),
        ] {
            OutOfRange::non_negative(field, v)?;
        }
        if let Some(a) = self.sigma_attitude_rad {
            OutOfRange::non_negative("sigma_attitude_rad", a)?;
        }
        crate::checks::rate("rate_hz", self.rate_hz)
    }
}

/// One delivered sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionReading {
    /// When the truth it measures was true, s.
    pub measured_at_s: f64,
    /// Position, world frame, m.
    pub position_world: Vector3<f64>,
    /// Velocity, world frame, m/s (`None` for a sensor without velocity).
    pub velocity_world: Option<Vector3<f64>>,
    /// Attitude, body to world (`None` for a sensor without attitude).
    pub attitude: Option<UnitQuaternion<f64>>,
}

/// A position sensor fed the truth every physics step: it measures at its rate and delivers each
/// measurement `latency` later (rounded to whole physics steps). Fixed memory: a ring of the
/// measurements in flight, sized at construction.
#[derive(Debug, Clone)]
pub struct PositionSensor {
    params: PositionSensorParams,
    dt_s: f64,
    every: u64,
    delay_steps: u64,
    step: u64,
    in_flight: Vec<(u64, PositionReading)>,
    head: usize,
    len: usize,
    rng: SplitMix64,
}

impl PositionSensor {
    /// A sensor of `params` on a simulation stepped every `dt_s`.
    pub fn new(params: &PositionSensorParams, dt_s: f64) -> Result<Self, OutOfRange> {
        params.validate()?;
        crate::checks::step(dt_s)?;
        let every = crate::steps_per_sample(params.rate_hz, dt_s);
        let delay_steps = quadsim_core::delay_steps(params.latency_s, dt_s);
        let capacity = (delay_steps / every + 2) as usize;
        Ok(Self {
            params: *params,
            dt_s,
            every,
            delay_steps,
            step: 0,
            in_flight: vec![
                (
                    0,
                    PositionReading {
                        measured_at_s: 0.0,
                        position_world: Vector3::zeros(),
                        velocity_world: None,
                        attitude: None,
                    },
                );
                capacity
            ],
            head: 0,
            len: 0,
            rng: SplitMix64::stream(params.seed, quadsim_core::stream_ids::POSITION),
        })
    }

    /// The sample period actually used, s (the rate rounded to whole physics steps).
    pub fn period_s(&self) -> f64 {
        self.every as f64 * self.dt_s
    }

    /// The latency actually used, s.
    pub fn latency_s(&self) -> f64 {
        self.delay_steps as f64 * self.dt_s
    }

    fn noise(&mut self, sigma: f64) -> f64 {
        sigma * normal(&mut self.rng)
    }

    /// One physics step: the truth now; returns the sample delivered at this step, if any.
    pub fn step(&mut self, truth: &VehicleState) -> Option<PositionReading> {
        let position_world = &truth.position_world;
        let velocity_world = &truth.velocity_world;
        let k = self.step;
        self.step += 1;
        if k.is_multiple_of(self.every) {
            let p = self.params;
            let position = position_world
                + Vector3::new(
                    self.noise(p.sigma_horizontal_m),
                    self.noise(p.sigma_horizontal_m),
                    self.noise(p.sigma_vertical_m),
                );
            let velocity = p.velocity.then(|| {
                velocity_world
                    + Vector3::new(
                        self.noise(p.sigma_velocity_m_s),
                        self.noise(p.sigma_velocity_m_s),
                        self.noise(p.sigma_velocity_m_s),
                    )
            });
            let attitude = p.sigma_attitude_rad.map(|sigma| {
                let tilt = Vector3::new(self.noise(sigma), self.noise(sigma), self.noise(sigma));
                UnitQuaternion::from_scaled_axis(tilt) * truth.attitude
            });
            let reading = PositionReading {
                measured_at_s: k as f64 * self.dt_s,
                position_world: position,
                velocity_world: velocity,
                attitude,
            };
            let slot = (self.head + self.len) % self.in_flight.len();
            self.in_flight[slot] = (k + self.delay_steps, reading);
            self.len += 1;
        }
        if self.len > 0 && self.in_flight[self.head].0 == k {
            let (_, reading) = self.in_flight[self.head];
            self.head = (self.head + 1) % self.in_flight.len();
            self.len -= 1;
            return Some(reading);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sensor fed `truth(t)` for `seconds` at 1 kHz: every delivered sample with its
    /// delivery time.
    fn delivered(
        params: &PositionSensorParams,
        seconds: f64,
        truth: impl Fn(f64) -> Vector3<f64>,
    ) -> Vec<(f64, PositionReading)> {
        let dt = 0.001;
        let mut s = PositionSensor::new(params, dt).unwrap();
        let mut out = Vec::new();
        for k in 0..(seconds / dt).round() as u64 {
            let t = k as f64 * dt;
            let state = VehicleState {
                position_world: truth(t),
                velocity_world: Vector3::new(1.0, 0.0, 0.0),
                ..VehicleState::at_rest(Vector3::zeros())
            };
            if let Some(r) = s.step(&state) {
                out.push((t, r));
            }
        }
        out
    }

    #[test]
    fn samples_come_at_the_rate_with_the_latency_and_measure_the_past() {
        let p = PositionSensorParams {
            sigma_horizontal_m: 0.0,
            sigma_vertical_m: 0.0,
            sigma_velocity_m_s: 0.0,
            ..PositionSensorParams::RTK_GNSS
        };
        let out = delivered(&p, 2.0, |t| Vector3::new(t, 0.0, 0.0));
        // 10 Hz with 0.1 s of latency: the first at 0.1 s, then every 0.1 s, up to 1.9 s.
        assert_eq!(out.len(), 19);
        for (i, (t, r)) in out.iter().enumerate() {
            assert!((t - 0.1 * (i + 1) as f64).abs() < 1e-9, "{t}");
            assert!((t - r.measured_at_s - 0.1).abs() < 1e-9);
            // Noise-free: the truth when it was measured, not now.
            assert!((r.position_world.x - r.measured_at_s).abs() < 1e-12);
            assert_eq!(r.velocity_world, Some(Vector3::new(1.0, 0.0, 0.0)));
        }
        // Motion capture has no velocity. Its 120 Hz is 8.33 physics steps at 1 kHz, rounded to
        // 8: a sample every 8 ms, the first delivered after its 10 ms latency.
        let m = delivered(&PositionSensorParams::MOCAP, 1.0, |_| Vector3::zeros());
        let s = PositionSensor::new(&PositionSensorParams::MOCAP, 0.001).unwrap();
        assert!((s.period_s() - 0.008).abs() < 1e-12 && (s.latency_s() - 0.010).abs() < 1e-12);
        assert!(
            m.iter()
                .all(|(_, r)| r.velocity_world.is_none() && r.attitude.is_some())
        );
        assert_eq!(m.len(), 124);
        assert!((m[0].0 - 0.010).abs() < 1e-12 && (m[1].0 - 0.018).abs() < 1e-12);
    }

    #[test]
    fn the_noise_has_the_configured_spread_and_the_seed_decides_it() {
        let p = PositionSensorParams::RTK_GNSS;
        let out = delivered(&p, 2000.0, |_| Vector3::zeros());
        let n = out.len() as f64;
        let rms = |f: &dyn Fn(&PositionReading) -> f64| {
            (out.iter().map(|(_, r)| f(r).powi(2)).sum::<f64>() / n).sqrt()
        };
        for (got, want) in [
            (rms(&|r| r.position_world.x), p.sigma_horizontal_m),
            (rms(&|r| r.position_world.y), p.sigma_horizontal_m),
            (rms(&|r| r.position_world.z), p.sigma_vertical_m),
            (rms(&|r| r.velocity_world.unwrap().y), p.sigma_velocity_m_s),
        ] {
            assert!((got / want - 1.0).abs() < 0.05, "{got} against {want}");
        }
        let a = delivered(&p, 1.0, |_| Vector3::zeros());
        let b = delivered(&p, 1.0, |_| Vector3::zeros());
        let c = delivered(&PositionSensorParams { seed: 1, ..p }, 1.0, |_| {
            Vector3::zeros()
        });
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let p = PositionSensorParams {
            rate_hz: 0.0,
            ..PositionSensorParams::MOCAP
        };
        assert_eq!(PositionSensor::new(&p, 0.001).unwrap_err().field, "rate_hz");
        let p = PositionSensorParams {
            latency_s: -0.1,
            ..PositionSensorParams::MOCAP
        };
        let e = PositionSensor::new(&p, 0.001).unwrap_err();
        assert_eq!(e.field, "latency_s");
        assert!(e.to_string().contains("allowed"));
    }
}
