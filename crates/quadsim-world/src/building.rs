//! Building a world's parts from its checked configuration: faults, the reference trajectory,
//! the range finder.

use std::path::Path;

use nalgebra::Vector3;
use quadsim_core::Trajectory;
use quadsim_model::{ModelWarning, VehicleModel};
use quadsim_sim::{Environment, RangeFinder};
use quadsim_trajectory::{
    Circle, Hover, Lemniscate, Line, PaperReference, Setpoints, Timing, Waypoints,
};

use crate::file::{ActuatorsConfig, TrajectoryConfig};
use crate::obstacle_layout::{LayoutContext, build_obstacles};
use crate::validation::{Invalid, out_of_range, positive};
use crate::{WorldError, WorldFile};

/// The vehicle that `vehicle.urdf` names (relative to the world file at `path`), with the
/// actuators the world asks for, and what the loader warned about.
pub(crate) fn load_vehicle(
    file: &WorldFile,
    path: &Path,
) -> Result<(VehicleModel, Vec<ModelWarning>), WorldError> {
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    let loaded = quadsim_model::load_urdf(dir.join(&file.vehicle.urdf)).map_err(|error| {
        WorldError::Vehicle {
            path: path.to_path_buf(),
            line: None,
            error: Box::new(error),
        }
    })?;
    let model = match file.vehicle.actuators {
        ActuatorsConfig::Limited => loaded.model,
        ActuatorsConfig::Ideal => loaded.model.with_ideal_actuators(),
    };
    Ok((model, loaded.warnings))
}

/// The world's obstacles (laid out around `trajectory`) and collision policy.
pub(crate) fn environment(
    file: &WorldFile,
    dir: &Path,
    trajectory: &dyn Trajectory,
    invalid: &Invalid,
) -> Result<Environment, WorldError> {
    let obstacles = build_obstacles(
        &file.obstacles,
        &LayoutContext {
            dir,
            trajectory,
            duration_s: file.run.duration_s,
            invalid,
        },
    )?;
    Ok(Environment {
        obstacles,
        on_collision: file.run.on_collision,
    })
}

/// A world file's `[x, y, z]` as a vector.
pub(crate) fn vector(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The `[[faults]]` of a world, checked, split by where they act: the rotors' (the plant's)
/// and the measurements' and the controller's (the flight stack's).
pub(crate) fn build_faults(
    file: &WorldFile,
    rotor_count: usize,
    invalid: &Invalid,
) -> Result<
    (
        Vec<quadsim_sim::plant::RotorFault>,
        quadsim_sim::stack::StackFaults,
    ),
    WorldError,
> {
    use crate::file::FaultConfig;
    let mut rotors = Vec::new();
    let mut faults = quadsim_sim::stack::StackFaults::default();
    for (i, f) in file.faults.iter().enumerate() {
        let at = |k: &str| format!("faults[{i}].{k}");
        let time = |k: &str, t: f64| {
            if t.is_finite() && t >= 0.0 {
                Ok(())
            } else {
                Err(invalid(
                    &at(k),
                    t.to_string(),
                    "allowed: a finite number >= 0 (s)",
                ))
            }
        };
        match f {
            FaultConfig::RotorFailure {
                rotor,
                time_s,
                efficiency,
            } => {
                time("time_s", *time_s)?;
                let fault = rotor_fault(*rotor, *time_s, *efficiency, rotor_count, &at, invalid)?;
                rotors.push(fault);
            }
            FaultConfig::SensorNoise(noise) => {
                noise
                    .validate()
                    .map_err(|e| out_of_range(invalid, &format!("faults[{i}]"), e))?;
                faults.noise = Some(*noise);
            }
            FaultConfig::Dropout { start_s, end_s } => {
                time("start_s", *start_s)?;
                if !(end_s.is_finite() && end_s > start_s) {
                    return Err(invalid(
                        &at("end_s"),
                        end_s.to_string(),
                        "allowed: a finite number > start_s (s)",
                    ));
                }
                faults.dropouts.push(quadsim_sim::stack::Dropout {
                    start_s: *start_s,
                    end_s: *end_s,
                });
            }
            FaultConfig::ControllerNan { time_s } => {
                time("time_s", *time_s)?;
                faults.controller_nan_at_s = Some(*time_s);
            }
        }
    }
    Ok((rotors, faults))
}

/// A `rotor_failure` fault: a rotor of the vehicle, an efficiency in [0, 1].
fn rotor_fault(
    rotor: usize,
    start_s: f64,
    efficiency: f64,
    rotor_count: usize,
    at: &dyn Fn(&str) -> String,
    invalid: &Invalid,
) -> Result<quadsim_sim::plant::RotorFault, WorldError> {
    if rotor >= rotor_count {
        return Err(invalid(
            &at("rotor"),
            rotor.to_string(),
            &format!("allowed: 0 to {} (the vehicle's rotors)", rotor_count - 1),
        ));
    }
    if !(0.0..=1.0).contains(&efficiency) {
        return Err(invalid(
            &at("efficiency"),
            efficiency.to_string(),
            "allowed: 0 to 1",
        ));
    }
    Ok(quadsim_sim::plant::RotorFault {
        rotor,
        start_s,
        efficiency,
    })
}

/// `{ type = "…" }` of a trajectory, for messages.
pub(crate) fn trajectory_type(config: &TrajectoryConfig) -> String {
    let name = match config {
        TrajectoryConfig::Hover { .. } => "hover",
        TrajectoryConfig::PaperReference { .. } => "paper_reference",
        TrajectoryConfig::Line { .. } => "line",
        TrajectoryConfig::Circle { .. } => "circle",
        TrajectoryConfig::Lemniscate { .. } => "lemniscate",
        TrajectoryConfig::Waypoints { .. } => "waypoints",
        TrajectoryConfig::Setpoints { .. } => "setpoints",
    };
    format!("{{ type = \"{name}\", … }}")
}

/// The trajectory a `[trajectory]` table describes; the error says why it cannot be built.
pub(crate) fn build_trajectory(config: &TrajectoryConfig) -> Result<Box<dyn Trajectory>, String> {
    Ok(match config {
        TrajectoryConfig::Hover { position, yaw } => Box::new(Hover {
            position_world: vector(position),
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::PaperReference { smoothing_s } => Box::new(PaperReference {
            smoothing_s: *smoothing_s,
        }),
        TrajectoryConfig::Circle {
            centre,
            radius_m,
            period_s,
            yaw,
        } => Box::new(Circle {
            centre_world: vector(centre),
            radius_m: *radius_m,
            period_s: *period_s,
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::Line {
            start,
            velocity,
            yaw,
        } => Box::new(Line {
            start_world: vector(start),
            velocity_world: vector(velocity),
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::Lemniscate {
            centre,
            amplitude_m,
            period_s,
            yaw,
        } => Box::new(Lemniscate {
            centre_world: vector(centre),
            amplitude_m: *amplitude_m,
            period_s: *period_s,
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::Waypoints {
            points,
            times,
            max_speed_m_s,
            yaw,
        } => {
            let timing = match (times, max_speed_m_s) {
                (Some(t), None) => Timing::Times(t.clone()),
                (None, Some(v)) => Timing::MaxSpeed(*v),
                _ => {
                    return Err(
                        "give exactly one of `times` and `max_speed_m_s`; allowed: one of them"
                            .into(),
                    );
                }
            };
            let points: Vec<_> = points.iter().map(vector).collect();
            Box::new(Waypoints::new(&points, &timing, *yaw).map_err(|e| e.to_string())?)
        }
        TrajectoryConfig::Setpoints { points, times, yaw } => {
            let points: Vec<_> = points.iter().map(vector).collect();
            Box::new(Setpoints::new(&points, times, *yaw).map_err(|e| e.to_string())?)
        }
    })
}

pub(crate) fn range_finder(
    r: &crate::obstacle_config::RangeFinderConfig,
    invalid: &Invalid,
) -> Result<RangeFinder, WorldError> {
    if r.directions_body.is_empty() || r.directions_body.len() > quadsim_core::MAX_RANGES {
        return Err(invalid(
            "range_finder.directions_body",
            format!("{} beams", r.directions_body.len()),
            &format!("allowed: 1 to {} beams", quadsim_core::MAX_RANGES),
        ));
    }
    let mut directions_body = Vec::with_capacity(r.directions_body.len());
    for (i, d) in r.directions_body.iter().enumerate() {
        let v = vector(d);
        if !(v.iter().all(|x| x.is_finite()) && v.norm() > 1e-9) {
            return Err(invalid(
                &format!("range_finder.directions_body[{i}]"),
                format!("{d:?}"),
                "allowed: a finite, non-zero vector",
            ));
        }
        directions_body.push(v.normalize());
    }
    positive("range_finder.max_range_m", r.max_range_m, invalid)?;
    Ok(RangeFinder {
        directions_body,
        max_range_m: r.max_range_m,
    })
}
