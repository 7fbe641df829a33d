//! External disturbances: forces and torques the simulator applies on top of rotors, gravity and
//! drag. The controller never sees them; observers estimate them.

mod constant;
mod paper_sinusoids;
mod step_gust;

pub use constant::ConstantWrench;
pub use paper_sinusoids::PaperSinusoids;
pub use step_gust::StepGust;

use crate::{VehicleParams, VehicleState, Wrench};

/// A source of external force and torque.
pub trait Disturbance: Send {
    /// A short name for tables and logs.
    fn name(&self) -> &str;

    /// The wrench at time `t_s` on a vehicle in `state` with parameters `vehicle` (acceleration-level
    /// disturbances scale by its mass and inertia).
    fn wrench(&mut self, t_s: f64, state: &VehicleState, vehicle: &VehicleParams) -> Wrench;
}

/// Any disturbance, boxed (see the `From` impl of `Box<dyn Controller>`).
impl<D: Disturbance + 'static> From<D> for Box<dyn Disturbance> {
    fn from(disturbance: D) -> Self {
        Box::new(disturbance)
    }
}
