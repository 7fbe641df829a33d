use nalgebra::Vector3;
use quadsim_core::{FlatOutput, Trajectory};

/// The paper's reference (50), `t` in seconds:
///
/// ```text
/// t ≤ 9:  r = [0, 0, 9(1 − e^{−0.3t})]
/// t > 9:  r = [10(1 − cos(2π(t − 9)/23)), 5 sin(4π(t − 9)/23), 9(1 − e^{−0.3t})]
/// ```
/// with yaw 0. As printed, `ṙ_y` jumps from 0 to `5·4π/23 ≈ 2.73 m/s` at `t = 9 s`.
///
/// With `smoothing_s = Some(d)` the `y` term is blended in over `[9, 9 + d]` s by the quintic
/// smoothstep `h(s) = 10s³ − 15s⁴ + 6s⁵`, `s = (t − 9)/d`: `r_y = h(s)·5 sin(4π(t − 9)/23)`, so
/// position, velocity and acceleration are continuous (the paper spec's §8, with `d = 3`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperReference {
    /// Blend time of the `y` term after `t = 9 s`, s; `None` for the printed reference.
    pub smoothing_s: Option<f64>,
}

impl PaperReference {
    /// The reference as printed.
    pub fn printed() -> Self {
        Self { smoothing_s: None }
    }

    /// The smoothed reference of the spec's §8 (blend over 3 s).
    pub fn smoothed() -> Self {
        Self {
            smoothing_s: Some(3.0),
        }
    }
}

/// `h(s) = 10s³ − 15s⁴ + 6s⁵` on `[0, 1]` and its first three derivatives (0 and 1 outside).
fn smoothstep(s: f64) -> [f64; 4] {
    if s <= 0.0 {
        return [0.0; 4];
    }
    if s >= 1.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    let (s2, s3) = (s * s, s * s * s);
    [
        10.0 * s3 - 15.0 * s2 * s2 + 6.0 * s2 * s3,
        30.0 * s2 - 60.0 * s3 + 30.0 * s2 * s2,
        60.0 * s - 180.0 * s2 + 120.0 * s3,
        60.0 - 360.0 * s + 360.0 * s2,
    ]
}

impl Trajectory for PaperReference {
    fn name(&self) -> &str {
        match self.smoothing_s {
            None => "paper_reference",
            Some(_) => "paper_reference_smoothed",
        }
    }

    fn sample(&self, t: f64) -> FlatOutput {
        // z: 9(1 − e^{−0.3t}) for all t.
        let e = (-0.3 * t).exp();
        let z = [9.0 * (1.0 - e), 2.7 * e, -0.81 * e, 0.243 * e];
        let (mut x, mut y) = ([0.0; 4], [0.0; 4]);
        if t > 9.0 {
            let tau = t - 9.0;
            let wx = 2.0 * std::f64::consts::PI / 23.0;
            let (sx, cx) = (wx * tau).sin_cos();
            x = [
                10.0 * (1.0 - cx),
                10.0 * wx * sx,
                10.0 * wx * wx * cx,
                -10.0 * wx * wx * wx * sx,
            ];
            let wy = 4.0 * std::f64::consts::PI / 23.0;
            let (sy, cy) = (wy * tau).sin_cos();
            let g = [
                5.0 * sy,
                5.0 * wy * cy,
                -5.0 * wy * wy * sy,
                -5.0 * wy * wy * wy * cy,
            ];
            y = match self.smoothing_s {
                None => g,
                Some(d) => {
                    // y = h(s(t)) g(t), s = τ/d: Leibniz rule up to the third derivative.
                    let hs = smoothstep(tau / d);
                    let h = [hs[0], hs[1] / d, hs[2] / (d * d), hs[3] / (d * d * d)];
                    [
                        h[0] * g[0],
                        h[1] * g[0] + h[0] * g[1],
                        h[2] * g[0] + 2.0 * h[1] * g[1] + h[0] * g[2],
                        h[3] * g[0] + 3.0 * h[2] * g[1] + 3.0 * h[1] * g[2] + h[0] * g[3],
                    ]
                }
            };
        }
        FlatOutput {
            position_world: Vector3::new(x[0], y[0], z[0]),
            velocity_world: Vector3::new(x[1], y[1], z[1]),
            acceleration_world: Vector3::new(x[2], y[2], z[2]),
            jerk_world: Vector3::new(x[3], y[3], z[3]),
            yaw_rad: 0.0,
            yaw_rate_rad_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(r: &PaperReference, t: f64) {
        let h = 1e-6;
        let d = |f: fn(&FlatOutput) -> Vector3<f64>| {
            (f(&r.sample(t + h)) - f(&r.sample(t - h))) / (2.0 * h)
        };
        let s = r.sample(t);
        assert!(
            (d(|o| o.position_world) - s.velocity_world).norm() < 1e-6,
            "v at {t}"
        );
        assert!(
            (d(|o| o.velocity_world) - s.acceleration_world).norm() < 1e-6,
            "a at {t}"
        );
        assert!(
            (d(|o| o.acceleration_world) - s.jerk_world).norm() < 1e-5,
            "j at {t}"
        );
    }

    #[test]
    fn derivatives_are_consistent() {
        for t in [0.5, 5.0, 10.0, 11.5, 20.0, 35.0] {
            check_derivatives(&PaperReference::printed(), t);
            check_derivatives(&PaperReference::smoothed(), t);
        }
    }

    #[test]
    fn printed_reference_has_the_velocity_step_and_the_smoothed_one_does_not() {
        let before = PaperReference::printed()
            .sample(9.0 - 1e-9)
            .velocity_world
            .y;
        let after = PaperReference::printed()
            .sample(9.0 + 1e-9)
            .velocity_world
            .y;
        assert!((after - before - 5.0 * 4.0 * std::f64::consts::PI / 23.0).abs() < 1e-6);
        let s = PaperReference::smoothed();
        assert!(s.sample(9.0 + 1e-9).velocity_world.y.abs() < 1e-6);
        assert!(
            (s.sample(12.5).position_world - PaperReference::printed().sample(12.5).position_world)
                .norm()
                < 1e-12
        );
    }

    #[test]
    fn matches_equation_50() {
        let r = PaperReference::printed().sample(20.0);
        let tau: f64 = 11.0;
        let pi = std::f64::consts::PI;
        assert!((r.position_world.x - 10.0 * (1.0 - (2.0 * pi * tau / 23.0).cos())).abs() < 1e-12);
        assert!((r.position_world.y - 5.0 * (4.0 * pi * tau / 23.0).sin()).abs() < 1e-12);
        assert!((r.position_world.z - 9.0 * (1.0 - (-0.3f64 * 20.0).exp())).abs() < 1e-12);
    }
}
