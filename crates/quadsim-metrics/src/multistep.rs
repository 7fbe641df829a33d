//! The multi-step prediction protocol of system-identification benchmarks (Busetto, Cereda,
//! Forgione, Maroni, Piga, Palossi, "Nonlinear System Identification for a Nano-drone Benchmark",
//! Control Engineering Practice 172 (2026) 106871): from the measured state at every sample, a
//! model predicts `H` steps open loop on the logged inputs; the error norms of position,
//! velocity, orientation (the geodesic angle between the attitudes) and body rates at each
//! horizon `1..=H`, averaged over every window.

use quadsim_core::VehicleState;
use serde::Serialize;

/// The mean errors of every window's prediction `h` steps ahead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HorizonErrors {
    /// Steps ahead (1 is the first predicted sample).
    pub horizon: usize,
    /// Mean `|p̂ − p|`, world frame, m.
    pub position_m: f64,
    /// Mean `|v̂ − v|`, world frame, m/s.
    pub velocity_m_s: f64,
    /// Mean geodesic angle between the predicted and the measured attitude, rad.
    pub orientation_rad: f64,
    /// Mean `|ω̂ − ω|`, body frame, rad/s.
    pub rates_rad_s: f64,
}

/// What [`multistep_errors`] found: how many windows, and the errors at every horizon.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MultistepReport {
    /// Windows evaluated (one from every sample that has `H` samples after it).
    pub windows: usize,
    /// The errors at horizons `1..=H`, in order.
    pub horizons: Vec<HorizonErrors>,
}

impl MultistepReport {
    /// The errors `horizon` steps ahead (`None` beyond `H` or at 0).
    pub fn at(&self, horizon: usize) -> Option<&HorizonErrors> {
        horizon.checked_sub(1).and_then(|i| self.horizons.get(i))
    }
}

/// Why the protocol could not run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MultistepError {
    /// The horizon is 0.
    #[error("horizon 0: allowed: at least 1 step")]
    ZeroHorizon,
    /// Fewer samples than a window needs.
    #[error(
        "{samples} samples cannot hold a window of {horizon} steps; allowed: at least {needed} samples"
    )]
    TooShort {
        /// Samples given.
        samples: usize,
        /// The horizon.
        horizon: usize,
        /// Samples a window needs (`H + 1`).
        needed: usize,
    },
    /// The inputs do not pair with the states.
    #[error(
        "{states} states but {inputs} inputs; allowed: one input per state (input k acts from sample k to k + 1)"
    )]
    Mismatch {
        /// States given.
        states: usize,
        /// Inputs given.
        inputs: usize,
    },
    /// The model predicted another number of samples than the horizon.
    #[error("the model predicted {got} samples from window {window}; allowed: exactly {expected}")]
    PredictionLength {
        /// The window (its first sample).
        window: usize,
        /// The horizon.
        expected: usize,
        /// Samples predicted.
        got: usize,
    },
}

/// Runs the protocol: for every window start `k` with `k + horizon` samples measured,
/// `predict(&measured[k], &inputs[k..k + horizon], out)` writes the `horizon` predicted states
/// of samples `k + 1 ..= k + horizon` into `out` (cleared first; input `k + j` acts from sample
/// `k + j` to `k + j + 1`), and each is compared with the measured state of its sample.
///
/// # Errors
/// [`MultistepError`] for a zero horizon, too few samples, inputs that do not pair with the
/// states, or a prediction of the wrong length.
pub fn multistep_errors<I>(
    measured: &[VehicleState],
    inputs: &[I],
    horizon: usize,
    mut predict: impl FnMut(&VehicleState, &[I], &mut Vec<VehicleState>),
) -> Result<MultistepReport, MultistepError> {
    if horizon == 0 {
        return Err(MultistepError::ZeroHorizon);
    }
    if inputs.len() != measured.len() {
        return Err(MultistepError::Mismatch {
            states: measured.len(),
            inputs: inputs.len(),
        });
    }
    if measured.len() <= horizon {
        return Err(MultistepError::TooShort {
            samples: measured.len(),
            horizon,
            needed: horizon + 1,
        });
    }
    let windows = measured.len() - horizon;
    let mut sums = vec![[0.0_f64; 4]; horizon];
    let mut predicted = Vec::with_capacity(horizon);
    for k in 0..windows {
        predicted.clear();
        predict(&measured[k], &inputs[k..k + horizon], &mut predicted);
        if predicted.len() != horizon {
            return Err(MultistepError::PredictionLength {
                window: k,
                expected: horizon,
                got: predicted.len(),
            });
        }
        for (j, (p, m)) in predicted.iter().zip(&measured[k + 1..]).enumerate() {
            let sum = &mut sums[j];
            sum[0] += (p.position_world - m.position_world).norm();
            sum[1] += (p.velocity_world - m.velocity_world).norm();
            sum[2] += p.attitude.angle_to(&m.attitude);
            sum[3] += (p.rates_body - m.rates_body).norm();
        }
    }
    let n = windows as f64;
    let horizons = sums
        .iter()
        .enumerate()
        .map(|(j, s)| HorizonErrors {
            horizon: j + 1,
            position_m: s[0] / n,
            velocity_m_s: s[1] / n,
            orientation_rad: s[2] / n,
            rates_rad_s: s[3] / n,
        })
        .collect();
    Ok(MultistepReport { windows, horizons })
}

#[cfg(test)]
mod tests {
    use nalgebra::{UnitQuaternion, Vector3};

    use super::*;

    fn state(x: f64, vx: f64, yaw: f64, wz: f64) -> VehicleState {
        VehicleState {
            position_world: Vector3::new(x, 0.0, 0.0),
            velocity_world: Vector3::new(vx, 0.0, 0.0),
            attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
            rates_body: Vector3::new(0.0, 0.0, wz),
        }
    }

    /// Four samples, a horizon of 2: windows from samples 0 and 1. The model moves at the input's
    /// speed (1 m per step), sets the velocity to it and keeps the start's attitude and rates.
    ///
    /// Measured: x = 0, 1, 3, 6; v = 1, 2, 3, 4; yaw = 0, 0.1, 0.3, 0.6; ω_z = 0, 1, 2, 3.
    /// Window 0 predicts x = 1, 2 (errors 0, 1); window 1 predicts x = 2, 3 (errors 1, 3): means
    /// 0.5 and 2. Velocity errors |1 − 2|, |1 − 3| and |1 − 3|, |1 − 4|: 1.5 and 2.5. Yaw errors
    /// 0.1, 0.3 and 0.2, 0.5: 0.15 and 0.4. Rate errors 1, 2 and 1, 2: 1 and 2.
    #[test]
    fn a_hand_computed_case() {
        let measured = [
            state(0.0, 1.0, 0.0, 0.0),
            state(1.0, 2.0, 0.1, 1.0),
            state(3.0, 3.0, 0.3, 2.0),
            state(6.0, 4.0, 0.6, 3.0),
        ];
        let speeds = [1.0; 4];
        let report = multistep_errors(&measured, &speeds, 2, |start, inputs, out| {
            let mut s = *start;
            for u in inputs {
                s.position_world.x += u;
                s.velocity_world.x = *u;
                out.push(s);
            }
        })
        .unwrap();
        assert_eq!(report.windows, 2);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let h1 = report.at(1).unwrap();
        let h2 = report.at(2).unwrap();
        assert!(
            close(h1.position_m, 0.5) && close(h2.position_m, 2.0),
            "{report:?}"
        );
        assert!(close(h1.velocity_m_s, 1.5) && close(h2.velocity_m_s, 2.5));
        assert!(close(h1.orientation_rad, 0.15) && close(h2.orientation_rad, 0.4));
        assert!(close(h1.rates_rad_s, 1.0) && close(h2.rates_rad_s, 2.0));
        assert!(report.at(0).is_none() && report.at(3).is_none());
    }

    #[test]
    fn what_cannot_be_evaluated_is_refused_with_the_sizes() {
        let measured = [state(0.0, 0.0, 0.0, 0.0); 3];
        let keep = |s: &VehicleState, u: &[f64], out: &mut Vec<VehicleState>| {
            out.extend(u.iter().map(|_| *s));
        };
        let e = multistep_errors(&measured, &[0.0; 3], 3, keep).unwrap_err();
        assert_eq!(
            e.to_string(),
            "3 samples cannot hold a window of 3 steps; allowed: at least 4 samples"
        );
        let e = multistep_errors(&measured, &[0.0; 2], 1, keep).unwrap_err();
        assert!(matches!(
            e,
            MultistepError::Mismatch {
                states: 3,
                inputs: 2
            }
        ));
        assert_eq!(
            multistep_errors(&measured, &[0.0; 3], 0, keep),
            Err(MultistepError::ZeroHorizon)
        );
        let short = |_: &VehicleState, _: &[f64], _: &mut Vec<VehicleState>| {};
        let e = multistep_errors(&measured, &[0.0; 3], 1, short).unwrap_err();
        assert!(matches!(
            e,
            MultistepError::PredictionLength {
                window: 0,
                expected: 1,
                got: 0
            }
        ));
    }
}
