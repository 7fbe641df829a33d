//! The names of the telemetry signals that controllers report and that sinks, metrics and
//! figures read, defined once (per axis x, y, z unless said otherwise).
//!
//! They are `static`, not `const`: a `const` is copied into every crate that names it, so the
//! name a controller pushes and the one a sink asks for could be two copies of the text, and
//! [`crate::Telemetry::get`] would have to compare their bytes; a `static` is one place, and the
//! lookup compares addresses.

/// The funnel's bound `B(t)` on the position error, m.
pub static FUNNEL_BOUND_M: [&str; 3] = ["funnel_bound_x_m", "funnel_bound_y_m", "funnel_bound_z_m"];
/// The funnel variable `z`.
pub static FUNNEL_VARIABLE: [&str; 3] = ["z_x", "z_y", "z_z"];
/// Its rate `ż`, 1/s.
pub static FUNNEL_VARIABLE_RATE: [&str; 3] = ["z_dot_x", "z_dot_y", "z_dot_z"];
/// The position error the controller saw, world frame, m.
pub static POSITION_ERROR_M: [&str; 3] = ["error_x_m", "error_y_m", "error_z_m"];
/// The position-level disturbance estimate `D̂_p`, m/s².
pub static POSITION_DISTURBANCE_ESTIMATE: [&str; 3] = ["d_hat_p_x", "d_hat_p_y", "d_hat_p_z"];
/// The attitude-level disturbance estimate `D̂_a`, rad/s² (roll, pitch, yaw channels).
pub static ATTITUDE_DISTURBANCE_ESTIMATE: [&str; 3] = ["d_hat_a_x", "d_hat_a_y", "d_hat_a_z"];
/// The attitude reference `r_Θ` (roll, pitch, yaw), rad.
pub static ATTITUDE_REFERENCE_RAD: [&str; 3] = ["r_phi_rad", "r_theta_rad", "r_psi_rad"];
/// The commanded collective thrust, N.
pub static THRUST_COMMAND_N: &str = "u_thrust_n";
/// The commanded body torques (roll, pitch, yaw), N·m.
pub static TORQUE_COMMAND_NM: [&str; 3] = ["u_phi_nm", "u_theta_nm", "u_psi_nm"];
/// Control steps so far with the error outside the funnel.
pub static FUNNEL_VIOLATION_STEPS: &str = "funnel_violation_steps";
/// Times a controller's numerical guard clamped a value so far.
pub static GUARD_CLAMPS: &str = "guard_clamps";
