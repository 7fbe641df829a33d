use std::sync::Arc;
use std::time::Instant;

use quadsim_core::{
    AppliedInput, ControlInput, Controller, Disturbance, EventLevel, FlatOutput, LogEvent, LogSink,
    LumpedDisturbance, Measurement, RotorVec, StepRecord, Telemetry, Trajectory, VehicleParams,
    VehicleState, Wrench,
};
use quadsim_model::VehicleModel;

mod accessors;
mod construction;

use crate::dynamics::{Dynamics, SharedBody};
use crate::surroundings::Surroundings;
use crate::{Actuators, ExternalForces, Outcome, RunSummary, SimError, SimulationConfig};

/// Whether a run goes on after a step.
#[derive(Debug, Clone, PartialEq)]
pub enum StepStatus {
    /// More steps to go.
    Running,
    /// The run has ended.
    Finished(Outcome),
}

/// Running error statistics of `|p − r|`.
#[derive(Debug, Clone, Copy, Default)]
struct ErrorStats {
    max_m: f64,
    sum_squares: f64,
    count: u64,
    last_m: f64,
}

impl ErrorStats {
    fn add(&mut self, error_m: f64) {
        self.max_m = self.max_m.max(error_m);
        self.sum_squares += error_m * error_m;
        self.count += 1;
        self.last_m = error_m;
    }
}

/// One vehicle, one controller, one trajectory, flown for a fixed duration.
///
/// Each physics step: the controller runs if its period is due (it sees the measurement, the
/// reference and the input applied during its previous period, never the disturbance); the
/// command is allocated by the mixer and held; the motors advance through their lag; the
/// disturbances are evaluated; the backend applies all forces and steps. The run stops early with
/// [`Outcome::NonFinite`] or [`Outcome::FlyAway`].
///
/// quadsim allocates nothing per step (rapier 0.36 does, twice: see the README).
///
/// Built with [`Simulation::builder`]; flown to its end with [`Simulation::run`], or step by
/// step:
///
/// ```
/// use nalgebra::Vector3;
/// use quadsim_core::VehicleState;
/// use quadsim_sim::{Simulation, StepStatus};
///
/// let mut sim = Simulation::builder(quadsim_model::paper_quadrotor())
///     .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0)))
///     .duration_s(0.1)
///     .build()?;
/// let mut steps = 0;
/// while sim.step() == StepStatus::Running {
///     steps += 1;
/// }
/// assert_eq!(steps + 1, 100);
/// assert!((sim.time_s() - 0.1).abs() < 1e-12);
/// assert!(sim.outcome().unwrap().is_completed());
/// # Ok::<(), quadsim_sim::SimError>(())
/// ```
pub struct Simulation {
    model: Arc<VehicleModel>,
    params: VehicleParams,
    config: SimulationConfig,
    dynamics: Dynamics,
    actuators: Actuators,
    controller: Box<dyn Controller>,
    trajectory: Box<dyn Trajectory>,
    disturbances: Vec<Box<dyn Disturbance>>,
    dt_s: f64,
    control_divider: u64,
    total_steps: u64,
    step_index: u64,
    state: VehicleState,
    reference: FlatOutput,
    applied: AppliedInput,
    disturbance: Wrench,
    lumped: LumpedDisturbance,
    /// Whether the dynamics include the gyroscopic torque (then it is part of `D_a`).
    gyroscopic: bool,
    telemetry: Telemetry,
    surroundings: Surroundings,
    ranges_m: quadsim_core::RangeVec,
    stats: ErrorStats,
    saturated_steps: u64,
    outcome: Option<Outcome>,
    /// Contacts already handed to a sink as events.
    contacts_reported: usize,
    faults: crate::faults::FaultState,
    /// The wind now, world frame, m/s: the mean wind plus the turbulence's gust.
    wind_now_world: nalgebra::Vector3<f64>,
    /// The turbulence and the rotation from its axes to the world (`None`: none).
    gusts: Option<(crate::Dryden, nalgebra::Rotation3<f64>)>,
    /// The sensors and the estimator (`None`: the controller sees the truth).
    sensing: Option<crate::sensing::SensingState>,
    /// Height of the world's ground plane, m, when the vehicle has a ground effect and the world
    /// a ground.
    ground_height_m: Option<f64>,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("vehicle", &self.model.name)
            .field("controller", &self.controller.name())
            .field("trajectory", &self.trajectory.name())
            .field("step", &self.step_index)
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// Evaluates the disturbances at the current time and state (they then act over the next
    /// step) and the true lumped disturbance they make together with drag and, where the dynamics
    /// have it, the gyroscopic torque.
    fn evaluate_disturbances(&mut self) {
        let t = self.time_s();
        let mut disturbance = Wrench::zero();
        for d in &mut self.disturbances {
            disturbance += d.wrench(t, &self.state, &self.params);
        }
        self.disturbance = disturbance;
        let s = &self.state;
        let mass = self.model.mass_kg();
        let inertia = self.model.inertia_body();
        let airspeed = s.velocity_world - self.wind_now_world;
        let force =
            self.model.drag.force_world(mass, &s.attitude, &airspeed) + disturbance.force_world;
        let mut torque =
            self.model.drag.torque_body(&inertia, &s.rates_body) + disturbance.torque_body;
        if self.gyroscopic {
            torque -= s.rates_body.cross(&(inertia * s.rates_body));
        }
        self.lumped = LumpedDisturbance {
            acceleration_world: force / mass,
            angular_acceleration_body: inertia.try_inverse().unwrap_or_default() * torque,
        };
    }

    /// Near the ground each rotor's thrust grows by the vehicle's ground-effect ratio at its
    /// hub's height (only while the vehicle is upright, |roll| and |pitch| < 90°, as
    /// gym-pybullet-drones does). The extra force is part of the true lumped disturbance; the
    /// controller's `applied` input stays what the motors made.
    fn apply_ground_effect(&mut self, rotor_thrusts_n: &mut RotorVec) {
        let (Some(ground_z), Some(effect)) = (self.ground_height_m, self.model.ground_effect)
        else {
            return;
        };
        let s = &self.state;
        let up = s.attitude * nalgebra::Vector3::z();
        if up.z <= 0.0 || s.euler_rpy().xy().abs().max() >= std::f64::consts::FRAC_PI_2 {
            return;
        }
        let com = self.model.mass.com_body;
        let mut force_body = nalgebra::Vector3::zeros();
        let mut torque_body = nalgebra::Vector3::zeros();
        for (thrust, rotor) in rotor_thrusts_n
            .as_mut_slice()
            .iter_mut()
            .zip(&self.model.rotors)
        {
            let arm = rotor.position_body - com;
            let hub_z = (s.position_world + (s.attitude * arm)).z - ground_z;
            let extra = *thrust * (effect.thrust_ratio(hub_z) - 1.0);
            *thrust += extra;
            let f = nalgebra::Vector3::new(0.0, 0.0, extra);
            force_body += f;
            torque_body += arm.cross(&f);
        }
        let mass = self.model.mass_kg();
        let inertia_inv = self.model.inertia_body().try_inverse().unwrap_or_default();
        self.lumped.acceleration_world += s.attitude * force_body / mass;
        self.lumped.angular_acceleration_body += inertia_inv * torque_body;
    }

    fn finish(&mut self, outcome: Outcome) -> StepStatus {
        self.outcome = Some(outcome.clone());
        StepStatus::Finished(outcome)
    }

    /// Advances by one physics step.
    pub fn step(&mut self) -> StepStatus {
        match self.step_recorded(&mut quadsim_core::NullSink) {
            Ok(status) => status,
            Err(_) => unreachable!("the null sink never fails"),
        }
    }

    /// Advances by one physics step and hands `sink` the record of the step's start: the state at
    /// `t_k`, the reference, the controller's telemetry of its update at `t_k` (or the held one),
    /// the input applied over `[t_k, t_k+1]`, and the disturbances acting over it. When the run ends
    /// here, the final state is recorded too (with the last input held).
    ///
    /// Events go to the sink too: each contact that begins (with `on_collision = "continue"`) and,
    /// once, the outcome, after the final record.
    pub fn step_recorded(&mut self, sink: &mut dyn LogSink) -> Result<StepStatus, SimError> {
        if let Some(outcome) = &self.outcome {
            return Ok(StepStatus::Finished(outcome.clone()));
        }
        let status = self.advance_recorded(sink)?;
        self.report_events(sink)?;
        Ok(status)
    }

    /// Ends the run now with [`Outcome::Interrupted`] (Ctrl-C): records the current state, reports
    /// the outcome, and leaves the sink to be finished. Does nothing to a run that has ended.
    pub fn interrupt(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        if self.outcome.is_some() {
            return Ok(());
        }
        self.finish(Outcome::Interrupted {
            time_s: self.time_s(),
        });
        self.record(sink)?;
        self.report_events(sink)
    }

    fn report_events(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        let contacts = self.surroundings.contacts();
        for c in &contacts[self.contacts_reported..] {
            let message = format!(
                "contact with {} at t = {:.3} s at ({:.2}, {:.2}, {:.2}) m, depth {:.4} m",
                c.obstacle,
                c.time_s,
                c.point_world[0],
                c.point_world[1],
                c.point_world[2],
                c.depth_m
            );
            sink.event(&LogEvent {
                time_s: c.time_s,
                level: EventLevel::Warning,
                kind: "contact",
                message: &message,
            })?;
        }
        self.contacts_reported = contacts.len();
        if let Some(outcome) = &self.outcome {
            sink.outcome(outcome)?;
            let message = format!("outcome: {outcome}");
            sink.event(&LogEvent {
                time_s: self.time_s(),
                level: if outcome.is_completed() {
                    EventLevel::Info
                } else {
                    EventLevel::Error
                },
                kind: "outcome",
                message: &message,
            })?;
        }
        Ok(())
    }

    fn advance_recorded(&mut self, sink: &mut dyn LogSink) -> Result<StepStatus, SimError> {
        if let Some(status) = self.before_physics(sink)? {
            return Ok(status);
        }
        self.after_physics(sink)
    }

    /// The first half of a step of a run in a fleet; the fleet then steps its world, writes the
    /// new state back ([`Self::shared_body`]) and calls [`Self::end_shared_step`]. `Some` when
    /// the run has ended here (or had before).
    pub(crate) fn begin_shared_step(
        &mut self,
        sink: &mut dyn LogSink,
    ) -> Result<Option<StepStatus>, SimError> {
        if let Some(outcome) = &self.outcome {
            return Ok(Some(StepStatus::Finished(outcome.clone())));
        }
        let status = self.before_physics(sink)?;
        if status.is_some() {
            self.report_events(sink)?;
        }
        Ok(status)
    }

    /// The second half of a step of a run in a fleet.
    pub(crate) fn end_shared_step(
        &mut self,
        sink: &mut dyn LogSink,
    ) -> Result<StepStatus, SimError> {
        let status = self.after_physics(sink)?;
        self.report_events(sink)?;
        Ok(status)
    }

    /// The state and forces exchanged with a fleet's world (`None` for a run of its own).
    pub(crate) fn shared_body(&mut self) -> Option<&mut SharedBody> {
        match &mut self.dynamics {
            Dynamics::Shared(b) => Some(b),
            _ => None,
        }
    }

    /// The first half of a step: the controller when due, the actuators, the record of the
    /// step's start, the forces handed to the dynamics. `Some` when the run ends here.
    fn before_physics(&mut self, sink: &mut dyn LogSink) -> Result<Option<StepStatus>, SimError> {
        let t = self.time_s();
        if let Some(s) = self.sensing.as_mut() {
            s.step(self.step_index, &self.state);
        }
        if self.step_index.is_multiple_of(self.control_divider) {
            let dt_control = self.dt_s * self.control_divider as f64;
            let mut seen = Measurement {
                time_s: t,
                state: self.state,
                ranges_m: self.ranges_m,
            };
            if let Some(s) = self.sensing.as_mut() {
                seen.state = s.measured_state();
                let max = self
                    .config
                    .environment
                    .range_finder
                    .as_ref()
                    .map_or(0.0, |r| r.max_range_m);
                s.noisy_ranges(&mut seen.ranges_m, max);
            }
            let measurement = self.faults.sense(&seen, dt_control);
            let input = ControlInput {
                dt_s: dt_control,
                measurement: &measurement,
                reference: &self.reference,
                applied: &self.applied,
            };
            let mut command = self.controller.update(&input);
            if self.faults.controller_nan(t) {
                command = quadsim_core::Command::ThrustTorque {
                    thrust_n: f64::NAN,
                    torque_body: nalgebra::Vector3::zeros(),
                };
            }
            self.telemetry.clear();
            self.controller.telemetry(&mut self.telemetry);
            if !command.is_finite() {
                // Nothing of this step is recorded: its telemetry may hold the NaN.
                return Ok(Some(self.finish(Outcome::NonFinite {
                    time_s: t,
                    what: "controller command",
                })));
            }
            self.actuators.command(&self.model, &command);
        }
        let mut rotor_thrusts_n: RotorVec = self.actuators.step();
        self.applied = if self.faults.any_rotor_fault(t) {
            self.faults.rotor_thrusts(t, &mut rotor_thrusts_n);
            let (thrust_n, torque_body) = self.model.mixer().wrench(&rotor_thrusts_n);
            AppliedInput {
                rotor_thrusts_n,
                thrust_n,
                torque_body,
            }
        } else {
            self.actuators.applied(&self.model)
        };
        if self.actuators.saturated() {
            self.saturated_steps += 1;
        }
        self.apply_ground_effect(&mut rotor_thrusts_n);
        self.record(sink)?;
        self.dynamics.step(&ExternalForces {
            rotor_thrusts_n,
            disturbance: self.disturbance,
            wind_world: self.wind_now_world,
        });
        Ok(None)
    }

    /// The second half of a step, after the physics: the new state, the reference, the checks.
    fn after_physics(&mut self, sink: &mut dyn LogSink) -> Result<StepStatus, SimError> {
        self.step_index += 1;
        let t = self.time_s();
        self.state = self.dynamics.state();
        self.reference = self.trajectory.sample(t);
        if !self.state.is_finite() {
            // A non-finite state is never handed to a sink: what is logged stays readable.
            return Ok(self.finish(Outcome::NonFinite {
                time_s: t,
                what: "vehicle state",
            }));
        }
        self.stats
            .add((self.state.position_world - self.reference.position_world).norm());
        if let Some((gusts, to_world)) = self.gusts.as_mut() {
            self.wind_now_world = self.config.wind_world + *to_world * gusts.step();
        }
        self.evaluate_disturbances();
        self.surroundings
            .read_ranges(&self.state, &mut self.ranges_m);
        let collision = self
            .surroundings
            .check_contacts(&self.dynamics, &self.state, t);
        let status = if let Some(outcome) = collision {
            self.finish(outcome)
        } else if let Some(bounds) = &self.config.bounds
            && !bounds.contains(&self.state.position_world)
        {
            let p = self.state.position_world;
            self.finish(Outcome::FlyAway {
                time_s: t,
                position_world: [p.x, p.y, p.z],
            })
        } else if self.step_index >= self.total_steps {
            self.finish(Outcome::Completed)
        } else {
            StepStatus::Running
        };
        if status != StepStatus::Running {
            self.record(sink)?;
        }
        Ok(status)
    }

    fn record(&self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        sink.record(&StepRecord {
            step: self.step_index,
            time_s: self.time_s(),
            state: &self.state,
            reference: &self.reference,
            applied: &self.applied,
            disturbance: &self.disturbance,
            lumped: &self.lumped,
            ranges_m: &self.ranges_m,
            telemetry: &self.telemetry,
            estimate: self.sensing.as_ref().map(|s| s.estimate()),
            sensors: self.sensing.as_ref().map(|s| s.readings()),
        })?;
        Ok(())
    }

    /// Flies the run to its end, recording every step into `sink` (from the initial state to the
    /// final one), and finishes the sink whatever the outcome.
    pub fn run(&mut self, sink: &mut dyn LogSink) -> Result<RunSummary, SimError> {
        let started = Instant::now();
        let result = self.run_steps(sink);
        let finished = sink.finish();
        result?;
        finished?;
        Ok(self.summary(started.elapsed().as_secs_f64()))
    }

    fn run_steps(&mut self, sink: &mut dyn LogSink) -> Result<(), SimError> {
        while let StepStatus::Running = self.step_recorded(sink)? {}
        Ok(())
    }

    /// The summary of the run so far.
    pub fn summary(&self, wall_time_s: f64) -> RunSummary {
        let p = self.state.position_world;
        RunSummary {
            outcome: self.outcome.clone().unwrap_or(Outcome::Completed),
            sim_time_s: self.time_s(),
            steps: self.step_index,
            wall_time_s,
            final_position_error_m: self.stats.last_m,
            max_position_error_m: self.stats.max_m,
            rms_position_error_m: (self.stats.sum_squares / self.stats.count.max(1) as f64).sqrt(),
            saturated_steps: self.saturated_steps,
            final_position_world: [p.x, p.y, p.z],
            estimation: self.sensing.as_ref().map(|s| s.summary()),
        }
    }
}
