use crate::FlatOutput;

/// A reference trajectory: a flat output for every time.
pub trait Trajectory: Send + Sync {
    /// A short name for tables and logs.
    fn name(&self) -> &str;

    /// The reference at time `t_s` (s, from the start of the run).
    fn sample(&self, t_s: f64) -> FlatOutput;
}

/// A flat output held for ever: the reference of a hover at its position and yaw (as from
/// [`FlatOutput::stationary`]), or any other constant sample.
impl Trajectory for FlatOutput {
    fn name(&self) -> &str {
        "constant"
    }

    fn sample(&self, _t_s: f64) -> FlatOutput {
        *self
    }
}

/// Any trajectory, boxed (see the `From` impl of `Box<dyn Controller>`).
impl<T: Trajectory + 'static> From<T> for Box<dyn Trajectory> {
    fn from(trajectory: T) -> Self {
        Box::new(trajectory)
    }
}
