//! The project's one seeded random-number generator: SplitMix64 (Steele, Lea, Flood 2014) with
//! Box-Muller normals. The same seed gives the same numbers on every machine, bit for bit, with
//! no dependency whose stream could change between versions.
//!
//! One type, two ways to read the stream:
//! - **streaming** ([`SplitMix64::next_u64`], [`uniform`](SplitMix64::uniform),
//!   [`normal`](SplitMix64::normal), ...): what training and test-data generation draw from;
//! - **random access** ([`SplitMix64::nth`], [`SplitMix64::normal_at`]): the `i`-th output of a
//!   seed without drawing the ones before, for signals that must be a pure function of the
//!   sample index (the scenario stimuli, evaluated in any order).
//!
//! The stream from state `s` is `mix(s + g)`, `mix(s + 2g)`, ... with `g = 0x9E3779B97F4A7C15`,
//! so `SplitMix64::from_state(s)` draws exactly `nth(s, 0)`, `nth(s, 1)`, ...
//!
//! ```
//! use airmotor_rng::SplitMix64;
//! let mut a = SplitMix64::from_state(0);
//! assert_eq!(a.next_u64(), 0xE220_A839_7B1D_CDAF);
//! assert_eq!(SplitMix64::nth(0, 1), a.next_u64());
//! ```

/// The golden-ratio increment of the SplitMix64 state.
pub const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64 with Box-Muller normals (the second normal of a pair is kept for the next call).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SplitMix64 {
    /// The SplitMix64 state (advanced by [`GOLDEN_GAMMA`] before each output).
    state: u64,
    /// The second Box-Muller value not yet handed out.
    spare: Option<f64>,
}

/// The SplitMix64 output function: a bijective 64-bit mix.
pub fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64 random bits to [0, 1): the top 53 bits over 2^53.
pub fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// 64 random bits to (0, 1]: the top 53 bits plus one half, over 2^53. Never 0, so a logarithm
/// of it stays finite; the half is lost to rounding above 2^52, so the largest bits give
/// exactly 1.
pub fn open_unit(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

impl SplitMix64 {
    /// A generator from a seed (any value, 0 included), scrambled with [`GOLDEN_GAMMA`] so
    /// that seed 0 does not start the stream at state 0.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64::from_state(seed ^ GOLDEN_GAMMA)
    }

    /// A generator whose state starts at `state` exactly (no scrambling): the stream of
    /// [`SplitMix64::nth`]`(state, 0, 1, ...)`, which the Python peers rebuild bit for bit.
    pub fn from_state(state: u64) -> SplitMix64 {
        SplitMix64 { state, spare: None }
    }

    /// The current state (what [`from_state`](SplitMix64::from_state) would continue from,
    /// the spare normal aside).
    pub fn state(&self) -> u64 {
        self.state
    }

    /// The `i`-th output (0-based) of the stream that starts at `state`, without drawing the
    /// ones before it (random access).
    pub fn nth(state: u64, i: u64) -> u64 {
        mix(state.wrapping_add(i.wrapping_add(1).wrapping_mul(GOLDEN_GAMMA)))
    }

    /// The `k`-th standard normal of the stream at `state`, by random access: Box-Muller on
    /// outputs `2k` and `2k + 1`, `sqrt(-2 ln(1 - u1)) cos(2 pi u2)` with `u1`, `u2` in [0, 1).
    pub fn normal_at(state: u64, k: u64) -> f64 {
        // 1 - u1 is in (0, 1]: the logarithm stays finite.
        let u1 = 1.0 - unit(SplitMix64::nth(state, k.wrapping_mul(2)));
        let u2 = unit(SplitMix64::nth(state, k.wrapping_mul(2).wrapping_add(1)));
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN_GAMMA);
        mix(self.state)
    }

    /// Uniform in [0, 1): the top 53 bits over 2^53.
    pub fn unit(&mut self) -> f64 {
        unit(self.next_u64())
    }

    /// Uniform in (0, 1] (see [`open_unit`]): never 0.
    pub fn uniform(&mut self) -> f64 {
        open_unit(self.next_u64())
    }

    /// Uniform between `low` and `high` ([`uniform`](SplitMix64::uniform) scaled).
    pub fn range(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// Uniform integer in `0..n` (n > 0), without modulo bias.
    pub fn below(&mut self, n: usize) -> usize {
        assert!(n > 0, "SplitMix64::below(0)");
        let n = n as u64;
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.next_u64();
            if v < zone {
                return (v % n) as usize;
            }
        }
    }

    /// Standard normal (Box-Muller on two uniforms in (0, 1]: `r cos(phi)` now, `r sin(phi)`
    /// on the next call).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (r, phi) = (
            (-2.0 * self.uniform().ln()).sqrt(),
            std::f64::consts::TAU * self.uniform(),
        );
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }

    /// Fisher-Yates shuffle in place.
    pub fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            let j = self.below(i + 1);
            v.swap(i, j);
        }
    }

    /// `k` distinct indices out of `0..n` (k <= n), in the order drawn.
    pub fn sample(&mut self, n: usize, k: usize) -> Vec<usize> {
        let mut all: Vec<usize> = (0..n).collect();
        let k = k.min(n);
        for i in 0..k {
            let j = i + self.below(n - i);
            all.swap(i, j);
        }
        all.truncate(k);
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_outputs_and_random_access_equals_streaming() {
        // Reference outputs of SplitMix64 from state 0 (Vigna's splitmix64.c).
        let mut g = SplitMix64::from_state(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(g.next_u64(), 0x06C4_5D18_8009_454F);
        let mut s = SplitMix64::new(42);
        let start = s.state();
        for i in 0..50 {
            assert_eq!(s.next_u64(), SplitMix64::nth(start, i));
        }
        assert!(unit(u64::MAX) < 1.0 && unit(0) == 0.0);
        assert!(open_unit(0) > 0.0 && open_unit(u64::MAX) == 1.0);
        assert!(SplitMix64::normal_at(7, 3).is_finite());
    }

    #[test]
    fn same_seed_same_stream_and_sane_moments() {
        let (mut a, mut b) = (SplitMix64::new(7), SplitMix64::new(7));
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut r = SplitMix64::new(1);
        let n = 20_000;
        let z: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        let w: Vec<f64> = (0..n as u64).map(|k| SplitMix64::normal_at(3, k)).collect();
        let mean = w.iter().sum::<f64>() / n as f64;
        let var = w.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        let s = r.sample(10, 4);
        assert_eq!(s.len(), 4);
        assert!(s.iter().all(|&i| i < 10));
        let mut d = s.clone();
        d.sort_unstable();
        d.dedup();
        assert_eq!(d.len(), 4);
    }
}
