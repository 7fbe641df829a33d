//! [`BetaflightStack`]: Betaflight's SITL, flown by quadsim's [`StickPilot`], as the flight
//! stack.

use std::time::{Duration, Instant};

use quadsim_core::{Command, FlatOutput, OutOfRange, Outcome, RotorVec, Telemetry, Trajectory};
use quadsim_sensors::{ImuReading, SensorSuite, SensorSuiteParams};
use quadsim_sim::{stack::FlightStack, stack::PlantOutput, stack::StackCommand};

use super::frames as bf;
use super::packets::{FdmPacket, RcPacket};
use super::{BetaflightLink, StickPilot, Sticks};
use crate::{ImuTruth, Mission};

/// Telemetry keys of [`BetaflightStack`] (the log's `/controller/telemetry`).
pub mod telemetry_keys {
    /// The firmware's motor outputs in [0, 1], quadsim's rotor order.
    pub const MOTOR: [&str; 4] = ["motor_1", "motor_2", "motor_3", "motor_4"];
    /// The sticks sent, µs: roll, pitch, throttle, yaw, AUX1 (arm).
    pub const STICK_US: [&str; 5] = [
        "stick_roll_us",
        "stick_pitch_us",
        "stick_throttle_us",
        "stick_yaw_us",
        "stick_aux1_us",
    ];
    /// The body rates the pilot asked for, FLU, rad/s.
    pub const RATE_COMMAND: [&str; 3] = [
        "rate_command_x_rad_s",
        "rate_command_y_rad_s",
        "rate_command_z_rad_s",
    ];
    /// The collective thrust the pilot asked for, N.
    pub const THRUST_COMMAND_N: &str = "thrust_command_n";
    /// 1 while the firmware spins its motors.
    pub const ARMED: &str = "armed";
    /// Simulated over wall-clock time so far.
    pub const REAL_TIME_FACTOR: &str = "real_time_factor";
    /// The share of flight dynamics packets the firmware answered in time.
    pub const ANSWERED: &str = "answered_share";
    /// Flight dynamics packets sent again so far (unanswered after three usual intervals).
    pub const RESENT: &str = "resent_packets";
    /// Wall-clock time so far that new packets were held back not to follow the previous one
    /// too closely, s (`BetaflightLink::exchange`).
    pub const HELD_BACK_S: &str = "held_back_s";
}

/// quadsim's sensor models between the truth and the firmware, and their latest readings.
struct OnboardSensors {
    suite: SensorSuite,
    imu: Option<ImuReading>,
    barometer_m: Option<f64>,
}

/// Betaflight's SITL as the flight stack: every physics step, the truth goes to the firmware as
/// its flight dynamics packet ([`bf`]'s frames: gyro, accelerometer, attitude, virtual GPS,
/// pressure; the gyro, accelerometer and barometer from quadsim's sensor models with
/// [`Self::with_sensors`]), the pilot's sticks as RC (every `rc_divider` steps), and the motor outputs it
/// answers with become the rotor thrusts (`output² · T_max`: the output is the rotor's speed
/// over its largest). A step the firmware does not answer in time holds the last outputs; a
/// firmware silent for `silence` of wall-clock time ends the run ([`Outcome::FirmwareSilent`]).
pub struct BetaflightStack {
    link: BetaflightLink,
    pilot: StickPilot,
    mission: Mission,
    max_thrust_n: RotorVec,
    dt_s: f64,
    rc_divider: u64,
    packet_divider: u64,
    silence: Duration,
    motors: [f32; 4],
    sticks: Sticks,
    imu: ImuTruth,
    sensors: Option<OnboardSensors>,
    last_answer: Option<Instant>,
    started: Instant,
    time_s: f64,
    telemetry: Telemetry,
    /// The cameras' and lidars' images as read (runs with any): what the log records.
    readouts: Option<quadsim_sim::stack::RayReadouts>,
}

impl std::fmt::Debug for BetaflightStack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BetaflightStack")
            .field("motors", &self.motors)
            .finish_non_exhaustive()
    }
}

impl BetaflightStack {
    /// The stack for a run at `physics_rate_hz` of a vehicle whose rotors give at most
    /// `max_thrust_n` each, flown by `pilot` along `trajectory`.
    pub fn new(
        link: BetaflightLink,
        pilot: StickPilot,
        max_thrust_n: RotorVec,
        physics_rate_hz: f64,
        trajectory: Box<dyn Trajectory>,
    ) -> Self {
        Self {
            link,
            pilot,
            mission: Mission::new(trajectory),
            max_thrust_n,
            dt_s: 1.0 / physics_rate_hz,
            rc_divider: 2,
            packet_divider: 1,
            silence: Duration::from_secs(5),
            motors: [0.0; 4],
            sticks: Sticks::default(),
            imu: ImuTruth::new(1.0 / physics_rate_hz),
            sensors: None,
            last_answer: None,
            started: Instant::now(),
            time_s: 0.0,
            telemetry: Telemetry::new(),
            readouts: None,
        }
    }

    /// The stack for `model` at `physics_rate_hz`, its pilot sized for it.
    pub fn for_model(
        link: BetaflightLink,
        model: &quadsim_model::VehicleModel,
        physics_rate_hz: f64,
        trajectory: Box<dyn Trajectory>,
    ) -> Self {
        let (_, max_thrust_n) = model.rotor_limits_n();
        let pilot = StickPilot::new(model.mass_kg(), max_thrust_n.sum(), model.gravity_m_s2);
        Self::new(link, pilot, max_thrust_n, physics_rate_hz, trajectory)
    }

    /// The firmware's gyro, accelerometer and barometer from quadsim's sensor models (`params`:
    /// the world's `[[sensors]]`, with their noise, bias, rate and seed) instead of the truth:
    /// each packet carries the latest IMU sample and barometer reading.
    ///
    /// # Errors
    /// [`OutOfRange`] for parameters the sensors refuse.
    pub fn with_sensors(mut self, params: &SensorSuiteParams) -> Result<Self, OutOfRange> {
        self.sensors = Some(OnboardSensors {
            suite: SensorSuite::new(params, self.dt_s)?,
            imu: None,
            barometer_m: None,
        });
        Ok(self)
    }

    /// The pilot, to change its gains, arming time or rate step before the run.
    pub fn pilot_mut(&mut self) -> &mut StickPilot {
        &mut self.pilot
    }

    /// Exchange a packet with the firmware every `divider` physics steps (default 1): the
    /// firmware answers about a thousand packets per second of wall clock however fast they
    /// come (its SITL main loop), so a run goes about `divider` times faster than real time at
    /// 1 kHz physics — with the firmware's loop at `1/divider` of the physics rate.
    pub fn set_packet_divider(&mut self, divider: u64) {
        self.packet_divider = divider.max(1);
        self.rc_divider = self.rc_divider.max(self.packet_divider);
    }

    /// How long the firmware may stay silent (wall clock) before the run ends.
    pub fn set_silence(&mut self, silence: Duration) {
        self.silence = silence;
    }

    /// The link's counts.
    pub fn link(&self) -> &BetaflightLink {
        &self.link
    }

    fn armed(&self) -> bool {
        self.motors.iter().any(|m| *m > 0.01)
    }

    fn fdm(&self, plant: &PlantOutput<'_>) -> FdmPacket {
        let state = plant.state;
        let (rates, specific_force, height_m) = match &self.sensors {
            Some(OnboardSensors {
                imu: Some(imu),
                barometer_m,
                ..
            }) => (
                imu.rates_body,
                imu.specific_force_body,
                barometer_m.unwrap_or(state.position_world.z),
            ),
            _ => (
                state.rates_body,
                self.imu.specific_force_body(state),
                state.position_world.z,
            ),
        };
        let gps = bf::gps_from_position_world(&state.position_world);
        FdmPacket {
            timestamp_s: plant.step as f64 * self.dt_s,
            gyro: bf::gyro_from_rates_body(&rates),
            accel: bf::accel_from_specific_force_body(&specific_force),
            attitude_wxyz: bf::attitude_wxyz_from_attitude(&state.attitude),
            velocity: state.velocity_world.into(),
            position: gps,
            pressure_pa: bf::pressure_pa(bf::HOME_ALTITUDE_M + height_m),
        }
    }
}

impl FlightStack for BetaflightStack {
    fn name(&self) -> &str {
        "betaflight"
    }

    fn step(&mut self, plant: &PlantOutput<'_>) -> StackCommand {
        quadsim_sim::stack::RayReadouts::update(&mut self.readouts, &plant.frames);
        let t = plant.time_s;
        if let Some(sensors) = &mut self.sensors {
            // The sensors sample every physics step, whether a packet goes now or not.
            let readings = sensors
                .suite
                .step(plant.state, &self.imu.specific_force_body(plant.state));
            sensors.imu = readings.imu.or(sensors.imu);
            sensors.barometer_m = readings.barometer_m.or(sensors.barometer_m);
        }
        if plant.step.is_multiple_of(self.rc_divider) {
            let armed = self.armed();
            self.sticks = self.pilot.sticks(
                t,
                self.dt_s * self.rc_divider as f64,
                plant.state,
                self.mission.reference(),
                armed,
            );
            let rc = RcPacket {
                timestamp_s: plant.step as f64 * self.dt_s,
                channels_us: self.sticks.channels_us,
            };
            if self.link.send_rc(&rc).is_err() {
                return StackCommand::End(Outcome::FirmwareSilent {
                    time_s: t,
                    waited_s: 0.0,
                });
            }
        }
        if !plant.step.is_multiple_of(self.packet_divider) {
            self.imu.observe(plant.state);
            return StackCommand::Hold;
        }
        let fdm = self.fdm(plant);
        self.imu.observe(plant.state);
        match self.link.exchange(&fdm) {
            Ok(Some(packet)) => {
                self.motors = packet.motors;
                self.last_answer = Some(Instant::now());
            }
            Ok(None) => {
                let since = self.last_answer.unwrap_or(self.started);
                if since.elapsed() >= self.silence {
                    return StackCommand::End(Outcome::FirmwareSilent {
                        time_s: t,
                        waited_s: since.elapsed().as_secs_f64(),
                    });
                }
            }
            Err(_) => {
                return StackCommand::End(Outcome::FirmwareSilent {
                    time_s: t,
                    waited_s: 0.0,
                });
            }
        }
        let mut thrusts = RotorVec::zeros(self.max_thrust_n.len());
        for (i, th) in thrusts.as_mut_slice().iter_mut().enumerate() {
            let m = f64::from(self.motors.get(i).copied().unwrap_or(0.0)).clamp(0.0, 1.0);
            *th = crate::pwm_motors::square_law_thrust_n(m, self.max_thrust_n.as_slice()[i]);
        }
        StackCommand::New(Command::RotorThrusts(thrusts))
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
        let armed = self.armed();
        let t = &mut self.telemetry;
        t.clear();
        for (key, m) in k::MOTOR.iter().zip(self.motors) {
            t.push(key, f64::from(m));
        }
        for (key, c) in k::STICK_US.iter().zip(self.sticks.channels_us) {
            t.push(key, f64::from(c));
        }
        for (key, r) in k::RATE_COMMAND.iter().zip(self.sticks.rates_body.iter()) {
            t.push(key, *r);
        }
        t.push(k::THRUST_COMMAND_N, self.sticks.thrust_n);
        t.push(k::ARMED, if armed { 1.0 } else { 0.0 });
        let wall = self.started.elapsed().as_secs_f64();
        if wall > 0.0 {
            t.push(k::REAL_TIME_FACTOR, self.time_s / wall);
        }
        let s = self.link.stats();
        if s.sent > 0 {
            t.push(k::ANSWERED, s.answered as f64 / s.sent as f64);
        }
        t.push(k::RESENT, s.resent as f64);
        t.push(k::HELD_BACK_S, s.held_back_s);
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn ray_readouts(&self) -> Option<&quadsim_sim::stack::RayReadouts> {
        self.readouts.as_ref()
    }
}
