//! The firmware bridges add no allocation per physics step: the loop on the model backend (which
//! allocates nothing per step) with the firmware's side played over UDP — ArduPilot's JSON
//! backend, Betaflight's simulator protocol — allocations counted on the simulation's thread
//! only.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::net::UdpSocket;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use nalgebra::Vector3;
use quadsim_core::{FlatOutput, VehicleState};
use quadsim_sim::{BackendKind, Simulation, StepStatus, stack::FlightStack};
use quadsim_sitl::{ArduPilotStack, JsonLink, ServoPacket};

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call goes to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

fn iris() -> quadsim_model::VehicleModel {
    quadsim_model::load_urdf(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/iris.urdf"
    ))
    .unwrap()
    .model
}

fn hover() -> Box<FlatOutput> {
    Box::new(FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0))
}

/// The iris at 1 m on model (1) flown by `stack` for 4500 steps of 1 ms: the allocations on
/// this thread during the last 4000.
fn allocations_of_4000_steps(
    model: quadsim_model::VehicleModel,
    stack: impl FlightStack + 'static,
) -> u64 {
    let mut sim = Simulation::builder(model)
        .flight_stack(stack)
        .no_disturbances()
        .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0)))
        .duration_s(10.0)
        .backend(BackendKind::Model)
        .build()
        .unwrap();
    for _ in 0..500 {
        assert_eq!(sim.step(), StepStatus::Running);
    }
    let before = allocations();
    for _ in 0..4000 {
        assert_eq!(sim.step(), StepStatus::Running);
    }
    allocations() - before
}

#[test]
fn the_bridge_allocates_nothing_per_physics_step() {
    let link = JsonLink::bind("127.0.0.1:0").unwrap();
    let address = link.local_addr().unwrap();
    let link = Arc::new(Mutex::new(link));
    let simulation = std::thread::spawn(move || {
        let model = iris();
        let stack = ArduPilotStack::for_model(link, &model, 1000.0, hover());
        allocations_of_4000_steps(model, stack)
    });
    let firmware = UdpSocket::bind("127.0.0.1:0").unwrap();
    firmware
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    let mut datagram = Vec::new();
    let mut reply = [0u8; 1024];
    // 4500 steps at 1 kHz are 1800 frames at 400 Hz; the last is answered after the count ends.
    for frame_count in 1..=1800 {
        let pwm = 1500 + (frame_count % 7) as u16 * 10;
        ServoPacket {
            frame_rate_hz: 400,
            frame_count,
            pwm_us: [pwm; 32],
            channels: 16,
        }
        .encode(&mut datagram);
        firmware.send_to(&datagram, address).unwrap();
        if frame_count < 1800 {
            firmware.recv(&mut reply).unwrap();
        }
    }
    assert_eq!(simulation.join().unwrap(), 0);
}

/// The same for the Betaflight bridge, a firmware played on free ports: it answers each flight
/// dynamics packet with a motor packet at hover.
#[test]
fn the_betaflight_bridge_allocates_nothing_per_physics_step() {
    use quadsim_sitl::betaflight::{BetaflightLink, BetaflightStack, FdmPacket, RcPacket};
    let firmware_state = UdpSocket::bind("127.0.0.1:0").unwrap();
    let firmware_rc = UdpSocket::bind("127.0.0.1:0").unwrap();
    let ports = [
        0,
        firmware_state.local_addr().unwrap().port(),
        firmware_rc.local_addr().unwrap().port(),
    ];
    let link = BetaflightLink::bind_ports(
        std::net::Ipv4Addr::LOCALHOST.into(),
        ports,
        Duration::from_secs(2),
    )
    .unwrap();
    let motors_to = link.motor_address().unwrap();
    let steps = 4500;
    let firmware = std::thread::spawn(move || {
        firmware_state
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        let mut datagram = [0u8; 256];
        let mut answer = Vec::new();
        for m in [0.6f32; 4] {
            answer.extend_from_slice(&m.to_le_bytes());
        }
        let mut packets = 0;
        while packets < steps {
            let n = firmware_state.recv(&mut datagram).unwrap();
            assert_eq!(n, FdmPacket::BYTES);
            firmware_state.send_to(&answer, motors_to).unwrap();
            packets += 1;
        }
        let mut rc = [0u8; 64];
        firmware_rc
            .set_read_timeout(Some(Duration::from_millis(100)))
            .unwrap();
        assert_eq!(firmware_rc.recv(&mut rc).unwrap(), RcPacket::BYTES);
    });
    let model = iris();
    let stack = BetaflightStack::for_model(link, &model, 1000.0, hover());
    assert_eq!(allocations_of_4000_steps(model, stack), 0);
    firmware.join().unwrap();
}
