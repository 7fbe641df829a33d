use nalgebra::Vector3;

/// The direction a propeller turns, seen from above (looking down the body −z axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spin {
    /// Counter-clockwise seen from above (propeller angular velocity along +z body). The drag on
    /// the propeller pushes the body the other way: reaction torque along −z.
    Ccw,
    /// Clockwise seen from above: reaction torque along +z.
    Cw,
}

impl Spin {
    /// Sign of the reaction torque on the body about +z body per unit thrust.
    pub fn reaction_sign(self) -> f64 {
        match self {
            Spin::Ccw => -1.0,
            Spin::Cw => 1.0,
        }
    }
}

/// One rotor: where it sits, which way it turns, what it can do.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    /// Name, for messages and logs.
    pub name: String,
    /// Position of the rotor hub in the body frame (relative to the body origin), m.
    pub position_body: Vector3<f64>,
    /// Spin direction.
    pub spin: Spin,
    /// Reaction torque per newton of thrust, m (the paper's `c`; `k_m / k_f` for propellers).
    pub torque_per_thrust_m: f64,
    /// Smallest thrust, N (0 for real propellers).
    pub min_thrust_n: f64,
    /// Largest thrust, N.
    pub max_thrust_n: f64,
    /// First-order motor time constant, s (0: the thrust follows the command at once). Not
    /// used when the rotor has a [`MotorSpeed`] model.
    pub time_constant_s: f64,
    /// A rotor-speed motor (RotorS/PX4 convention), or `None` for the thrust-level lag above.
    pub motor: Option<MotorSpeed>,
}

/// A motor modelled by its speed, as RotorS and PX4's Gazebo plugins do: thrust `k_f ω²`, drag
/// torque `k_m ω² = c · thrust` (with `c` the rotor's `torque_per_thrust_m`, RotorS's
/// `momentConstant`), and the speed following its command with one time constant spinning up and
/// another spinning down, between 0 and the largest speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorSpeed {
    /// `k_f`, N/(rad/s)² (RotorS's `motorConstant`).
    pub thrust_constant: f64,
    /// Time constant spinning up, s (`timeConstantUp`; 0: at once).
    pub time_constant_up_s: f64,
    /// Time constant spinning down, s (`timeConstantDown`; 0: at once).
    pub time_constant_down_s: f64,
    /// Largest speed, rad/s (`maxRotVelocity`).
    pub max_speed_rad_s: f64,
}

impl MotorSpeed {
    /// The thrust at speed `omega_rad_s`, N.
    pub fn thrust_n(&self, omega_rad_s: f64) -> f64 {
        self.thrust_constant * omega_rad_s * omega_rad_s
    }

    /// The speed that makes `thrust_n` (0 for a thrust ≤ 0), rad/s.
    pub fn speed_for(&self, thrust_n: f64) -> f64 {
        (thrust_n.max(0.0) / self.thrust_constant).sqrt()
    }
}

impl Rotor {
    /// The rotor's thrust axis in the body frame (always body +z).
    pub fn axis_body(&self) -> Vector3<f64> {
        Vector3::z()
    }

    /// The reaction torque on the body for thrust `thrust_n`, body frame, N·m.
    pub fn reaction_torque_body(&self, thrust_n: f64) -> Vector3<f64> {
        Vector3::new(
            0.0,
            0.0,
            self.spin.reaction_sign() * self.torque_per_thrust_m * thrust_n,
        )
    }
}
