//! [`FlightLog`]: a logged flight as the replay reads it — states and rotor speeds at uniform
//! samples — and its CSV file.

use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quadsim_core::{RotorVec, VehicleState};

use crate::ExperimentError;

/// The columns of a flight log's CSV file, before the rotor speeds `w1`, `w2`, … (rad/s, in the
/// vehicle's rotor order): time (s); position and velocity in the world frame (ENU, m and m/s);
/// the body-to-world attitude as a unit quaternion (`qw` first); body rates (FLU, rad/s).
pub const STATE_COLUMNS: [&str; 14] = [
    "t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "wx", "wy", "wz",
];

/// A logged flight: its measured state and its rotors' measured speeds at every sample, the
/// samples `sample_period_s` apart.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLog {
    /// Time between samples, s.
    pub sample_period_s: f64,
    /// The measured state at each sample.
    pub states: Vec<VehicleState>,
    /// Each rotor's measured speed at each sample, rad/s (held until the next sample).
    pub rotor_speeds_rad_s: Vec<RotorVec>,
}

fn input_error(path: &Path, message: String) -> ExperimentError {
    ExperimentError::Input {
        path: path.to_path_buf(),
        message,
    }
}

impl FlightLog {
    /// Reads a flight log's CSV file: a header naming [`STATE_COLUMNS`] (in any order) and the
    /// rotor speeds `w1` … `wN`, then one row per sample, the times uniform (within 1 % of the
    /// period).
    ///
    /// # Errors
    /// [`ExperimentError::Input`] naming the file, the line and the column for a missing column,
    /// a value that is not a finite number, a quaternion that is not a rotation, a rotor speed
    /// below 0, times that are not uniform, or fewer than two samples.
    pub fn read_csv(path: &Path) -> Result<Self, ExperimentError> {
        let mut reader = csv::Reader::from_path(path)
            .map_err(|e| input_error(path, format!("cannot read it: {e}")))?;
        let header = reader
            .headers()
            .map_err(|e| input_error(path, format!("line 1: {e}")))?
            .clone();
        let columns = Columns::of(path, &header)?;
        let mut times = Vec::new();
        let mut log = Self {
            sample_period_s: 0.0,
            states: Vec::new(),
            rotor_speeds_rad_s: Vec::new(),
        };
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|e| input_error(path, format!("line {line}: {e}")))?;
            let (t, state, speeds) = columns.sample(path, line, &record)?;
            times.push((line, t));
            log.states.push(state);
            log.rotor_speeds_rad_s.push(speeds);
        }
        log.sample_period_s = uniform_period(path, &times)?;
        Ok(log)
    }
}

/// Where the state's and the rotor speeds' columns are in a flight log's rows.
struct Columns {
    state: Vec<usize>,
    rotors: Vec<usize>,
}

impl Columns {
    /// The columns of `header`, refusing a missing one or a count of rotors out of range.
    fn of(path: &Path, header: &csv::StringRecord) -> Result<Self, ExperimentError> {
        let index = |name: &str| header.iter().position(|h| h.trim() == name);
        let mut state = Vec::with_capacity(STATE_COLUMNS.len());
        for name in STATE_COLUMNS {
            state.push(index(name).ok_or_else(|| {
                input_error(
                    path,
                    format!(
                        "line 1: no column `{name}`; allowed: a header with {} and w1 … wN",
                        STATE_COLUMNS.join(", ")
                    ),
                )
            })?);
        }
        let rotors: Vec<usize> = (1..).map_while(|i| index(&format!("w{i}"))).collect();
        if rotors.is_empty() || rotors.len() > quadsim_core::MAX_ROTORS {
            return Err(input_error(
                path,
                format!(
                    "line 1: {} rotor speed columns; allowed: w1 … wN with 1 ≤ N ≤ {}",
                    rotors.len(),
                    quadsim_core::MAX_ROTORS
                ),
            ));
        }
        Ok(Self { state, rotors })
    }

    /// Row `record` (line `line`): its time, state and rotor speeds.
    fn sample(
        &self,
        path: &Path,
        line: usize,
        record: &csv::StringRecord,
    ) -> Result<(f64, VehicleState, RotorVec), ExperimentError> {
        let value = |column: usize, name: &str| -> Result<f64, ExperimentError> {
            let text = record.get(column).unwrap_or("").trim();
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(input_error(
                    path,
                    format!("line {line}: column `{name}`: {text:?}; allowed: a finite number"),
                )),
            }
        };
        let v: Vec<f64> = self
            .state
            .iter()
            .zip(STATE_COLUMNS)
            .map(|(&c, name)| value(c, name))
            .collect::<Result<_, _>>()?;
        let q = Quaternion::new(v[7], v[8], v[9], v[10]);
        if (q.norm() - 1.0).abs() > 1e-3 {
            return Err(input_error(
                path,
                format!(
                    "line {line}: the quaternion (qw, qx, qy, qz) has norm {:.6}; allowed: a unit \
                     quaternion (within 1e-3)",
                    q.norm()
                ),
            ));
        }
        let mut speeds = RotorVec::zeros(self.rotors.len());
        for (i, &c) in self.rotors.iter().enumerate() {
            let name = format!("w{}", i + 1);
            let w = value(c, &name)?;
            if w < 0.0 {
                return Err(input_error(
                    path,
                    format!("line {line}: column `{name}`: {w}; allowed: a rotor speed ≥ 0 rad/s"),
                ));
            }
            speeds[i] = w;
        }
        let state = VehicleState {
            position_world: Vector3::new(v[1], v[2], v[3]),
            velocity_world: Vector3::new(v[4], v[5], v[6]),
            attitude: UnitQuaternion::from_quaternion(q),
            rates_body: Vector3::new(v[11], v[12], v[13]),
        };
        Ok((v[0], state, speeds))
    }
}

/// The period of `times` (line, s), refusing fewer than two or times that are not uniform.
fn uniform_period(path: &Path, times: &[(usize, f64)]) -> Result<f64, ExperimentError> {
    if times.len() < 2 {
        return Err(input_error(
            path,
            format!("{} samples; allowed: at least 2", times.len()),
        ));
    }
    let period = (times[times.len() - 1].1 - times[0].1) / (times.len() - 1) as f64;
    let increasing = period > 0.0;
    for pair in times.windows(2) {
        let step = pair[1].1 - pair[0].1;
        if !increasing || (step - period).abs() > 0.01 * period {
            return Err(input_error(
                path,
                format!(
                    "line {}: t = {} s after {} s; allowed: uniform samples ({period:.6} s apart, within 1 %)",
                    pair[1].0, pair[1].1, pair[0].1
                ),
            ));
        }
    }
    Ok(period)
}

impl FlightLog {
    /// A quadsim run's `recording` as a flight log: the state of every `steps_per_sample`-th
    /// record, and the speeds that made the rotor thrusts applied from it (`model`'s motors:
    /// `ω = √(T / k_f)`).
    ///
    /// # Errors
    /// [`ExperimentError::Argument`] for a vehicle whose rotors have no motor model, a period of
    /// 0 steps, or a recording of fewer than two samples.
    pub fn from_recording(
        recording: &quadsim_log::Recording,
        model: &quadsim_model::VehicleModel,
        steps_per_sample: usize,
    ) -> Result<Self, ExperimentError> {
        let argument = |message: String| ExperimentError::Argument {
            argument: "steps_per_sample",
            message,
        };
        let motors: Vec<quadsim_model::MotorSpeed> = model
            .rotors()
            .iter()
            .map(|r| r.motor)
            .collect::<Option<_>>()
            .ok_or_else(|| argument(format!("vehicle {}: a rotor without a motor model; allowed: rotors with motor_constant", model.name)))?;
        let t = &recording.time_s;
        if steps_per_sample == 0 || t.len() < 1 + steps_per_sample {
            return Err(argument(format!(
                "{} records, {steps_per_sample} per sample; allowed: at least 1 step per sample and two samples",
                t.len()
            )));
        }
        let picks: Vec<usize> = (0..t.len()).step_by(steps_per_sample).collect();
        Ok(Self {
            sample_period_s: t[steps_per_sample] - t[0],
            states: picks
                .iter()
                .map(|&k| VehicleState {
                    position_world: recording.position_world[k],
                    velocity_world: recording.velocity_world[k],
                    attitude: recording.attitude[k],
                    rates_body: recording.rates_body[k],
                })
                .collect(),
            rotor_speeds_rad_s: picks
                .iter()
                .map(|&k| {
                    let thrusts = &recording.rotor_thrusts_n[k];
                    let mut w = RotorVec::zeros(thrusts.len());
                    for (i, (t, m)) in thrusts.iter().zip(&motors).enumerate() {
                        w[i] = m.speed_for(*t);
                    }
                    w
                })
                .collect(),
        })
    }

    /// The same flight with its rotor speeds `samples` samples later than logged: the state of
    /// sample `k` paired with the speeds logged at `k − samples` (the first `samples` samples
    /// dropped) — for a log whose speed telemetry leads its state (an onboard estimate that lags).
    pub fn with_speeds_delayed(&self, samples: usize) -> Self {
        let n = self.states.len();
        let keep = n.saturating_sub(samples);
        Self {
            sample_period_s: self.sample_period_s,
            states: self.states[n - keep..].to_vec(),
            rotor_speeds_rad_s: self.rotor_speeds_rad_s[..keep].to_vec(),
        }
    }

    /// Flies `scenario` (its own controller, trajectory and physics) and logs every
    /// `steps_per_sample`-th physics step: a flight log quadsim made itself.
    ///
    /// # Errors
    /// [`ExperimentError::World`] for a scenario that cannot be built,
    /// [`ExperimentError::Flight`] for a run that fails, and [`FlightLog::from_recording`]'s.
    pub fn fly(
        scenario: &quadsim_world::Scenario,
        steps_per_sample: usize,
    ) -> Result<Self, ExperimentError> {
        let mut sim = scenario.located(scenario.builder().build())?;
        let steps = scenario.config().total_steps() as usize + 1;
        let mut recording = quadsim_log::Recording::with_capacity(steps);
        sim.run(&mut recording)
            .map_err(|e| ExperimentError::Flight {
                context: format!("flying {}", scenario.path().display()),
                source: Box::new(e),
            })?;
        Self::from_recording(&recording, scenario.model(), steps_per_sample)
    }

    /// Writes the log as its CSV file ([`FlightLog::read_csv`] reads it back; every value in
    /// full precision).
    ///
    /// # Errors
    /// [`ExperimentError::Output`] when the file cannot be written.
    pub fn write_csv(&self, path: &Path) -> Result<(), ExperimentError> {
        let output = |e: csv::Error| ExperimentError::Output {
            context: format!("writing {}", path.display()),
            source: e.into(),
        };
        let mut writer = csv::Writer::from_path(path).map_err(output)?;
        let rotors = self.rotor_speeds_rad_s.first().map_or(0, |w| w.len());
        let mut header: Vec<String> = STATE_COLUMNS.iter().map(|c| c.to_string()).collect();
        header.extend((1..=rotors).map(|i| format!("w{i}")));
        writer.write_record(&header).map_err(output)?;
        for (k, (s, w)) in self.states.iter().zip(&self.rotor_speeds_rad_s).enumerate() {
            let q = s.attitude.quaternion();
            let mut row = vec![
                k as f64 * self.sample_period_s,
                s.position_world.x,
                s.position_world.y,
                s.position_world.z,
                s.velocity_world.x,
                s.velocity_world.y,
                s.velocity_world.z,
                q.w,
                q.i,
                q.j,
                q.k,
                s.rates_body.x,
                s.rates_body.y,
                s.rates_body.z,
            ];
            row.extend(w.iter());
            writer
                .write_record(row.iter().map(|v| v.to_string()))
                .map_err(output)?;
        }
        writer.flush().map_err(|e| output(e.into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delayed_speeds_pair_each_state_with_the_speeds_logged_before_it() {
        let log = FlightLog {
            sample_period_s: 0.01,
            states: (0..5)
                .map(|k| VehicleState::at_rest(Vector3::new(k as f64, 0.0, 0.0)))
                .collect(),
            rotor_speeds_rad_s: (0..5).map(|k| RotorVec::from_slice(&[k as f64])).collect(),
        };
        let delayed = log.with_speeds_delayed(2);
        assert_eq!(delayed.states.len(), 3);
        assert_eq!(delayed.states[0].position_world.x, 2.0);
        assert_eq!(delayed.rotor_speeds_rad_s[0][0], 0.0);
        assert_eq!(delayed.rotor_speeds_rad_s[2][0], 2.0);
        assert_eq!(log.with_speeds_delayed(0), log);
        assert!(log.with_speeds_delayed(9).states.is_empty());
    }
}
