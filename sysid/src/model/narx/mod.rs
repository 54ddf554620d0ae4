//! Nonlinear NARX / NARMAX models: a static nonlinear map (RBF network, GRNN, MLP, ANFIS,
//! polynomial) of a regressor vector made of lagged outputs, inputs and (for NARMAX) residuals,
//!
//! ```text
//! y(t) = f( y(t-1) .. y(t-ny),  u(t-nk) .. u(t-nk-nu+1),  e(t-1) .. e(t-ne) ) + e(t)
//! ```
//!
//! in that column order. Every network implements [`Map`]; [`NarxModel`] is the identified
//! model: its lag structure, its trained [`Network`], the scaling it works in and how its
//! training went - what `airmotor identify --save-models` writes and `airmotor predict` reads.

pub mod anfis;
pub mod grnn;
pub mod mlp;
pub mod poly;
pub mod rbf;

use crate::data::Scaling;
use crate::model::{ModelKind, Parameter};
use anfis::Anfis;
use grnn::Grnn;
use mlp::Mlp;
use poly::{Polynomial, term_name};
use rbf::Rbf;
use serde::{Deserialize, Serialize};

/// The lag structure of a NARX / NARMAX model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Lags {
    /// Output lags y(t-1) .. y(t-ny).
    pub ny: usize,
    /// Input lags u(t-nk) .. u(t-nk-nu+1).
    pub nu: usize,
    /// Input delay (1: u(t-1) is the newest input used).
    pub nk: usize,
    /// Residual lags e(t-1) .. e(t-ne) (NARMAX; 0 for NARX).
    pub ne: usize,
}

impl Lags {
    /// Length of the regressor vector.
    pub fn width(&self) -> usize {
        self.ny + self.nu + self.ne
    }

    /// The longest lag: the samples at the start of a segment that cannot be predicted.
    pub fn max_lag(&self) -> usize {
        let input = if self.nu == 0 {
            0
        } else {
            self.nk + self.nu - 1
        };
        self.ny.max(input).max(self.ne)
    }

    /// Regressor names in column order: `y(t-1)`, `u(t-1)`, `e(t-1)`, ...
    pub fn names(&self) -> Vec<String> {
        let mut out: Vec<String> = (1..=self.ny).map(|i| format!("y(t-{i})")).collect();
        out.extend((0..self.nu).map(|j| format!("u(t-{})", self.nk + j)));
        out.extend((1..=self.ne).map(|i| format!("e(t-{i})")));
        out
    }

    /// Writes the regressor vector at time `t` from the series `y`, `u` and `e` (the caller
    /// guarantees `t >= max_lag` within the segment, and `t - max_lag` not before it).
    pub fn fill(&self, y: &[f64], u: &[f64], e: &[f64], t: usize, out: &mut [f64]) {
        let mut k = 0;
        for i in 1..=self.ny {
            out[k] = y[t - i];
            k += 1;
        }
        for j in 0..self.nu {
            out[k] = u[t - self.nk - j];
            k += 1;
        }
        for i in 1..=self.ne {
            out[k] = e[t - i];
            k += 1;
        }
    }
}

/// A static nonlinear map from a regressor vector to the predicted output.
pub trait Map {
    /// The prediction for one regressor vector (length [`Lags::width`]).
    fn eval(&self, x: &[f64]) -> f64;

    /// Number of adjustable parameters (for reports).
    fn parameter_count(&self) -> usize;
}

/// Why training stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// The error goal was reached.
    Goal,
    /// The epoch (or unit) limit was reached.
    EpochLimit,
    /// The error stopped improving.
    NoImprovement,
    /// The validation error rose (early stopping); the best weights were kept.
    EarlyStopping,
    /// A closed-form or one-pass method (nothing iterative to stop).
    Direct,
}

/// What a training run did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Epochs (or growth steps) run.
    pub epochs: usize,
    /// Training error (MSE on the training rows, scaled units) at the end.
    pub error: f64,
    /// Why it stopped.
    pub stop: Stop,
    /// The training MSE after each epoch.
    pub history: Vec<f64>,
}

impl Training {
    /// A one-pass method: no epochs, `error` = the training MSE.
    pub fn direct(error: f64) -> Training {
        Training {
            epochs: 0,
            error,
            stop: Stop::Direct,
            history: Vec::new(),
        }
    }
}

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
