//! A small seeded Gaussian noise source (the project's SplitMix64 plus Box-Muller, from
//! `airmotor-rng`) for the measurement noise of the ADC: deterministic, serialisable and
//! independent of any global state.

use airmotor_rng::SplitMix64;
use serde::{Deserialize, Serialize};

/// A reproducible stream of standard-normal numbers (serialised as the generator's state and
/// its spare normal).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct GaussianNoise(SplitMix64);

impl GaussianNoise {
    /// A generator whose stream is fixed by `seed`.
    pub fn new(seed: i32) -> GaussianNoise {
        // Spread the 32-bit seed over the 64-bit state so that nearby seeds differ everywhere.
        let state = (i64::from(seed) as u64) ^ 0x5DEE_CE66_D1CE_4E5B;
        GaussianNoise(SplitMix64::from_state(state))
    }

    /// Next uniform value in (0, 1] (never 0).
    pub fn uniform(&mut self) -> f64 {
        self.0.uniform()
    }

    /// Next standard-normal value (mean 0, standard deviation 1).
    pub fn gaussian(&mut self) -> f64 {
        self.0.normal()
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
