use nalgebra::{DMatrix, DVector, Vector3};
use quadsim_core::{FlatOutput, Trajectory};

/// Why a waypoint trajectory cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WaypointError {
    /// Fewer than two waypoints.
    #[error("waypoints: {count} given; allowed: at least 2")]
    TooFew {
        /// How many were given.
        count: usize,
    },
    /// Times that do not increase, or a time list of the wrong length.
    #[error("waypoints: {reason}")]
    BadTimes {
        /// What is wrong.
        reason: String,
    },
    /// A non-positive or non-finite maximum speed.
    #[error("waypoints: max_speed_m_s = {0}; allowed: a finite number > 0")]
    BadSpeed(f64),
    /// Two consecutive waypoints at the same place.
    #[error("waypoints {0} and {1} coincide; allowed: distinct consecutive waypoints")]
    Coincident(usize, usize),
}

/// When the waypoints are reached.
#[derive(Debug, Clone, PartialEq)]
pub enum Timing {
    /// At these times, s (one per waypoint, increasing; the first is the start).
    Times(Vec<f64>),
    /// As soon as the speed limit allows: segment times are chosen so that the speed never exceeds
    /// this value, m/s.
    MaxSpeed(f64),
}

/// One quintic segment per axis: `x(τ) = Σ c_k τ^k`, `τ = t − t_start`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    start_s: f64,
    duration_s: f64,
    coefficients: [Vector3<f64>; 6],
}

/// The quintic with the given position, velocity and acceleration at both ends (duration `t`).
fn quintic(p0: f64, v0: f64, a0: f64, p1: f64, v1: f64, a1: f64, t: f64) -> [f64; 6] {
    let (c0, c1, c2) = (p0, v0, a0 / 2.0);
    let h = p1 - (c0 + c1 * t + c2 * t * t);
    let hv = v1 - (c1 + 2.0 * c2 * t);
    let ha = a1 - 2.0 * c2;
    let (t2, t3) = (t * t, t * t * t);
    [
        c0,
        c1,
        c2,
        (10.0 * h - 4.0 * hv * t + 0.5 * ha * t2) / t3,
        (-15.0 * h + 7.0 * hv * t - ha * t2) / (t3 * t),
        (6.0 * h - 3.0 * hv * t + 0.5 * ha * t2) / (t3 * t2),
    ]
}

/// `∫₀ᵀ (x‴)² dt` of a quintic.
fn jerk_cost(c: &[f64; 6], t: f64) -> f64 {
    let (a, b, cc) = (6.0 * c[3], 24.0 * c[4], 60.0 * c[5]);
    a * a * t
        + a * b * t * t
        + (b * b + 2.0 * a * cc) * t.powi(3) / 3.0
        + b * cc * t.powi(4) / 2.0
        + cc * cc * t.powi(5) / 5.0
}

/// A smooth trajectory through waypoints: one quintic polynomial per segment and axis, with the
/// velocities and accelerations at the interior waypoints chosen to **minimise the total squared
/// jerk** `Σ∫|x‴|² dt` (the global minimum-jerk solution for the segment times; a linear solve).
/// Position, velocity and acceleration are continuous everywhere; it starts and ends at rest.
/// Before the first time it holds the first waypoint, after the last the last; yaw is fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    segments: Vec<Segment>,
    yaw_rad: f64,
}

impl Waypoints {
    /// Builds the trajectory through `points` (world frame, m) with `timing`.
    pub fn new(
        points: &[Vector3<f64>],
        timing: &Timing,
        yaw_rad: f64,
    ) -> Result<Self, WaypointError> {
        let n = points.len();
        if n < 2 {
            return Err(WaypointError::TooFew { count: n });
        }
        for i in 1..n {
            if (points[i] - points[i - 1]).norm() < 1e-9 {
                return Err(WaypointError::Coincident(i - 1, i));
            }
        }
        match timing {
            Timing::Times(times) => {
                if times.len() != n {
                    return Err(WaypointError::BadTimes {
                        reason: format!(
                            "{} times for {n} waypoints; allowed: one per waypoint",
                            times.len()
                        ),
                    });
                }
                if let Some(i) = (1..n).find(|&i| {
                    times[i] <= times[i - 1] || !times[i].is_finite() || !times[i - 1].is_finite()
                }) {
                    return Err(WaypointError::BadTimes {
                        reason: format!(
                            "time {} = {} s does not follow {} s; allowed: increasing finite times",
                            i,
                            times[i],
                            times[i - 1]
                        ),
                    });
                }
                if !times[0].is_finite() {
                    return Err(WaypointError::BadTimes {
                        reason: "the first time is not finite".into(),
                    });
                }
                Ok(Self::solve(points, times, yaw_rad))
            }
            Timing::MaxSpeed(v) => {
                if !(v.is_finite() && *v > 0.0) {
                    return Err(WaypointError::BadSpeed(*v));
                }
                // Rest-to-rest quintics peak at 1.875 × the mean speed: start there, then scale all
                // times (scaling time by k scales every velocity by 1/k) until the limit holds.
                let mut times = vec![0.0];
                for i in 1..n {
                    let d = (points[i] - points[i - 1]).norm();
                    times.push(times[i - 1] + 1.875 * d / v);
                }
                let mut trajectory = Self::solve(points, &times, yaw_rad);
                for _ in 0..3 {
                    let peak = trajectory.peak_speed();
                    if peak <= *v * (1.0 + 1e-9) {
                        break;
                    }
                    let k = peak / v * 1.001;
                    times.iter_mut().for_each(|t| *t *= k);
                    trajectory = Self::solve(points, &times, yaw_rad);
                }
                Ok(trajectory)
            }
        }
    }

    fn solve(points: &[Vector3<f64>], times: &[f64], yaw_rad: f64) -> Self {
        let n = points.len();
        let segments_count = n - 1;
        let durations: Vec<f64> = (0..segments_count)
            .map(|i| times[i + 1] - times[i])
            .collect();
        let mut coefficients = vec![[Vector3::zeros(); 6]; segments_count];
        for axis in 0..3 {
            let x: Vec<f64> = points.iter().map(|p| p[axis]).collect();
            // Unknowns z = [v_1, a_1, …, v_{n-2}, a_{n-2}] at the interior waypoints.
            let z = minimize_quadratic(2 * (n - 2), |z| {
                axis_quintics(&x, &durations, z)
                    .zip(&durations)
                    .map(|(c, &d)| jerk_cost(&c, d))
                    .sum()
            });
            for (i, c) in axis_quintics(&x, &durations, &z).enumerate() {
                for k in 0..6 {
                    coefficients[i][k][axis] = c[k];
                }
            }
        }
        let segments = (0..segments_count)
            .map(|i| Segment {
                start_s: times[i],
                duration_s: durations[i],
                coefficients: coefficients[i],
            })
            .collect();
        Self { segments, yaw_rad }
    }

    /// Time of the first waypoint, s.
    pub fn start_s(&self) -> f64 {
        self.segments[0].start_s
    }

    /// Time of the last waypoint, s.
    pub fn end_s(&self) -> f64 {
        let last = self.segments[self.segments.len() - 1];
        last.start_s + last.duration_s
    }

    /// The times at which the waypoints are reached, s.
    pub fn waypoint_times_s(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self.segments.iter().map(|s| s.start_s).collect();
        t.push(self.end_s());
        t
    }

    /// Largest speed along the trajectory, m/s: each segment's speed sampled at
    /// 256 points (`PEAK_SAMPLES`), then the best sample refined by golden-section search on its
    /// bracket (the speed of a quintic is smooth and has few maxima per segment). The cost does
    /// not grow with the duration: a waypoint a kilometre away is as cheap as one a metre away.
    pub fn peak_speed(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| {
                let speed = |tau: f64| segment_velocity(&s.coefficients, tau).norm();
                let h = s.duration_s / PEAK_SAMPLES as f64;
                let (best, peak) = (0..=PEAK_SAMPLES)
                    .map(|k| (k, speed(k as f64 * h)))
                    .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
                let (mut lo, mut hi) = (
                    (best.saturating_sub(1)) as f64 * h,
                    ((best + 1).min(PEAK_SAMPLES)) as f64 * h,
                );
                let ratio = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..40 {
                    let a = hi - ratio * (hi - lo);
                    let b = lo + ratio * (hi - lo);
                    if speed(a) > speed(b) {
                        hi = b;
                    } else {
                        lo = a;
                    }
                }
                peak.max(speed(0.5 * (lo + hi)))
            })
            .fold(0.0, f64::max)
    }
}

/// Samples per segment of [`Waypoints::peak_speed`]'s search.
const PEAK_SAMPLES: usize = 256;

/// Velocity of the quintic `c` at `tau` s into its segment.
fn segment_velocity(c: &[Vector3<f64>; 6], tau: f64) -> Vector3<f64> {
    let (t2, t3, t4) = (tau * tau, tau * tau * tau, tau * tau * tau * tau);
    c[1] + c[2] * (2.0 * tau) + c[3] * (3.0 * t2) + c[4] * (4.0 * t3) + c[5] * (5.0 * t4)
}

impl Trajectory for Waypoints {
    fn name(&self) -> &str {
        "waypoints"
    }

    fn sample(&self, t: f64) -> FlatOutput {
        let i = self
            .segments
            .partition_point(|s| s.start_s + s.duration_s < t)
            .min(self.segments.len() - 1);
        let s = &self.segments[i];
        let tau = (t - s.start_s).clamp(0.0, s.duration_s);
        let c = &s.coefficients;
        let (t2, t3, t4) = (tau * tau, tau * tau * tau, tau * tau * tau * tau);
        let moving = t > s.start_s - 1e-12 && t < s.start_s + s.duration_s + 1e-12;
        let position = c[0] + c[1] * tau + c[2] * t2 + c[3] * t3 + c[4] * t4 + c[5] * t4 * tau;
        let (velocity, acceleration, jerk) = if moving {
            (
                segment_velocity(c, tau),
                c[2] * 2.0 + c[3] * (6.0 * tau) + c[4] * (12.0 * t2) + c[5] * (20.0 * t3),
                c[3] * 6.0 + c[4] * (24.0 * tau) + c[5] * (60.0 * t2),
            )
        } else {
            (Vector3::zeros(), Vector3::zeros(), Vector3::zeros())
        };
        FlatOutput {
            position_world: position,
            velocity_world: velocity,
            acceleration_world: acceleration,
            jerk_world: jerk,
            yaw_rad: self.yaw_rad,
            yaw_rate_rad_s: 0.0,
        }
    }
}

/// The quintic of each segment of one axis through the waypoints `x` with the interior
/// velocities and accelerations `z = [v_1, a_1, …]` (zero at both ends).
fn axis_quintics<'a>(
    x: &'a [f64],
    durations: &'a [f64],
    z: &'a DVector<f64>,
) -> impl Iterator<Item = [f64; 6]> + 'a {
    let n = x.len();
    let va = move |k: usize| {
        if k == 0 || k == n - 1 {
            (0.0, 0.0)
        } else {
            (z[2 * (k - 1)], z[2 * (k - 1) + 1])
        }
    };
    (0..n - 1).map(move |i| {
        let (v0, a0) = va(i);
        let (v1, a1) = va(i + 1);
        quintic(x[i], v0, a0, x[i + 1], v1, a1, durations[i])
    })
}

/// The minimiser of a cost that is exactly quadratic in `m` unknowns: its Hessian and gradient
/// read off unit vectors, then a Cholesky solve (LU if the Hessian is not positive definite).
fn minimize_quadratic(m: usize, cost: impl Fn(&DVector<f64>) -> f64) -> DVector<f64> {
    if m == 0 {
        return DVector::zeros(0);
    }
    let zero = DVector::zeros(m);
    let j0 = cost(&zero);
    let unit = |i: usize| {
        let mut e = DVector::zeros(m);
        e[i] = 1.0;
        e
    };
    let ji: Vec<f64> = (0..m).map(|i| cost(&unit(i))).collect();
    let mut h = DMatrix::zeros(m, m);
    for i in 0..m {
        for j in i..m {
            let hij = cost(&(unit(i) + unit(j))) - ji[i] - ji[j] + j0;
            h[(i, j)] = hij;
            h[(j, i)] = hij;
        }
    }
    let g = DVector::from_iterator(m, (0..m).map(|i| ji[i] - j0 - 0.5 * h[(i, i)]));
    h.clone()
        .cholesky()
        .map(|c| c.solve(&(-&g)))
        .unwrap_or_else(|| h.lu().solve(&(-g)).unwrap_or_else(|| DVector::zeros(m)))
}

#[cfg(test)]
mod tests;
