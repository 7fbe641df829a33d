//! Identification: a vehicle's parameters fitted to logged flights by linear least squares.
//!
//! Over each sample interval `[t_k, t_k+1]` (the rotor speeds of sample `k` held), with the mass
//! given and the rotors' places and spins those of the vehicle file:
//!
//! - forces, body frame: `m Rᵀ(Δv/Δt + g e_z) = Σ k_i ω_i² e_z − m diag(k_p) Rᵀ v` — linear in
//!   each rotor's thrust constant `k_i` and the linear drag `k_p`;
//! - moments: `J Δω/Δt + ω × Jω = Σ (r_i − c) × k_i ω_i² e_z + c_m Σ s_i k_i ω_i² e_z` — linear
//!   in the inertia's diagonal, the centre of mass `c` (x, y) and the torque per thrust `c_m`
//!   once the `k_i` are known (`s_i` the reaction's sign of rotor `i`'s spin);
//!
//! with the attitude and the rates at the interval's middle. Each value comes with its standard
//! error `σ √((AᵀA)⁻¹)_jj`; a value the flights cannot pin down (relative standard error above
//! [`MAX_RELATIVE_ERROR`]) is refused by name.

use nalgebra::{DMatrix, DVector, Vector3};
use quadsim_model::VehicleModel;
use serde::Serialize;

use crate::ExperimentError;
use crate::replay::FlightLog;

/// The largest relative standard error of an identified value (10 %).
pub const MAX_RELATIVE_ERROR: f64 = 0.1;

/// A fitted value and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fitted {
    /// The value.
    pub value: f64,
    /// Its standard error (same unit).
    pub std_error: f64,
}

/// What [`identify`] fitted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identified {
    /// Each rotor's thrust constant `k_f`, N/(rad/s)², in the vehicle's rotor order.
    pub thrust_constants: Vec<Fitted>,
    /// Whether the flights could not tell the rotors apart, and one thrust constant was fitted
    /// for all (the same value in every entry above).
    pub thrust_constant_shared: bool,
    /// Linear drag `k_p` per body axis, 1/s.
    pub drag_linear_per_s: [Fitted; 3],
    /// The inertia's diagonal, body axes, kg·m².
    pub inertia_kg_m2: [Fitted; 3],
    /// The centre of mass in the body frame (x, y), m.
    pub com_body_m: [Fitted; 2],
    /// Reaction torque per newton of thrust, m (≥ 0 unless held: see `spins_reversed`).
    pub torque_per_thrust_m: Fitted,
    /// Whether the flights yaw the vehicle against its rotors' spins (the torque per thrust
    /// fitted negative): the identified vehicle's rotors then turn the other way.
    pub spins_reversed: bool,
    /// Sample intervals used.
    pub intervals: usize,
    /// RMS residual of the force equations, N, and of the moment equations, N·m.
    pub residual_rms: [f64; 2],
}

/// Why a least-squares problem has no unique answer.
enum Unidentifiable {
    /// This unknown's column is zero: it never acts.
    Never(usize),
    /// These unknowns always act together (the normal matrix is singular).
    Together(Vec<usize>),
}

/// Least squares of `a p = b`, each column scaled to unit norm first: the values and their
/// standard errors, and the RMS residual.
fn least_squares(a: &DMatrix<f64>, b: &DVector<f64>) -> Result<(Vec<Fitted>, f64), Unidentifiable> {
    let (n, p) = a.shape();
    let scales: Vec<f64> = (0..p).map(|j| a.column(j).norm()).collect();
    if let Some(j) = scales.iter().position(|s| *s <= 0.0 || !s.is_finite()) {
        return Err(Unidentifiable::Never(j));
    }
    let mut scaled = a.clone();
    for (j, s) in scales.iter().enumerate() {
        scaled.column_mut(j).scale_mut(1.0 / s);
    }
    let normal = scaled.transpose() * &scaled;
    let singular = normal.clone().symmetric_eigen();
    let (smallest, &low) = singular
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .expect("at least one unknown");
    let inverse = match normal.try_inverse() {
        Some(inverse) if low > 1e-12 => inverse,
        _ => {
            let direction = singular.eigenvectors.column(smallest);
            let together = (0..p).filter(|&j| direction[j].abs() > 0.2).collect();
            return Err(Unidentifiable::Together(together));
        }
    };
    let x = &inverse * (scaled.transpose() * b);
    let residual = b - &scaled * &x;
    let dof = n.saturating_sub(p).max(1) as f64;
    let sigma2 = residual.norm_squared() / dof;
    let fitted = (0..p)
        .map(|j| Fitted {
            value: x[j] / scales[j],
            std_error: (sigma2 * inverse[(j, j)]).max(0.0).sqrt() / scales[j],
        })
        .collect();
    Ok((fitted, (residual.norm_squared() / n as f64).sqrt()))
}

/// One sample interval, as the equations read it.
struct Interval {
    /// Mass times the specific force, body frame, N.
    force_body: Vector3<f64>,
    /// Velocity, body frame, m/s.
    velocity_body: Vector3<f64>,
    /// Rates and their derivative, body frame.
    rates: Vector3<f64>,
    rates_dot: Vector3<f64>,
    /// Each rotor's `ω²`.
    speeds_squared: Vec<f64>,
}

fn intervals(model: &VehicleModel, logs: &[FlightLog]) -> Vec<Interval> {
    let m = model.mass_kg();
    let g = Vector3::new(0.0, 0.0, model.gravity_m_s2);
    let mut out = Vec::new();
    for log in logs {
        let dt = log.sample_period_s;
        for k in 0..log.states.len().saturating_sub(1) {
            let (s0, s1) = (&log.states[k], &log.states[k + 1]);
            let attitude = s0.attitude.slerp(&s1.attitude, 0.5);
            let acceleration = (s1.velocity_world - s0.velocity_world) / dt;
            out.push(Interval {
                force_body: m * attitude.inverse_transform_vector(&(acceleration + g)),
                velocity_body: attitude
                    .inverse_transform_vector(&(0.5 * (s0.velocity_world + s1.velocity_world))),
                rates: 0.5 * (s0.rates_body + s1.rates_body),
                rates_dot: (s1.rates_body - s0.rates_body) / dt,
                speeds_squared: log.rotor_speeds_rad_s[k].iter().map(|w| w * w).collect(),
            });
        }
    }
    out
}

/// Refuses `fitted[j]` named `names[j]` whose relative standard error is too large.
fn check(names: &[String], fitted: &[Fitted]) -> Result<(), ExperimentError> {
    let loose: Vec<String> = names
        .iter()
        .zip(fitted)
        .filter(|(_, f)| f.std_error.is_nan() || f.std_error > MAX_RELATIVE_ERROR * f.value.abs())
        .map(|(n, f)| format!("{n} ({:.3e} ± {:.1e})", f.value, f.std_error))
        .collect();
    if loose.is_empty() {
        return Ok(());
    }
    Err(ExperimentError::Argument {
        argument: "logs",
        message: format!(
            "the flights cannot identify {}; allowed: flights that excite them (relative standard \
             error at most {:.0} %: move, turn and yaw)",
            loose.join(", "),
            100.0 * MAX_RELATIVE_ERROR
        ),
    })
}

fn unidentifiable(names: &[String], why: Unidentifiable) -> ExperimentError {
    let message = match why {
        Unidentifiable::Never(j) => format!(
            "the flights cannot identify {}: it never acts in them; allowed: flights that excite it",
            names[j]
        ),
        Unidentifiable::Together(js) => format!(
            "the flights cannot tell apart {}: they always act together; allowed: flights that \
             excite each (move, turn and yaw)",
            js.iter()
                .map(|&j| names[j].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    ExperimentError::Argument {
        argument: "logs",
        message,
    }
}

/// The vertical force equation's thrust constants (one per rotor, or with `shared` one for all)
/// and vertical drag: the fitted values (the thrust constants first, one per rotor either way)
/// and the RMS residual.
fn fit_vertical(
    model: &VehicleModel,
    rows: &[Interval],
    shared: bool,
) -> Result<(Vec<Fitted>, f64), ExperimentError> {
    let n_rotors = model.rotors().len();
    let m = model.mass_kg();
    let thrusts = if shared { 1 } else { n_rotors };
    let names: Vec<String> = if shared {
        vec!["the rotors' shared thrust constant".to_string()]
    } else {
        model
            .rotors()
            .iter()
            .map(|r| format!("{}'s thrust constant", r.name))
            .collect()
    };
    let names: Vec<String> = names.into_iter().chain(["drag z".to_string()]).collect();
    let mut a = DMatrix::zeros(rows.len(), thrusts + 1);
    let mut b = DVector::zeros(rows.len());
    for (r, row) in rows.iter().enumerate() {
        for (i, w2) in row.speeds_squared.iter().enumerate() {
            a[(r, if shared { 0 } else { i })] += *w2;
        }
        a[(r, thrusts)] = -m * row.velocity_body.z;
        b[r] = row.force_body.z;
    }
    let (z, rms) = least_squares(&a, &b).map_err(|why| unidentifiable(&names, why))?;
    check(&names[..thrusts], &z[..thrusts])?;
    let mut fitted: Vec<Fitted> = (0..n_rotors)
        .map(|i| z[if shared { 0 } else { i }])
        .collect();
    fitted.push(z[thrusts]);
    Ok((fitted, rms))
}

/// The thrust constants (per rotor where the flights tell the rotors apart, else one for all:
/// `true` then) and the drag from the force equations, and the vertical RMS residual.
#[allow(clippy::type_complexity)]
fn fit_forces(
    model: &VehicleModel,
    rows: &[Interval],
    one_thrust_constant: bool,
) -> Result<(Vec<Fitted>, bool, [Fitted; 3], f64), ExperimentError> {
    let n_rotors = model.rotors().len();
    let m = model.mass_kg();
    let (z, shared, rms_z) = if one_thrust_constant {
        let (z, rms) = fit_vertical(model, rows, true)?;
        (z, true, rms)
    } else {
        match fit_vertical(model, rows, false) {
            Ok((z, rms)) => (z, false, rms),
            Err(per_rotor) => match fit_vertical(model, rows, true) {
                Ok((z, rms)) => (z, true, rms),
                Err(one) => {
                    return Err(ExperimentError::Argument {
                        argument: "logs",
                        message: format!(
                            "{per_rotor}; with one thrust constant for all rotors: {one}"
                        ),
                    });
                }
            },
        }
    };
    let mut drag = [z[n_rotors]; 3];
    for axis in 0..2 {
        let a = DMatrix::from_iterator(
            rows.len(),
            1,
            rows.iter().map(|r| -m * r.velocity_body[axis]),
        );
        let b = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.force_body[axis]));
        let name = [["drag x", "drag y"][axis].to_string()];
        let (fitted, _) = least_squares(&a, &b).map_err(|why| unidentifiable(&name, why))?;
        drag[axis] = fitted[0];
    }
    Ok((z[..n_rotors].to_vec(), shared, drag, rms_z))
}

/// The parameters of the moment equations, by the names [`identify`]'s `held` takes.
pub const MOMENT_PARAMETERS: [&str; 6] =
    ["ixx", "iyy", "izz", "com_x", "com_y", "torque_per_thrust"];

/// The index into [`MOMENT_PARAMETERS`] of `spec`, `name` (held at the vehicle file's value) or
/// `name=value` (held at `value`, written into `values`).
fn held_parameter(spec: &str, values: &mut [f64; 6]) -> Result<usize, ExperimentError> {
    let (name, value) = match spec.split_once('=') {
        Some((name, value)) => (name.trim(), Some(value.trim())),
        None => (spec.trim(), None),
    };
    let refuse = |why: String| ExperimentError::Argument {
        argument: "--hold",
        message: why,
    };
    let j = MOMENT_PARAMETERS
        .iter()
        .position(|p| *p == name)
        .ok_or_else(|| {
            refuse(format!(
                "--hold {spec}: allowed: NAME or NAME=VALUE, NAME one of {}",
                MOMENT_PARAMETERS.join(", ")
            ))
        })?;
    if let Some(text) = value {
        let v: f64 = text
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && (j >= 3 || *v > 0.0))
            .ok_or_else(|| {
                refuse(format!(
                    "--hold {spec}: {text:?}; allowed: a number{}",
                    if j < 3 { " > 0 (kg·m²)" } else { " (m)" }
                ))
            })?;
        values[j] = v;
    }
    Ok(j)
}

/// `model`'s own values of [`MOMENT_PARAMETERS`].
fn file_values(model: &VehicleModel) -> [f64; 6] {
    let j = model.mass().inertia_body;
    let c = model.mass().com_body;
    let c_m = model
        .rotors()
        .first()
        .map_or(0.0, |r| r.torque_per_thrust_m);
    [j[(0, 0)], j[(1, 1)], j[(2, 2)], c.x, c.y, c_m]
}

/// The rotors' moments at one interval: `Σ y_i T_i`, `−Σ x_i T_i`, `Σ s_i T_i` and `Σ T_i`.
fn rotor_moments(model: &VehicleModel, row: &Interval, thrust_constants: &[f64]) -> [f64; 4] {
    let mut m = [0.0; 4];
    for ((rotor, k), w2) in model
        .rotors()
        .iter()
        .zip(thrust_constants)
        .zip(&row.speeds_squared)
    {
        let t = k * w2;
        m[0] += rotor.position_body.y * t;
        m[1] -= rotor.position_body.x * t;
        m[2] += rotor.spin.reaction_sign() * t;
        m[3] += t;
    }
    m
}

/// One axis' angular acceleration regressed on its regressors (`columns(row)`), those held moved
/// to the left: the measured acceleration is the dependent variable, so the gyroscope's noise
/// does not bias the fit (as it would the inertia's, were the acceleration a regressor).
fn fit_axis(
    rows: &[Interval],
    names: &[String],
    columns: impl Fn(usize, &Interval) -> (f64, Vec<f64>),
) -> Result<Vec<Fitted>, ExperimentError> {
    let p = names.len();
    let mut a = DMatrix::zeros(rows.len(), p);
    let mut b = DVector::zeros(rows.len());
    for (r, row) in rows.iter().enumerate() {
        let (y, x) = columns(r, row);
        b[r] = y;
        for (j, v) in x.iter().enumerate() {
            a[(r, j)] = *v;
        }
    }
    least_squares(&a, &b)
        .map(|(f, _)| f)
        .map_err(|why| unidentifiable(names, why))
}

/// `a / b` with its standard error (the two taken as independent).
fn ratio(a: Fitted, b: Fitted) -> Fitted {
    let value = a.value / b.value;
    let relative = ((a.std_error / a.value).powi(2) + (b.std_error / b.value).powi(2)).sqrt();
    Fitted {
        value,
        std_error: (value * relative).abs(),
    }
}

/// The inertia, the centre of mass and the torque per thrust from the moment equations, written
/// as accelerations: `ω̇_x = (Σ y_i T_i − c_y T)/J_x + κ_x ω_y ω_z` with `κ_x = (J_y − J_z)/J_x`,
/// `ω̇_y = (−Σ x_i T_i + c_x T)/J_y + κ_y ω_z ω_x` with `κ_y = (J_z − J_x)/J_y`,
/// `ω̇_z = (c_m/J_z) Σ s_i T_i + κ_z ω_x ω_y`; `J_z` from `κ_x` and `κ_y`, unless held. Those
/// `held` (indices into [`MOMENT_PARAMETERS`]) keep their values in `file`.
fn fit_moments(
    model: &VehicleModel,
    rows: &[Interval],
    thrust_constants: &[f64],
    held: &[usize],
    file: [f64; 6],
) -> Result<(Vec<Fitted>, f64), ExperimentError> {
    let hold = |j: usize| held.contains(&j);
    let kept = |j: usize| Fitted {
        value: file[j],
        std_error: 0.0,
    };
    let moments: Vec<[f64; 4]> = rows
        .iter()
        .map(|r| rotor_moments(model, r, thrust_constants))
        .collect();
    let mut fitted = [kept(0), kept(1), kept(2), kept(3), kept(4), kept(5)];
    let mut kappa = [kept(0), kept(0)];
    for (axis, coupling) in kappa.iter_mut().enumerate() {
        let (j, c) = (axis, 4 - axis);
        let p = fit_roll_or_pitch(rows, &moments, axis)?;
        let one = Fitted {
            value: 1.0,
            std_error: 0.0,
        };
        if !hold(j) {
            fitted[j] = ratio(one, p[0]);
        }
        if !hold(c) {
            // x: p1 = −c_y/J_x; y: p1 = c_x/J_y.
            let sign = if axis == 0 { -1.0 } else { 1.0 };
            let r = ratio(p[1], p[0]);
            fitted[c] = Fitted {
                value: sign * r.value,
                std_error: r.std_error,
            };
        }
        *coupling = p[2];
    }
    if !hold(2) {
        // J_z = J_y − κ_x J_x and J_z = J_x + κ_y J_y: their mean.
        let [kx, ky] = kappa;
        let (jx, jy) = (fitted[0].value, fitted[1].value);
        let value = 0.5 * ((jy - kx.value * jx) + (jx + ky.value * jy));
        let std_error = 0.5 * ((kx.std_error * jx).powi(2) + (ky.std_error * jy).powi(2)).sqrt();
        fitted[2] = Fitted { value, std_error };
    }
    let jz = fitted[2];
    let names = vec![
        "torque_per_thrust (as c_m/izz)".to_string(),
        "the gyroscopic coupling about z".to_string(),
    ];
    let r = fit_axis(rows, &names, |r, row| {
        let m = moments[r];
        (row.rates_dot.z, vec![m[2], row.rates.x * row.rates.y])
    })?;
    if !hold(5) {
        let c_m = r[0].value * jz.value;
        let relative =
            ((r[0].std_error / r[0].value).powi(2) + (jz.std_error / jz.value).powi(2)).sqrt();
        fitted[5] = Fitted {
            value: c_m,
            std_error: (c_m * relative).abs(),
        };
    }
    check_moments(model, &fitted, held)?;
    let rms = moment_residual(model, rows, thrust_constants, &fitted);
    Ok((fitted.to_vec(), rms))
}

/// Roll (`axis` 0) or pitch (1): `ω̇ = p₀ · moment + p₁ · T + p₂ · coupling`.
fn fit_roll_or_pitch(
    rows: &[Interval],
    moments: &[[f64; 4]],
    axis: usize,
) -> Result<Vec<Fitted>, ExperimentError> {
    let (j, c) = (axis, 4 - axis);
    let names: Vec<String> = [
        format!("{} (as 1/{})", MOMENT_PARAMETERS[j], MOMENT_PARAMETERS[j]),
        format!("{} (as its moment)", MOMENT_PARAMETERS[c]),
        format!("the gyroscopic coupling about {}", ["x", "y"][axis]),
    ]
    .to_vec();
    fit_axis(rows, &names, |r, row| {
        let m = moments[r];
        let w = row.rates;
        let coupling = if axis == 0 { w.y * w.z } else { w.z * w.x };
        (row.rates_dot[axis], vec![m[axis], m[3], coupling])
    })
}

/// Refuses a fitted moment parameter (not `held`) the flights do not pin down; the centre of
/// mass, which may sit on the origin, judged against the rotors' arm.
fn check_moments(
    model: &VehicleModel,
    fitted: &[Fitted; 6],
    held: &[usize],
) -> Result<(), ExperimentError> {
    let arm = model
        .rotors()
        .iter()
        .map(|r| r.position_body.xy().norm())
        .fold(0.0, f64::max);
    let free: Vec<usize> = (0..6).filter(|j| !held.contains(j)).collect();
    let names: Vec<String> = free
        .iter()
        .map(|&j| MOMENT_PARAMETERS[j].to_string())
        .collect();
    let judged: Vec<Fitted> = free
        .iter()
        .map(|&j| match j {
            3 | 4 => Fitted {
                value: arm,
                std_error: fitted[j].std_error,
            },
            _ => fitted[j],
        })
        .collect();
    check(&names, &judged)
}

/// The RMS residual of the moment equations (N·m) at the fitted values.
fn moment_residual(
    model: &VehicleModel,
    rows: &[Interval],
    thrust_constants: &[f64],
    p: &[Fitted; 6],
) -> f64 {
    let j = Vector3::new(p[0].value, p[1].value, p[2].value);
    let (cx, cy, c_m) = (p[3].value, p[4].value, p[5].value);
    let mut sum = 0.0;
    for row in rows {
        let m = rotor_moments(model, row, thrust_constants);
        let torque = Vector3::new(m[0] - cy * m[3], m[1] + cx * m[3], c_m * m[2]);
        let w = row.rates;
        let residual = j.component_mul(&row.rates_dot) + w.cross(&j.component_mul(&w)) - torque;
        sum += residual.norm_squared();
    }
    (sum / (3 * rows.len()).max(1) as f64).sqrt()
}

/// How [`identify_with`] fits: the moment parameters held, and whether the rotors share one
/// thrust constant.
#[derive(Debug, Clone, Copy, Default)]
pub struct IdentifyOptions<'a> {
    /// [`MOMENT_PARAMETERS`] kept instead of fitted, each `name` (at the vehicle file's value) or
    /// `name=value`.
    pub held: &'a [&'a str],
    /// One thrust constant for all rotors (the same propellers), even where the flights would
    /// tell the rotors apart.
    pub one_thrust_constant: bool,
}

/// [`identify_with`] with `held` and a thrust constant per rotor where the flights tell them
/// apart.
///
/// # Errors
/// As [`identify_with`].
pub fn identify(
    model: &VehicleModel,
    logs: &[FlightLog],
    held: &[&str],
) -> Result<Identified, ExperimentError> {
    identify_with(
        model,
        logs,
        &IdentifyOptions {
            held,
            one_thrust_constant: false,
        },
    )
}

/// Fits `model`'s rotor thrust constants (one for all with `options.one_thrust_constant`), linear
/// drag, inertia, centre of mass and torque per thrust to `logs` (its mass, its rotors' places
/// and spins kept; see the module); the parameters named in `options.held`
/// ([`MOMENT_PARAMETERS`], each `name` or `name=value`) keep
/// `model`'s values or the value given (standard error 0). A torque per thrust fitted negative
/// comes back positive with [`Identified::spins_reversed`] set.
///
/// # Errors
/// [`ExperimentError::Argument`] when the flights cannot identify a value (named, with its
/// value and standard error), hold fewer intervals than values, or `held` names something else.
pub fn identify_with(
    model: &VehicleModel,
    logs: &[FlightLog],
    options: &IdentifyOptions<'_>,
) -> Result<Identified, ExperimentError> {
    let held = options.held;
    let mut values = file_values(model);
    let held: Vec<usize> = held
        .iter()
        .map(|spec| held_parameter(spec, &mut values))
        .collect::<Result<_, _>>()?;
    let rows = intervals(model, logs);
    let n_rotors = model.rotors().len();
    if rows.len() < 2 * (n_rotors + 7)
        || logs
            .iter()
            .any(|l| l.rotor_speeds_rad_s.iter().any(|w| w.len() != n_rotors))
    {
        return Err(ExperimentError::Argument {
            argument: "logs",
            message: format!(
                "{} sample intervals of {} rotors' speeds for a vehicle of {n_rotors}; allowed: \
                 logs with a speed per rotor and at least {} intervals",
                rows.len(),
                logs.first()
                    .and_then(|l| l.rotor_speeds_rad_s.first())
                    .map_or(0, |w| w.len()),
                2 * (n_rotors + 7)
            ),
        });
    }
    let (thrust, shared_thrust, drag, force_rms) =
        fit_forces(model, &rows, options.one_thrust_constant)?;
    let k: Vec<f64> = thrust.iter().map(|f| f.value).collect();
    let (mut moments, moment_rms) = fit_moments(model, &rows, &k, &held, values)?;
    // A negative torque per thrust: the flights turn the vehicle the other way about z than its
    // rotors' spins say. The value is kept positive and the spins reversed.
    let spins_reversed = !held.contains(&5) && moments[5].value < 0.0;
    if spins_reversed {
        moments[5].value = -moments[5].value;
    }
    Ok(Identified {
        spins_reversed,
        thrust_constants: thrust,
        thrust_constant_shared: shared_thrust,
        drag_linear_per_s: drag,
        inertia_kg_m2: [moments[0], moments[1], moments[2]],
        com_body_m: [moments[3], moments[4]],
        torque_per_thrust_m: moments[5],
        intervals: rows.len(),
        residual_rms: [force_rms, moment_rms],
    })
}

impl Identified {
    /// The identified vehicle as a URDF file's text: `model` (the vehicle identified, its mass
    /// kept) with the fitted inertia, centre of mass, thrust constants, torque per thrust and
    /// linear drag, each value's standard error in a comment beside it; the collision shapes are
    /// copied from `model`'s own file when it has one.
    ///
    /// # Errors
    /// [`ExperimentError::Argument`] when the values make no vehicle quadsim can load (an
    /// inertia breaking the triangle inequality, a negative value): quadsim's own refusal.
    pub fn vehicle_urdf(&self, model: &VehicleModel) -> Result<String, ExperimentError> {
        let text = self.urdf_text(model);
        let here = model
            .source
            .clone()
            .unwrap_or_else(|| std::path::PathBuf::from("identified.urdf"));
        quadsim_model::parse_urdf(&text, &here).map_err(|e| ExperimentError::Argument {
            argument: "--hold",
            message: format!(
                "the identified values make no vehicle ({e}); allowed: flights that identify \
                 them, or --hold on what they cannot"
            ),
        })?;
        Ok(text)
    }

    /// The URDF text of [`Identified::vehicle_urdf`], unchecked.
    fn urdf_text(&self, model: &VehicleModel) -> String {
        let e = |f: &Fitted| format!("{:.6e} ± {:.1e}", f.value, f.std_error);
        let [ixx, iyy, izz] = &self.inertia_kg_m2;
        let [cx, cy] = &self.com_body_m;
        let com_z = model.mass().com_body.z;
        let mut x = String::new();
        x.push_str("<?xml version=\"1.0\"?>\n<!--\n");
        x.push_str(&format!(
            "  {}, identified by quadsim identify from {} sample intervals.\n  \
             The mass and the rotors' places and spins are kept from the vehicle file, the rest\n  \
             fitted by least squares; RMS residuals {:.3e} N (forces), {:.3e} N·m (moments).\n  \
             Each value ± its standard error.{}\n-->\n",
            model.name,
            self.intervals,
            self.residual_rms[0],
            self.residual_rms[1],
            if self.spins_reversed {
                "\n  The flights yaw the vehicle against the file's spins: every rotor turns the other\n  \
                 way here."
            } else {
                ""
            }
        ));
        x.push_str(&format!(
            "<robot name=\"{}_identified\">\n  <link name=\"base_link\">\n    <inertial>\n",
            model.name
        ));
        x.push_str(&format!(
            "      <!-- com x {}, com y {} m -->\n",
            e(cx),
            e(cy)
        ));
        x.push_str(&format!(
            "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n",
            cx.value,
            cy.value,
            com_z,
            model.mass_kg()
        ));
        x.push_str(&format!(
            "      <!-- ixx {}, iyy {}, izz {} kg·m² -->\n      <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>\n    </inertial>\n",
            e(ixx), e(iyy), e(izz), ixx.value, iyy.value, izz.value
        ));
        x.push_str(&collision_of(model));
        x.push_str("  </link>\n\n  <quadsim version=\"1\">\n");
        let d = &self.drag_linear_per_s;
        x.push_str(&format!(
            "    <!-- drag x {}, y {}, z {} 1/s -->\n    <drag linear=\"{} {} {}\" angular=\"{} {} {}\"/>\n",
            e(&d[0]), e(&d[1]), e(&d[2]), d[0].value, d[1].value, d[2].value,
            model.drag.angular_per_s.x, model.drag.angular_per_s.y, model.drag.angular_per_s.z
        ));
        x.push_str(&format!(
            "    <!-- torque per thrust {} m -->\n    <rotors torque_per_thrust=\"{}\">\n",
            e(&self.torque_per_thrust_m),
            self.torque_per_thrust_m.value
        ));
        for (rotor, k) in model.rotors().iter().zip(&self.thrust_constants) {
            let p = rotor.position_body;
            let motor = rotor.motor.map_or(String::new(), |m| {
                format!(
                    " max_rot_velocity=\"{}\" time_constant_up=\"{}\" time_constant_down=\"{}\"",
                    m.max_speed_rad_s, m.time_constant_up_s, m.time_constant_down_s
                )
            });
            let spin = match (rotor.spin, self.spins_reversed) {
                (quadsim_model::Spin::Ccw, false) | (quadsim_model::Spin::Cw, true) => "ccw",
                _ => "cw",
            };
            x.push_str(&format!(
                "      <!-- thrust constant {} N/(rad/s)² -->\n      <rotor name=\"{}\" xyz=\"{} {} {}\" spin=\"{spin}\" motor_constant=\"{}\"{motor}/>\n",
                e(k), rotor.name, p.x, p.y, p.z, k.value
            ));
        }
        x.push_str("    </rotors>\n  </quadsim>\n</robot>\n");
        x
    }
}

/// The `<collision>` elements of `model`'s own URDF file, verbatim (none without one).
fn collision_of(model: &VehicleModel) -> String {
    let Some(text) = model
        .source
        .as_ref()
        .and_then(|p| std::fs::read_to_string(p).ok())
    else {
        return String::new();
    };
    let Ok(doc) = roxmltree::Document::parse(&text) else {
        return String::new();
    };
    doc.descendants()
        .filter(|n| n.has_tag_name("collision"))
        .map(|n| format!("    {}\n", &text[n.range()]))
        .collect()
}
