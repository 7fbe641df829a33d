//! # quadsim-sitl
//!
//! Real flight firmware in quadsim's loop: what a bridge to a software-in-the-loop autopilot
//! needs besides its socket.
//!
//! - [`frames`]: quadsim's REP 103 frames (world ENU, body FLU) against the firmware's (earth
//!   NED, body FRD), each conversion a named function;
//! - [`ServoPacket`]: ArduPilot's JSON backend's servo packet, decoded with its magic and length
//!   checked ([`PacketError`] for anything else, never a panic);
//! - [`FdmReply`]: the JSON line answering each frame, from [`FlightDynamics`] in quadsim's
//!   frames;
//! - [`Lockstep`]: what a frame asks for — a step, the same reply again, or a reset;
//! - [`JsonLink`]: quadsim's end of the backend, a UDP socket in lockstep with the firmware
//!   (repeats answered with the same line, foreign datagrams counted and dropped, silence timed);
//! - [`ArduPilotStack`]: the firmware as quadsim's [`quadsim_sim::stack::FlightStack`] (its servo
//!   outputs as rotor thrusts through [`PwmMotors`]; the truth as its flight dynamics);
//! - [`fly_json`]: a world flown run after run while the firmware restarts;
//! - [`betaflight`]: Betaflight's SITL (its simulator protocol, frames, process and CLI
//!   configuration) flown in acro mode by quadsim's outer loop ([`betaflight::StickPilot`]).
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use quadsim_sitl::{FdmReply, FlightDynamics, FrameAction, Lockstep, ServoPacket};
//!
//! // The firmware's first frame: 16 channels at 400 Hz, motors at 1500 µs.
//! let sent = ServoPacket { frame_rate_hz: 400, frame_count: 1, pwm_us: [1500; 32], channels: 16 };
//! let mut datagram = Vec::new();
//! sent.encode(&mut datagram);
//!
//! let packet = ServoPacket::decode(&datagram)?;
//! let mut lockstep = Lockstep::new();
//! assert_eq!(lockstep.on_frame(&packet), FrameAction::Step { dt_s: 0.0025 });
//! let mut reply = FdmReply::new();
//! let line = reply.write(&FlightDynamics {
//!     time_s: 0.0025,
//!     rates_body: Vector3::zeros(),
//!     specific_force_body: Vector3::new(0.0, 0.0, 9.80665),
//!     position_world: Vector3::new(0.0, 0.0, 1.0),
//!     velocity_world: Vector3::zeros(),
//!     attitude: UnitQuaternion::identity(),
//! });
//! assert!(line.contains("\"position\":[0,0,-1]"));
//! # Ok::<(), quadsim_sitl::PacketError>(())
//! ```
#![warn(missing_docs)]

mod ardupilot_stack;
pub mod betaflight;
mod fdm_reply;
pub mod frames;

mod json_link;
mod json_session;
mod lockstep;
mod mission;
mod pwm_motors;
mod servo_packet;

pub use ardupilot_stack::{ArduPilotStack, telemetry_keys};
pub use fdm_reply::{FdmReply, FlightDynamics};
pub use json_link::{DEFAULT_SILENCE, Frame, JsonLink, LinkError, LinkStats};
pub use json_session::fly_json;
pub use lockstep::{FrameAction, Lockstep};
pub use mission::Mission;
pub use pwm_motors::PwmMotors;
/// What a firmware's IMU reads, from the truth (quadsim-sensors' [`quadsim_sensors::ImuTruth`]).
pub use quadsim_sensors::ImuTruth;
pub use servo_packet::{MAGIC_16, MAGIC_32, PacketError, ServoPacket};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
