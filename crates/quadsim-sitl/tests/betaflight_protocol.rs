//! Betaflight's simulator protocol, the test playing the firmware on free ports (no firmware
//! needed): what each flight dynamics packet carries, the RC the pilot sends before arming, the
//! motor outputs as thrusts (the hover output holds the vehicle), and quadsim's sensor models in
//! the packets when the world declares them.

use std::net::UdpSocket;
use std::time::Duration;

use nalgebra::Vector3;
use quadsim_core::{FlatOutput, VehicleState};
use quadsim_sim::{BackendKind, Simulation, StepStatus};
use quadsim_sitl::betaflight::{
    BetaflightLink, BetaflightStack, FdmPacket, RcPacket, frames as bf,
};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// The packets a fake firmware received, decoded (18 doubles each), and the RC it got.
struct Seen {
    fdm: Vec<[f64; 18]>,
    rc: Vec<[u16; 16]>,
    final_height_m: f64,
}

/// What a fake firmware received: each packet's 18 values, and the RC channels.
type Received = (Vec<[f64; 18]>, Vec<[u16; 16]>);

/// A firmware on `state_socket` answering each of `steps` packets with `output` on every motor,
/// then reading what RC came: the packets' values and the RC channels.
fn fake_firmware(
    state_socket: UdpSocket,
    rc_socket: UdpSocket,
    motors_to: std::net::SocketAddr,
    steps: usize,
    output: f32,
) -> std::thread::JoinHandle<Received> {
    std::thread::spawn(move || {
        state_socket
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        let mut answer = Vec::new();
        for _ in 0..4 {
            answer.extend_from_slice(&output.to_le_bytes());
        }
        let mut datagram = [0u8; 256];
        let mut fdm = Vec::new();
        while fdm.len() < steps {
            let n = state_socket.recv(&mut datagram).unwrap();
            assert_eq!(n, FdmPacket::BYTES);
            let mut values = [0.0; 18];
            for (k, v) in values.iter_mut().enumerate() {
                *v = f64::from_le_bytes(datagram[8 * k..8 * k + 8].try_into().unwrap());
            }
            fdm.push(values);
            state_socket.send_to(&answer, motors_to).unwrap();
        }
        rc_socket
            .set_read_timeout(Some(Duration::from_millis(200)))
            .unwrap();
        let mut rc = Vec::new();
        while let Ok(n) = rc_socket.recv(&mut datagram) {
            assert_eq!(n, RcPacket::BYTES);
            let mut channels = [0u16; 16];
            for (k, c) in channels.iter_mut().enumerate() {
                *c = u16::from_le_bytes([datagram[8 + 2 * k], datagram[9 + 2 * k]]);
            }
            rc.push(channels);
        }
        (fdm, rc)
    })
}

/// Flies the iris at 1 m on model (1) for `steps` physics steps with a fake firmware that
/// answers every packet with `output` on each motor.
fn fly(steps: usize, output: f32, sensors: bool) -> Seen {
    let state_socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let rc_socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let ports = [
        0,
        state_socket.local_addr().unwrap().port(),
        rc_socket.local_addr().unwrap().port(),
    ];
    let link = BetaflightLink::bind_ports(
        std::net::Ipv4Addr::LOCALHOST.into(),
        ports,
        Duration::from_secs(2),
    )
    .unwrap();
    let motors_to = link.motor_address().unwrap();
    let firmware = fake_firmware(state_socket, rc_socket, motors_to, steps, output);
    let scenario =
        quadsim_world::Scenario::load(format!("{ROOT}/worlds/hover_sensors.toml")).unwrap();
    let model = quadsim_model::load_urdf(format!("{ROOT}/models/iris.urdf"))
        .unwrap()
        .model;
    let hover = Box::new(FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0));
    let mut stack = BetaflightStack::for_model(link, &model, 1000.0, hover);
    if sensors {
        let sensing = scenario
            .config()
            .stack
            .sensing
            .expect("hover_sensors has sensors");
        stack = stack.with_sensors(&sensing.sensors).unwrap();
    }
    let mut sim = Simulation::builder(model)
        .flight_stack(stack)
        .no_disturbances()
        .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0)))
        .duration_s(60.0)
        .backend(BackendKind::Model)
        .build()
        .unwrap();
    for _ in 0..steps {
        assert_eq!(sim.step(), StepStatus::Running);
    }
    let final_height_m = sim.state().position_world.z;
    drop(sim);
    let (fdm, rc) = firmware.join().unwrap();
    Seen {
        fdm,
        rc,
        final_height_m,
    }
}

/// The motor output that holds the iris: its thrust goes with the output's square.
fn hover_output() -> f32 {
    let model = quadsim_model::load_urdf(format!("{ROOT}/models/iris.urdf"))
        .unwrap()
        .model;
    let (_, max) = model.rotor_limits_n();
    (model.mass_kg() * model.gravity_m_s2 / max.sum()).sqrt() as f32
}

#[test]
fn each_packet_carries_the_truth_in_the_firmwares_frames() {
    let seen = fly(1000, hover_output(), false);
    for (k, p) in seen.fdm.iter().enumerate() {
        assert!((p[0] - k as f64 * 1e-3).abs() < 1e-12, "timestamp {}", p[0]);
    }
    let p = seen.fdm[500];
    // Level at hover: no rates, the packet's accelerometer −g on z (the firmware negates it),
    // the attitude the identity, 1 m above the home, the ISA pressure there.
    assert_eq!(&p[1..4], &[0.0, 0.0, 0.0]);
    assert!((p[4]).abs() < 1e-6 && (p[5]).abs() < 1e-6, "{p:?}");
    assert!((p[6] + 9.80665).abs() < 1e-3, "{}", p[6]);
    assert_eq!(&p[7..11], &[1.0, 0.0, 0.0, 0.0]);
    assert_eq!(p[14], bf::HOME_LONGITUDE_DEG);
    assert_eq!(p[15], bf::HOME_LATITUDE_DEG);
    assert!(
        (p[16] - (bf::HOME_ALTITUDE_M + 1.0)).abs() < 1e-3,
        "{}",
        p[16]
    );
    assert!((p[17] - bf::pressure_pa(p[16])).abs() < 1e-6);
    // The hover output holds the vehicle: the motor mapping is the square law.
    assert!(
        (seen.final_height_m - 1.0).abs() < 1e-3,
        "{}",
        seen.final_height_m
    );
    // Before arming (6 s): sticks centred, throttle and AUX1 low, every other step (500 sent;
    // the socket's buffer keeps a few hundred of those the fake firmware reads at the end).
    assert!((100..=500).contains(&seen.rc.len()), "{}", seen.rc.len());
    assert_eq!(&seen.rc[0][..5], &[1500, 1500, 1000, 1500, 1000]);
}

#[test]
fn a_world_with_sensors_sends_the_imu_s_readings() {
    let seen = fly(1000, hover_output(), true);
    let gyro_x: Vec<f64> = seen.fdm.iter().map(|p| p[1]).collect();
    let mean = gyro_x.iter().sum::<f64>() / gyro_x.len() as f64;
    let std = (gyro_x.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / gyro_x.len() as f64).sqrt();
    // The truth is still (no rates): what the firmware gets is the IMU's noise (ADIS16448's).
    assert!(std > 1e-4 && std < 0.1, "{std}");
    let accel_z: Vec<f64> = seen.fdm.iter().map(|p| p[6]).collect();
    assert!(accel_z.windows(2).any(|w| w[0] != w[1]));
}

/// A firmware that never answers: the link sends the packet, again after its resend time, and
/// reports no answer once its wait is over — with a wait of zero too (taken as 1 ms; a socket's
/// read timeout cannot be zero).
#[test]
fn an_unanswered_packet_is_no_answer_even_with_no_wait() {
    for wait in [Duration::ZERO, Duration::from_millis(7)] {
        let state_socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        let rc_socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        let ports = [
            0,
            state_socket.local_addr().unwrap().port(),
            rc_socket.local_addr().unwrap().port(),
        ];
        let mut link =
            BetaflightLink::bind_ports(std::net::Ipv4Addr::LOCALHOST.into(), ports, wait).unwrap();
        let answer = link.exchange(&FdmPacket::default()).unwrap();
        assert!(answer.is_none(), "{answer:?}");
        let stats = *link.stats();
        assert_eq!((stats.sent, stats.answered), (1, 0), "{stats:?}");
        // 7 ms at 2 ms a resend: sent again three times; no wait: not sent again.
        let again = if wait.is_zero() { 0 } else { 3 };
        assert_eq!(stats.resent, again, "{stats:?}");
        // What reached the silent firmware: the packet and each resend, all the same.
        state_socket.set_nonblocking(true).unwrap();
        let mut datagram = [0u8; 256];
        let mut got = 0;
        while let Ok(n) = state_socket.recv(&mut datagram) {
            assert_eq!(n, FdmPacket::BYTES);
            got += 1;
        }
        assert_eq!(got, 1 + again);
    }
}
