//! The flight stack: what flies the vehicle from what it can know. [`FlightStack`] is the seam
//! (quadsim's own [`OnboardStack`], or an autopilot in the loop); [`Sensing`] is the onboard
//! stack's sensors and estimator.
//!
//! [`FlightStack`]: flight_stack::FlightStack
//! [`OnboardStack`]: onboard_stack::OnboardStack
//! [`Sensing`]: sensing::Sensing

pub(crate) mod faults;
pub(crate) mod flight_stack;
pub(crate) mod onboard_stack;
pub(crate) mod ray_readouts;
pub(crate) mod sensing;
