//! The saved form of a GRNN (trained by `estimate::narx::grnn`): one Gaussian unit on
//! every training sample and a normalised linear layer,
//!
//! ```text
//! w_i(x) = radbas(b ||x - samples[i]||) = exp(-(b ||x - samples[i]||)^2),  b = 0.8326 / spread
//! yhat(x) = sum_i w_i(x) targets[i] / sum_i w_i(x)
//! ```
//!
//! Evaluated with the smallest squared distance subtracted in the exponent: the ratio is the
//! same, the nearest sample always weighs 1, and far from every sample the prediction is the
//! nearest sample's target instead of 0/0.

use super::Map;
use serde::{Deserialize, Serialize};

/// `radbas(0.8326) = 0.5`: the scale that makes a unit weigh one half at distance `spread`.
pub const HALF_WIDTH: f64 = 0.8326;

/// A trained GRNN: the training regressors, their targets and the common spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grnn {
    /// One radial-basis unit centre per training row (regressor vectors).
    pub samples: Vec<Vec<f64>>,
    /// The training target of each unit (the normalised layer's weights).
    pub targets: Vec<f64>,
    /// Distance at which a unit's weight is 0.5.
    pub spread: f64,
}

/// `b^2 = (0.8326 / spread)^2`, the factor of the squared distance in the exponent.
pub(crate) fn precision(spread: f64) -> f64 {
    let b = HALF_WIDTH / spread;
    b * b
}

/// The exponent `b^2 (d2 - min)` (0 at the minimum, also when `b^2` is infinite).
#[inline(always)]
pub(crate) fn exponent(c: f64, d2: f64, min: f64) -> f64 {
    if d2 == min { 0.0 } else { c * (d2 - min) }
}

/// Squared Euclidean distance.
pub(crate) fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum()
}

impl Map for Grnn {
    /// One pass over the samples, rescaling the running sums whenever a nearer sample turns up
    /// (so the nearest weighs 1). NaN only for a network without samples (or a NaN input).
    fn eval(&self, x: &[f64]) -> f64 {
        let c = precision(self.spread);
        let (mut min, mut num, mut den) = (f64::INFINITY, 0.0, 0.0);
        for (s, &t) in self.samples.iter().zip(&self.targets) {
            let d2 = squared_distance(s, x);
            if d2 < min {
                let scale = if den > 0.0 {
                    (-exponent(c, min, d2)).exp()
                } else {
                    0.0
                };
                num = num * scale + t;
                den = den * scale + 1.0;
                min = d2;
            } else {
                let w = (-exponent(c, d2, min)).exp();
                num += w * t;
                den += w;
            }
        }
        num / den
    }

    /// Stored numbers: every centre and target, and the spread.
    fn parameter_count(&self) -> usize {
        self.samples.iter().map(|s| s.len() + 1).sum::<usize>() + 1
    }
}
