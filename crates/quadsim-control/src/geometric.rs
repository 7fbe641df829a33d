use nalgebra::{Matrix3, Rotation3, Vector3};
use quadsim_core::{Command, ControlInput, Controller, Measurement, Telemetry, VehicleParams};
use serde::{Deserialize, Serialize};

use quadsim_core::OutOfRange;

/// Gains of [`GeometricController`], normalised by mass and inertia so that one set flies vehicles
/// of any size: position and velocity gains are accelerations per metre and per m/s, attitude
/// gains angular accelerations per radian and per rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeometricGains {
    /// Position gain `k_x`, 1/s².
    pub position: f64,
    /// Velocity gain `k_v`, 1/s.
    pub velocity: f64,
    /// Integral gain on the position error, 1/s³ (0, the default, disables it: the baseline is
    /// meant to be disturbance-unaware).
    pub integral: f64,
    /// Largest magnitude of each component of the integrated position error, m·s.
    pub integral_limit: f64,
    /// Attitude gain `k_R`, 1/s².
    pub attitude: f64,
    /// Body-rate gain `k_Ω`, 1/s.
    pub rate: f64,
    /// Largest tilt the position loop may ask for, rad.
    pub max_tilt_rad: f64,
}

impl Default for GeometricGains {
    fn default() -> Self {
        Self {
            position: 6.0,
            velocity: 4.5,
            integral: 0.0,
            integral_limit: 0.5,
            attitude: 150.0,
            rate: 24.0,
            max_tilt_rad: 0.7,
        }
    }
}

/// The geometric tracking controller on SE(3) of Lee, Leok & McClamroch (CDC 2010), with an
/// integral term, drag feed-forward and a tilt limit:
///
/// ```text
/// a_d = −k_x e_p − k_v e_v − k_i ∫e_p + r̈ + g ẑ + k_p ⊙ v        (tilt-limited)
/// u_T = m a_d · R ẑ
/// R_d = [b₁ b₂ b₃],  b₃ = a_d/|a_d|,  b₂ = b₃ × [cos ψ_r, sin ψ_r, 0] normalised,  b₁ = b₂ × b₃
/// e_R = ½ (R_dᵀ R − Rᵀ R_d)^∨,   e_Ω = Ω − Rᵀ R_d Ω_d  (Ω_d from the yaw rate)
/// u_ω = J (−k_R e_R − k_Ω e_Ω) + Ω × J Ω
/// ```
/// It knows nothing of disturbances: the baseline that tests the simulator itself.
#[derive(Debug, Clone)]
pub struct GeometricController {
    gains: GeometricGains,
    mass_kg: f64,
    inertia: Matrix3<f64>,
    gravity: f64,
    linear_drag_per_s: Vector3<f64>,
    integral: Vector3<f64>,
    last_error_m: Vector3<f64>,
    last_thrust_n: f64,
    last_torque_body: Vector3<f64>,
}

impl GeometricGains {
    /// Checks every gain against its allowed range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        for (name, value) in [
            ("position", self.position),
            ("velocity", self.velocity),
            ("attitude", self.attitude),
            ("rate", self.rate),
            ("max_tilt_rad", self.max_tilt_rad),
        ] {
            OutOfRange::positive(name, value)?;
        }
        OutOfRange::non_negative("integral", self.integral)?;
        OutOfRange::non_negative("integral_limit", self.integral_limit)?;
        if self.max_tilt_rad >= std::f64::consts::FRAC_PI_2 {
            return Err(OutOfRange::new(
                "max_tilt_rad",
                self.max_tilt_rad,
                "(0, π/2) rad",
            ));
        }
        Ok(())
    }
}

impl Default for GeometricController {
    /// The controller with [`GeometricGains::default`].
    fn default() -> Self {
        Self::new(GeometricGains::default()).expect("the default gains are in range")
    }
}

impl GeometricController {
    /// A controller with `gains`, refused unless every gain is finite and > 0 (`integral` and
    /// `integral_limit` ≥ 0) and `max_tilt_rad` < π/2; vehicle parameters arrive with
    /// [`Controller::reset`].
    pub fn new(gains: GeometricGains) -> Result<Self, OutOfRange> {
        gains.validate()?;
        Ok(Self {
            gains,
            mass_kg: 1.0,
            inertia: Matrix3::identity(),
            gravity: quadsim_core::STANDARD_GRAVITY_M_S2,
            linear_drag_per_s: Vector3::zeros(),
            integral: Vector3::zeros(),
            last_error_m: Vector3::zeros(),
            last_thrust_n: 0.0,
            last_torque_body: Vector3::zeros(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &GeometricGains {
        &self.gains
    }
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

impl Controller for GeometricController {
    fn name(&self) -> &str {
        "geometric"
    }

    /// Never: it flies on the state alone.
    fn reads_ranges(&self) -> bool {
        false
    }

    fn reset(&mut self, vehicle: &VehicleParams, _initial: &Measurement) {
        self.mass_kg = vehicle.mass_kg;
        self.inertia = vehicle.inertia_body;
        self.gravity = vehicle.gravity_m_s2;
        self.linear_drag_per_s = vehicle.linear_drag_per_s;
        self.integral = Vector3::zeros();
        self.last_error_m = Vector3::zeros();
        self.last_thrust_n = 0.0;
        self.last_torque_body = Vector3::zeros();
    }

    fn update(&mut self, input: &ControlInput<'_>) -> Command {
        let g = &self.gains;
        let s = &input.measurement.state;
        let r = input.reference;
        let e_p = s.position_world - r.position_world;
        let e_v = s.velocity_world - r.velocity_world;
        self.integral = (self.integral + e_p * input.dt_s)
            .map(|x| x.clamp(-g.integral_limit, g.integral_limit));
        self.last_error_m = e_p;

        let mut a_d = -g.position * e_p - g.velocity * e_v - g.integral * self.integral
            + r.acceleration_world
            + Vector3::new(0.0, 0.0, self.gravity)
            + self.linear_drag_per_s.component_mul(&s.velocity_world);
        // Tilt limit: keep some upward acceleration and cap the horizontal part.
        a_d.z = a_d.z.max(0.2 * self.gravity);
        let horizontal = (a_d.x * a_d.x + a_d.y * a_d.y).sqrt();
        let max_horizontal = a_d.z * g.max_tilt_rad.tan();
        if horizontal > max_horizontal {
            let k = max_horizontal / horizontal;
            a_d.x *= k;
            a_d.y *= k;
        }

        let rot = s.attitude.to_rotation_matrix();
        let body_z = rot * Vector3::z();
        let thrust_n = self.mass_kg * a_d.dot(&body_z);
        self.last_thrust_n = thrust_n;

        let b3 = a_d.normalize();
        let heading = Vector3::new(r.yaw_rad.cos(), r.yaw_rad.sin(), 0.0);
        let b2 = b3.cross(&heading).normalize();
        let b1 = b2.cross(&b3);
        let rot_d = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[b1, b2, b3]));
        let r_m = rot.matrix();
        let rd_m = rot_d.matrix();
        let e_r = 0.5 * vee(&(rd_m.transpose() * r_m - r_m.transpose() * rd_m));
        let omega_d_body = r_m.transpose() * rd_m * Vector3::new(0.0, 0.0, r.yaw_rate_rad_s);
        let e_w = s.rates_body - omega_d_body;
        let w = s.rates_body;
        let torque_body =
            self.inertia * (-g.attitude * e_r - g.rate * e_w) + w.cross(&(self.inertia * w));
        self.last_torque_body = torque_body;
        Command::ThrustTorque {
            thrust_n,
            torque_body,
        }
    }

    fn telemetry(&self, out: &mut Telemetry) {
        use quadsim_core::telemetry_keys as key;
        for i in 0..3 {
            out.push(key::POSITION_ERROR_M[i], self.last_error_m[i]);
        }
        out.push(key::THRUST_COMMAND_N, self.last_thrust_n);
        for i in 0..3 {
            out.push(key::TORQUE_COMMAND_NM[i], self.last_torque_body[i]);
        }
    }
}
