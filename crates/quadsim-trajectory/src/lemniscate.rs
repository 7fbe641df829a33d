use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

/// A horizontal figure eight (the lemniscate of Gerono) at constant height:
/// `x = c_x + a sin(ωt)`, `y = c_y + (a/2) sin(2ωt)`, `ω = 2π/period`; yaw held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemniscate {
    /// Centre, world frame, m.
    pub centre_world: Vector3<f64>,
    /// Half-width along x, m.
    pub amplitude_m: f64,
    /// Time for one figure eight, s.
    pub period_s: f64,
    /// Yaw, rad.
    pub yaw_rad: f64,
}

impl Trajectory for Lemniscate {
    fn name(&self) -> &str {
        "lemniscate"
    }

    fn sample(&self, t: f64) -> FlatOutput {
        let w = 2.0 * std::f64::consts::PI / self.period_s;
        let a = self.amplitude_m;
        let (s1, c1) = (w * t).sin_cos();
        let (s2, c2) = (2.0 * w * t).sin_cos();
        let b = a / 2.0;
        let w2 = 2.0 * w;
        FlatOutput {
            position_world: self.centre_world + Vector3::new(a * s1, b * s2, 0.0),
            velocity_world: Vector3::new(a * w * c1, b * w2 * c2, 0.0),
            acceleration_world: Vector3::new(-a * w * w * s1, -b * w2 * w2 * s2, 0.0),
            jerk_world: Vector3::new(-a * w * w * w * c1, -b * w2 * w2 * w2 * c2, 0.0),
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
        let l = Lemniscate {
            centre_world: Vector3::new(0.0, 0.0, 2.0),
            amplitude_m: 3.0,
            period_s: 12.0,
            yaw_rad: 0.0,
        };
        let (t, h) = (2.3, 1e-5);
        let d = |f: fn(&FlatOutput) -> Vector3<f64>| {
            (f(&l.sample(t + h)) - f(&l.sample(t - h))) / (2.0 * h)
        };
        let s = l.sample(t);
        assert!((d(|o| o.position_world) - s.velocity_world).norm() < 1e-8);
        assert!((d(|o| o.velocity_world) - s.acceleration_world).norm() < 1e-8);
        assert!((d(|o| o.acceleration_world) - s.jerk_world).norm() < 1e-7);
    }
}
