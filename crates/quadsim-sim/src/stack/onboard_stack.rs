//! [`OnboardStack`]: quadsim's own flight stack — the sensors and the estimator (or the truth),
//! measurement faults, range-finder noise, the cameras' and lidars' noise, the trajectory and a
//! [`Controller`] at its own rate.

use quadsim_core::{
    Command, ControlInput, Controller, Estimate, FlatOutput, Measurement, SensorRecord, Telemetry,
    Trajectory, VehicleState,
};

use crate::plant::Plant;
use crate::stack::ray_readouts::RayReadouts;

use crate::stack::faults::MeasurementFaults;
use crate::stack::flight_stack::{FlightStack, PlantOutput, StackCommand};
use crate::stack::sensing::SensingState;
use crate::{EstimationSummary, Estimator, SimError, SimulationConfig};

/// The sensors, the estimator, the measurement faults, the trajectory and the controller of a
/// run, as [`crate::Simulation::builder`] assembles them from a [`SimulationConfig`].
pub struct OnboardStack {
    controller: Box<dyn Controller>,
    trajectory: Box<dyn Trajectory>,
    reference: FlatOutput,
    /// The sensors and the estimator (`None`: the controller sees the truth).
    sensing: Option<SensingState>,
    faults: MeasurementFaults,
    /// The controller's telemetry, as of its last update when `telemetry_due` is false.
    telemetry: Telemetry,
    /// Whether the controller has updated since `telemetry` was filled.
    telemetry_due: bool,
    /// Physics steps per control period.
    control_divider: u64,
    /// The control period, s.
    dt_control_s: f64,
    /// The range finder's range (for its noise's clamp), m.
    max_range_m: f64,
    /// The cameras' and lidars' images as read (runs with any).
    readouts: Option<RayReadouts>,
}

impl OnboardStack {
    /// The stack of `config` around `controller` and `trajectory` (the EKF of `config.stack.sensing`
    /// unless `estimator` is given), for a vehicle of `params` starting from `initial` with the
    /// range readings `ranges_m`: the controller is checked against the start and reset.
    ///
    /// # Errors
    /// [`SimError`] for sensing parameters out of range, a control rate that does not divide the
    /// physics rate, or a start the controller refuses (outside its funnel, say).
    pub(crate) fn new(
        config: &SimulationConfig,
        mut controller: Box<dyn Controller>,
        estimator: Option<Box<dyn Estimator>>,
        trajectory: Box<dyn Trajectory>,
        plant: &Plant,
    ) -> Result<Self, SimError> {
        let (params, initial, ranges_m) = (plant.params(), plant.state(), &plant.ranges_m());
        let dt_s = 1.0 / config.physics_rate_hz;
        let control_divider = config.control_divider()?;
        let sensing = config
            .stack
            .sensing
            .as_ref()
            .map(|s| SensingState::new(s, estimator, dt_s, initial))
            .transpose()?;
        let measurement = Measurement {
            time_s: 0.0,
            state: sensing.as_ref().map_or(*initial, |s| s.measured_state()),
            ranges_m: *ranges_m,
        };
        let reference = trajectory.sample(0.0);
        controller.check_start(params, &measurement, &reference)?;
        controller.reset(params, &measurement);
        Ok(Self {
            controller,
            trajectory,
            reference,
            sensing,
            faults: MeasurementFaults::new(&config.stack.faults),
            telemetry: Telemetry::new(),
            telemetry_due: true,
            control_divider,
            dt_control_s: dt_s * control_divider as f64,
            max_range_m: config
                .plant
                .range_finder
                .as_ref()
                .map_or(0.0, |r| r.max_range_m),
            readouts: plant.vision().map(RayReadouts::new),
        })
    }
}

impl FlightStack for OnboardStack {
    fn name(&self) -> &str {
        self.controller.name()
    }

    fn step(&mut self, plant: &PlantOutput<'_>) -> StackCommand {
        if let Some(s) = self.sensing.as_mut() {
            s.step(plant.step, plant.state);
        }
        if let (Some(readouts), Some(vision)) = (self.readouts.as_mut(), plant.frames.vision()) {
            readouts.read(vision, plant.step);
            for frame in readouts.frames_at(vision, plant.step) {
                self.controller.observe(&frame);
            }
        }
        if !plant.step.is_multiple_of(self.control_divider) {
            return StackCommand::Hold;
        }
        let t = plant.time_s;
        let mut seen = Measurement {
            time_s: t,
            state: *plant.state,
            ranges_m: *plant.ranges_m,
        };
        if let Some(s) = self.sensing.as_mut() {
            seen.state = s.measured_state();
            if self.controller.reads_ranges() {
                s.noisy_ranges(&mut seen.ranges_m, self.max_range_m);
            }
        }
        let faulty = self.faults.sense(&seen, self.dt_control_s);
        let input = ControlInput {
            dt_s: self.dt_control_s,
            measurement: faulty.as_ref().unwrap_or(&seen),
            reference: &self.reference,
            applied: plant.applied,
        };
        let mut command = self.controller.update(&input);
        if self.faults.controller_nan(t) {
            command = Command::ThrustTorque {
                thrust_n: f64::NAN,
                torque_body: nalgebra::Vector3::zeros(),
            };
        }
        // Filled when asked for: the controller is not touched again before its next update.
        self.telemetry_due = true;
        if command.is_finite() {
            StackCommand::New(command)
        } else {
            StackCommand::NonFinite("controller command")
        }
    }

    fn reads_ranges(&self, step: u64) -> bool {
        // The controller sees the ranges at its own rate only, and only if it reads them.
        step.is_multiple_of(self.control_divider) && self.controller.reads_ranges()
    }

    fn reference(&self) -> &FlatOutput {
        &self.reference
    }

    fn advance(&mut self, time_s: f64) {
        self.reference = self.trajectory.sample(time_s);
    }

    fn refresh_telemetry(&mut self) {
        if self.telemetry_due {
            self.telemetry.clear();
            self.controller.telemetry(&mut self.telemetry);
            self.telemetry_due = false;
        }
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn estimate(&self) -> Option<&Estimate> {
        self.sensing.as_ref().map(|s| s.estimate())
    }

    fn estimated_state(&self) -> Option<VehicleState> {
        self.sensing.as_ref().map(|s| s.measured_state())
    }

    fn sensors(&self) -> Option<&SensorRecord> {
        self.sensing.as_ref().map(|s| s.readings())
    }

    fn estimation(&self) -> Option<EstimationSummary> {
        self.sensing.as_ref().map(|s| s.summary())
    }

    fn ray_readouts(&self) -> Option<&RayReadouts> {
        self.readouts.as_ref()
    }
}
