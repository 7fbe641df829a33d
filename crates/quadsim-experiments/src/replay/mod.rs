//! Replay: a logged flight's rotor speeds flown open loop by quadsim's physics from its logged
//! states ([`Replayer`]), and the multi-step protocol of system-identification benchmarks on it
//! ([`replay_multistep`]: from every sample, `H` steps ahead, the mean error norms per horizon).

mod flight_log;

use std::sync::Arc;

use quadsim_core::{Command, FlatOutput, RotorVec, VehicleState};
use quadsim_metrics::{MultistepReport, multistep_errors};
use quadsim_model::VehicleModel;
use quadsim_sim::stack::ReplayStack;
use quadsim_sim::{BackendKind, SimError, Simulation};

pub use flight_log::{FlightLog, STATE_COLUMNS};

use crate::ExperimentError;

/// The vehicle of `path`: a URDF file, or a world file (`.toml`: its vehicle).
///
/// # Errors
/// [`ExperimentError::World`] for a world that cannot be loaded, [`ExperimentError::Argument`]
/// for a URDF that cannot (its file, line and element named).
pub fn load_vehicle(path: &std::path::Path) -> Result<VehicleModel, ExperimentError> {
    if path.extension().is_some_and(|e| e == "toml") {
        let scenario = quadsim_world::Scenario::load(path)?;
        return Ok((**scenario.model()).clone());
    }
    quadsim_model::load_urdf(path)
        .map(|loaded| loaded.model)
        .map_err(|e| ExperimentError::Argument {
            argument: "vehicle",
            message: e.to_string(),
        })
}

/// How a logged flight is replayed: the physics' backend and rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayOptions {
    /// The backend that flies the replay.
    pub backend: BackendKind,
    /// The physics rate, Hz: a whole number of physics steps per sample of the log.
    pub physics_rate_hz: f64,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        Self {
            backend: BackendKind::Rapier,
            physics_rate_hz: 1000.0,
        }
    }
}

/// Flies a vehicle open loop on logged rotor speeds: each speed `ω` becomes the rotor's thrust
/// `k_f ω²` (its motor's thrust constant) and reaction torque, applied at once (the speeds are
/// measured: no motor lag, no limits) and held over the sample; the vehicle's drag and the rest
/// of its model act as in any run. No obstacles, no ground, no disturbance: free flight.
#[derive(Debug, Clone)]
pub struct Replayer {
    /// The vehicle with ideal actuators (no lag, no limits).
    model: Arc<VehicleModel>,
    /// Each rotor's thrust constant `k_f`, N/(rad/s)².
    thrust_constants: Vec<f64>,
    options: ReplayOptions,
    steps_per_sample: u64,
    sample_period_s: f64,
}

impl Replayer {
    /// A replayer of `model` for samples `sample_period_s` apart.
    ///
    /// # Errors
    /// [`ExperimentError::Argument`] for a vehicle whose rotors have no motor model (no thrust
    /// constant to turn a speed into a thrust), or a physics rate that does not divide the
    /// samples into whole steps.
    pub fn new(
        model: &VehicleModel,
        sample_period_s: f64,
        options: ReplayOptions,
    ) -> Result<Self, ExperimentError> {
        let thrust_constants = model
            .rotors()
            .iter()
            .map(|r| r.motor.map(|m| m.thrust_constant))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| ExperimentError::Argument {
                argument: "vehicle",
                message: format!(
                    "vehicle {}: a rotor without a motor model: a replay of rotor speeds needs each \
                     rotor's thrust constant; allowed: a vehicle whose rotors have \
                     motor_constant (models/README.md)",
                    model.name
                ),
            })?;
        let ratio = sample_period_s * options.physics_rate_hz;
        let steps = ratio.round();
        if !(steps >= 1.0 && (ratio - steps).abs() < 1e-6) {
            return Err(ExperimentError::Argument {
                argument: "--physics-rate",
                message: format!(
                    "--physics-rate {} Hz: {ratio} physics steps per sample of {sample_period_s} s; \
                     allowed: a rate making a whole number of steps per sample",
                    options.physics_rate_hz
                ),
            });
        }
        Ok(Self {
            model: Arc::new(model.with_ideal_actuators()),
            thrust_constants,
            options,
            steps_per_sample: steps as u64,
            sample_period_s,
        })
    }

    /// Each rotor's thrust at speeds `speeds_rad_s`, N.
    fn thrusts(&self, speeds_rad_s: &RotorVec) -> Command {
        let mut thrusts = RotorVec::zeros(speeds_rad_s.len());
        for (i, (w, k)) in speeds_rad_s.iter().zip(&self.thrust_constants).enumerate() {
            thrusts[i] = k * w * w;
        }
        Command::RotorThrusts(thrusts)
    }

    /// Flies from `start` on `speeds` (one per sample) and writes the state at the end of each
    /// sample into `out`.
    ///
    /// # Errors
    /// [`SimError`] for a replay that cannot be built (a bad state).
    pub fn predict(
        &self,
        start: &VehicleState,
        speeds: &[RotorVec],
        out: &mut Vec<VehicleState>,
    ) -> Result<(), SimError> {
        let commands: Vec<Command> = speeds.iter().map(|w| self.thrusts(w)).collect();
        let reference = FlatOutput::stationary(start.position_world, start.euler_rpy().z);
        let samples = speeds.len() as f64;
        let mut sim = Simulation::builder(Arc::clone(&self.model))
            .backend(self.options.backend)
            .physics_rate_hz(self.options.physics_rate_hz)
            .control_rate_hz(1.0 / self.sample_period_s)
            .duration_s((samples + 1.0) * self.sample_period_s)
            .initial_state(*start)
            .no_disturbances()
            .bounds(None)
            .rotors_start_at_hover(false)
            .flight_stack(ReplayStack::new(commands, self.steps_per_sample, reference))
            .build()?;
        for _ in speeds {
            for _ in 0..self.steps_per_sample {
                sim.step();
            }
            out.push(*sim.state());
        }
        Ok(())
    }
}

/// One window of `log` replayed by `model`: from the logged state of sample `start`, `horizon`
/// samples open loop; the logged states of samples `start ..= start + horizon` and the predicted
/// ones (the start first in both), for figures of predicted against measured.
///
/// # Errors
/// [`ExperimentError::Argument`] for a vehicle or rate the replay cannot fly, or a window the
/// log does not hold (`--windows`); [`ExperimentError::Flight`] for a replay that could not be
/// built.
pub fn replay_window(
    model: &VehicleModel,
    log: &FlightLog,
    start: usize,
    horizon: usize,
    options: ReplayOptions,
) -> Result<(Vec<VehicleState>, Vec<VehicleState>), ExperimentError> {
    let samples = log.states.len();
    if horizon == 0 || start + horizon >= samples {
        return Err(ExperimentError::Argument {
            argument: "--windows",
            message: format!(
                "a window from sample {start} (t = {:.3} s), {horizon} samples long, in a log of \
                 {samples} samples; allowed: a start with {horizon} samples after it (t at most \
                 {:.3} s)",
                start as f64 * log.sample_period_s,
                (samples.saturating_sub(horizon + 1)) as f64 * log.sample_period_s
            ),
        });
    }
    let replayer = Replayer::new(model, log.sample_period_s, options)?;
    let mut predicted = vec![log.states[start]];
    replayer
        .predict(
            &log.states[start],
            &log.rotor_speeds_rad_s[start..start + horizon],
            &mut predicted,
        )
        .map_err(|e| ExperimentError::Flight {
            context: format!("replaying the window from sample {start}"),
            source: Box::new(e),
        })?;
    Ok((log.states[start..=start + horizon].to_vec(), predicted))
}

/// The multi-step protocol on `log` replayed by `model`: from the logged state at every sample,
/// `horizon` samples open loop on the logged rotor speeds; the mean error norms of position,
/// velocity, orientation and body rates at each horizon.
///
/// # Errors
/// [`ExperimentError::Argument`] for a vehicle or rate the replay cannot fly
/// ([`Replayer::new`]) or a horizon the log cannot hold; [`ExperimentError::Flight`] for a
/// replay that could not be built.
pub fn replay_multistep(
    model: &VehicleModel,
    log: &FlightLog,
    horizon: usize,
    options: ReplayOptions,
) -> Result<MultistepReport, ExperimentError> {
    let replayer = Replayer::new(model, log.sample_period_s, options)?;
    let rotors = model.rotors().len();
    if let Some(speeds) = log.rotor_speeds_rad_s.iter().find(|w| w.len() != rotors) {
        return Err(ExperimentError::Argument {
            argument: "vehicle",
            message: format!(
                "vehicle {}: {rotors} rotors, the log {}; allowed: a log with a speed per rotor",
                model.name,
                speeds.len()
            ),
        });
    }
    let mut failed: Option<SimError> = None;
    let report = multistep_errors(
        &log.states,
        &log.rotor_speeds_rad_s,
        horizon,
        |start, speeds, out| {
            if failed.is_none()
                && let Err(e) = replayer.predict(start, speeds, out)
            {
                failed = Some(e);
            }
            // A failed window predicts where it started: the protocol goes on, the error is
            // reported below.
            out.resize(speeds.len(), *start);
        },
    )
    .map_err(|e| ExperimentError::Argument {
        argument: "--horizon",
        message: e.to_string(),
    })?;
    if let Some(e) = failed {
        return Err(ExperimentError::Flight {
            context: "replaying the log".into(),
            source: Box::new(e),
        });
    }
    Ok(report)
}
