//! [`normal`]: a standard normal number by Marsaglia and Tsang's ziggurat (2000), 256 layers: one
//! 64-bit draw, one multiplication and one comparison for 98.8 % of the numbers, against the polar
//! method's logarithm and square root for every pair. Every sensor draws its per-sample noise
//! with it: the IMU (six numbers a sample), the position sensor, the barometer, the magnetometer,
//! and the ray-cast sensors (a 64 × 48 image with noise on every pixel draws 3 072 numbers).

use std::sync::OnceLock;

use quadsim_core::SplitMix64;

/// Layers of the ziggurat.
const LAYERS: usize = 256;
/// Where the tail begins: the rightmost layer's edge.
const R: f64 = 3.654_152_885_361_009;
/// The area of every layer (the base's rectangle plus the tail beyond `R`).
const V: f64 = 0.004_928_673_233_974_655;

/// The layers' edges `x[0] = V / f(R) > x[1] = R > … > x[256] = 0` and the density there,
/// `f(x) = exp(−x² / 2)`.
struct Tables {
    x: [f64; LAYERS + 1],
    f: [f64; LAYERS + 1],
}

fn density(x: f64) -> f64 {
    (-0.5 * x * x).exp()
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let mut x = [0.0; LAYERS + 1];
        x[0] = V / density(R);
        x[1] = R;
        for i in 1..LAYERS - 1 {
            x[i + 1] = (-2.0 * (V / x[i] + density(x[i])).ln()).sqrt();
        }
        x[LAYERS] = 0.0;
        let f = x.map(density);
        Tables { x, f }
    })
}

/// A standard normal number from `rng`.
#[inline]
pub fn normal(rng: &mut SplitMix64) -> f64 {
    let t = tables();
    loop {
        let bits = rng.next_u64();
        let i = (bits & 0xff) as usize;
        // A uniform number in (−1, 1) from the 53 upper bits (bit 8 and up are unused by `i`).
        let u = ((bits >> 11) as f64 + 0.5) * (2.0 / (1u64 << 53) as f64) - 1.0;
        let x = u * t.x[i];
        if x.abs() < t.x[i + 1] {
            return x;
        }
        if i == 0 {
            // The tail beyond R (Marsaglia's method).
            loop {
                let a = -(1.0 - rng.next_unit()).ln() / R;
                let b = -(1.0 - rng.next_unit()).ln();
                if 2.0 * b >= a * a {
                    return if u < 0.0 { -(R + a) } else { R + a };
                }
            }
        }
        if t.f[i + 1] + (t.f[i] - t.f[i + 1]) * rng.next_unit() < density(x) {
            return x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layers_close_at_zero() {
        let t = tables();
        // The recurrence ends near the peak: the last computed edge is small, and the top
        // layer's area matches V.
        assert!(
            t.x[LAYERS - 1] > 0.0 && t.x[LAYERS - 1] < 0.3,
            "{}",
            t.x[LAYERS - 1]
        );
        let top = t.x[LAYERS - 1] * (1.0 - t.f[LAYERS - 1]);
        assert!((top / V - 1.0).abs() < 1e-3, "{top} vs {V}");
    }

    #[test]
    fn its_moments_and_its_distribution_are_the_normals() {
        let mut rng = SplitMix64::new(17);
        let n = 4_000_000;
        let draws: Vec<f64> = (0..n).map(|_| normal(&mut rng)).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let kurtosis =
            draws.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n as f64 / (var * var);
        assert!(mean.abs() < 0.005, "mean {mean}");
        assert!((var - 1.0).abs() < 0.005, "variance {var}");
        assert!((kurtosis - 3.0).abs() < 0.03, "kurtosis {kurtosis}");
        // The fraction beyond ±1, ±2, ±3 and in the tail beyond R, against Φ.
        for (k, expected) in [
            (1.0, 0.317_310_5),
            (2.0, 0.045_500_26),
            (3.0, 0.002_699_796),
            (R, 2.58e-4),
        ] {
            let beyond = draws.iter().filter(|x| x.abs() > k).count() as f64 / n as f64;
            assert!(
                (beyond / expected - 1.0).abs() < 0.08,
                "P(|x| > {k}) = {beyond}, not {expected}"
            );
        }
    }
}
