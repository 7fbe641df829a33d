//! [`ArduPilotStack`]: ArduPilot, over its JSON backend, as quadsim's flight stack.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use quadsim_core::{Command, FlatOutput, Outcome, RotorVec, Telemetry, Trajectory};
use quadsim_sim::{stack::FlightStack, stack::PlantOutput, stack::StackCommand};

use crate::{
    FlightDynamics, Frame, ImuTruth, JsonLink, LinkError, Mission, PwmMotors, ServoPacket,
};

/// Telemetry keys of [`ArduPilotStack`] (the log's `/telemetry` channel): the firmware's servo
/// outputs and throttles, its frame rate and the bridge's timing.
pub mod telemetry_keys {
    /// Servo output 1..4 (the rotors' outputs, quadsim's rotor order), µs.
    pub const PWM_US: [&str; 4] = ["pwm_1_us", "pwm_2_us", "pwm_3_us", "pwm_4_us"];
    /// The same as throttles in [0, 1].
    pub const THROTTLE: [&str; 4] = ["throttle_1", "throttle_2", "throttle_3", "throttle_4"];
    /// The frame rate the firmware asks for, Hz.
    pub const FRAME_RATE_HZ: &str = "frame_rate_hz";
    /// The frame's count.
    pub const FRAME_COUNT: &str = "frame_count";
    /// Simulated time over wall-clock time since the first frame.
    pub const REAL_TIME_FACTOR: &str = "real_time_factor";
    /// Repeated frames answered so far.
    pub const REPEATS: &str = "frames_repeated";
    /// Datagrams dropped so far (not servo packets).
    pub const DROPPED: &str = "datagrams_dropped";
}

/// ArduPilot (any vehicle firmware speaking ArduPilot's JSON backend: ArduCopter's SITL
/// `--model JSON`) as the flight stack: at each of the firmware's frames, the stack answers the
/// frame just flown with the flight dynamics of the truth — gyro and specific force in FRD,
/// position and velocity in NED, the attitude as a quaternion — then waits for the next frame
/// and commands its servo outputs, as rotor thrusts ([`PwmMotors`]), for the frame's time step.
/// The plant holds them between frames.
///
/// A frame's time step need not be a whole number of physics steps: frame `n` ends at the first
/// physics step at or after `n / frame_rate`, and the reply's timestamp is that step's time (an
/// integer step count times the physics step), so a repeated frame gets the very same reply.
///
/// The stack ends the run with [`Outcome::FirmwareSilent`] when the firmware stops sending, and
/// with [`Outcome::FirmwareRestarted`] when it restarts (a bridge such as [`crate::fly_json`]
/// then starts the world again). The reference, for the run's statistics, is the world's
/// trajectory: what the firmware was told to do, not what it decided.
///
/// The link is shared (`Arc<Mutex<_>>`) so that it outlives a run: it is locked only at the
/// firmware's frames.
pub struct ArduPilotStack {
    link: Arc<Mutex<JsonLink>>,
    motors: PwmMotors,
    max_thrust_n: RotorVec,
    mission: Mission,
    dt_s: f64,
    /// The physics step at which the frame in flight ends (`None`: no frame yet).
    frame_end_step: Option<u64>,
    /// The simulated time the frames so far add up to, s.
    frames_time_s: f64,
    imu: ImuTruth,
    last_packet: Option<ServoPacket>,
    wall_started: Option<Instant>,
    time_s: f64,
    telemetry: Telemetry,
    /// The cameras' and lidars' images as read (runs with any): what the log records.
    readouts: Option<quadsim_sim::stack::RayReadouts>,
}

impl std::fmt::Debug for ArduPilotStack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArduPilotStack")
            .field("motors", &self.motors)
            .field("frame_end_step", &self.frame_end_step)
            .finish_non_exhaustive()
    }
}

impl ArduPilotStack {
    /// The stack for a run at `physics_rate_hz` of a vehicle whose rotors give at most
    /// `max_thrust_n` each, the firmware's outputs mapped by `motors`, the run's reference
    /// `trajectory`.
    pub fn new(
        link: Arc<Mutex<JsonLink>>,
        motors: PwmMotors,
        max_thrust_n: RotorVec,
        physics_rate_hz: f64,
        trajectory: Box<dyn Trajectory>,
    ) -> Self {
        Self {
            link,
            motors,
            max_thrust_n,
            mission: Mission::new(trajectory),
            dt_s: 1.0 / physics_rate_hz,
            frame_end_step: None,
            frames_time_s: 0.0,
            imu: ImuTruth::new(1.0 / physics_rate_hz),
            last_packet: None,
            wall_started: None,
            time_s: 0.0,
            telemetry: Telemetry::new(),
            readouts: None,
        }
    }

    /// The stack for a run of `model` at `physics_rate_hz`: full throttle is each rotor's
    /// largest thrust, the outputs as [`PwmMotors::in_order`].
    pub fn for_model(
        link: Arc<Mutex<JsonLink>>,
        model: &quadsim_model::VehicleModel,
        physics_rate_hz: f64,
        trajectory: Box<dyn Trajectory>,
    ) -> Self {
        let (_, max_thrust_n) = model.rotor_limits_n();
        let motors = PwmMotors::in_order(model.rotors().len());
        Self::new(link, motors, max_thrust_n, physics_rate_hz, trajectory)
    }

    /// The link to the firmware.
    pub fn link(&self) -> &Arc<Mutex<JsonLink>> {
        &self.link
    }

    /// The flight dynamics of the step that starts with `plant`, the specific force from the
    /// velocity change over the physics step that led here.
    fn flight_dynamics(&self, plant: &PlantOutput<'_>) -> FlightDynamics {
        let state = plant.state;
        FlightDynamics {
            time_s: plant.step as f64 * self.dt_s,
            rates_body: state.rates_body,
            specific_force_body: self.imu.specific_force_body(state),
            position_world: state.position_world,
            velocity_world: state.velocity_world,
            attitude: state.attitude,
        }
    }

    /// The physics step at which a frame of `dt_s` that starts now ends.
    fn schedule(&mut self, step: u64, dt_s: f64) -> u64 {
        self.frames_time_s += dt_s;
        // The first step at or after the frames' end (a hair of rounding forgiven).
        let end = (self.frames_time_s / self.dt_s - 1e-9).ceil().max(0.0) as u64;
        end.max(step + 1)
    }
}

impl FlightStack for ArduPilotStack {
    fn name(&self) -> &str {
        "ardupilot"
    }

    fn step(&mut self, plant: &PlantOutput<'_>) -> StackCommand {
        quadsim_sim::stack::RayReadouts::update(&mut self.readouts, &plant.frames);
        let due = self.frame_end_step.is_none_or(|end| plant.step >= end);
        if !due {
            self.imu.observe(plant.state);
            return StackCommand::Hold;
        }
        let fdm = self.flight_dynamics(plant);
        self.imu.observe(plant.state);
        let mut link = self.link.lock().unwrap_or_else(PoisonError::into_inner);
        // A socket that cannot send is a firmware gone.
        if self.frame_end_step.is_some() && link.reply(&fdm).is_err() {
            return StackCommand::End(Outcome::FirmwareSilent {
                time_s: plant.time_s,
                waited_s: 0.0,
            });
        }
        let packet = match link.next_frame() {
            Ok(Frame::New(packet)) => packet,
            Ok(Frame::Restart(packet)) => {
                return StackCommand::End(Outcome::FirmwareRestarted {
                    time_s: plant.time_s,
                    frame_count: packet.frame_count,
                });
            }
            Err(LinkError::Silent { waited }) => {
                return StackCommand::End(Outcome::FirmwareSilent {
                    time_s: plant.time_s,
                    waited_s: waited.as_secs_f64(),
                });
            }
            Err(LinkError::Io(_)) => {
                return StackCommand::End(Outcome::FirmwareSilent {
                    time_s: plant.time_s,
                    waited_s: 0.0,
                });
            }
        };
        drop(link);
        self.wall_started.get_or_insert_with(Instant::now);
        self.frame_end_step = Some(self.schedule(plant.step, packet.dt_s()));
        self.last_packet = Some(packet);
        StackCommand::New(Command::RotorThrusts(
            self.motors.thrusts_n(&packet.pwm_us, &self.max_thrust_n),
        ))
    }

    fn reads_ranges(&self, _step: u64) -> bool {
        false
    }

    fn reference(&self) -> &FlatOutput {
        self.mission.reference()
    }

    fn advance(&mut self, time_s: f64) {
        self.time_s = time_s;
        self.mission.advance(time_s);
    }

    fn refresh_telemetry(&mut self) {
        use telemetry_keys as k;
        let t = &mut self.telemetry;
        t.clear();
        let Some(packet) = self.last_packet else {
            return;
        };
        for i in 0..self.motors.rotors.min(4) {
            let pwm = packet.pwm_us[self.motors.channels[i]];
            t.push(k::PWM_US[i], f64::from(pwm));
            t.push(k::THROTTLE[i], self.motors.throttle(pwm));
        }
        t.push(k::FRAME_RATE_HZ, f64::from(packet.frame_rate_hz));
        t.push(k::FRAME_COUNT, f64::from(packet.frame_count));
        if let Some(started) = self.wall_started {
            let wall = started.elapsed().as_secs_f64();
            if wall > 0.0 {
                t.push(k::REAL_TIME_FACTOR, self.time_s / wall);
            }
        }
        if let Ok(link) = self.link.try_lock() {
            let s = link.stats();
            t.push(k::REPEATS, s.lockstep.repeats as f64);
            t.push(k::DROPPED, s.dropped as f64);
        }
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn ray_readouts(&self) -> Option<&quadsim_sim::stack::RayReadouts> {
        self.readouts.as_ref()
    }
}
