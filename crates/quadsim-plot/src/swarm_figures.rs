//! A swarm's figures: every vehicle's path from above against its reference
//! (`swarm_paths`), and the smallest clearance between any two vehicles over time beside the
//! separation certificate's margin, with each vehicle's largest axis error inside its funnel
//! (`swarm_separation`).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::PlotError;
use crate::series::FlightSeries;
use crate::toolkit::{
    BLACK_ISH, COLORS, FUNNEL, Line, Panel, grid_figure, line, prepare_folder, range, write_both,
};

/// One vehicle of a swarm's figures: its flight (named by the vehicle) and its bounding radius.
#[derive(Debug, Clone)]
pub struct SwarmVehicleSeries {
    /// The vehicle's flight; its `name` is the vehicle's.
    pub flight: FlightSeries,
    /// Its bounding radius, m (two vehicles touch, at the latest, when their centres are the sum
    /// of their radii apart).
    pub radius_m: f64,
}

/// The closest two vehicles came: when, how close, which.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Time, s.
    pub time_s: f64,
    /// Clearance `|p_a − p_b| − R_a − R_b`, m.
    pub clearance_m: f64,
    /// The two vehicles (indices, in the swarm's order).
    pub pair: [usize; 2],
}

/// The smallest clearance between any two vehicles at each sample (time, `|p_a − p_b| − R_a −
/// R_b` in m) while at least two fly, and the closest they came.
pub fn smallest_clearance(vehicles: &[SwarmVehicleSeries]) -> (Vec<(f64, f64)>, Option<Closest>) {
    let longest = vehicles
        .iter()
        .map(|v| v.flight.time_s.len())
        .max()
        .unwrap_or(0);
    let mut series = Vec::new();
    let mut smallest: Option<Closest> = None;
    for k in 0..longest {
        let mut at_k: Option<Closest> = None;
        for (a, va) in vehicles.iter().enumerate() {
            for (b, vb) in vehicles.iter().enumerate().skip(a + 1) {
                let (Some(pa), Some(pb)) = (va.flight.position.get(k), vb.flight.position.get(k))
                else {
                    continue;
                };
                let d = (0..3).map(|i| (pa[i] - pb[i]).powi(2)).sum::<f64>().sqrt();
                let clearance = d - va.radius_m - vb.radius_m;
                if at_k.is_none_or(|c| clearance < c.clearance_m) {
                    at_k = Some(Closest {
                        time_s: va.flight.time_s[k],
                        clearance_m: clearance,
                        pair: [a, b],
                    });
                }
            }
        }
        if let Some(found) = at_k {
            series.push((found.time_s, found.clearance_m));
            if smallest.is_none_or(|c| found.clearance_m < c.clearance_m) {
                smallest = Some(found);
            }
        }
    }
    (series, smallest)
}

/// Every vehicle's path (solid) and reference (dashed) seen from above, in `world`.
fn draw_paths<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    vehicles: &[SwarmVehicleSeries],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut lines: Vec<Line> = Vec::new();
    for (n, v) in vehicles.iter().enumerate() {
        let color = COLORS[n % COLORS.len()];
        let f = &v.flight;
        let xy = |p: &[[f64; 3]]| p.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>();
        lines.push(Line {
            name: f.name.clone(),
            color,
            dashed: false,
            points: xy(&f.position),
        });
        lines.push(Line {
            name: format!("{} reference", f.name),
            color,
            dashed: true,
            points: xy(&f.reference),
        });
    }
    let ((x0, x1), (y0, y1)) = range(&lines);
    // The same scale on both axes: the wider span sets it.
    let span = (x1 - x0).max(y1 - y0) * 1.1;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let mut chart = ChartBuilder::on(&root)
        .caption("swarm — paths from above", ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (cx - 0.5 * span)..(cx + 0.5 * span),
            (cy - 0.5 * span)..(cy + 0.5 * span),
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for l in &lines {
        let style = l.color.stroke_width(if l.dashed { 1 } else { 2 });
        let drawn = if l.dashed {
            chart.draw_series(DashedLineSeries::new(l.points.iter().copied(), 6, 4, style))
        } else {
            chart.draw_series(LineSeries::new(l.points.iter().copied(), style))
        }
        .map_err(|e| e.to_string())?;
        if !l.dashed {
            let color = l.color;
            drawn.label(l.name.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
        if let Some(&start) = l.points.first().filter(|_| !l.dashed) {
            chart
                .draw_series(std::iter::once(Circle::new(start, 4, l.color.filled())))
                .map_err(|e| e.to_string())?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK_ISH)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// The clearance panel and the errors panel of `swarm_separation`.
fn separation_panels(
    vehicles: &[SwarmVehicleSeries],
    certified_margin_m: Option<f64>,
) -> Vec<Panel> {
    let (clearance, smallest) = smallest_clearance(vehicles);
    let t_end = clearance.last().map_or(1.0, |p| p.0);
    let constant = |name: &str, color, value: f64| Line {
        name: name.to_string(),
        color,
        dashed: true,
        points: vec![(0.0, value), (t_end, value)],
    };
    let mut lines = vec![Line {
        name: "smallest clearance, flown".into(),
        color: COLORS[0],
        dashed: false,
        points: clearance,
    }];
    if let Some(m) = certified_margin_m {
        lines.push(constant("certified margin", FUNNEL, m));
    }
    lines.push(constant("touching", BLACK_ISH, 0.0));
    let title = match smallest {
        Some(Closest {
            time_s,
            clearance_m,
            pair: [a, b],
        }) => format!(
            "smallest clearance between any two vehicles: {clearance_m:.3} m ({}–{} at t = \
             {time_s:.2} s)",
            vehicles[a].flight.name, vehicles[b].flight.name
        ),
        None => "smallest clearance between any two vehicles".to_string(),
    };
    let mut errors = Vec::new();
    for (n, v) in vehicles.iter().enumerate() {
        let f = &v.flight;
        let color = COLORS[n % COLORS.len()];
        let largest = |e: &[f64; 3]| e.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        errors.push(line(&f.name, color, false, &f.time_s, |k| {
            largest(&f.error[k])
        }));
        if let Some(b) = &f.bound {
            let name = format!("{} funnel min B", f.name);
            errors.push(line(&name, color, true, &f.time_s, |k| {
                b[k].iter().fold(f64::INFINITY, |m, x| m.min(*x))
            }));
        }
    }
    vec![
        Panel {
            title,
            y_label: "clearance (m)".into(),
            lines,
        },
        Panel {
            title: "each vehicle's largest axis error max |e_i| and its funnel".into(),
            y_label: "max |e_i| (m)".into(),
            lines: errors,
        },
    ]
}

/// Writes a swarm's figures into `dir` (`swarm_paths`, `swarm_separation`; `.svg` and `.png`),
/// with the separation certificate's margin when the world is certified; returns the files.
pub fn write_swarm_figures(
    dir: &Path,
    vehicles: &[SwarmVehicleSeries],
    certified_margin_m: Option<f64>,
) -> Result<Vec<PathBuf>, PlotError> {
    let empty = vehicles.iter().all(|v| v.flight.time_s.is_empty());
    prepare_folder(dir, empty)?;
    let mut files = write_both(
        dir,
        "swarm_paths",
        (1100, 1000),
        |a| draw_paths(a, vehicles),
        |a| draw_paths(a, vehicles),
    )?;
    let panels = separation_panels(vehicles, certified_margin_m);
    files.extend(grid_figure(
        dir,
        "swarm_separation",
        "swarm — separation and tracking",
        1,
        &panels,
    )?);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vehicle(name: &str, xs: &[f64]) -> SwarmVehicleSeries {
        SwarmVehicleSeries {
            flight: FlightSeries {
                name: name.into(),
                time_s: (0..xs.len()).map(|k| k as f64).collect(),
                position: xs.iter().map(|&x| [x, 0.0, 1.0]).collect(),
                ..FlightSeries::default()
            },
            radius_m: 0.25,
        }
    }

    #[test]
    fn the_smallest_clearance_is_over_the_vehicles_still_flying() {
        // a and b close in; c stays far and flies on alone after b stops.
        let a = vehicle("a", &[0.0, 0.5, 1.0, 1.0]);
        let b = vehicle("b", &[3.0, 2.0, 1.5]);
        let c = vehicle("c", &[10.0, 10.0, 10.0, 10.0]);
        let (series, smallest) = smallest_clearance(&[a, b, c]);
        // At k = 3 a and c are left: 9 m apart, less the two radii.
        assert_eq!(series, [(0.0, 2.5), (1.0, 1.0), (2.0, 0.0), (3.0, 8.5)]);
        let closest = Closest {
            time_s: 2.0,
            clearance_m: 0.0,
            pair: [0, 1],
        };
        assert_eq!(smallest, Some(closest));
    }
}
