//! The saved form of a polynomial NARX model (selected by `estimate::narx::poly`):
//!
//! ```text
//! y(t) = sum_k w_k prod_i x_i(t)^p_ki + e(t)
//! ```
//!
//! where `x` is the regressor vector of [`super::Lags`] (`y(t-1)..`, `u(t-nk)..`, `e(t-1)..`, in
//! that column order).

use super::Map;
use serde::{Deserialize, Serialize};

/// One monomial: the exponent of each regressor, in the column order of
/// [`super::Lags::names`]; all zeros is the constant term.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Term {
    /// Exponent of each regressor.
    pub powers: Vec<u32>,
}

impl Term {
    /// The total degree (0 for the constant).
    pub fn degree(&self) -> u32 {
        self.powers.iter().sum()
    }

    /// The value of the monomial at regressor vector `x`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.powers
            .iter()
            .zip(x)
            .filter(|(p, _)| **p > 0)
            .map(|(&p, &v)| v.powi(p as i32))
            .product()
    }
}

/// A polynomial NARX model: `yhat = sum_k weights[k] * terms[k](x)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Polynomial {
    /// The selected terms, in the order FROLS chose them.
    pub terms: Vec<Term>,
    /// The least-squares weight of each term.
    pub weights: Vec<f64>,
    /// The error reduction ratio of each term when it was chosen.
    pub err: Vec<f64>,
}

impl Map for Polynomial {
    fn eval(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .zip(&self.weights)
            .map(|(t, w)| w * t.eval(x))
            .sum()
    }

    fn parameter_count(&self) -> usize {
        self.weights.len()
    }
}

/// A term written with the regressor names, factors separated by spaces and powers above 1
/// as `^p` (e.g. `y(t-1)^2 u(t-2)`); the constant is `1`.
pub fn term_name(term: &Term, names: &[String]) -> String {
    let factors: Vec<String> = term
        .powers
        .iter()
        .enumerate()
        .filter(|(_, p)| **p > 0)
        .map(|(i, &p)| {
            let name = names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("x{}", i + 1));
            if p == 1 { name } else { format!("{name}^{p}") }
        })
        .collect();
    if factors.is_empty() {
        "1".into()
    } else {
        factors.join(" ")
    }
}
