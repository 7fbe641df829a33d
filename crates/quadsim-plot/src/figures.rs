//! The paper's figures (Figs. 3–8 of Zhang, Shao et al. 2022), drawn with plotters as SVG and PNG.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::series::{FlightSeries, OutlineKind};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The folder could not be made.
    #[error("{path}: {source}")]
    Io {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// plotters failed.
    #[error("{path}: cannot draw: {message}")]
    Draw {
        /// The file.
        path: PathBuf,
        /// What plotters said.
        message: String,
    },
    /// Nothing to draw.
    #[error("the flight has no samples to plot")]
    Empty,
}

/// Most points drawn per series; longer series are reduced to the minimum and maximum of each
/// bucket, so that spikes survive.
const MAX_POINTS: usize = 3000;

const WIDTH: u32 = 1400;
const PANEL_HEIGHT: u32 = 300;

static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One line of a panel.
struct Line {
    name: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// One panel: a titled time plot.
struct Panel {
    title: String,
    y_label: String,
    lines: Vec<Line>,
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
const BLACK_ISH: RGBColor = RGBColor(40, 40, 40);
const FUNNEL: RGBColor = RGBColor(200, 140, 0);

fn decimate(t: &[f64], y: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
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

fn line(name: &str, color: RGBColor, dashed: bool, t: &[f64], y: impl Fn(usize) -> f64) -> Line {
    Line {
        name: name.to_string(),
        color,
        dashed,
        points: decimate(t, y),
    }
}

/// One line per run, named after it, coloured in turn.
fn per_run(runs: &[&FlightSeries], get: impl Fn(&FlightSeries, usize) -> f64) -> Vec<Line> {
    runs.iter()
        .enumerate()
        .map(|(n, f)| {
            line(&f.name, COLORS[n % COLORS.len()], false, &f.time_s, |k| {
                get(f, k)
            })
        })
        .collect()
}

fn range(lines: &[Line]) -> ((f64, f64), (f64, f64)) {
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

fn draw_panel<DB: DrawingBackend>(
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

fn draw_grid<DB: DrawingBackend>(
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
fn write_both(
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

fn grid_figure(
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

const AXES: [&str; 3] = ["x", "y", "z"];
const ANGLES: [&str; 3] = ["φ", "θ", "ψ"];

/// Fig. 4: the tracking errors inside `±B(t)`, and the funnel variables' derivatives.
#[allow(clippy::needless_range_loop)]
fn fig4(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
    let t = &f.time_s;
    let mut panels = Vec::new();
    for i in 0..3 {
        let mut lines = vec![line(&format!("e_{}", AXES[i]), COLORS[0], false, t, |k| {
            f.error[k][i]
        })];
        if let Some(b) = &f.bound {
            lines.push(line(&format!("+B_{}", AXES[i]), FUNNEL, true, t, |k| {
                b[k][i]
            }));
            lines.push(line(&format!("−B_{}", AXES[i]), FUNNEL, true, t, |k| {
                -b[k][i]
            }));
        }
        panels.push(Panel {
            title: format!("tracking error e_{} and funnel ±B_{}", AXES[i], AXES[i]),
            y_label: format!("e_{} (m)", AXES[i]),
            lines,
        });
        if let Some(z) = &f.funnel_rate {
            panels.push(Panel {
                title: format!("funnel variable derivative ż_{}", AXES[i]),
                y_label: format!("ż_{} (1/s)", AXES[i]),
                lines: vec![line(&format!("ż_{}", AXES[i]), COLORS[1], false, t, |k| {
                    z[k][i]
                })],
            });
        }
    }
    let cols = if f.funnel_rate.is_some() { 2 } else { 1 };
    grid_figure(
        dir,
        "fig4_tracking_errors",
        &format!("Fig. 4 — tracking errors inside the funnel ({})", f.name),
        cols,
        &panels,
    )
}

/// Fig. 5: tracking errors of several runs (initial states).
#[allow(clippy::needless_range_loop)]
fn fig5(dir: &Path, runs: &[&FlightSeries]) -> Result<Vec<PathBuf>, PlotError> {
    let mut panels = Vec::new();
    for i in 0..3 {
        let lines = per_run(runs, |f, k| f.error[k][i]);
        panels.push(Panel {
            title: format!("tracking error e_{} from each initial state", AXES[i]),
            y_label: format!("e_{} (m)", AXES[i]),
            lines,
        });
    }
    grid_figure(
        dir,
        "fig5_initial_states",
        &format!(
            "Fig. 5 — tracking errors from {} initial state(s)",
            runs.len()
        ),
        1,
        &panels,
    )
}

/// Fig. 6: position and attitude against their references.
#[allow(clippy::needless_range_loop)]
fn fig6(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
    let t = &f.time_s;
    let mut panels = Vec::new();
    for i in 0..3 {
        panels.push(Panel {
            title: format!("position {}", AXES[i]),
            y_label: format!("{} (m)", AXES[i]),
            lines: vec![
                line(AXES[i], COLORS[0], false, t, |k| f.position[k][i]),
                line(&format!("reference {}", AXES[i]), BLACK_ISH, true, t, |k| {
                    f.reference[k][i]
                }),
            ],
        });
        let mut lines = vec![line(ANGLES[i], COLORS[1], false, t, |k| f.rpy[k][i])];
        if let Some(r) = &f.rpy_reference {
            lines.push(line(
                &format!("reference {}", ANGLES[i]),
                BLACK_ISH,
                true,
                t,
                |k| r[k][i],
            ));
        }
        panels.push(Panel {
            title: format!("attitude {}", ANGLES[i]),
            y_label: format!("{} (rad)", ANGLES[i]),
            lines,
        });
    }
    grid_figure(
        dir,
        "fig6_states",
        &format!(
            "Fig. 6 — position and attitude against their references ({})",
            f.name
        ),
        2,
        &panels,
    )
}

/// Fig. 7: true lumped disturbances against the observers' estimates.
#[allow(clippy::needless_range_loop)]
fn fig7(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
    let t = &f.time_s;
    let mut panels = Vec::new();
    // One panel: the truth, and the estimate when the controller has that observer.
    let panel = |name: String,
                 title: String,
                 unit: &str,
                 truth: &[[f64; 3]],
                 estimate: Option<&Vec<[f64; 3]>>,
                 color: RGBColor,
                 i: usize| {
        let mut lines = vec![line(&format!("{name} true"), BLACK_ISH, false, t, |k| {
            truth[k][i]
        })];
        if let Some(e) = estimate {
            lines.push(line(&format!("{name} estimated"), color, true, t, |k| {
                e[k][i]
            }));
        }
        Panel {
            title,
            y_label: unit.into(),
            lines,
        }
    };
    for i in 0..3 {
        panels.push(panel(
            format!("D_p{}", AXES[i]),
            format!("position-level disturbance D_p,{}", AXES[i]),
            "m/s²",
            &f.d_position,
            f.d_position_estimate.as_ref(),
            COLORS[1],
            i,
        ));
        panels.push(panel(
            format!("D_a{}", ANGLES[i]),
            format!("attitude-level disturbance D_a,{}", ANGLES[i]),
            "rad/s²",
            &f.d_attitude,
            f.d_attitude_estimate.as_ref(),
            COLORS[0],
            i,
        ));
    }
    grid_figure(
        dir,
        "fig7_disturbances",
        &format!(
            "Fig. 7 — true and estimated lumped disturbances ({})",
            f.name
        ),
        2,
        &panels,
    )
}

/// Fig. 8: the control inputs.
fn fig8(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
    let t = &f.time_s;
    let torque = |i: usize, name: &str| Panel {
        title: format!("torque {name}"),
        y_label: format!("{name} (N·m)"),
        lines: vec![line(name, COLORS[i + 1], false, t, |k| f.torque_nm[k][i])],
    };
    let panels = [
        Panel {
            title: "collective thrust u_T".into(),
            y_label: "u_T (N)".into(),
            lines: vec![line("u_T", COLORS[0], false, t, |k| f.thrust_n[k])],
        },
        torque(0, "u_φ"),
        torque(1, "u_θ"),
        torque(2, "u_ψ"),
    ];
    grid_figure(
        dir,
        "fig8_control_inputs",
        &format!("Fig. 8 — control inputs ({})", f.name),
        2,
        &panels,
    )
}

#[allow(clippy::needless_range_loop)]
fn draw_fig3<DB: DrawingBackend>(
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

/// Writes Figs. 3–8 for `main` into `dir` (Fig. 5 overlays `main` and `others`: the runs from
/// other initial states), each as `.svg` and `.png`; returns the files.
pub fn write_figures(
    dir: &Path,
    main: &FlightSeries,
    others: &[FlightSeries],
) -> Result<Vec<PathBuf>, PlotError> {
    if main.time_s.is_empty() {
        return Err(PlotError::Empty);
    }
    register_font();
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files = write_both(
        dir,
        "fig3_trajectory_3d",
        (1200, 1000),
        |a| draw_fig3(a, main),
        |a| draw_fig3(a, main),
    )?;
    files.extend(fig4(dir, main)?);
    let runs: Vec<&FlightSeries> = std::iter::once(main).chain(others).collect();
    files.extend(fig5(dir, &runs)?);
    files.extend(fig6(dir, main)?);
    files.extend(fig7(dir, main)?);
    files.extend(fig8(dir, main)?);
    Ok(files)
}

/// Fig. 9: for each controller of a comparison, the tracking errors and the position-level
/// observer's estimation error `D̂_p − D_p`, per axis.
#[allow(clippy::needless_range_loop)]
fn fig9(dir: &Path, runs: &[&FlightSeries]) -> Result<Vec<PathBuf>, PlotError> {
    let mut panels = Vec::new();
    for i in 0..3 {
        panels.push(Panel {
            title: format!("tracking error e_{}", AXES[i]),
            y_label: format!("e_{} (m)", AXES[i]),
            lines: per_run(runs, |f, k| f.error[k][i]),
        });
        panels.push(Panel {
            title: format!("estimation error of D_p,{}: estimated − true", AXES[i]),
            y_label: "m/s²".into(),
            lines: runs
                .iter()
                .enumerate()
                .filter_map(|(n, f)| {
                    let e = f.d_position_estimate.as_ref()?;
                    Some(line(
                        &format!("{} observer", f.name),
                        COLORS[n % COLORS.len()],
                        false,
                        &f.time_s,
                        |k| e[k][i] - f.d_position[k][i],
                    ))
                })
                .collect(),
        });
    }
    grid_figure(
        dir,
        "fig9_comparison_errors",
        "Fig. 9 — tracking and estimation errors of each controller",
        2,
        &panels,
    )
}

/// Fig. 10: the control inputs of each controller of a comparison.
fn fig10(dir: &Path, runs: &[&FlightSeries]) -> Result<Vec<PathBuf>, PlotError> {
    let input = |title: &str, unit: &str, get: &dyn Fn(&FlightSeries, usize) -> f64| Panel {
        title: title.to_string(),
        y_label: unit.to_string(),
        lines: per_run(runs, get),
    };
    let panels = [
        input("collective thrust u_T", "u_T (N)", &|f, k| f.thrust_n[k]),
        input("torque u_φ", "u_φ (N·m)", &|f, k| f.torque_nm[k][0]),
        input("torque u_θ", "u_θ (N·m)", &|f, k| f.torque_nm[k][1]),
        input("torque u_ψ", "u_ψ (N·m)", &|f, k| f.torque_nm[k][2]),
    ];
    grid_figure(
        dir,
        "fig10_comparison_inputs",
        "Fig. 10 — control inputs of each controller",
        2,
        &panels,
    )
}

/// Writes Figs. 9 and 10 of a controller comparison (one line per run, named after its
/// controller) into `dir`, as `.svg` and `.png`; returns the files.
pub fn write_comparison_figures(
    dir: &Path,
    runs: &[FlightSeries],
) -> Result<Vec<PathBuf>, PlotError> {
    if runs.iter().all(|r| r.time_s.is_empty()) {
        return Err(PlotError::Empty);
    }
    register_font();
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let refs: Vec<&FlightSeries> = runs.iter().collect();
    let mut files = fig9(dir, &refs)?;
    files.extend(fig10(dir, &refs)?);
    Ok(files)
}
