use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

/// Why set-points cannot be held.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetpointError {
    /// No point, or not one time per point.
    #[error("{points} points and {times} times: allowed: at least one point, one time per point")]
    Count {
        /// Points given.
        points: usize,
        /// Times given.
        times: usize,
    },
    /// A time that is not finite, negative, or not after the one before.
    #[error("times[{index}] = {time_s}: allowed: finite, >= 0 and increasing")]
    Time {
        /// Its index.
        index: usize,
        /// Its value, s.
        time_s: f64,
    },
    /// A point that is not finite.
    #[error("points[{index}]: allowed: finite coordinates")]
    Point {
        /// Its index.
        index: usize,
    },
}

/// Set-points held in turn: the reference jumps to `points[i]` at `times[i]` and holds it (the
/// first point before its time), at rest — a step input for a step response.
#[derive(Debug, Clone, PartialEq)]
pub struct Setpoints {
    points_world: Vec<Vector3<f64>>,
    times_s: Vec<f64>,
    yaw_rad: f64,
}

impl Setpoints {
    /// Set-points `points_world` (m) from `times_s` (s) on, at yaw `yaw_rad`.
    ///
    /// # Errors
    /// [`SetpointError`] naming what is wrong.
    pub fn new(
        points_world: &[Vector3<f64>],
        times_s: &[f64],
        yaw_rad: f64,
    ) -> Result<Self, SetpointError> {
        if points_world.is_empty() || points_world.len() != times_s.len() {
            return Err(SetpointError::Count {
                points: points_world.len(),
                times: times_s.len(),
            });
        }
        for (index, &time_s) in times_s.iter().enumerate() {
            let after_previous = index == 0 || time_s > times_s[index - 1];
            if !(time_s.is_finite() && time_s >= 0.0 && after_previous) {
                return Err(SetpointError::Time { index, time_s });
            }
        }
        if let Some(index) = points_world
            .iter()
            .position(|p| !p.iter().all(|x| x.is_finite()))
        {
            return Err(SetpointError::Point { index });
        }
        Ok(Self {
            points_world: points_world.to_vec(),
            times_s: times_s.to_vec(),
            yaw_rad,
        })
    }
}

impl Trajectory for Setpoints {
    fn name(&self) -> &str {
        "setpoints"
    }

    fn sample(&self, t_s: f64) -> FlatOutput {
        let reached = self.times_s.partition_point(|&t| t <= t_s);
        let index = reached.saturating_sub(1);
        FlatOutput::stationary(self.points_world[index], self.yaw_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_point_from_its_time_the_first_before() {
        let p = [
            Vector3::new(0.0, 0.0, 0.1),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::x(),
        ];
        let s = Setpoints::new(&p, &[2.0, 8.0, 33.0], 0.3).unwrap();
        assert_eq!(s.sample(0.0).position_world, p[0]);
        assert_eq!(s.sample(7.999).position_world, p[0]);
        assert_eq!(s.sample(8.0).position_world, p[1]);
        assert_eq!(s.sample(40.0).position_world, p[2]);
        assert_eq!(s.sample(40.0).yaw_rad, 0.3);
        assert_eq!(s.sample(40.0).velocity_world, Vector3::zeros());
    }

    #[test]
    fn bad_times_and_counts_are_named() {
        let p = [Vector3::zeros(), Vector3::x()];
        assert_eq!(
            Setpoints::new(&p, &[0.0], 0.0).unwrap_err(),
            SetpointError::Count {
                points: 2,
                times: 1
            }
        );
        let e = Setpoints::new(&p, &[1.0, 1.0], 0.0).unwrap_err();
        assert_eq!(
            e,
            SetpointError::Time {
                index: 1,
                time_s: 1.0
            }
        );
        assert!(e.to_string().contains("times[1]"));
        assert!(Setpoints::new(&p, &[-1.0, 1.0], 0.0).is_err());
        let nan = [Vector3::new(f64::NAN, 0.0, 0.0)];
        assert_eq!(
            Setpoints::new(&nan, &[0.0], 0.0).unwrap_err(),
            SetpointError::Point { index: 0 }
        );
    }
}
