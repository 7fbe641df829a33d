//! [`Dryden`]: atmospheric turbulence with the Dryden spectra of MIL-F-8785C (and
//! MIL-HDBK-1797), low-altitude form, seeded: gusts added to the mean wind.
//!
//! Spectra (one-sided, per rad/s, `V` the airspeed of the frozen-turbulence hypothesis, `L` the
//! scale lengths, `σ` the intensities):
//!
//! - longitudinal `Φ_u(ω) = σ_u² (2 L_u / π V) / (1 + (L_u ω / V)²)`,
//! - lateral and vertical `Φ_v(ω) = σ_v² (L_v / π V) (1 + 3 (L_v ω / V)²) / (1 + (L_v ω / V)²)²`.
//!
//! Below 1000 ft (h in ft): `L_w = h`, `L_u = L_v = h / (0.177 + 0.000823 h)^1.2`,
//! `σ_w = 0.1 W₂₀`, `σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4`, with `W₂₀` the wind speed at
//! 20 ft: 15 kt light, 30 kt moderate, 45 kt severe. Altitudes below 10 ft use 10 ft (as
//! MATLAB's Dryden block does). The filters are the spectra's rational factors, discretised per
//! step: the longitudinal gust an Ornstein–Uhlenbeck process (exact), the others the same
//! process followed by `(1 + √3 T s) / (1 + T s)` (`T = L/V`).

use nalgebra::Vector3;
use quadsim_core::SplitMix64;

const FT: f64 = 0.3048;
const KNOT: f64 = 0.514_444;

/// MIL-F-8785C's low-altitude severity levels (in files: `"light"`, `"moderate"`, `"severe"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TurbulenceSeverity {
    /// `W₂₀` = 15 kt.
    Light,
    /// `W₂₀` = 30 kt.
    Moderate,
    /// `W₂₀` = 45 kt.
    Severe,
}

impl TurbulenceSeverity {
    /// The wind speed at 20 ft that sets the intensities, m/s.
    pub fn wind_at_20_ft_m_s(self) -> f64 {
        KNOT * match self {
            TurbulenceSeverity::Light => 15.0,
            TurbulenceSeverity::Moderate => 30.0,
            TurbulenceSeverity::Severe => 45.0,
        }
    }
}

impl std::str::FromStr for TurbulenceSeverity {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "light" => Ok(Self::Light),
            "moderate" => Ok(Self::Moderate),
            "severe" => Ok(Self::Severe),
            _ => Err(format!(
                "{s:?}: allowed: \"light\", \"moderate\", \"severe\""
            )),
        }
    }
}

/// The Dryden model's parameters: intensities (m/s), scale lengths (m) and airspeed (m/s), per
/// axis `u` (along the mean wind, or world x without one), `v` (lateral), `w` (vertical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParams {
    /// `σ_u, σ_v, σ_w`, m/s.
    pub sigma_m_s: [f64; 3],
    /// `L_u, L_v, L_w`, m.
    pub length_m: [f64; 3],
    /// `V`, m/s.
    pub airspeed_m_s: f64,
}

impl DrydenParams {
    /// MIL-F-8785C's low-altitude model at `altitude_m` (clamped to [10 ft, 1000 ft]) for
    /// `severity`, at airspeed `airspeed_m_s` (at least 1 m/s: a hovering vehicle in still air
    /// still meets the turbulence at the air's own pace).
    pub fn low_altitude(severity: TurbulenceSeverity, altitude_m: f64, airspeed_m_s: f64) -> Self {
        let h = (altitude_m / FT).clamp(10.0, 1000.0);
        let k = 0.177 + 0.000_823 * h;
        let sigma_w = 0.1 * severity.wind_at_20_ft_m_s();
        let sigma_uv = sigma_w / k.powf(0.4);
        let length_uv = h / k.powf(1.2) * FT;
        Self {
            sigma_m_s: [sigma_uv, sigma_uv, sigma_w],
            length_m: [length_uv, length_uv, h * FT],
            airspeed_m_s: airspeed_m_s.max(1.0),
        }
    }

    /// The analytic one-sided spectrum of axis `axis` (0 `u`, 1 `v`, 2 `w`) at `omega_rad_s`,
    /// (m/s)² per rad/s.
    pub fn psd(&self, axis: usize, omega_rad_s: f64) -> f64 {
        let (s, l, v) = (self.sigma_m_s[axis], self.length_m[axis], self.airspeed_m_s);
        let x = (l * omega_rad_s / v).powi(2);
        if axis == 0 {
            s * s * 2.0 * l / (std::f64::consts::PI * v) / (1.0 + x)
        } else {
            s * s * l / (std::f64::consts::PI * v) * (1.0 + 3.0 * x) / (1.0 + x).powi(2)
        }
    }
}

/// One axis's filter state: the unit-variance OU process `y₁` and its low-passed copy `y₂`.
#[derive(Debug, Clone, Copy, Default)]
struct Axis {
    y1: f64,
    y2: f64,
    a: f64,
    drive: f64,
}

/// Dryden turbulence, stepped every `dt_s` (see the module's documentation).
#[derive(Debug, Clone)]
pub struct Dryden {
    params: DrydenParams,
    axes: [Axis; 3],
    rng: SplitMix64,
}

impl Dryden {
    /// The gusts of `params`, stepped every `dt_s`, from `seed`; the processes start in their
    /// stationary distribution.
    pub fn new(params: DrydenParams, dt_s: f64, seed: u64) -> Self {
        let mut rng = SplitMix64::stream(seed, quadsim_core::stream_ids::TURBULENCE);
        let axes = std::array::from_fn(|i| {
            let a = (-params.airspeed_m_s * dt_s / params.length_m[i]).exp();
            let y1 = rng.normal();
            Axis {
                y1,
                y2: y1,
                a,
                drive: (1.0 - a * a).sqrt(),
            }
        });
        Self { params, axes, rng }
    }

    /// The parameters.
    pub fn params(&self) -> &DrydenParams {
        &self.params
    }

    /// Advances one step; the gust `(u, v, w)`, m/s.
    pub fn step(&mut self) -> Vector3<f64> {
        let mut gust = Vector3::zeros();
        for (i, axis) in self.axes.iter_mut().enumerate() {
            let y1 = axis.y1;
            axis.y1 = axis.a * y1 + axis.drive * self.rng.normal();
            axis.y2 = axis.a * axis.y2 + (1.0 - axis.a) * y1;
            let sigma = self.params.sigma_m_s[i];
            gust[i] = if i == 0 {
                sigma * axis.y1
            } else {
                sigma * (1.5f64).sqrt() * (axis.y1 + (1.0 / 3f64.sqrt() - 1.0) * axis.y2)
            };
        }
        gust
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An in-place radix-2 FFT of `(re, im)` (length a power of two).
    fn fft(re: &mut [f64], im: &mut [f64]) {
        let n = re.len();
        let mut j = 0;
        for i in 1..n {
            let mut bit = n >> 1;
            while j & bit != 0 {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
            if i < j {
                re.swap(i, j);
                im.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= n {
            let angle = -2.0 * std::f64::consts::PI / len as f64;
            for start in (0..n).step_by(len) {
                for k in 0..len / 2 {
                    let (s, c) = (angle * k as f64).sin_cos();
                    let (a, b) = (start + k, start + k + len / 2);
                    let tr = re[b] * c - im[b] * s;
                    let ti = re[b] * s + im[b] * c;
                    re[b] = re[a] - tr;
                    im[b] = im[a] - ti;
                    re[a] += tr;
                    im[a] += ti;
                }
            }
            len <<= 1;
        }
    }

    /// Welch's estimate of the one-sided spectrum (per rad/s) of `x` sampled every `dt`:
    /// Hann-windowed segments of `n`, half-overlapping. Returns `(ω, Φ)` per bin.
    fn welch(x: &[f64], dt: f64, n: usize) -> Vec<(f64, f64)> {
        let window: Vec<f64> = (0..n)
            .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos())
            .collect();
        let power: f64 = window.iter().map(|w| w * w).sum();
        let mut sum = vec![0.0; n / 2];
        let mut segments = 0;
        let mut start = 0;
        while start + n <= x.len() {
            let mut re: Vec<f64> = (0..n).map(|k| x[start + k] * window[k]).collect();
            let mut im = vec![0.0; n];
            fft(&mut re, &mut im);
            for (k, s) in sum.iter_mut().enumerate() {
                *s += re[k] * re[k] + im[k] * im[k];
            }
            segments += 1;
            start += n / 2;
        }
        // Two-sided per Hz: |X|² dt / Σw²; one-sided doubles it; per rad/s divides by 2π.
        let scale = 2.0 * dt / power / (2.0 * std::f64::consts::PI) / segments as f64;
        (1..n / 2)
            .map(|k| {
                let omega = 2.0 * std::f64::consts::PI * k as f64 / (n as f64 * dt);
                (omega, sum[k] * scale)
            })
            .collect()
    }

    #[test]
    fn the_gusts_have_the_dryden_spectra_over_a_decade() {
        // Moderate turbulence at 30 m, flown at 8 m/s: corner frequencies V/L of about 0.06
        // rad/s (u, v) and 0.27 rad/s (w). A decade from each axis's corner up is compared, bin
        // by bin averaged over a sixth of an octave, within 20 %.
        let params = DrydenParams::low_altitude(TurbulenceSeverity::Moderate, 30.0, 8.0);
        let dt = 0.05;
        let mut d = Dryden::new(params, dt, 3);
        let n = 1 << 21;
        let mut series: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
        for _ in 0..n {
            let g = d.step();
            for i in 0..3 {
                series[i].push(g[i]);
            }
        }
        for (i, s) in series.iter().enumerate() {
            let corner = params.airspeed_m_s / params.length_m[i];
            let bins = welch(s, dt, 1 << 14);
            let mut omega = corner;
            while omega <= 10.0 * corner {
                let band: Vec<&(f64, f64)> = bins
                    .iter()
                    .filter(|(w, _)| *w >= omega && *w < omega * 2f64.powf(1.0 / 6.0))
                    .collect();
                assert!(!band.is_empty(), "axis {i}: no bin at {omega}");
                let measured = band.iter().map(|(_, p)| p).sum::<f64>() / band.len() as f64;
                let analytic =
                    band.iter().map(|(w, _)| params.psd(i, *w)).sum::<f64>() / band.len() as f64;
                assert!(
                    (measured / analytic - 1.0).abs() < 0.2,
                    "axis {i} at {omega:.3} rad/s: {measured:.4e} against {analytic:.4e}"
                );
                omega *= 2f64.powf(1.0 / 6.0);
            }
            // The intensity is the model's.
            let var = s.iter().map(|g| g * g).sum::<f64>() / s.len() as f64;
            assert!(
                (var.sqrt() / params.sigma_m_s[i] - 1.0).abs() < 0.1,
                "axis {i}: σ {} against {}",
                var.sqrt(),
                params.sigma_m_s[i]
            );
        }
    }

    #[test]
    fn the_low_altitude_model_has_mil_f_8785c_figures() {
        // At 20 ft light turbulence: σ_w = 0.1 · 15 kt = 0.772 m/s; L_w = 20 ft = 6.10 m.
        let p = DrydenParams::low_altitude(TurbulenceSeverity::Light, 20.0 * FT, 5.0);
        assert!((p.sigma_m_s[2] - 0.7717).abs() < 1e-3, "{:?}", p);
        assert!((p.length_m[2] - 6.096).abs() < 1e-3);
        // σ_u/σ_w = 1/(0.177 + 0.000823·20)^0.4 = 1.929; L_u = 20/(0.19346)^1.2 ft = 143.9 ft.
        assert!((p.sigma_m_s[0] / p.sigma_m_s[2] - 1.929).abs() < 1e-3);
        assert!(
            (p.length_m[0] / FT - 143.9).abs() < 0.5,
            "{}",
            p.length_m[0] / FT
        );
        // Severity scales the intensities only; below 10 ft the 10 ft figures.
        let s = DrydenParams::low_altitude(TurbulenceSeverity::Severe, 20.0 * FT, 5.0);
        assert!((s.sigma_m_s[2] / p.sigma_m_s[2] - 3.0).abs() < 1e-12);
        assert_eq!(
            DrydenParams::low_altitude(TurbulenceSeverity::Light, 0.1, 5.0),
            DrydenParams::low_altitude(TurbulenceSeverity::Light, 10.0 * FT, 5.0)
        );
        assert!(
            "stormy"
                .parse::<TurbulenceSeverity>()
                .unwrap_err()
                .contains("moderate")
        );
        // Same seed, same gusts.
        let a: Vec<_> = {
            let mut d = Dryden::new(p, 0.01, 9);
            (0..5).map(|_| d.step()).collect()
        };
        let b: Vec<_> = {
            let mut d = Dryden::new(p, 0.01, 9);
            (0..5).map(|_| d.step()).collect()
        };
        assert_eq!(a, b);
    }
}
