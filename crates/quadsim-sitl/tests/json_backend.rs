//! ArduPilot's JSON backend over UDP on loopback, the test playing the firmware's side: frames at
//! the firmware's rate, repeats, foreign datagrams, a restart, silence, and a closed-loop hover
//! held by a PD controller written here (in the firmware's frames: NED, FRD).

use std::net::{SocketAddr, UdpSocket};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use nalgebra::{Matrix4, UnitQuaternion, Vector3, Vector4};
use quadsim_core::{FlatOutput, Outcome, VehicleState};
use quadsim_log::Recording;
use quadsim_sim::{BackendKind, RunSummary, Simulation};
use quadsim_sitl::{ArduPilotStack, JsonLink, ServoPacket, fly_json, telemetry_keys};
use serde_json::Value;

const IRIS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/iris.urdf");
const PHYSICS_HZ: f64 = 1000.0;
const FRAME_HZ: u16 = 400;

fn iris() -> quadsim_model::VehicleModel {
    quadsim_model::load_urdf(IRIS).unwrap().model
}

/// The bridge's side: the iris at `start` (ENU), flown for `duration_s` per run for whatever
/// firmware talks to the link, run after run while it restarts.
struct Bridge {
    address: SocketAddr,
    handle: JoinHandle<Vec<(RunSummary, Recording)>>,
}

fn bridge(start: VehicleState, duration_s: f64, backend: BackendKind, silence: Duration) -> Bridge {
    let mut link = JsonLink::bind("127.0.0.1:0").unwrap();
    link.set_silence_timeout(silence).unwrap();
    let address = link.local_addr().unwrap();
    let link = Arc::new(Mutex::new(link));
    let handle = std::thread::spawn(move || {
        let model = Arc::new(iris());
        let mut recordings = Vec::new();
        let runs = fly_json(&link, |_, link| {
            let stack = ArduPilotStack::for_model(
                link,
                &model,
                PHYSICS_HZ,
                Box::new(FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0)),
            );
            let mut sim = Simulation::builder(model.clone())
                .flight_stack(stack)
                .no_disturbances()
                .initial_state(start)
                .duration_s(duration_s)
                .physics_rate_hz(PHYSICS_HZ)
                .backend(backend)
                .rotors_start_at_hover(true)
                .build()
                .unwrap();
            let mut recording = Recording::new();
            let summary = sim.run(&mut recording);
            recordings.push(recording);
            summary
        })
        .unwrap();
        runs.into_iter().zip(recordings).collect()
    });
    Bridge { address, handle }
}

/// The firmware's side.
struct Firmware {
    socket: UdpSocket,
    bridge: SocketAddr,
    datagram: Vec<u8>,
    reply: [u8; 2048],
}

impl Firmware {
    fn new(bridge: SocketAddr) -> Self {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        Self {
            socket,
            bridge,
            datagram: Vec::new(),
            reply: [0; 2048],
        }
    }

    fn send(&mut self, frame_count: u32, pwm: [u16; 4]) {
        let mut pwm_us = [0u16; 32];
        pwm_us[..16].fill(1000);
        pwm_us[..4].copy_from_slice(&pwm);
        let packet = ServoPacket {
            frame_rate_hz: FRAME_HZ,
            frame_count,
            pwm_us,
            channels: 16,
        };
        packet.encode(&mut self.datagram);
        self.socket.send_to(&self.datagram, self.bridge).unwrap();
    }

    fn send_raw(&self, bytes: &[u8]) {
        self.socket.send_to(bytes, self.bridge).unwrap();
    }

    /// The reply line, or `None` when nothing came within `timeout`.
    fn receive_within(&mut self, timeout: Duration) -> Option<String> {
        self.socket.set_read_timeout(Some(timeout)).unwrap();
        match self.socket.recv(&mut self.reply) {
            Ok(n) => Some(String::from_utf8(self.reply[..n].to_vec()).unwrap()),
            Err(_) => None,
        }
    }

    fn receive(&mut self) -> String {
        self.receive_within(Duration::from_secs(5))
            .expect("the bridge answers every new frame")
    }

    fn exchange(&mut self, frame_count: u32, pwm: [u16; 4]) -> Value {
        self.send(frame_count, pwm);
        serde_json::from_str(&self.receive()).unwrap()
    }
}

fn vector(v: &Value, key: &str) -> Vector3<f64> {
    let a = key
        .split('.')
        .fold(v, |v, k| &v[k])
        .as_array()
        .unwrap_or_else(|| panic!("{key} in {v}"));
    Vector3::new(
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    )
}

/// The reply's timestamp is `t_s` (an integer count of 1 ms steps).
fn assert_at(fdm: &Value, t_s: f64) {
    let timestamp = fdm["timestamp"].as_f64().unwrap();
    assert!(
        (timestamp - t_s).abs() < 1e-12,
        "{timestamp} s, not {t_s} s"
    );
}

fn quaternion(v: &Value) -> UnitQuaternion<f64> {
    let q: Vec<f64> = v["quaternion"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// Hover PWM for the iris (thrust ∝ throttle²): mg/4 of 10.34 N at full throttle.
fn hover_pwm() -> u16 {
    let model = iris();
    let (_, max) = model.rotor_limits_n();
    let u = (model.hover_thrust_per_rotor_n() / max.as_slice()[0]).sqrt();
    (1000.0 + 1000.0 * u).round() as u16
}

#[test]
fn frames_repeats_foreign_datagrams_restart_and_silence() {
    let start = VehicleState::at_rest(Vector3::new(1.0, 2.0, 3.0));
    let bridge = bridge(start, 10.0, BackendKind::Model, Duration::from_millis(300));
    let mut fw = Firmware::new(bridge.address);
    let hover = hover_pwm();

    // Frame 1 at 400 Hz is 2.5 physics steps at 1 kHz: it ends at step 3; frame 2 at step 5,
    // frame 3 at step 8 (7.5 rounded up), frame 4 at 10.
    let first = fw.exchange(1, [hover; 4]);
    assert_at(&first, 0.003);
    // NED of ENU (1, 2, 3): (2, 1, −3).
    let p = vector(&first, "position");
    assert!((p - Vector3::new(2.0, 1.0, -3.0)).norm() < 1e-4, "{p}");
    // At hover: the accelerometer reads g up (−z in FRD), the attitude level.
    let f = vector(&first, "imu.accel_body");
    assert!((f - Vector3::new(0.0, 0.0, -9.80665)).norm() < 0.05, "{f}");
    // Level, facing quadsim's +x (east): the firmware's heading of 90°.
    let (roll, pitch, yaw) = quaternion(&first).euler_angles();
    assert!(roll.abs() < 1e-9 && pitch.abs() < 1e-9, "{roll} {pitch}");
    assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{yaw}");
    for (count, t) in [(2, 0.005), (3, 0.008), (4, 0.010)] {
        assert_at(&fw.exchange(count, [hover; 4]), t);
    }

    // A repeated frame gets the very same line, and nothing is stepped.
    fw.send(4, [hover; 4]);
    let line4 = fw.receive();
    fw.send(4, [2000; 4]);
    assert_eq!(fw.receive(), line4);
    assert_at(&fw.exchange(5, [hover; 4]), 0.013);

    // Foreign datagrams (a wrong magic, a short packet, a zero frame rate) are dropped
    // unanswered.
    fw.send_raw(&[0x12, 0x34, 0, 0]);
    fw.send_raw(&18458u16.to_le_bytes());
    let mut zero_rate = Vec::new();
    ServoPacket {
        frame_rate_hz: 0,
        frame_count: 6,
        pwm_us: [1500; 32],
        channels: 16,
    }
    .encode(&mut zero_rate);
    fw.send_raw(&zero_rate);
    assert!(fw.receive_within(Duration::from_millis(100)).is_none());
    assert_at(&fw.exchange(6, [hover; 4]), 0.015);

    // Full throttle for 40 frames (0.1 s): the iris climbs, the specific force goes up.
    let mut last = Value::Null;
    for count in 7..47 {
        last = fw.exchange(count, [2000; 4]);
    }
    assert!(vector(&last, "velocity").z < -0.5, "climbing: {last}");
    assert!(vector(&last, "imu.accel_body").z < -20.0, "{last}");

    // A restart (the frame count goes back): the world starts again, and the restarted
    // firmware's first frame is flown from the start.
    let again = fw.exchange(1, [hover; 4]);
    assert_at(&again, 0.003);
    assert_eq!(vector(&again, "position"), vector(&first, "position"));
    for count in 2..=20 {
        fw.exchange(count, [hover; 4]);
    }

    // Silence ends the run, its log finished.
    drop(fw);
    check_restart_and_silence(&bridge.handle.join().unwrap(), hover);
}

/// The first run ended by the restart, the second by silence, both logs finished, with the
/// servo outputs and the dropped datagrams in the telemetry.
fn check_restart_and_silence(runs: &[(RunSummary, Recording)], hover: u16) {
    assert_eq!(runs.len(), 2);
    let (restarted, log0) = &runs[0];
    assert_eq!(restarted.outcome.kind(), "firmware_restarted");
    assert!(log0.is_finished());
    let (silent, log1) = &runs[1];
    match &silent.outcome {
        Outcome::FirmwareSilent { time_s, waited_s } => {
            // 20 frames of 2.5 ms: 50 ms flown.
            assert!((time_s - 0.050).abs() < 1e-12, "{time_s}");
            assert!(*waited_s >= 0.3, "{waited_s}");
        }
        other => panic!("{other}"),
    }
    assert!(log1.is_finished());
    assert!((log1.time_s.last().unwrap() - 0.050).abs() < 1e-12);
    // The log holds the servo outputs the firmware sent.
    let pwm = log0.telemetry(telemetry_keys::PWM_US[0]).unwrap();
    assert!(pwm.contains(&2000.0) && pwm.contains(&f64::from(hover)));
    let dropped = log0.telemetry(telemetry_keys::DROPPED).unwrap();
    assert_eq!(*dropped.last().unwrap(), 3.0);
}

/// A PD controller in the firmware's frames: position and velocity in NED, attitude FRD → NED,
/// rates FRD; out come four PWM values for the iris (quad X: front right, rear left, front left,
/// rear right; the first two turn counter-clockwise).
struct Pd {
    mixer_inverse: Matrix4<f64>,
    max_thrust_n: f64,
    mass_kg: f64,
    inertia: Vector3<f64>,
}

impl Pd {
    fn new() -> Self {
        let model = iris();
        let (_, max) = model.rotor_limits_n();
        // Rotor positions in FRD (quadsim's FLU with y and z negated).
        let xy_frd = [(0.13, 0.22), (-0.13, -0.2), (0.13, -0.22), (-0.13, 0.2)];
        let yaw = [0.06, 0.06, -0.06, -0.06];
        let mut mixer = Matrix4::zeros();
        for i in 0..4 {
            let (x, y) = xy_frd[i];
            // Thrust along −z at (x, y): torque (−y T, x T, 0); the reaction torque ± k T.
            mixer[(0, i)] = 1.0;
            mixer[(1, i)] = -y;
            mixer[(2, i)] = x;
            mixer[(3, i)] = yaw[i];
        }
        let j = model.inertia_body();
        Self {
            mixer_inverse: mixer.try_inverse().unwrap(),
            max_thrust_n: max.as_slice()[0],
            mass_kg: model.mass_kg(),
            inertia: Vector3::new(j[(0, 0)], j[(1, 1)], j[(2, 2)]),
        }
    }

    fn pwm(&self, fdm: &Value, target_ned: Vector3<f64>) -> [u16; 4] {
        let g = 9.80665;
        let p = vector(fdm, "position");
        let v = vector(fdm, "velocity");
        let rates = vector(fdm, "imu.gyro");
        let (roll, pitch, yaw) = quaternion(fdm).euler_angles();
        let a = 3.0 * (target_ned - p) - 3.5 * v;
        let thrust = self.mass_kg * (g - a.z) / (roll.cos() * pitch.cos());
        // The heading held at 90° (east, where quadsim's vehicle faces at the start): the
        // acceleration wanted, forward and right of the heading.
        let heading = std::f64::consts::FRAC_PI_2;
        let forward = heading.cos() * a.x + heading.sin() * a.y;
        let right = -heading.sin() * a.x + heading.cos() * a.y;
        let roll_target = (right / g).clamp(-0.4, 0.4);
        let pitch_target = (-forward / g).clamp(-0.4, 0.4);
        let yaw_error = (heading - yaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let (kp, kd) = (200.0, 25.0);
        let torque = Vector3::new(
            self.inertia.x * (kp * (roll_target - roll) - kd * rates.x),
            self.inertia.y * (kp * (pitch_target - pitch) - kd * rates.y),
            self.inertia.z * (0.3 * kp * yaw_error - kd * rates.z),
        );
        let thrusts = self.mixer_inverse * Vector4::new(thrust, torque.x, torque.y, torque.z);
        thrusts
            .map(|t| {
                let u = (t / self.max_thrust_n).clamp(0.0, 1.0).sqrt();
                (1000.0 + 1000.0 * u).round() as u16
            })
            .into()
    }
}

#[test]
fn a_pd_written_in_ned_holds_a_hover_over_udp() {
    // The iris 0.4 m east, 0.3 m south of the target and 0.5 m below it, on rapier.
    let start = VehicleState::at_rest(Vector3::new(0.4, -0.3, 0.5));
    let duration_s = 6.0;
    let bridge = bridge(
        start,
        duration_s,
        BackendKind::Rapier,
        Duration::from_millis(500),
    );
    let mut fw = Firmware::new(bridge.address);
    let pd = Pd::new();
    // ENU (0, 0, 1) in NED.
    let target_ned = Vector3::new(0.0, 0.0, -1.0);
    let mut fdm = fw.exchange(1, [hover_pwm(); 4]);
    let mut count = 2;
    let mut worst_tilt: f64 = 0.0;
    // The run completes at 6 s; the frame then in flight gets no answer.
    while let Some(line) = {
        fw.send(count, pd.pwm(&fdm, target_ned));
        fw.receive_within(Duration::from_secs(2))
    } {
        fdm = serde_json::from_str(&line).unwrap();
        let (roll, pitch, _) = quaternion(&fdm).euler_angles();
        worst_tilt = worst_tilt.max(roll.abs().max(pitch.abs()));
        count += 1;
    }
    let p = vector(&fdm, "position");
    assert!((p - target_ned).norm() < 0.05, "held at {p} (NED)");
    assert!(worst_tilt < 0.45, "{worst_tilt}");
    // 6 s at 400 Hz: 2400 frames (the last unanswered).
    assert_eq!(count, 2400);

    let runs = bridge.handle.join().unwrap();
    assert_eq!(runs.len(), 1);
    let (summary, log) = &runs[0];
    assert!(summary.outcome.is_completed(), "{}", summary.outcome);
    // quadsim's own log of the truth agrees with what the firmware was told.
    let last = log.position_world.last().unwrap();
    assert!((last - Vector3::new(0.0, 0.0, 1.0)).norm() < 0.05, "{last}");
}
