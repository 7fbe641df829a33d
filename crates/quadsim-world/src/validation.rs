//! Checking a world file's numbers before anything is built from them: every field finite and
//! in its range, with the field named.

use quadsim_control::{FunnelController, FunnelError};
use quadsim_core::OutOfRange;

use crate::file::{ControllerConfig, DisturbanceConfig, TrajectoryConfig};
use crate::{WorldError, WorldFile};

/// Builds a [`WorldError::Invalid`] for the world file at hand: `(field, value, reason)`.
pub(crate) type Invalid<'a> = dyn Fn(&str, String, &str) -> WorldError + 'a;

/// A lower crate's refusal of a struct the world file's `table` holds (its fields are that
/// table's keys), as an error of the file at that key.
pub(crate) fn out_of_range(invalid: &Invalid, table: &str, e: OutOfRange) -> WorldError {
    let e = e.within(table);
    invalid(&e.field, e.value, &format!("allowed: {}", e.allowed))
}

pub(crate) fn finite3(field: &str, a: &[f64; 3], invalid: &Invalid) -> Result<(), WorldError> {
    if a.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(invalid(field, format!("{a:?}"), "allowed: finite numbers"))
    }
}

pub(crate) fn positive(field: &str, x: f64, invalid: &Invalid) -> Result<(), WorldError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            x.to_string(),
            "allowed: a finite number > 0",
        ))
    }
}

pub(crate) fn validate_trajectory(
    t: &TrajectoryConfig,
    invalid: &Invalid,
) -> Result<(), WorldError> {
    let yaw = |yaw: &f64| {
        if yaw.is_finite() {
            Ok(())
        } else {
            Err(invalid(
                "trajectory.yaw",
                yaw.to_string(),
                "allowed: a finite number (rad)",
            ))
        }
    };
    match t {
        TrajectoryConfig::Hover { position, yaw: y } => {
            finite3("trajectory.position", position, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::PaperReference { smoothing_s } => match smoothing_s {
            Some(s) => positive("trajectory.smoothing_s", *s, invalid),
            None => Ok(()),
        },
        TrajectoryConfig::Line {
            start,
            velocity,
            yaw: y,
        } => {
            finite3("trajectory.start", start, invalid)?;
            finite3("trajectory.velocity", velocity, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::Circle {
            centre,
            radius_m,
            period_s,
            yaw: y,
        } => {
            finite3("trajectory.centre", centre, invalid)?;
            positive("trajectory.radius_m", *radius_m, invalid)?;
            positive("trajectory.period_s", *period_s, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::Lemniscate {
            centre,
            amplitude_m,
            period_s,
            yaw: y,
        } => {
            finite3("trajectory.centre", centre, invalid)?;
            positive("trajectory.amplitude_m", *amplitude_m, invalid)?;
            positive("trajectory.period_s", *period_s, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::Waypoints { points, yaw: y, .. } => {
            for (i, p) in points.iter().enumerate() {
                finite3(&format!("trajectory.points[{i}]"), p, invalid)?;
            }
            yaw(y)
        }
        TrajectoryConfig::Setpoints {
            points,
            times,
            yaw: y,
        } => {
            for (i, p) in points.iter().enumerate() {
                finite3(&format!("trajectory.points[{i}]"), p, invalid)?;
            }
            setpoint_times(points.len(), times, invalid)?;
            yaw(y)
        }
    }
}

/// A set-point trajectory's `times`: one per point, finite, from 0 on, increasing.
fn setpoint_times(points: usize, times: &[f64], invalid: &Invalid) -> Result<(), WorldError> {
    if points == 0 || times.len() != points {
        return Err(invalid(
            "trajectory.times",
            format!("{} times for {points} points", times.len()),
            "allowed: at least one point, one time per point",
        ));
    }
    for (i, t) in times.iter().enumerate() {
        if !(t.is_finite() && *t >= 0.0 && (i == 0 || *t > times[i - 1])) {
            return Err(invalid(
                &format!("trajectory.times[{i}]"),
                t.to_string(),
                "allowed: finite, >= 0 s and increasing",
            ));
        }
    }
    Ok(())
}

/// Every `[[disturbances]]` entry: finite wrenches, a start ≥ 0 and an end after it.
fn validate_disturbances(
    disturbances: &[DisturbanceConfig],
    invalid: &Invalid,
) -> Result<(), WorldError> {
    for (i, d) in disturbances.iter().enumerate() {
        let at = |k: &str| format!("disturbances[{i}].{k}");
        match d {
            DisturbanceConfig::PaperTable1 { scale } => {
                if !scale.is_finite() {
                    return Err(invalid(
                        &at("scale"),
                        scale.to_string(),
                        "allowed: a finite number",
                    ));
                }
            }
            DisturbanceConfig::Constant {
                force_world,
                torque_body,
            } => {
                finite3(&at("force_world"), force_world, invalid)?;
                finite3(&at("torque_body"), torque_body, invalid)?;
            }
            DisturbanceConfig::StepGust {
                force_world,
                torque_body,
                start_s,
                end_s,
            } => {
                finite3(&at("force_world"), force_world, invalid)?;
                finite3(&at("torque_body"), torque_body, invalid)?;
                if !(start_s.is_finite() && *start_s >= 0.0) {
                    return Err(invalid(
                        &at("start_s"),
                        start_s.to_string(),
                        "allowed: a finite number >= 0 (s)",
                    ));
                }
                if let Some(end) = end_s
                    && !(end.is_finite() && end > start_s)
                {
                    return Err(invalid(
                        &at("end_s"),
                        end.to_string(),
                        "allowed: a finite number > start_s (s)",
                    ));
                }
            }
        }
    }
    Ok(())
}

pub(crate) fn validate_numbers(file: &WorldFile, invalid: &Invalid) -> Result<(), WorldError> {
    finite3("initial.position", &file.initial.position, invalid)?;
    finite3("initial.velocity", &file.initial.velocity, invalid)?;
    finite3("initial.rpy", &file.initial.rpy, invalid)?;
    finite3("initial.rates_body", &file.initial.rates_body, invalid)?;
    finite3("wind.velocity_world", &file.wind.velocity_world, invalid)?;
    if let Some(h) = file.wind.turbulence_altitude_m
        && !(h.is_finite() && h >= 0.0)
    {
        return Err(invalid(
            "wind.turbulence_altitude_m",
            h.to_string(),
            "allowed: a finite number >= 0 (m)",
        ));
    }
    if let Some(b) = &file.bounds
        && let (Some(min), Some(max)) = (&b.min, &b.max)
    {
        finite3("bounds.min", min, invalid)?;
        finite3("bounds.max", max, invalid)?;
        if (0..3).any(|i| min[i] >= max[i]) {
            return Err(invalid(
                "bounds.max",
                format!("{max:?}"),
                "allowed: each component greater than bounds.min's",
            ));
        }
    }
    validate_trajectory(&file.trajectory, invalid)?;
    match &file.controller {
        ControllerConfig::Geometric(g) => g
            .validate()
            .map_err(|e| out_of_range(invalid, "controller", e))?,
        ControllerConfig::Smc(p) => p
            .validate()
            .map_err(|e| out_of_range(invalid, "controller", e))?,
        ControllerConfig::Funnel(params) => match FunnelController::new(*params) {
            Ok(_) => {}
            Err(FunnelError::OutOfRange(e)) => return Err(out_of_range(invalid, "controller", e)),
            Err(e) => return Err(invalid("controller", String::new(), &e.to_string())),
        },
    }
    validate_disturbances(&file.disturbances, invalid)
}
