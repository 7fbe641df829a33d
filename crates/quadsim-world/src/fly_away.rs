//! The fly-away rule of a world: the box the vehicle must stay inside (`[bounds]`).

use nalgebra::Vector3;
use quadsim_core::Trajectory;
use quadsim_sim::Bounds;

use crate::WorldError;
use crate::file::BoundsConfig;
use crate::validation::Invalid;

/// The margin, m, by which a world's default fly-away box extends beyond the reference's extent
/// over the run and the start, on every side: generous (a controller that tracks at all stays
/// far inside it), but a vehicle that has lost its reference leaves it within seconds.
pub const DEFAULT_FLY_AWAY_MARGIN_M: f64 = 10.0;

/// The reference is sampled every 10 ms for the default box and for checking an explicit one,
/// at most a million times (a run longer than 10⁴ s is sampled more sparsely).
const SAMPLE_STEP_S: f64 = 0.01;
const MAX_SAMPLES: f64 = 1.0e6;

/// The box a world's `[bounds]` (or its absence) asks for, checked: `None` with
/// `fly_away = false`.
pub(crate) fn fly_away_bounds(
    config: Option<&BoundsConfig>,
    trajectory: &dyn Trajectory,
    trajectory_value: &str,
    duration_s: f64,
    start_world: &Vector3<f64>,
    invalid: &Invalid,
) -> Result<Option<Bounds>, WorldError> {
    let default = BoundsConfig::default();
    let c = config.unwrap_or(&default);
    let format3 = |v: &Option<[f64; 3]>| format!("{v:?}");
    if c.fly_away == Some(false) {
        if c.min.is_some() || c.max.is_some() || c.margin_m.is_some() {
            return Err(invalid(
                "bounds.fly_away",
                "false".into(),
                "allowed: alone (with min, max or margin_m, leave fly_away out or set it true)",
            ));
        }
        return Ok(None);
    }
    match (c.min, c.max) {
        (Some(min), Some(max)) => {
            if c.margin_m.is_some() {
                return Err(invalid(
                    "bounds.margin_m",
                    format!("{:?}", c.margin_m),
                    "allowed: without min and max (it grows the default box around the reference)",
                ));
            }
            let bounds = Bounds {
                min_world: Vector3::from(min),
                max_world: Vector3::from(max),
            };
            check_reference_inside(&bounds, trajectory, trajectory_value, duration_s, invalid)?;
            Ok(Some(bounds))
        }
        (None, None) => {
            let margin_m = c.margin_m.unwrap_or(DEFAULT_FLY_AWAY_MARGIN_M);
            if !(margin_m.is_finite() && margin_m > 0.0) {
                return Err(invalid(
                    "bounds.margin_m",
                    margin_m.to_string(),
                    "allowed: a finite number > 0 (m)",
                ));
            }
            let (mut lo, mut hi) = (*start_world, *start_world);
            for_each_sample(trajectory, duration_s, |_, p| {
                lo = lo.inf(p);
                hi = hi.sup(p);
            });
            let margin = Vector3::repeat(margin_m);
            Ok(Some(Bounds {
                min_world: lo - margin,
                max_world: hi + margin,
            }))
        }
        (min, max) => Err(invalid(
            if min.is_none() {
                "bounds.min"
            } else {
                "bounds.max"
            },
            format!("min = {}, max = {}", format3(&min), format3(&max)),
            "allowed: both min and max, or neither",
        )),
    }
}

fn for_each_sample(
    trajectory: &dyn Trajectory,
    duration_s: f64,
    mut f: impl FnMut(f64, &Vector3<f64>),
) {
    let step_s = SAMPLE_STEP_S.max(duration_s / MAX_SAMPLES);
    let n = (duration_s / step_s).ceil() as usize;
    for k in 0..=n {
        let t = (k as f64 * step_s).min(duration_s);
        f(t, &trajectory.sample(t).position_world);
    }
}

/// Rejects a reference that leaves an explicit box during the run (sampled every 10 ms).
fn check_reference_inside(
    b: &Bounds,
    trajectory: &dyn Trajectory,
    trajectory_value: &str,
    duration_s: f64,
    invalid: &Invalid,
) -> Result<(), WorldError> {
    let mut outside = None;
    for_each_sample(trajectory, duration_s, |t, p| {
        if outside.is_none() && !b.contains(p) {
            outside = Some((t, *p));
        }
    });
    match outside {
        None => Ok(()),
        Some((t, p)) => Err(invalid(
            "trajectory",
            trajectory_value.to_string(),
            &format!(
                "the reference leaves the world bounds at t = {t:.2} s, at ({:.3}, {:.3}, {:.3}) m; \
                 allowed: inside bounds.min = {:?} .. bounds.max = {:?} for the whole run",
                p.x,
                p.y,
                p.z,
                <[f64; 3]>::from(b.min_world),
                <[f64; 3]>::from(b.max_world)
            ),
        )),
    }
}
