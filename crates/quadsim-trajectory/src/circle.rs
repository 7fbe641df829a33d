use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

/// A horizontal circle flown at constant speed, starting at `centre + (radius, 0, 0)` at `t = 0`,
/// counter-clockwise seen from above; yaw held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre, world frame, m.
    pub centre_world: Vector3<f64>,
    /// Radius, m.
    pub radius_m: f64,
    /// Time for one lap, s.
    pub period_s: f64,
    /// Yaw, rad.
    pub yaw_rad: f64,
}

impl Trajectory for Circle {
    fn name(&self) -> &str {
        "circle"
    }

    fn sample(&self, t_s: f64) -> FlatOutput {
        let w = 2.0 * std::f64::consts::PI / self.period_s;
        let (s, c) = (w * t_s).sin_cos();
        let r = self.radius_m;
        FlatOutput {
            position_world: self.centre_world + Vector3::new(r * c, r * s, 0.0),
            velocity_world: Vector3::new(-r * w * s, r * w * c, 0.0),
            acceleration_world: Vector3::new(-r * w * w * c, -r * w * w * s, 0.0),
            jerk_world: Vector3::new(r * w * w * w * s, -r * w * w * w * c, 0.0),
            yaw_rad: self.yaw_rad,
            yaw_rate_rad_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let c = Circle {
            centre_world: Vector3::new(1.0, 2.0, 3.0),
            radius_m: 2.0,
            period_s: 7.0,
            yaw_rad: 0.0,
        };
        let (t, h) = (1.3, 1e-5);
        let d = |f: fn(&FlatOutput) -> Vector3<f64>| {
            (f(&c.sample(t + h)) - f(&c.sample(t - h))) / (2.0 * h)
        };
        let s = c.sample(t);
        assert!((d(|o| o.position_world) - s.velocity_world).norm() < 1e-8);
        assert!((d(|o| o.velocity_world) - s.acceleration_world).norm() < 1e-8);
        assert!((d(|o| o.acceleration_world) - s.jerk_world).norm() < 1e-7);
    }
}
