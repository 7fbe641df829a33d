//! Fig. 3: the 3-D trajectory against the reference, with the obstacles.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::series::{FlightSeries, Outline, OutlineKind};

use crate::toolkit::*;

/// A point of the chart: plotters' 3-D axes are (x, z, y), so that z is up.
type ChartPoint = (f64, f64, f64);

fn chart_point(p: nalgebra::Point3<f64>) -> ChartPoint {
    (p.x, p.z, p.y)
}

/// The 12 edges of a box, as pairs of indices into [`box_corners`].
const BOX_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// Segments of a circle outline.
const RING_SEGMENTS: usize = 24;

/// The 8 corners of an outline's bounding box, world frame.
fn box_corners(o: &Outline) -> Vec<nalgebra::Point3<f64>> {
    let h = o.half_extents;
    let mut corners = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                corners.push(o.pose_world * nalgebra::Point3::new(sx * h.x, sy * h.y, sz * h.z));
            }
        }
    }
    corners
}

/// The axis ranges holding the flight, the reference and every obstacle (1 m either side of a
/// degenerate range).
fn extent(f: &FlightSeries) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut grow = |p: [f64; 3]| {
        for ((l, h), x) in lo.iter_mut().zip(hi.iter_mut()).zip(p) {
            if x.is_finite() {
                *l = l.min(x);
                *h = h.max(x);
            }
        }
    };
    f.position.iter().chain(&f.reference).for_each(|p| grow(*p));
    for o in &f.obstacles {
        box_corners(o).iter().for_each(|p| grow([p.x, p.y, p.z]));
    }
    for (l, h) in lo.iter_mut().zip(hi.iter_mut()) {
        if *h - *l <= 1e-6 || h.is_nan() || l.is_nan() {
            *l -= 1.0;
            *h += 1.0;
        }
    }
    (lo, hi)
}

/// A ring of the outline in its local frame: `at(angle)` gives the local point.
fn ring(o: &Outline, at: impl Fn(f64) -> nalgebra::Point3<f64>) -> Vec<ChartPoint> {
    (0..=RING_SEGMENTS)
        .map(|k| {
            let a = k as f64 / RING_SEGMENTS as f64 * std::f64::consts::TAU;
            chart_point(o.pose_world * at(a))
        })
        .collect()
}

/// The line segments that draw an obstacle: a box's edges; a cylinder's end rings and four
/// generatrices; a sphere's horizontal and vertical rings.
fn outline_segments(o: &Outline) -> Vec<Vec<ChartPoint>> {
    let h = o.half_extents;
    match o.kind {
        OutlineKind::Box => {
            let corners = box_corners(o);
            BOX_EDGES
                .iter()
                .map(|&(a, b)| vec![chart_point(corners[a]), chart_point(corners[b])])
                .collect()
        }
        OutlineKind::Cylinder => {
            let mut segments: Vec<Vec<ChartPoint>> = [-1.0, 1.0]
                .iter()
                .map(|&s| {
                    ring(o, |a| {
                        nalgebra::Point3::new(h.x * a.cos(), h.y * a.sin(), s * h.z)
                    })
                })
                .collect();
            for a in [0.0, 0.5, 1.0, 1.5].map(|q: f64| q * std::f64::consts::PI) {
                let side = [-1.0, 1.0].map(|s| {
                    chart_point(
                        o.pose_world * nalgebra::Point3::new(h.x * a.cos(), h.y * a.sin(), s * h.z),
                    )
                });
                segments.push(side.to_vec());
            }
            segments
        }
        OutlineKind::Ellipsoid => vec![
            ring(o, |a| {
                nalgebra::Point3::new(h.x * a.cos(), h.y * a.sin(), 0.0)
            }),
            ring(o, |a| {
                nalgebra::Point3::new(h.x * a.cos(), 0.0, h.z * a.sin())
            }),
        ],
    }
}

pub(crate) fn draw_fig3<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    f: &FlightSeries,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (lo, hi) = extent(f);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Fig. 3 — 3D trajectory and reference ({})", f.name),
            ("sans-serif", 26),
        )
        .margin(20)
        .build_cartesian_3d(lo[0]..hi[0], lo[2]..hi[2], lo[1]..hi[1])
        .map_err(|e| e.to_string())?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.8;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 14))
        .x_formatter(&|x| format!("x {x:.0} m"))
        .y_formatter(&|z| format!("z {z:.0} m"))
        .z_formatter(&|y| format!("y {y:.0} m"))
        .draw()
        .map_err(|e| e.to_string())?;
    let step = (f.position.len() / MAX_POINTS).max(1);
    let pts = |v: &[[f64; 3]]| -> Vec<ChartPoint> {
        v.iter().step_by(step).map(|p| (p[0], p[2], p[1])).collect()
    };
    chart
        .draw_series(LineSeries::new(
            pts(&f.reference),
            BLACK_ISH.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?
        .label("reference")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK_ISH.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(pts(&f.position), COLORS[0].stroke_width(2)))
        .map_err(|e| e.to_string())?
        .label("trajectory")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], COLORS[0].stroke_width(2)));
    let obstacle_color = RGBColor(120, 120, 130);
    let segments = f.obstacles.iter().flat_map(outline_segments);
    for (k, segment) in segments.enumerate() {
        let drawn = chart
            .draw_series(LineSeries::new(segment, obstacle_color.stroke_width(1)))
            .map_err(|e| e.to_string())?;
        if k == 0 {
            drawn.label("obstacles").legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], obstacle_color.stroke_width(2))
            });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK_ISH)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outline(kind: OutlineKind) -> Outline {
        Outline {
            name: "o".into(),
            pose_world: nalgebra::Isometry3::translation(10.0, 0.0, 0.0),
            half_extents: nalgebra::Vector3::new(1.0, 2.0, 3.0),
            kind,
        }
    }

    #[test]
    fn outlines_have_their_edges_and_rings_on_the_shape() {
        let b = outline_segments(&outline(OutlineKind::Box));
        assert_eq!(b.len(), 12);
        for seg in &b {
            // Every edge joins two corners that differ along exactly one axis.
            let (p, q) = (seg[0], seg[1]);
            let differs = [p.0 != q.0, p.1 != q.1, p.2 != q.2];
            assert_eq!(differs.iter().filter(|d| **d).count(), 1, "{seg:?}");
        }
        let c = outline_segments(&outline(OutlineKind::Cylinder));
        assert_eq!(c.len(), 6);
        // The end rings lie at z = ±3 (chart's second coordinate) on the ellipse (x/1)² + (y/2)² = 1.
        for (seg, z) in c[..2].iter().zip([-3.0, 3.0]) {
            assert_eq!(seg.len(), RING_SEGMENTS + 1);
            for &(x, zz, y) in seg {
                assert!((zz - z).abs() < 1e-12);
                assert!((((x - 10.0) / 1.0).powi(2) + (y / 2.0).powi(2) - 1.0).abs() < 1e-12);
            }
        }
        let e = outline_segments(&outline(OutlineKind::Ellipsoid));
        assert_eq!(e.len(), 2);
        for &(x, z, _) in &e[1] {
            assert!((((x - 10.0) / 1.0).powi(2) + (z / 3.0).powi(2) - 1.0).abs() < 1e-12);
        }
    }
}
