//! The robustness figure: a measure of each controller against a noise level, log–log.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::PlotError;
use crate::toolkit::{BLACK_ISH, COLORS, prepare_folder, register_font, write_both};

/// One controller's curve: `(level, value)` points; a point whose run did not hold is drawn
/// hollow, one whose value is infinite (a run lost) as a cross along the top edge.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustnessCurve {
    /// The controller's name.
    pub name: String,
    /// `(noise level, measure, held)` per level.
    pub points: Vec<(f64, f64, bool)>,
}

/// Curve `n` of the figure: its line, a marker per finite point (filled where it held), a cross
/// on the "lost" row per lost run.
fn draw_curve<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>,
    n: usize,
    c: &RobustnessCurve,
    lost_y: f64,
) -> Result<(), String> {
    let finite = |v: f64| v.is_finite() && v > 0.0;
    let color = COLORS[n % COLORS.len()];
    let points: Vec<(f64, f64)> = c
        .points
        .iter()
        .filter(|p| finite(p.0) && finite(p.1))
        .map(|p| (p.0, p.1))
        .collect();
    chart
        .draw_series(LineSeries::new(
            points.iter().copied(),
            color.stroke_width(2),
        ))
        .map_err(|e| e.to_string())?
        .label(c.name.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    chart
        .draw_series(
            c.points
                .iter()
                .filter(|p| finite(p.0) && finite(p.1))
                .map(|p| {
                    let style = if p.2 {
                        color.filled()
                    } else {
                        color.stroke_width(2)
                    };
                    Circle::new((p.0, p.1), 5, style)
                }),
        )
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(
            c.points
                .iter()
                .filter(|p| finite(p.0) && p.1.is_infinite())
                .map(|p| {
                    Cross::new(
                        (p.0, lost_y * (1.0 + 0.08 * n as f64)),
                        6,
                        color.stroke_width(2),
                    )
                }),
        )
        .map_err(|e| e.to_string())?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[RobustnessCurve],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let finite = |v: f64| v.is_finite() && v > 0.0;
    let xs = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .filter(|v| finite(*v));
    let ys = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .filter(|v| finite(*v));
    let (x0, x1) = xs.fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
    let (y0, y1) = ys.fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
    if !(x0.is_finite() && y0.is_finite()) {
        return Err("nothing to draw: no positive finite values".into());
    }
    // Lost runs sit on a row of their own above the finite values.
    let lost_y = y1 * 2.0;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(
            (x0 / 1.5..x1 * 1.5).log_scale(),
            (y0 / 2.0..lost_y * 1.5).log_scale(),
        )
        .map_err(|e| e.to_string())?;
    let short = |v: &f64| {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&short)
        .y_label_formatter(&|v| {
            if *v >= lost_y {
                "lost".into()
            } else {
                short(v)
            }
        })
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for (n, c) in curves.iter().enumerate() {
        draw_curve(&mut chart, n, c, lost_y)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK_ISH)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// Writes `<dir>/robustness.svg` and `.png`: one curve per controller of `measure` (y, log)
/// against the noise level (x, log); filled markers where the run held (its funnel, for
/// instance), hollow where it did not.
pub fn write_robustness_figure(
    dir: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[RobustnessCurve],
) -> Result<Vec<PathBuf>, PlotError> {
    prepare_folder(dir, curves.iter().all(|c| c.points.is_empty()))?;
    register_font();
    write_both(
        dir,
        "robustness",
        (1200, 800),
        |a| draw(a, title, x_label, y_label, curves),
        |a| draw(a, title, x_label, y_label, curves),
    )
}
