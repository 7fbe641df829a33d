//! Fig. 3: the 3-D trajectory against the reference, with the obstacles.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::series::{FlightSeries, OutlineKind};

use crate::toolkit::*;

#[allow(clippy::needless_range_loop)]
pub(crate) fn draw_fig3<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    f: &FlightSeries,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut grow = |p: [f64; 3]| {
        for i in 0..3 {
            if p[i].is_finite() {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
    };
    f.position.iter().chain(&f.reference).for_each(|p| grow(*p));
    let mut corners_of = Vec::new();
    for o in &f.obstacles {
        let h = o.half_extents;
        let mut corners = Vec::with_capacity(8);
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let p = o.pose_world * nalgebra::Point3::new(sx * h.x, sy * h.y, sz * h.z);
                    corners.push([p.x, p.y, p.z]);
                }
            }
        }
        corners_of.push((o, corners));
    }
    for (_, corners) in &corners_of {
        corners.iter().for_each(|p| grow(*p));
    }
    for i in 0..3 {
        if hi[i] - lo[i] <= 1e-6 || hi[i].is_nan() || lo[i].is_nan() {
            lo[i] -= 1.0;
            hi[i] += 1.0;
        }
    }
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
    let pts = |v: &[[f64; 3]]| -> Vec<(f64, f64, f64)> {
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
    let edges = [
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
    let obstacle_color = RGBColor(120, 120, 130);
    let mut first = true;
    for (o, corners) in &corners_of {
        let segments: Vec<Vec<(f64, f64, f64)>> = match o.kind {
            OutlineKind::Box => edges
                .iter()
                .map(|&(a, b)| {
                    [corners[a], corners[b]]
                        .iter()
                        .map(|p| (p[0], p[2], p[1]))
                        .collect()
                })
                .collect(),
            OutlineKind::Cylinder | OutlineKind::Ellipsoid => {
                let h = o.half_extents;
                let rings: &[f64] = if o.kind == OutlineKind::Cylinder {
                    &[-1.0, 1.0]
                } else {
                    &[0.0]
                };
                let mut segs: Vec<Vec<(f64, f64, f64)>> = rings
                    .iter()
                    .map(|&s| {
                        (0..=24)
                            .map(|k| {
                                let a = k as f64 / 24.0 * std::f64::consts::TAU;
                                let p = o.pose_world
                                    * nalgebra::Point3::new(h.x * a.cos(), h.y * a.sin(), s * h.z);
                                (p.x, p.z, p.y)
                            })
                            .collect()
                    })
                    .collect();
                if o.kind == OutlineKind::Cylinder {
                    for a in [0.0, 0.5, 1.0, 1.5].map(|q: f64| q * std::f64::consts::PI) {
                        let seg = [-1.0, 1.0]
                            .iter()
                            .map(|&s| {
                                let p = o.pose_world
                                    * nalgebra::Point3::new(h.x * a.cos(), h.y * a.sin(), s * h.z);
                                (p.x, p.z, p.y)
                            })
                            .collect();
                        segs.push(seg);
                    }
                } else {
                    // A vertical ring too, for the sphere.
                    segs.push(
                        (0..=24)
                            .map(|k| {
                                let a = k as f64 / 24.0 * std::f64::consts::TAU;
                                let p = o.pose_world
                                    * nalgebra::Point3::new(h.x * a.cos(), 0.0, h.z * a.sin());
                                (p.x, p.z, p.y)
                            })
                            .collect(),
                    );
                }
                segs
            }
        };
        for seg in segments {
            let s = chart
                .draw_series(LineSeries::new(seg, obstacle_color.stroke_width(1)))
                .map_err(|e| e.to_string())?;
            if first {
                s.label("obstacles").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], obstacle_color.stroke_width(2))
                });
                first = false;
            }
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
