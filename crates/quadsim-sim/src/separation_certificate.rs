//! The separation certificate of a swarm: pairs of vehicles that cannot touch, from their
//! references and the error bounds their controllers guarantee, before anything is flown.
//!
//! A funnel controller keeps vehicle `a`'s centre of mass in the box `r_a(t) ± B_a(t)` (per axis,
//! the appointed-time bound: `B(t)` before `T`, `B∞` after), so the vehicle itself stays in the
//! ball of radius `|B_a(t)| + R_a` about `r_a(t)` (`R_a` its bounding radius). Two vehicles
//! cannot touch while `|r_a(t) − r_b(t)| > |B_a(t)| + |B_b(t)| + R_a + R_b`: the difference is
//! the pair's **margin**. [`sweep_separation`] samples it every `step_s`, each sample standing for
//! its whole interval as the obstacle certificate's do ([`crate::sweep_clearance`]: the box of the
//! interval's chord, the bound's larger end and the reference's curvature).
//!
//! The certificate is **sufficient, not necessary**: a pair it refuses may never come close (the
//! balls hold the boxes, the boxes the errors the funnel allows, and a flown error is usually far
//! inside its funnel).

use nalgebra::Vector3;
use quadsim_core::Trajectory;
use serde::Serialize;

use crate::SimError;
use crate::clearance::tube_interval;

/// One vehicle as the certificate sees it.
pub struct CertifiedVehicle<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its reference.
    pub trajectory: &'a dyn Trajectory,
    /// The per-axis bound on its position error at `t`, m (zero without a guarantee).
    pub half_width: &'a dyn Fn(f64) -> Vector3<f64>,
    /// Its bounding radius about the centre of mass, m.
    pub bounding_radius_m: f64,
}

/// The smallest margin of one pair over the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairMargin {
    /// The two vehicles, in the swarm's order.
    pub vehicles: [String; 2],
    /// The smallest margin, m (≤ 0: not certified).
    pub min_margin_m: f64,
    /// When, s (the start of its sampling interval).
    pub time_s: f64,
}

/// The result of [`sweep_separation`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeparationReport {
    /// Every pair, in the swarm's order (`(0, 1), (0, 2), …, (1, 2), …`).
    pub pairs: Vec<PairMargin>,
    /// The first sampling interval whose margin is ≤ 0 (`None`: certified): its time and pair.
    pub first_violation: Option<PairMargin>,
    /// The sampling step, s.
    pub step_s: f64,
    /// The sweep's duration, s.
    pub duration_s: f64,
}

impl SeparationReport {
    /// True when no pair's margin reaches 0 over the run.
    pub fn certified(&self) -> bool {
        self.first_violation.is_none()
    }

    /// The pair with the smallest margin.
    pub fn tightest(&self) -> Option<&PairMargin> {
        self.pairs
            .iter()
            .min_by(|a, b| a.min_margin_m.total_cmp(&b.min_margin_m))
    }
}

/// Sweeps every pair of `vehicles` over `[0, duration_s]` in steps of `step_s` and measures their
/// margins (see the module).
pub fn sweep_separation(
    vehicles: &[CertifiedVehicle<'_>],
    duration_s: f64,
    step_s: f64,
) -> Result<SeparationReport, SimError> {
    quadsim_core::OutOfRange::positive("step_s", step_s)?;
    let n = vehicles.len();
    let mut pairs = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for a in 0..n {
        for b in a + 1..n {
            pairs.push(PairMargin {
                vehicles: [vehicles[a].name.to_string(), vehicles[b].name.to_string()],
                min_margin_m: f64::INFINITY,
                time_s: 0.0,
            });
        }
    }
    let mut report = SeparationReport {
        pairs,
        first_violation: None,
        step_s,
        duration_s,
    };
    let mut previous: Vec<_> = vehicles
        .iter()
        .map(|v| (v.trajectory.sample(0.0), (v.half_width)(0.0)))
        .collect();
    let mut balls = vec![(Vector3::zeros(), 0.0); n];
    let steps = (duration_s / step_s).ceil().max(1.0) as usize;
    for k in 0..steps {
        let t0 = k as f64 * step_s;
        let t1 = ((k + 1) as f64 * step_s).min(duration_s);
        for (v, (before, ball)) in vehicles.iter().zip(previous.iter_mut().zip(&mut balls)) {
            let next = (v.trajectory.sample(t1), (v.half_width)(t1));
            let (centre, half_extents) =
                tube_interval(&before.0, &next.0, &before.1, &next.1, t1 - t0);
            *ball = (centre, half_extents.norm() + v.bounding_radius_m);
            *before = next;
        }
        let mut pair = 0;
        for a in 0..n {
            for b in a + 1..n {
                let margin = (balls[a].0 - balls[b].0).norm() - balls[a].1 - balls[b].1;
                let entry = &mut report.pairs[pair];
                if margin < entry.min_margin_m {
                    entry.min_margin_m = margin;
                    entry.time_s = t0;
                }
                if margin <= 0.0 && report.first_violation.is_none() {
                    report.first_violation = Some(PairMargin {
                        vehicles: entry.vehicles.clone(),
                        min_margin_m: margin,
                        time_s: t0,
                    });
                }
                pair += 1;
            }
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadsim_core::FlatOutput;

    #[test]
    fn two_vehicles_hovering_apart_have_the_margin_of_the_formula() {
        let a = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0);
        let b = FlatOutput::stationary(Vector3::new(3.0, 4.0, 1.0), 0.0);
        let width = |_: f64| Vector3::new(0.1, 0.2, 0.2);
        let vehicle = |name, trajectory| CertifiedVehicle {
            name,
            trajectory,
            half_width: &width,
            bounding_radius_m: 0.5,
        };
        let report = sweep_separation(&[vehicle("a", &a), vehicle("b", &b)], 2.0, 0.01).unwrap();
        let want = 5.0 - 2.0 * (0.1f64 * 0.1 + 0.08).sqrt() - 1.0;
        assert!(
            (report.pairs[0].min_margin_m - want).abs() < 1e-12,
            "{report:?}"
        );
        assert!(report.certified());
        // Closer than the sum: refused, with the pair and the first time.
        let c = FlatOutput::stationary(Vector3::new(0.5, 0.0, 1.0), 0.0);
        let report = sweep_separation(
            &[vehicle("a", &a), vehicle("b", &b), vehicle("c", &c)],
            2.0,
            0.01,
        )
        .unwrap();
        let v = report.first_violation.unwrap();
        assert_eq!(v.vehicles, ["a".to_string(), "c".to_string()]);
        assert_eq!(v.time_s, 0.0);
    }
}
