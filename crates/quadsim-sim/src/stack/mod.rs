//! The flight stack: what flies the vehicle from what it can know. [`FlightStack`] is the seam
//! (quadsim's own [`OnboardStack`], or an autopilot in the loop); [`Sensing`] is the onboard
//! stack's sensors and estimator; [`RayReadouts`] its cameras' and lidars' images as read, with
//! their noise; [`StackFaults`] what is injected into what it sees and does; [`ReplayStack`] a
//! logged input sequence played back open loop.

pub(crate) mod faults;
pub(crate) mod flight_stack;
pub(crate) mod onboard_stack;
pub(crate) mod ray_readouts;
pub(crate) mod replay_stack;
pub(crate) mod sensing;

pub use faults::{Dropout, SensorNoise, StackFaults};
pub use flight_stack::{FlightStack, PlantOutput, StackCommand};
pub use onboard_stack::OnboardStack;
pub use ray_readouts::{DepthImage, LidarScan, RayReadouts};
pub use replay_stack::ReplayStack;
pub use sensing::{EstimationSummary, Sensing};
