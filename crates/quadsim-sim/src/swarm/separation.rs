//! The smallest separation between two vehicles of a swarm over a run, found each step by a sweep
//! along x over the vehicles kept in x order (nearly sorted from one step to the next: an
//! insertion sort costs one pass).

use nalgebra::Vector3;
use serde::Serialize;

/// The closest two vehicles of a run came.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Separation {
    /// Distance between their centres of mass, m.
    pub distance_m: f64,
    /// That distance less both vehicles' bounding radii, m (below 0: their bounding balls
    /// overlapped; their shapes need not have touched).
    pub clearance_m: f64,
    /// When, s.
    pub time_s: f64,
    /// The two vehicles, in the swarm's order.
    pub vehicles: [String; 2],
}

/// The running minimum of the distance between any two vehicles' centres.
#[derive(Debug, Clone)]
pub(crate) struct SeparationWatch {
    /// Vehicle indices by x of their centres.
    order: Vec<usize>,
    best: Option<(f64, f64, usize, usize)>,
}

impl SeparationWatch {
    pub(crate) fn new(vehicles: usize) -> Self {
        Self {
            order: (0..vehicles).collect(),
            best: None,
        }
    }

    /// Looks at the centres `positions_world` (of the vehicles for which `flying` is true) at
    /// time `t_s`.
    pub(crate) fn observe(
        &mut self,
        t_s: f64,
        positions_world: &[Vector3<f64>],
        flying: impl Fn(usize) -> bool,
    ) {
        // Insertion sort: the order of the last step is nearly right.
        let order = &mut self.order;
        for k in 1..order.len() {
            let mut j = k;
            while j > 0 && positions_world[order[j - 1]].x > positions_world[order[j]].x {
                order.swap(j - 1, j);
                j -= 1;
            }
        }
        // Only a pair closer than the best so far can improve it: the sweep along x stops there.
        let mut best = self.best.map_or(f64::INFINITY, |b| b.0);
        for (k, &i) in order.iter().enumerate() {
            if !flying(i) {
                continue;
            }
            for &j in &order[k + 1..] {
                if positions_world[j].x - positions_world[i].x >= best {
                    break;
                }
                if !flying(j) {
                    continue;
                }
                let d = (positions_world[j] - positions_world[i]).norm();
                if d < best {
                    best = d;
                    self.best = Some((d, t_s, i.min(j), i.max(j)));
                }
            }
        }
    }

    /// The closest pair so far: distance, time, the two indices.
    pub(crate) fn best(&self) -> Option<(f64, f64, usize, usize)> {
        self.best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_closest_pair_as_an_exhaustive_search_does() {
        let mut positions: Vec<Vector3<f64>> = (0..40)
            .map(|k| {
                let k = k as f64;
                Vector3::new((k * 7.3) % 11.0, (k * 3.1) % 5.0, (k * 1.7) % 3.0)
            })
            .collect();
        let mut watch = SeparationWatch::new(positions.len());
        let mut exhaustive = f64::INFINITY;
        for step in 0..20 {
            for (k, p) in positions.iter_mut().enumerate() {
                p.x += 0.05 * ((k * 13 + step) % 7) as f64 - 0.15;
            }
            watch.observe(step as f64, &positions, |_| true);
            for i in 0..positions.len() {
                for j in i + 1..positions.len() {
                    exhaustive = exhaustive.min((positions[i] - positions[j]).norm());
                }
            }
        }
        assert_eq!(watch.best().unwrap().0, exhaustive);
    }
}
