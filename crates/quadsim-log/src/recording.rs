use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{LogError, LogSink, RangeVec, RotorVec, StepRecord};

/// Every step of a run in memory, one column per quantity (reserve the run's length with
/// [`Recording::with_capacity`] and recording never reallocates).
///
/// Row `k` is the record of step `k`: the state at `t_k`, the reference, the controller's
/// telemetry of its update at `t_k`, the input applied over `[t_k, t_k+1]`, and the true external
/// and lumped disturbances.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// Position, world frame, m.
    pub position_world: Vec<Vector3<f64>>,
    /// Velocity, world frame, m/s.
    pub velocity_world: Vec<Vector3<f64>>,
    /// Body-to-world attitude.
    pub attitude: Vec<UnitQuaternion<f64>>,
    /// Body rates, rad/s.
    pub rates_body: Vec<Vector3<f64>>,
    /// Reference position, world frame, m.
    pub reference_position_world: Vec<Vector3<f64>>,
    /// Reference velocity, world frame, m/s.
    pub reference_velocity_world: Vec<Vector3<f64>>,
    /// Reference yaw, rad.
    pub reference_yaw_rad: Vec<f64>,
    /// Collective thrust applied, N.
    pub thrust_n: Vec<f64>,
    /// Torque applied, body frame, N·m.
    pub torque_body: Vec<Vector3<f64>>,
    /// Rotor thrusts applied, N.
    pub rotor_thrusts_n: Vec<RotorVec>,
    /// External disturbance force, world frame, N.
    pub disturbance_force_world: Vec<Vector3<f64>>,
    /// External disturbance torque, body frame, N·m.
    pub disturbance_torque_body: Vec<Vector3<f64>>,
    /// True lumped disturbance `D_p`, m/s².
    pub lumped_acceleration_world: Vec<Vector3<f64>>,
    /// True lumped disturbance `D_a`, rad/s².
    pub lumped_angular_acceleration_body: Vec<Vector3<f64>>,
    /// Range-finder readings, m: one entry per record when the world has a range finder, none
    /// otherwise.
    pub ranges_m: Vec<RangeVec>,
    telemetry_names: Vec<&'static str>,
    telemetry_values: Vec<f64>,
    finished: bool,
}

impl Recording {
    /// An empty recording.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty recording with room for `steps` records.
    pub fn with_capacity(steps: usize) -> Self {
        Self {
            time_s: Vec::with_capacity(steps),
            position_world: Vec::with_capacity(steps),
            velocity_world: Vec::with_capacity(steps),
            attitude: Vec::with_capacity(steps),
            rates_body: Vec::with_capacity(steps),
            reference_position_world: Vec::with_capacity(steps),
            reference_velocity_world: Vec::with_capacity(steps),
            reference_yaw_rad: Vec::with_capacity(steps),
            thrust_n: Vec::with_capacity(steps),
            torque_body: Vec::with_capacity(steps),
            rotor_thrusts_n: Vec::with_capacity(steps),
            disturbance_force_world: Vec::with_capacity(steps),
            disturbance_torque_body: Vec::with_capacity(steps),
            lumped_acceleration_world: Vec::with_capacity(steps),
            lumped_angular_acceleration_body: Vec::with_capacity(steps),
            ranges_m: Vec::new(),
            telemetry_names: Vec::new(),
            telemetry_values: Vec::new(),
            finished: false,
        }
    }

    /// Number of records.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// True once the run finished the sink.
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Tracking error `p − r` of each record, world frame, m.
    pub fn position_error_world(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        self.position_world
            .iter()
            .zip(&self.reference_position_world)
            .map(|(p, r)| p - r)
    }

    /// The names of the telemetry channels, in the order the controller reports them.
    pub fn telemetry_names(&self) -> &[&'static str] {
        &self.telemetry_names
    }

    /// One telemetry channel over the run (`None` if the controller never reported it).
    pub fn telemetry(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.telemetry_names.iter().position(|n| *n == name)?;
        let stride = self.telemetry_names.len();
        Some(
            self.telemetry_values
                .iter()
                .skip(k)
                .step_by(stride)
                .copied()
                .collect(),
        )
    }
}

impl LogSink for Recording {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        if self.time_s.is_empty() {
            self.telemetry_names = r.telemetry.entries().iter().map(|(n, _)| *n).collect();
            self.telemetry_values
                .reserve(self.time_s.capacity() * self.telemetry_names.len());
        }
        self.time_s.push(r.time_s);
        self.position_world.push(r.state.position_world);
        self.velocity_world.push(r.state.velocity_world);
        self.attitude.push(r.state.attitude);
        self.rates_body.push(r.state.rates_body);
        self.reference_position_world
            .push(r.reference.position_world);
        self.reference_velocity_world
            .push(r.reference.velocity_world);
        self.reference_yaw_rad.push(r.reference.yaw_rad);
        self.thrust_n.push(r.applied.thrust_n);
        self.torque_body.push(r.applied.torque_body);
        self.rotor_thrusts_n.push(r.applied.rotor_thrusts_n);
        self.disturbance_force_world.push(r.disturbance.force_world);
        self.disturbance_torque_body.push(r.disturbance.torque_body);
        self.lumped_acceleration_world
            .push(r.lumped.acceleration_world);
        self.lumped_angular_acceleration_body
            .push(r.lumped.angular_acceleration_body);
        if !r.ranges_m.is_empty() {
            if self.ranges_m.capacity() == 0 {
                self.ranges_m.reserve(self.time_s.capacity());
            }
            self.ranges_m.push(*r.ranges_m);
        }
        let entries = r.telemetry.entries();
        let same_layout = entries.len() == self.telemetry_names.len()
            && entries
                .iter()
                .zip(&self.telemetry_names)
                .all(|((n, _), m)| n == m);
        if same_layout {
            self.telemetry_values
                .extend(entries.iter().map(|(_, v)| *v));
        } else {
            // A controller whose channels change: keep the first layout, NaN where absent.
            for name in &self.telemetry_names {
                let v = r.telemetry.get(name).unwrap_or(f64::NAN);
                self.telemetry_values.push(v);
            }
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), LogError> {
        self.finished = true;
        Ok(())
    }
}
