//! What the funnel controller is configured with ([`FunnelParams`]) and what it reports about
//! itself ([`GainCondition`], [`FunnelViolation`]).

use serde::{Deserialize, Serialize};

#[cfg(doc)]
use crate::FunnelController;

/// Parameters of [`FunnelController`]; the defaults are the paper's Table 2 with the funnel sizes
/// and differentiator of the spec's §8.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FunnelParams {
    /// `k_1` (position, 1/s), per axis x, y, z.
    pub k1: [f64; 3],
    /// `k_2` (velocity, 1/s).
    pub k2: [f64; 3],
    /// `k_3` (attitude, 1/s), per φ, θ, ψ.
    pub k3: [f64; 3],
    /// `k_4` (Euler rate, 1/s).
    pub k4: [f64; 3],
    /// `τ_1`: position UIO filter constant, s.
    pub tau_position_s: f64,
    /// `τ_2`: attitude UIO filter constant, s.
    pub tau_attitude_s: f64,
    /// Funnel start width `ϕ_0` per axis, m.
    pub phi0_m: [f64; 3],
    /// Funnel final width `ϕ_∞` per axis, m.
    pub phi_inf_m: [f64; 3],
    /// Appointed time `T` per axis, s.
    pub appointed_time_s: [f64; 3],
    /// Funnel shape `ε` per axis, in (0, 1).
    pub epsilon: [f64; 3],
    /// How `α̇_1`, `ṙ_Θ`, `α̇_3` are obtained: `"dirty"` (default) or `"command_filter"`.
    pub derivative: crate::DerivativeKind,
    /// Time constant `τ_c` of the dirty derivatives `s/(τ_c s + 1)` for `α̇_1`, `ṙ_Θ`, `α̇_3`, s.
    pub differentiator_tau_s: f64,
    /// Natural frequency of the command filters, Hz (with `derivative = "command_filter"`).
    pub command_filter_hz: f64,
    /// Damping ratio of the command filters.
    pub command_filter_damping: f64,
    /// Where `|e| ≥ (1 − δ)B` the error is clamped to `(1 − δ)B` in (20)–(23).
    pub clamp_delta: f64,
    /// Use the UIO estimates (false: `D̂ = 0`, to see what the observers buy).
    pub use_observers: bool,
}

impl Default for FunnelParams {
    fn default() -> Self {
        Self {
            k1: [1.2, 1.2, 1.1],
            k2: [4.0, 4.0, 4.0],
            k3: [6.0, 6.0, 6.0],
            k4: [10.0, 10.0, 10.0],
            tau_position_s: 0.02,
            tau_attitude_s: 0.01,
            phi0_m: [5.0, 6.0, 4.0],
            phi_inf_m: [0.5, 0.5, 0.5],
            appointed_time_s: [2.0, 2.0, 2.0],
            epsilon: [0.5, 0.5, 0.5],
            derivative: crate::DerivativeKind::Dirty,
            differentiator_tau_s: 0.01,
            command_filter_hz: 5.0,
            command_filter_damping: 1.0,
            clamp_delta: 1e-3,
            use_observers: true,
        }
    }
}

impl FunnelParams {
    /// The funnels `B_x(t)`, `B_y(t)`, `B_z(t)` these parameters describe (what the controller
    /// keeps its error inside, and what a run's true error is judged against).
    pub fn boundaries(&self) -> Result<[crate::FunnelBoundary; 3], crate::FunnelError> {
        let axis = |i: usize| {
            crate::FunnelBoundary::new(
                ['x', 'y', 'z'][i],
                self.phi0_m[i],
                self.phi_inf_m[i],
                self.appointed_time_s[i],
                self.epsilon[i],
            )
        };
        Ok([axis(0)?, axis(1)?, axis(2)?])
    }

    /// Whether the error `error_m` (world frame, m) is outside any of `funnels` at `time_s`.
    pub fn outside(
        funnels: &[crate::FunnelBoundary; 3],
        error_m: &nalgebra::Vector3<f64>,
        time_s: f64,
    ) -> bool {
        (0..3).any(|i| quadsim_core::outside_funnel(error_m[i], funnels[i].value(time_s)))
    }
}

/// One of the sufficient gain conditions (33) of the paper, evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct GainCondition {
    /// `κ_p`, `κ_v`, `κ_e` or `κ_ω`.
    pub name: &'static str,
    /// The expression, in words.
    pub expression: &'static str,
    /// Its value.
    pub value: f64,
}

impl GainCondition {
    /// True when the condition holds (`value > 0`).
    pub fn holds(&self) -> bool {
        self.value > 0.0
    }
}

/// A funnel violation: the first time an axis's error reached its boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FunnelViolation {
    /// When, s.
    pub time_s: f64,
    /// `x`, `y` or `z`.
    pub axis: char,
    /// `|e|` then, m.
    pub error_m: f64,
    /// `B` then, m.
    pub bound_m: f64,
}
