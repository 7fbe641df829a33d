use quadsim_control::FunnelBoundary;
use quadsim_core::telemetry_keys as key;
use quadsim_log::Recording;
use serde::Serialize;

/// How the metrics are measured (the spec's §8 by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsDefinition {
    /// Convergence band, as a fraction of `|e_i(0)|` (0.05: 5 % settling).
    pub settle_fraction: f64,
    /// Smallest band, m (an axis that starts on its reference would otherwise have a band of 0).
    pub settle_floor_m: f64,
    /// Convergence is sought before this time, s (the reference's velocity step at 9 s).
    pub settle_before_s: f64,
    /// The window left out of the transient-free standard deviation, s.
    pub transient_window_s: [f64; 2],
    /// Estimation errors are measured after this time, s.
    pub estimation_after_s: f64,
}

impl Default for MetricsDefinition {
    fn default() -> Self {
        Self {
            settle_fraction: 0.05,
            settle_floor_m: 0.01,
            settle_before_s: 9.0,
            transient_window_s: [8.9, 12.0],
            estimation_after_s: 1.0,
        }
    }
}

/// `Q_j = ∫|u_j| dt` of the applied torques, and `∫|u_T − m g| dt`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ControlEffort {
    /// `∫|u_φ| dt`, N·m·s.
    pub q_phi: f64,
    /// `∫|u_θ| dt`, N·m·s.
    pub q_theta: f64,
    /// `∫|u_ψ| dt`, N·m·s.
    pub q_psi: f64,
    /// `∫|u_T − m g| dt`, N·s (what the paper's "Q_ψ ≈ 101" matches, spec §8).
    pub q_thrust: f64,
}

/// Where the tracking error reached the funnel boundary (`|e_i| ≥ B_i`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FunnelViolations {
    /// Records (physics steps) with at least one axis at or beyond its boundary.
    pub count: u64,
    /// The first such time, s.
    pub first_time_s: Option<f64>,
    /// The axis violated first.
    pub first_axis: Option<char>,
    /// Every axis that was violated at some time.
    pub axes: Vec<char>,
}

/// Estimation error of one observer channel after `estimation_after_s`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EstimationError {
    /// `position_x` … `attitude_psi`.
    pub channel: String,
    /// RMS of estimate − truth.
    pub rms: f64,
    /// Largest |estimate − truth|.
    pub max: f64,
    /// RMS of the truth (for scale).
    pub true_rms: f64,
    /// RMS of estimate − truth with `transient_window_s` left out.
    pub rms_no_transient: f64,
    /// RMS of the truth with `transient_window_s` left out.
    pub true_rms_no_transient: f64,
}

impl EstimationError {
    /// `rms / true_rms`.
    pub fn relative_rms(&self) -> f64 {
        self.rms / self.true_rms
    }
}

/// The paper's Table 3 metrics of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperMetrics {
    /// Per axis: the last time before `settle_before_s` at which
    /// `|e_i| > max(settle_fraction·|e_i(0)|, settle_floor_m)` (0 if never), s.
    pub convergence_time_s: [f64; 3],
    /// Per axis: the standard deviation of `e_i` over `[t_conv,i, end]`, m.
    pub tracking_std_m: [f64; 3],
    /// The same with `transient_window_s` left out, m.
    pub tracking_std_no_transient_m: [f64; 3],
    /// Integrated absolute control.
    pub control_effort: ControlEffort,
    /// Funnel violations (none counted when no funnel is given).
    pub funnel_violations: FunnelViolations,
    /// Observer channels the controller reported (telemetry `d_hat_p_*`, `d_hat_a_*`).
    pub estimation: Vec<EstimationError>,
}

fn std_dev(values: impl Iterator<Item = f64>) -> f64 {
    let (mut n, mut mean, mut m2) = (0.0, 0.0, 0.0);
    for x in values {
        // Welford's algorithm.
        n += 1.0;
        let d = x - mean;
        mean += d / n;
        m2 += d * (x - mean);
    }
    if n > 0.0 { (m2 / n).sqrt() } else { f64::NAN }
}

impl PaperMetrics {
    /// Computes the metrics of `rec`; `funnels` (per axis) count the violations.
    pub fn compute(
        rec: &Recording,
        mass_kg: f64,
        gravity_m_s2: f64,
        funnels: Option<&[FunnelBoundary; 3]>,
        def: &MetricsDefinition,
    ) -> Self {
        let errors: Vec<_> = rec.position_error_world().collect();
        let t = &rec.time_s;
        let convergence_time_s = convergence_times(&errors, t, def);
        let mut tracking_std_m = [f64::NAN; 3];
        let mut tracking_std_no_transient_m = [f64::NAN; 3];
        if !errors.is_empty() {
            let [w0, w1] = def.transient_window_s;
            for i in 0..3 {
                let after = || {
                    errors
                        .iter()
                        .zip(t)
                        .filter(|(_, time)| **time >= convergence_time_s[i])
                };
                tracking_std_m[i] = std_dev(after().map(|(e, _)| e[i]));
                tracking_std_no_transient_m[i] = std_dev(
                    after()
                        .filter(|(_, time)| **time < w0 || **time > w1)
                        .map(|(e, _)| e[i]),
                );
            }
        }
        Self {
            convergence_time_s,
            tracking_std_m,
            tracking_std_no_transient_m,
            control_effort: control_effort(rec, mass_kg * gravity_m_s2),
            funnel_violations: funnels
                .map_or_else(FunnelViolations::none, |f| funnel_violations(&errors, t, f)),
            estimation: estimation_errors(rec, def),
        }
    }
}

/// Per axis, the last time before `settle_before_s` with the error outside its settling band
/// (0 if never).
fn convergence_times(
    errors: &[nalgebra::Vector3<f64>],
    t: &[f64],
    def: &MetricsDefinition,
) -> [f64; 3] {
    let mut times = [0.0; 3];
    let Some(e0) = errors.first() else {
        return times;
    };
    for (i, time_i) in times.iter_mut().enumerate() {
        let band = (def.settle_fraction * e0[i].abs()).max(def.settle_floor_m);
        *time_i = errors
            .iter()
            .zip(t)
            .filter(|(e, time)| **time < def.settle_before_s && e[i].abs() > band)
            .map(|(_, time)| *time)
            .fold(0.0, f64::max);
    }
    times
}

/// `∫|u| dt` by the rectangle rule: record k's input acts over `[t_k, t_k+1]`.
fn control_effort(rec: &Recording, weight_n: f64) -> ControlEffort {
    let t = &rec.time_s;
    let mut effort = ControlEffort {
        q_phi: 0.0,
        q_theta: 0.0,
        q_psi: 0.0,
        q_thrust: 0.0,
    };
    for k in 0..rec.len().saturating_sub(1) {
        let dt = t[k + 1] - t[k];
        let tau = rec.torque_body[k];
        effort.q_phi += tau.x.abs() * dt;
        effort.q_theta += tau.y.abs() * dt;
        effort.q_psi += tau.z.abs() * dt;
        effort.q_thrust += (rec.thrust_n[k] - weight_n).abs() * dt;
    }
    effort
}

impl FunnelViolations {
    fn none() -> Self {
        Self {
            count: 0,
            first_time_s: None,
            first_axis: None,
            axes: Vec::new(),
        }
    }
}

/// Records with an axis outside its funnel ([`quadsim_core::outside_funnel`]).
fn funnel_violations(
    errors: &[nalgebra::Vector3<f64>],
    t: &[f64],
    funnels: &[FunnelBoundary; 3],
) -> FunnelViolations {
    let mut violations = FunnelViolations::none();
    for (e, time) in errors.iter().zip(t) {
        let mut any = false;
        for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
            if quadsim_core::outside_funnel(e[i], funnels[i].value(*time)) {
                any = true;
                if violations.first_time_s.is_none() {
                    violations.first_time_s = Some(*time);
                    violations.first_axis = Some(axis);
                }
                if !violations.axes.contains(&axis) {
                    violations.axes.push(axis);
                }
            }
        }
        violations.count += u64::from(any);
    }
    violations
}

/// The observer channels the controller reported, each against the true lumped disturbance.
fn estimation_errors(rec: &Recording, def: &MetricsDefinition) -> Vec<EstimationError> {
    let channels = [
        ("position_x", key::POSITION_DISTURBANCE_ESTIMATE[0], 0, true),
        ("position_y", key::POSITION_DISTURBANCE_ESTIMATE[1], 1, true),
        ("position_z", key::POSITION_DISTURBANCE_ESTIMATE[2], 2, true),
        (
            "attitude_phi",
            key::ATTITUDE_DISTURBANCE_ESTIMATE[0],
            0,
            false,
        ),
        (
            "attitude_theta",
            key::ATTITUDE_DISTURBANCE_ESTIMATE[1],
            1,
            false,
        ),
        (
            "attitude_psi",
            key::ATTITUDE_DISTURBANCE_ESTIMATE[2],
            2,
            false,
        ),
    ];
    let mut estimation = Vec::new();
    for (channel, name, i, position) in channels {
        let Some(estimate) = rec.telemetry(name) else {
            continue;
        };
        let truth: Vec<f64> = if position {
            rec.lumped_acceleration_world.iter().map(|v| v[i]).collect()
        } else {
            rec.lumped_angular_acceleration_body
                .iter()
                .map(|v| v[i])
                .collect()
        };
        if let Some(e) = estimation_error(channel, &rec.time_s, &estimate, &truth, def) {
            estimation.push(e);
        }
    }
    estimation
}

/// One channel's estimation error after `estimation_after_s` (`None`: no sample that late).
fn estimation_error(
    channel: &str,
    t: &[f64],
    estimate: &[f64],
    truth: &[f64],
    def: &MetricsDefinition,
) -> Option<EstimationError> {
    let (mut n, mut sq, mut max, mut true_sq) = (0.0, 0.0, 0.0f64, 0.0);
    let (mut n_q, mut sq_q, mut true_sq_q) = (0.0f64, 0.0, 0.0);
    let [w0, w1] = def.transient_window_s;
    for k in 0..t.len() {
        if t[k] < def.estimation_after_s {
            continue;
        }
        let err = estimate[k] - truth[k];
        let truth_sq = truth[k] * truth[k];
        n += 1.0;
        sq += err * err;
        max = max.max(err.abs());
        true_sq += truth_sq;
        if t[k] < w0 || t[k] > w1 {
            n_q += 1.0;
            sq_q += err * err;
            true_sq_q += truth_sq;
        }
    }
    (n > 0.0).then(|| EstimationError {
        channel: channel.to_string(),
        rms: (sq / n).sqrt(),
        max,
        true_rms: (true_sq / n).sqrt(),
        rms_no_transient: (sq_q / n_q.max(1.0)).sqrt(),
        true_rms_no_transient: (true_sq_q / n_q.max(1.0)).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_deviation_of_a_known_sample() {
        let s = std_dev([2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0].into_iter());
        assert!((s - 2.0).abs() < 1e-12);
    }
}
