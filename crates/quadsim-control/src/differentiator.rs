//! [`DerivativeKind`]: how a controller differentiates its virtual controls, and the
//! [`Differentiator`] that does it.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{CommandFilter, DirtyDerivative};

/// How the funnel controller differentiates `α₁`, `r_Θ` and `α₃`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DerivativeKind {
    /// The dirty derivative `s/(τ_c s + 1)` with `τ_c = differentiator_tau_s` (the spec's §8,
    /// the paper's worlds).
    #[default]
    Dirty,
    /// The second-order [`CommandFilter`] with natural frequency `command_filter_hz` and damping
    /// `command_filter_damping`: robust to measurement noise.
    CommandFilter,
}

/// One differentiator of either kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Differentiator {
    Dirty(DirtyDerivative),
    Filter(CommandFilter),
}

impl Differentiator {
    pub(crate) fn new(kind: DerivativeKind, tau_s: f64, filter_hz: f64, damping: f64) -> Self {
        match kind {
            DerivativeKind::Dirty => Self::Dirty(DirtyDerivative::new(tau_s)),
            DerivativeKind::CommandFilter => Self::Filter(CommandFilter::new(
                2.0 * std::f64::consts::PI * filter_hz,
                damping,
            )),
        }
    }

    pub(crate) fn reset(&mut self) {
        match self {
            Self::Dirty(d) => d.reset(),
            Self::Filter(f) => f.reset(),
        }
    }

    pub(crate) fn update(&mut self, dt_s: f64, x: Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::Dirty(d) => d.update(dt_s, x),
            Self::Filter(f) => f.update(dt_s, x),
        }
    }
}
