//! The paper's Figs. 4–8 (Zhang, Shao et al. 2022) and the writer of Figs. 3–8.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::series::FlightSeries;

use crate::PlotError;
use crate::fig3::draw_fig3;
use crate::toolkit::*;

/// Fig. 4: the tracking errors inside `±B(t)`, and the funnel variables' derivatives.
#[allow(clippy::needless_range_loop)]
pub(crate) fn fig4(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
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
pub(crate) fn fig5(dir: &Path, runs: &[&FlightSeries]) -> Result<Vec<PathBuf>, PlotError> {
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
pub(crate) fn fig6(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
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
pub(crate) fn fig7(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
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
pub(crate) fn fig8(dir: &Path, f: &FlightSeries) -> Result<Vec<PathBuf>, PlotError> {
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

/// Writes Figs. 3–8 for `main` into `dir` (Fig. 5 overlays `main` and `others`: the runs from
/// other initial states), each as `.svg` and `.png`; returns the files.
pub fn write_figures(
    dir: &Path,
    main: &FlightSeries,
    others: &[FlightSeries],
) -> Result<Vec<PathBuf>, PlotError> {
    prepare_folder(dir, main.time_s.is_empty())?;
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
