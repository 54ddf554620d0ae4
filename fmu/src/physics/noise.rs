//! A small seeded Gaussian noise source (SplitMix64 plus Box-Muller) for the measurement
//! noise of the ADC: deterministic, serialisable and independent of any global state.

use serde::{Deserialize, Serialize};

/// A reproducible stream of standard-normal numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaussianNoise {
    /// SplitMix64 state.
    state: u64,
    /// Second Box-Muller value not yet handed out.
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A generator whose stream is fixed by `seed`.
    pub fn new(seed: i32) -> GaussianNoise {
        // Spread the 32-bit seed over the 64-bit state so that nearby seeds differ everywhere.
        let state = (i64::from(seed) as u64) ^ 0x5DEE_CE66_D1CE_4E5B;
        GaussianNoise { state, spare: None }
    }

    /// Next raw 64-bit value (SplitMix64).
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Next uniform value in the open interval (0, 1).
    pub fn uniform(&mut self) -> f64 {
        // 53 random bits, shifted by half a unit so that 0 never occurs.
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Next standard-normal value (mean 0, standard deviation 1).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_different_seed_different_stream() {
        let mut a = GaussianNoise::new(7);
        let mut b = GaussianNoise::new(7);
        let mut c = GaussianNoise::new(8);
        let xa: Vec<f64> = (0..100).map(|_| a.gaussian()).collect();
        let xb: Vec<f64> = (0..100).map(|_| b.gaussian()).collect();
        let xc: Vec<f64> = (0..100).map(|_| c.gaussian()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
    }

    #[test]
    fn moments_are_standard_normal() {
        let mut g = GaussianNoise::new(12345);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| g.gaussian()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "variance {var}");
        let beyond = xs.iter().filter(|x| x.abs() > 1.96).count() as f64 / n as f64;
        assert!((beyond - 0.05).abs() < 0.005, "tail fraction {beyond}");
    }

    #[test]
    fn uniform_stays_inside_the_open_interval() {
        let mut g = GaussianNoise::new(-1);
        for _ in 0..10_000 {
            let u = g.uniform();
            assert!(u > 0.0 && u < 1.0);
        }
    }
}
