/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, fast, well-distributed generator. quadsim
/// implements it itself so that a seed gives the same course on every platform and with every
/// version of every dependency.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The generator of stream `index` of `seed` (sample `index` of a seeded sweep, say): its
    /// state is a hash of both, `mix(mix(seed) + index · K)` with `mix` SplitMix64's bijective
    /// finaliser and `K` odd, so distinct indices of one seed start at distinct, scattered places
    /// of SplitMix64's one cycle of 2⁶⁴ states. Two streams of `n` draws then overlap only if
    /// their starts fall within `n` of each other: for 10⁶ samples of 100 draws, a chance of
    /// about 10⁻⁵. (Seeding with `seed ^ index · γ`, SplitMix64's own increment `γ`, instead
    /// made every stream a shifted copy of another: sample 1's first draw was sample 0's second.)
    pub fn stream(seed: u64, index: u64) -> Self {
        let key = mix(seed).wrapping_add(index.wrapping_mul(0xd6e8_feb8_6659_fd93));
        Self { state: mix(key) }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        mix(self.state)
    }

    /// A uniform number in `[0, 1)` (53 random bits).
    pub fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in `[lo, hi)` (`lo` when they are equal).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_unit()
    }

    /// A standard normal number (Box–Muller; uses two draws).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.next_unit(); // (0, 1]
        let u2 = self.next_unit();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Two independent standard normal numbers (Marsaglia's polar method: one logarithm and one
    /// square root for both, no trigonometry; draws pairs of uniforms until one falls inside the
    /// unit disc, 1.27 pairs on average). (The sensor models draw theirs by the ziggurat of
    /// `quadsim-sensors`, faster still.)
    pub fn normal_pair(&mut self) -> (f64, f64) {
        loop {
            let u = 2.0 * self.next_unit() - 1.0;
            let v = 2.0 * self.next_unit() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                return (u * f, v * f);
            }
        }
    }
}

/// SplitMix64's output function (Stafford's "Mix13"): a bijection of `u64` that scatters bits.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_pairs_are_standard_and_uncorrelated() {
        let mut r = SplitMix64::new(9);
        let n = 200_000;
        let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..n {
            let (x, y) = r.normal_pair();
            sx += x;
            sy += y;
            sxx += x * x;
            syy += y * y;
            sxy += x * y;
        }
        let n = n as f64;
        assert!((sx / n).abs() < 0.01 && (sy / n).abs() < 0.01);
        assert!((sxx / n - 1.0).abs() < 0.01 && (syy / n - 1.0).abs() < 0.01);
        assert!((sxy / n).abs() < 0.01);
    }

    #[test]
    fn matches_the_reference_sequence() {
        // First outputs of the reference C implementation for seed 1234567.
        let mut g = SplitMix64::new(1234567);
        assert_eq!(g.next_u64(), 6457827717110365317);
        assert_eq!(g.next_u64(), 3203168211198807973);
        assert_eq!(g.next_u64(), 9817491932198370423);
    }

    #[test]
    fn normal_numbers_have_zero_mean_and_unit_variance() {
        let mut g = SplitMix64::new(11);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| g.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.01,
            "{mean} {var}"
        );
    }

    #[test]
    fn unit_numbers_lie_in_the_unit_interval() {
        let mut g = SplitMix64::new(7);
        for _ in 0..10_000 {
            let u = g.next_unit();
            assert!((0.0..1.0).contains(&u));
        }
    }

    #[test]
    fn uniform_draws_fill_their_interval_and_only_it() {
        let mut unit = SplitMix64::new(9);
        let mut scaled = SplitMix64::new(9);
        let (mut lo_seen, mut hi_seen) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..10_000 {
            let u = unit.next_unit();
            let x = scaled.uniform(-2.0, 6.0);
            assert_eq!(x, -2.0 + 8.0 * u, "an affine map of the unit draw");
            assert!((-2.0..6.0).contains(&x));
            lo_seen = lo_seen.min(x);
            hi_seen = hi_seen.max(x);
        }
        assert!(lo_seen < -1.99 && hi_seen > 5.99, "{lo_seen} {hi_seen}");
        assert_eq!(SplitMix64::new(1).uniform(3.0, 3.0), 3.0);
    }
}
