//! The flight stack's faults: noisy and dropped-out measurements, a controller that returns
//! NaN ([`StackFaults`], configured in [`crate::StackConfig::faults`]), and their running state.
//! (A rotor that fails is the plant's: [`crate::plant::RotorFault`].)

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{Measurement, OutOfRange, SplitMix64};
use serde::{Deserialize, Serialize};

/// Noise on the measurements the controller sees (the simulation and the logs keep the truth):
/// white noise per component and a random-walk bias on the body rates. Read from a file, a key
/// left out is 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorNoise {
    /// Position noise, standard deviation, m.
    pub position_std_m: f64,
    /// Velocity noise, m/s.
    pub velocity_std_m_s: f64,
    /// Attitude noise (a small random rotation), rad.
    pub attitude_std_rad: f64,
    /// Body-rate noise, rad/s.
    pub rates_std_rad_s: f64,
    /// Body-rate bias random walk, rad/s per √s.
    pub rates_bias_walk_rad_s: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl SensorNoise {
    /// Checks that every standard deviation and walk is finite and ≥ 0.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        for (field, v) in [
            ("position_std_m", self.position_std_m),
            ("velocity_std_m_s", self.velocity_std_m_s),
            ("attitude_std_rad", self.attitude_std_rad),
            ("rates_std_rad_s", self.rates_std_rad_s),
            ("rates_bias_walk_rad_s", self.rates_bias_walk_rad_s),
        ] {
            OutOfRange::non_negative(field, v)?;
        }
        Ok(())
    }
}

/// An interval during which the controller gets no new measurement (it keeps the last one).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dropout {
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

/// The faults of what the controller sees and does.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StackFaults {
    /// Measurement noise.
    pub noise: Option<SensorNoise>,
    /// Measurement dropouts.
    pub dropouts: Vec<Dropout>,
    /// From this time on the controller's command is replaced by NaN, s.
    pub controller_nan_at_s: Option<f64>,
}

/// The measurement faults' running state during a run.
#[derive(Debug, Clone)]
pub(crate) struct MeasurementFaults {
    faults: StackFaults,
    rng: SplitMix64,
    rates_bias: Vector3<f64>,
    last: Option<Measurement>,
}

impl MeasurementFaults {
    pub(crate) fn new(faults: &StackFaults) -> Self {
        Self {
            rng: SplitMix64::new(faults.noise.map_or(0, |n| n.seed)),
            faults: faults.clone(),
            rates_bias: Vector3::zeros(),
            last: None,
        }
    }

    /// True when the controller's command is to be replaced by NaN at `t_s`.
    pub(crate) fn controller_nan(&self, t_s: f64) -> bool {
        self.faults.controller_nan_at_s.is_some_and(|t| t_s >= t)
    }

    fn noise3(&mut self, std: f64) -> Vector3<f64> {
        if std == 0.0 {
            return Vector3::zeros();
        }
        Vector3::new(self.rng.normal(), self.rng.normal(), self.rng.normal()) * std
    }

    /// What the controller sees of `truth` at a control update `dt_s` after the previous one:
    /// `None` when the run has no measurement faults (it sees `truth` itself, not a copy).
    pub(crate) fn sense(&mut self, truth: &Measurement, dt_s: f64) -> Option<Measurement> {
        if self.faults.noise.is_none() && self.faults.dropouts.is_empty() {
            return None;
        }
        Some(self.faulty(truth, dt_s))
    }

    /// [`Self::sense`] with noise or dropouts.
    fn faulty(&mut self, truth: &Measurement, dt_s: f64) -> Measurement {
        let t = truth.time_s;
        if let Some(last) = &self.last
            && self
                .faults
                .dropouts
                .iter()
                .any(|d| t >= d.start_s && t < d.end_s)
        {
            return Measurement { time_s: t, ..*last };
        }
        let mut m = *truth;
        if let Some(n) = self.faults.noise {
            m.state.position_world += self.noise3(n.position_std_m);
            m.state.velocity_world += self.noise3(n.velocity_std_m_s);
            let tilt = self.noise3(n.attitude_std_rad);
            m.state.attitude = UnitQuaternion::from_scaled_axis(tilt) * m.state.attitude;
            let step = self.noise3(n.rates_bias_walk_rad_s * dt_s.sqrt());
            self.rates_bias += step;
            m.state.rates_body += self.noise3(n.rates_std_rad_s) + self.rates_bias;
        }
        self.last = Some(m);
        m
    }
}
