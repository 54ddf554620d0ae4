//! The identified NARX / NARMAX model: its lag structure, its trained network, the scaling it
//! works in and how its training went; what `airmotor identify --save-models` writes and
//! `airmotor predict` reads.

use super::anfis::Anfis;
use super::grnn::Grnn;
use super::mlp::Mlp;
use super::poly::{Polynomial, term_name};
use super::rbf::Rbf;
use super::{Lags, Map, Training};
use crate::identify::model::{ModelKind, Parameter, Scaling};
use serde::{Deserialize, Serialize};

/// The regressor convention, stated in every NARX model's output.
pub const NARX_CONVENTION: &str = "y(t) = f(y(t-1..t-ny), u(t-nk..t-nk-nu+1), e(t-1..t-ne)) + e(t), regressors in that order, in scaled units";

/// How far beyond the training output range free run may go, as a fraction of the range.
pub const FEEDBACK_MARGIN: f64 = 0.5;

/// A trained network (JSON: `{"rbf": {...}}`, `{"grnn": {...}}`, ...).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Network {
    /// Gaussian RBF network (also the recurrent RBF's network).
    Rbf(Rbf),
    /// General regression neural network.
    Grnn(Grnn),
    /// Multilayer perceptron.
    Mlp(Mlp),
    /// First-order Sugeno ANFIS.
    Anfis(Anfis),
    /// Polynomial selected by forward-regression OLS.
    Poly(Polynomial),
}

impl Network {
    /// The map behind the network.
    pub fn map(&self) -> &dyn Map {
        match self {
            Network::Rbf(m) => m,
            Network::Grnn(m) => m,
            Network::Mlp(m) => m,
            Network::Anfis(m) => m,
            Network::Poly(m) => m,
        }
    }

    /// Parameters worth listing one by one: polynomial terms and RBF output weights (the
    /// other networks' weights have no meaning of their own and are counted only).
    pub fn parameters(&self, lags: &Lags) -> Vec<Parameter> {
        let unnamed = |name: String, value: f64| Parameter {
            name,
            value,
            std: f64::NAN,
            significant: false,
        };
        match self {
            Network::Poly(p) => {
                let names = lags.names();
                p.terms
                    .iter()
                    .zip(&p.weights)
                    .map(|(t, &w)| unnamed(term_name(t, &names), w))
                    .collect()
            }
            Network::Rbf(r) => r
                .weights
                .iter()
                .enumerate()
                .map(|(i, &w)| unnamed(format!("w{}", i + 1), w))
                .chain(std::iter::once(unnamed("bias".into(), r.bias)))
                .collect(),
            _ => Vec::new(),
        }
    }
}

/// An identified nonlinear model, ready to predict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NarxModel {
    /// Which model family trained it.
    pub kind: ModelKind,
    /// Lag structure.
    pub lags: Lags,
    /// The trained network.
    pub network: Network,
    /// Scaling of the input the model works on.
    pub input_scaling: Scaling,
    /// Scaling of the output the model works on.
    pub output_scaling: Scaling,
    /// How training went.
    pub training: Training,
    /// The range of the training outputs (scaled units): free run clips what it feeds back to
    /// this range widened by [`FEEDBACK_MARGIN`] of its span on each side, so that a network
    /// that extrapolates without bound (ANFIS, polynomial) cannot run away to infinity.
    pub output_range: [f64; 2],
    /// The regressor convention, in words.
    pub convention: String,
}

impl NarxModel {
    /// The interval free run keeps its fed-back outputs in (scaled units).
    pub fn feedback_limits(&self) -> (f64, f64) {
        let [lo, hi] = self.output_range;
        let m = FEEDBACK_MARGIN * (hi - lo).abs();
        (lo - m, hi + m)
    }

    /// Number of adjustable parameters.
    pub fn parameter_count(&self) -> usize {
        self.network.map().parameter_count()
    }
}
