//! A progress bar for runs longer than a second: simulated time, real-time factor, ETA. Hidden
//! when stdout is not a terminal or with `--quiet`.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Shows a run's progress once it has taken a second.
pub(crate) struct Progress {
    bar: Option<ProgressBar>,
    started: Instant,
    shown: bool,
    duration_s: f64,
}

impl Progress {
    /// The bar moves every this many physics steps.
    pub(crate) const EVERY_STEPS: u64 = 256;

    /// A bar for a run of `duration_s` simulated seconds, or none.
    pub(crate) fn new(label: &str, duration_s: f64, quiet: bool) -> Self {
        let bar = (!quiet && std::io::stdout().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(
                Some((duration_s * 1000.0).round() as u64),
                ProgressDrawTarget::hidden(),
            );
            bar.set_style(
                ProgressStyle::with_template("{prefix} [{bar:30}] {msg} eta {eta}")
                    .expect("a valid template")
                    .progress_chars("=> "),
            );
            bar.set_prefix(label.to_string());
            bar
        });
        Self {
            bar,
            started: Instant::now(),
            shown: false,
            duration_s,
        }
    }

    /// Reports simulated time `t_s`; cheap enough to call every step (it looks every 256).
    pub(crate) fn update(&mut self, step: u64, t_s: f64) {
        let Some(bar) = &self.bar else { return };
        if !step.is_multiple_of(Self::EVERY_STEPS) {
            return;
        }
        let wall = self.started.elapsed();
        if !self.shown && wall > Duration::from_secs(1) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        if self.shown {
            bar.set_position((t_s * 1000.0).round() as u64);
            bar.set_message(format!(
                "{t_s:.1}/{:.1} s simulated, {:.0}× real time",
                self.duration_s,
                t_s / wall.as_secs_f64().max(1e-9)
            ));
        }
    }

    /// Removes the bar.
    pub(crate) fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
