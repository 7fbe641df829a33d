//! The plotting toolkit the figures share: decimated lines, panels, grids of panels, the font,
//! the colours, and writing each figure as SVG and PNG.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::series::FlightSeries;

use crate::PlotError;

/// Most points drawn per series; longer series are reduced to the minimum and maximum of each
/// bucket, so that spikes survive.
pub(crate) const MAX_POINTS: usize = 3000;

pub(crate) const WIDTH: u32 = 1400;
pub(crate) const PANEL_HEIGHT: u32 = 300;

pub(crate) static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One line of a panel.
pub(crate) struct Line {
    pub(crate) name: String,
    pub(crate) color: RGBColor,
    pub(crate) dashed: bool,
    pub(crate) points: Vec<(f64, f64)>,
}

/// One panel: a titled time plot.
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) y_label: String,
    pub(crate) lines: Vec<Line>,
}

pub(crate) const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
pub(crate) const BLACK_ISH: RGBColor = RGBColor(40, 40, 40);
pub(crate) const FUNNEL: RGBColor = RGBColor(200, 140, 0);

pub(crate) fn decimate(t: &[f64], y: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    let n = t.len();
    if n <= MAX_POINTS {
        return (0..n).map(|i| (t[i], y(i))).collect();
    }
    let buckets = MAX_POINTS / 2;
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for b in 0..buckets {
        let (lo, hi) = (
            b * n / buckets,
            ((b + 1) * n / buckets).max(b * n / buckets + 1),
        );
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi.min(n) {
            if y(i) < y(imin) {
                imin = i;
            }
            if y(i) > y(imax) {
                imax = i;
            }
        }
        let (a, c) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((t[a], y(a)));
        if c != a {
            out.push((t[c], y(c)));
        }
    }
    out
}

pub(crate) fn line(
    name: &str,
    color: RGBColor,
    dashed: bool,
    t: &[f64],
    y: impl Fn(usize) -> f64,
) -> Line {
    Line {
        name: name.to_string(),
        color,
        dashed,
        points: decimate(t, y),
    }
}

/// One line per run, named after it, coloured in turn.
pub(crate) fn per_run(
    runs: &[&FlightSeries],
    get: impl Fn(&FlightSeries, usize) -> f64,
) -> Vec<Line> {
    runs.iter()
        .enumerate()
        .map(|(n, f)| {
            line(&f.name, COLORS[n % COLORS.len()], false, &f.time_s, |k| {
                get(f, k)
            })
        })
        .collect()
}

pub(crate) fn range(lines: &[Line]) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for l in lines {
        for &(a, b) in &l.points {
            if a.is_finite() && b.is_finite() {
                x = (x.0.min(a), x.1.max(a));
                y = (y.0.min(b), y.1.max(b));
            }
        }
    }
    if !x.0.is_finite() {
        x = (0.0, 1.0);
    }
    if !y.0.is_finite() {
        y = (-1.0, 1.0);
    }
    if x.1 - x.0 < 1e-9 {
        x.1 = x.0 + 1.0;
    }
    let pad = ((y.1 - y.0) * 0.06).max(1e-6);
    ((x.0, x.1), (y.0 - pad, y.1 + pad))
}

pub(crate) fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> Result<(), String> {
    let ((x0, x1), (y0, y1)) = range(&panel.lines);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for l in &panel.lines {
        let color = l.color;
        let style = color.stroke_width(if l.dashed { 1 } else { 2 });
        let series = if l.dashed {
            chart
                .draw_series(DashedLineSeries::new(l.points.iter().copied(), 6, 4, style))
                .map_err(|e| e.to_string())?
        } else {
            chart
                .draw_series(LineSeries::new(l.points.iter().copied(), style))
                .map_err(|e| e.to_string())?
        };
        series.label(l.name.as_str()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
        });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK_ISH)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

pub(crate) fn draw_grid<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    cols: usize,
    panels: &[Panel],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 26))
        .map_err(|e| e.to_string())?;
    let rows = panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Writes `<dir>/<stem>.svg` and `.png`.
pub(crate) fn write_both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    svg: impl Fn(DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
    png: impl Fn(DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<Vec<PathBuf>, PlotError> {
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    svg(SVGBackend::new(&svg_path, size).into_drawing_area()).map_err(|message| {
        PlotError::Draw {
            path: svg_path.clone(),
            message,
        }
    })?;
    png(BitMapBackend::new(&png_path, size).into_drawing_area()).map_err(|message| {
        PlotError::Draw {
            path: png_path.clone(),
            message,
        }
    })?;
    Ok(vec![svg_path, png_path])
}

pub(crate) fn grid_figure(
    dir: &Path,
    stem: &str,
    title: &str,
    cols: usize,
    panels: &[Panel],
) -> Result<Vec<PathBuf>, PlotError> {
    let rows = panels.len().div_ceil(cols) as u32;
    let size = (WIDTH, 60 + rows * PANEL_HEIGHT);
    write_both(
        dir,
        stem,
        size,
        |a| draw_grid(a, title, cols, panels),
        |a| draw_grid(a, title, cols, panels),
    )
}

pub(crate) const AXES: [&str; 3] = ["x", "y", "z"];
pub(crate) const ANGLES: [&str; 3] = ["φ", "θ", "ψ"];

/// Before drawing into `dir`: refuses an `empty` flight, registers the font, makes the folder.
pub(crate) fn prepare_folder(dir: &Path, empty: bool) -> Result<(), PlotError> {
    if empty {
        return Err(PlotError::Empty);
    }
    register_font();
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })
}
