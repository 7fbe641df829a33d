//! The comparison figures of `quadsim compare`: Figs. 9 and 10.

use std::path::{Path, PathBuf};

use crate::series::FlightSeries;

use crate::PlotError;
use crate::toolkit::*;

/// Fig. 9: for each controller of a comparison, the tracking errors and the position-level
/// observer's estimation error `D̂_p − D_p`, per axis.
#[allow(clippy::needless_range_loop)]
pub(crate) fn fig9(dir: &Path, runs: &[&FlightSeries]) -> Result<Vec<PathBuf>, PlotError> {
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
pub(crate) fn fig10(dir: &Path, runs: &[&FlightSeries]) -> Result<Vec<PathBuf>, PlotError> {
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
    prepare_folder(dir, runs.iter().all(|r| r.time_s.is_empty()))?;
    let refs: Vec<&FlightSeries> = runs.iter().collect();
    let mut files = fig9(dir, &refs)?;
    files.extend(fig10(dir, &refs)?);
    Ok(files)
}
