//! The saved form of a first-order Sugeno ANFIS (trained by `estimate::narx::anfis`):
//! rule `k` has one Gaussian membership function per input and a linear consequent,
//!
//! ```text
//! mu_ki(x_i) = exp(-0.5 ((x_i - c_ki) / sigma_ki)^2)      w_k = prod_i mu_ki(x_i)
//! f_k(x)     = sum_i p_ki x_i + r_k                        yhat = sum_k w_k f_k / sum_k w_k
//! ```
//!
//! Evaluation works in log space (the largest log firing strength is subtracted before `exp`),
//! so a point far from every centre still gives a finite value: the consequent of the rule
//! that fires most, instead of `0 / 0`.

use super::Map;
use serde::{Deserialize, Serialize};

/// One fuzzy rule: a Gaussian membership function per input and a linear consequent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// Membership-function centres `c_i`, one per input.
    pub centres: Vec<f64>,
    /// Membership-function widths `sigma_i` (> 0), one per input.
    pub sigmas: Vec<f64>,
    /// Consequent `[p_1 .. p_d, r]`: `f = sum p_i x_i + r`.
    pub consequent: Vec<f64>,
}

/// How the premises were made (for the record).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Partition {
    /// A grid of `mfs` shared membership functions per input.
    Grid {
        /// Membership functions per input.
        mfs: usize,
    },
    /// Subtractive clustering with this radius (fraction of each variable's range).
    Subtractive {
        /// Cluster radius.
        radius: f64,
    },
    /// Fuzzy c-means with this many clusters.
    Fcm {
        /// Number of clusters (rules).
        clusters: usize,
    },
}

/// A first-order Sugeno ANFIS with product t-norm and normalised firing strengths.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Anfis {
    /// The rules, in data units.
    pub rules: Vec<Rule>,
    /// How the premises were made.
    pub partition: Partition,
}

impl Map for Anfis {
    fn eval(&self, x: &[f64]) -> f64 {
        // Online normalisation: the running sums are kept relative to the largest log firing
        // strength seen so far, so nothing underflows.
        let mut top = f64::NEG_INFINITY;
        let (mut sw, mut swf) = (0.0, 0.0);
        for rule in &self.rules {
            let d = rule.centres.len();
            debug_assert_eq!(x.len(), d, "ANFIS input length");
            let mut lw = 0.0;
            let mut f = rule.consequent[d];
            for (((xi, c), s), p) in x
                .iter()
                .zip(&rule.centres)
                .zip(&rule.sigmas)
                .zip(&rule.consequent)
            {
                let z = (xi - c) / s;
                lw -= 0.5 * z * z;
                f += p * xi;
            }
            accumulate(lw, f, &mut top, &mut sw, &mut swf);
        }
        if sw > 0.0 { swf / sw } else { 0.0 }
    }

    fn parameter_count(&self) -> usize {
        let k = self.rules.len();
        let d = self.rules.first().map_or(0, |r| r.centres.len());
        let premises = match self.partition {
            Partition::Grid { mfs } => 2 * d * mfs,
            _ => 2 * d * k,
        };
        premises + k * (d + 1)
    }
}

/// Adds a rule with log firing strength `lw` and consequent value `f` to the running sums
/// `sw = sum w / exp(top)`, `swf = sum w f / exp(top)`.
#[inline]
pub(crate) fn accumulate(lw: f64, f: f64, top: &mut f64, sw: &mut f64, swf: &mut f64) {
    // An overflowing distance (or NaN) counts as the smallest finite log strength.
    let lw = if lw >= -f64::MAX { lw } else { -f64::MAX };
    if lw > *top {
        let scale = (*top - lw).exp();
        *sw = *sw * scale + 1.0;
        *swf = *swf * scale + f;
        *top = lw;
    } else {
        let w = (lw - *top).exp();
        *sw += w;
        *swf += w * f;
    }
}
