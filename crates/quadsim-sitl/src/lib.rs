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
//! - [`Lockstep`]: what a frame asks for — a step, the same reply again, or a reset.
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

mod fdm_reply;
pub mod frames;
mod lockstep;
mod servo_packet;

pub use fdm_reply::{FdmReply, FlightDynamics};
pub use lockstep::{FrameAction, Lockstep};
pub use servo_packet::{MAGIC_16, MAGIC_32, PacketError, ServoPacket};
