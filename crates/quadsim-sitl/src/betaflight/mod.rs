//! Betaflight's SITL in the loop: its simulator protocol over UDP (flight dynamics to 9003, RC
//! to 9004, motors back on 9002), its frames, its process configured through its CLI, and the
//! outer loop that flies it in acro mode. Betaflight is GPL-3: quadsim talks to it over sockets
//! only, and nothing of its code is here.

mod firmware;
pub mod frames;
mod link;
mod msp;
mod pacing;
mod packets;
mod pilot;
mod stack;
mod step_response;

pub use firmware::{BetaflightSitl, CLI_PORT, FirmwareError};
pub use link::{BetaflightLink, BetaflightStats, MOTOR_PORT, RC_PORT, STATE_PORT};
pub use packets::{FdmPacket, MotorPacket, RcPacket};
pub use pilot::{RateStep, StickPilot, Sticks};
pub use stack::{BetaflightStack, telemetry_keys};
pub use step_response::{StepResponse, step_response};
