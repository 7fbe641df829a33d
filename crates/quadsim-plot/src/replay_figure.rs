//! The replay figure: a few windows of a logged flight, what quadsim's physics predicted from the
//! window's first logged state against what was logged (`quadsim replay --plots`).

use std::path::{Path, PathBuf};

use quadsim_core::VehicleState;

use crate::PlotError;
use crate::toolkit::{ANGLES, AXES, COLORS, Line, Panel, grid_figure, line, prepare_folder};

/// One window of a replay: the logged states from its start and the predicted ones, both
/// beginning with the logged state the prediction started from, one per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayWindow {
    /// The log's time of the window's first sample, s.
    pub start_s: f64,
    /// The time between samples, s.
    pub sample_period_s: f64,
    /// The logged states, the start first.
    pub measured: Vec<VehicleState>,
    /// The predicted states, the start first (as long as `measured`).
    pub predicted: Vec<VehicleState>,
}

/// Solid measured and dashed predicted lines of one component, a colour per axis.
fn pair(
    window: &ReplayWindow,
    get: impl Fn(&VehicleState) -> [f64; 3],
    names: [&str; 3],
) -> Vec<Line> {
    let time: Vec<f64> = (0..window.measured.len())
        .map(|k| window.start_s + k as f64 * window.sample_period_s)
        .collect();
    let mut lines = Vec::with_capacity(6);
    for (axis, name) in names.iter().enumerate() {
        let color = COLORS[axis];
        lines.push(line(&format!("{name} logged"), color, false, &time, |k| {
            get(&window.measured[k])[axis]
        }));
        lines.push(line(&format!("{name} quadsim"), color, true, &time, |k| {
            get(&window.predicted[k])[axis]
        }));
    }
    lines
}

/// The three panels of one window: position, attitude (deg), body rates.
fn window_panels(window: &ReplayWindow) -> [Panel; 3] {
    let at = format!("from t = {:.2} s", window.start_s);
    [
        Panel {
            title: format!("position, {at}"),
            y_label: "m".into(),
            lines: pair(window, |s| s.position_world.into(), AXES),
        },
        Panel {
            title: format!("attitude, {at}"),
            y_label: "deg".into(),
            lines: pair(
                window,
                |s| s.euler_rpy().map(f64::to_degrees).into(),
                ANGLES,
            ),
        },
        Panel {
            title: format!("body rates, {at}"),
            y_label: "rad/s".into(),
            lines: pair(window, |s| s.rates_body.into(), ["ωx", "ωy", "ωz"]),
        },
    ]
}

/// Writes `<dir>/replay_windows.svg` and `.png`: a row per window (position, attitude, body
/// rates), logged solid and quadsim's open-loop prediction dashed.
///
/// # Errors
/// [`PlotError::Empty`] for no window (or an empty one), [`PlotError::Io`] and
/// [`PlotError::Draw`] for a figure that cannot be written.
pub fn write_replay_figure(
    dir: &Path,
    title: &str,
    windows: &[ReplayWindow],
) -> Result<Vec<PathBuf>, PlotError> {
    let empty = windows.is_empty()
        || windows
            .iter()
            .any(|w| w.measured.is_empty() || w.measured.len() != w.predicted.len());
    prepare_folder(dir, empty)?;
    let panels: Vec<Panel> = windows.iter().flat_map(window_panels).collect();
    grid_figure(dir, "replay_windows", title, 3, &panels)
}
