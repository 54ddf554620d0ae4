//! The saved form of an RBF network (trained by `estimate::narx::rbf`): Gaussian units
//! with a linear output layer,
//!
//! ```text
//! phi_i(x) = exp(-((0.8326 / spread_i) |x - c_i|)^2)       (0.5 at distance spread_i)
//! yhat(x)  = bias + sum_i w_i phi_i(x)
//! ```

use super::Map;
use serde::{Deserialize, Serialize};

/// `b = SHARPNESS / spread`: a unit's response is `exp(-0.8326^2) = 0.5` at distance `spread`.
pub const SHARPNESS: f64 = 0.8326;

/// An RBF network (saved as JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rbf {
    /// Unit centres, each of the regressor width.
    pub centres: Vec<Vec<f64>>,
    /// Unit spreads (> 0): the distance at which a unit's response is 0.5.
    pub spreads: Vec<f64>,
    /// Output weights, one per unit.
    pub weights: Vec<f64>,
    /// Output bias.
    pub bias: f64,
}

impl Rbf {
    /// Number of units.
    pub fn units(&self) -> usize {
        self.centres.len()
    }
}

impl Map for Rbf {
    fn eval(&self, x: &[f64]) -> f64 {
        let mut out = self.bias;
        for ((c, &s), &w) in self.centres.iter().zip(&self.spreads).zip(&self.weights) {
            out += w * gauss(dist2(c, x), s);
        }
        out
    }

    /// Centres, spreads, weights and the bias.
    fn parameter_count(&self) -> usize {
        let width = self.centres.first().map_or(0, Vec::len);
        1 + self.units() * (width + 2)
    }
}

/// Squared distance.
pub(crate) fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (q - p) * (q - p)).sum()
}

/// A unit's response at squared distance `d2`.
pub(crate) fn gauss(d2: f64, spread: f64) -> f64 {
    let b = SHARPNESS / spread;
    (-(b * b) * d2).exp()
}
