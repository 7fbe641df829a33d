//! The clearance certificate: the tube the vehicle is guaranteed to stay in, swept against the
//! obstacles before anything is flown.
//!
//! A funnel controller guarantees `|p_i(t) − r_i(t)| < B_i(t)` on every axis `i`, so the vehicle's
//! centre of mass stays inside the box `r(t) ± B(t)`, and the vehicle itself inside that box grown
//! by its bounding radius `R` (a rounded cuboid). [`sweep_clearance`] samples that rounded cuboid
//! every `step_s` and asks parry for its distance to every obstacle.
//!
//! **Between samples.** The sample at `t_k` stands for the whole interval `[t_k, t_k+1]`: its centre
//! is the midpoint of `r(t_k)` and `r(t_k+1)`, its half extents are `max(B(t_k), B(t_k+1))` plus half
//! the chord `|r_i(t_k+1) − r_i(t_k)|` plus the deviation of `r` from that chord,
//! `ā_i h²/8` with `ā_i = max(|a_i(t_k)|, |a_i(t_k+1)|) + max(|j_i(t_k)|, |j_i(t_k+1)|) h` (a
//! second-order bound on the acceleration inside the interval). The swept tube is therefore covered
//! by the union of the samples for any reference whose jerk does not change abruptly within one
//! step (every trajectory quadsim builds; a reference with a jump in position, such as the paper's
//! printed (50) at `t = 9 s`, is covered on the step where the jump happens because the chord
//! spans it).
//!
//! The certificate is only as good as the guarantee behind it: the funnel bound holds for the
//! paper's model with unbounded inputs. Runs with saturating rotors can leave the funnel; the
//! flown run reports it.

use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};
use rapier3d_f64::prelude::{Pose, SharedShape};

use crate::convert::to_glam;
use crate::{Obstacle, ObstacleWorld, SimError};

/// The closest approach of the tube to one obstacle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ObstacleClearance {
    /// The obstacle's name.
    pub obstacle: String,
    /// Smallest distance between the tube and the obstacle, m (0 where they touch).
    pub min_clearance_m: f64,
    /// When it occurs, s (start of the sampling interval).
    pub time_s: f64,
}

/// The first place where the tube touches an obstacle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TubeContact {
    /// Start of the first sampling interval whose tube touches the obstacle, s.
    pub time_s: f64,
    /// The obstacle's name.
    pub obstacle: String,
    /// The tube's centre then, world frame, m.
    pub centre_world: [f64; 3],
}

/// The result of [`sweep_clearance`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClearanceReport {
    /// One entry per obstacle, in the world's order.
    pub obstacles: Vec<ObstacleClearance>,
    /// The first touch, if any (`None`: certified).
    pub first_contact: Option<TubeContact>,
    /// The sampling step, s.
    pub step_s: f64,
    /// The vehicle's bounding radius added to the tube, m.
    pub bounding_radius_m: f64,
    /// The sweep's duration, s.
    pub duration_s: f64,
}

impl ClearanceReport {
    /// True when the tube touches no obstacle over the whole run.
    pub fn certified(&self) -> bool {
        self.first_contact.is_none()
    }

    /// The obstacle the tube comes closest to.
    pub fn tightest(&self) -> Option<&ObstacleClearance> {
        self.obstacles
            .iter()
            .min_by(|a, b| a.min_clearance_m.total_cmp(&b.min_clearance_m))
    }
}

fn abs(v: Vector3<f64>) -> Vector3<f64> {
    v.map(f64::abs)
}

/// The box that holds the tube over one sampling interval of length `h` between the reference
/// samples `previous` and `next` with the error bounds `previous_width`, `next_width` (see the
/// module's "Between samples"): its centre and half extents, world frame, m.
pub(crate) fn tube_interval(
    previous: &FlatOutput,
    next: &FlatOutput,
    previous_width: &Vector3<f64>,
    next_width: &Vector3<f64>,
    h: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let chord = next.position_world - previous.position_world;
    let accel = abs(previous.acceleration_world).sup(&abs(next.acceleration_world))
        + abs(previous.jerk_world).sup(&abs(next.jerk_world)) * h;
    let half_extents = previous_width.sup(next_width) + abs(chord) / 2.0 + accel * h * h / 8.0;
    (previous.position_world + chord / 2.0, half_extents)
}

/// Sweeps the tube `r(t) ± half_width(t)`, grown by `bounding_radius_m`, over `[0, duration_s]` in
/// steps of `step_s`, and measures its clearance to each obstacle.
///
/// `half_width(t)` is the per-axis bound on the position error, m: the funnel `B(t)` for the funnel
/// controller, zero for plain reference clearance.
pub fn sweep_clearance(
    obstacles: &[Obstacle],
    trajectory: &dyn Trajectory,
    half_width: &dyn Fn(f64) -> Vector3<f64>,
    bounding_radius_m: f64,
    duration_s: f64,
    step_s: f64,
) -> Result<ClearanceReport, SimError> {
    quadsim_core::OutOfRange::positive("step_s", step_s)?;
    let world = ObstacleWorld::new(obstacles)?;
    let mut report = ClearanceReport {
        obstacles: obstacles
            .iter()
            .map(|o| ObstacleClearance {
                obstacle: o.name.clone(),
                min_clearance_m: f64::INFINITY,
                time_s: 0.0,
            })
            .collect(),
        first_contact: None,
        step_s,
        bounding_radius_m,
        duration_s,
    };
    let steps = (duration_s / step_s).ceil().max(1.0) as usize;
    let mut previous = trajectory.sample(0.0);
    let mut previous_width = half_width(0.0);
    for k in 0..steps {
        let t0 = k as f64 * step_s;
        let t1 = ((k + 1) as f64 * step_s).min(duration_s);
        let h = t1 - t0;
        let next = trajectory.sample(t1);
        let next_width = half_width(t1);
        let (centre, half_extents) =
            tube_interval(&previous, &next, &previous_width, &next_width, h);
        let tube = SharedShape::round_cuboid(
            half_extents.x.max(0.0),
            half_extents.y.max(0.0),
            half_extents.z.max(0.0),
            bounding_radius_m.max(0.0),
        );
        let pose = Pose::from_translation(to_glam(&centre));
        let tube_aabb = tube.compute_aabb(&pose);
        for (i, entry) in report.obstacles.iter_mut().enumerate() {
            // The AABB distance is a lower bound on the true distance: skip what cannot improve.
            let lower = world.aabb_distance(i, &tube_aabb);
            if lower >= entry.min_clearance_m {
                continue;
            }
            let d = world.distance(i, &tube, &pose);
            let d = if d.is_nan() { 0.0 } else { d };
            if d < entry.min_clearance_m {
                entry.min_clearance_m = d;
                entry.time_s = t0;
            }
            if d <= 0.0 && report.first_contact.is_none() {
                report.first_contact = Some(TubeContact {
                    time_s: t0,
                    obstacle: entry.obstacle.clone(),
                    centre_world: [centre.x, centre.y, centre.z],
                });
            }
        }
        previous = next;
        previous_width = next_width;
    }
    Ok(report)
}
