//! Errors met while reading a world file, as errors of that file: the line, the key, the value.

use std::path::Path;

use quadsim_sim::SimError;

use crate::{WorldError, WorldFile};

/// Parses world-file text, or says where and why not (line and column; inside `type = "…"`
/// tables, the line of the offending key).
pub(crate) fn parse_toml(text: &str, path: &Path) -> Result<WorldFile, WorldError> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
        // Inside `type = "…"` tables serde buffers the table and toml's span is the table's
        // header: look for the key (or the bad value) in the table's own lines.
        let (line, column) =
            crate::locate::refine(text, line, e.message()).map_or((line, column), |l| (l, 1));
        let source_line = text.lines().nth(line - 1).unwrap_or("").trim();
        let message = if source_line.is_empty() {
            e.message().trim().to_string()
        } else {
            format!("{} (in `{source_line}`)", e.message().trim())
        };
        WorldError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            message,
        }
    })
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// `e`, raised while building a run of the world in `file` at `path`, with the world-file key
/// it concerns.
pub(crate) fn sim_error(path: &Path, file: &WorldFile, e: SimError) -> WorldError {
    if let SimError::OutOfRange(r) = e {
        // The world checks the wind and the sensing itself before it builds the run's
        // configuration: what the simulation's check can still refuse are the rates and the
        // duration, which `[run]` writes under the configuration's own names.
        let r = r.within("run");
        return WorldError::Invalid {
            path: path.to_path_buf(),
            line: None,
            field: r.field,
            value: r.value,
            reason: format!("allowed: {}", r.allowed),
        };
    }
    let (field, value) = match &e {
        SimError::ControlRateDoesNotDivide {
            control_rate_hz, ..
        } => ("run.control_rate_hz".into(), control_rate_hz.to_string()),
        SimError::NonFiniteInitialState => ("initial".into(), format!("{:?}", file.initial)),
        SimError::StartsOutOfBounds => (
            "initial.position".into(),
            format!("{:?}", file.initial.position),
        ),
        SimError::SingularInitialAttitude => {
            ("initial.rpy".into(), format!("{:?}", file.initial.rpy))
        }
        SimError::StartRefused(_) => (
            "initial.position".into(),
            format!("{:?}", file.initial.position),
        ),
        SimError::StartsInsideObstacle { obstacle, .. } => (
            "initial.position".into(),
            format!("{:?} (inside obstacle {obstacle})", file.initial.position),
        ),
        SimError::BadObstacle { obstacle, .. } => {
            ("obstacles".into(), format!("name = {obstacle:?}"))
        }
        SimError::NotShareable { .. } => ("run".into(), String::new()),
        SimError::EstimatorWithoutSensors => ("estimator".into(), String::new()),
        SimError::Log(_) => ("log".into(), String::new()),
        SimError::Estimator(_) => ("estimator".into(), String::new()),
        _ => ("run".into(), String::new()),
    };
    WorldError::Invalid {
        path: path.to_path_buf(),
        line: None,
        field,
        value,
        reason: e.to_string(),
    }
}
