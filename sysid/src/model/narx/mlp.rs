//! The saved form of an MLP (trained by `estimate::narx::mlp`): one or two tansig /
//! logsig hidden layers and one linear output neuron,
//!
//! ```text
//! a1 = f(W1 x + b1),  [a2 = f(W2 a1 + b2)],  yhat = w_o a_last + b_o
//! tansig(n) = 2 / (1 + exp(-2n)) - 1  (= tanh, computed as tanh),  logsig(n) = 1 / (1 + exp(-n))
//! ```

use super::Map;
use serde::{Deserialize, Serialize};

/// Hidden layers wider than this are still evaluated without allocating, but more slowly.
pub(crate) const STACK: usize = 256;

/// Hidden-layer transfer function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// `tansig(n) = 2 / (1 + exp(-2n)) - 1 = tanh(n)`.
    Tansig,
    /// `logsig(n) = 1 / (1 + exp(-n))`.
    Logsig,
}

impl Activation {
    /// The transfer function at `n`.
    pub fn apply(self, n: f64) -> f64 {
        match self {
            Activation::Tansig => n.tanh(),
            Activation::Logsig => 1.0 / (1.0 + (-n).exp()),
        }
    }

    /// The derivative, written with the output `a = f(n)`.
    pub(crate) fn slope(self, a: f64) -> f64 {
        match self {
            Activation::Tansig => 1.0 - a * a,
            Activation::Logsig => a * (1.0 - a),
        }
    }

    /// The range of outputs.
    pub(crate) fn range(self) -> (f64, f64) {
        match self {
            Activation::Tansig => (-1.0, 1.0),
            Activation::Logsig => (0.0, 1.0),
        }
    }

    /// Width of the active region relative to tansig's.
    pub(crate) fn gain(self) -> f64 {
        match self {
            Activation::Tansig => 1.0,
            Activation::Logsig => 2.0,
        }
    }
}

/// One layer: `weights[j][i]` joins input `i` to neuron `j`, which has bias `biases[j]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    /// Weights, one row per neuron.
    pub weights: Vec<Vec<f64>>,
    /// Biases, one per neuron.
    pub biases: Vec<f64>,
}

/// A trained MLP: hidden layers with `activation`, then one linear output neuron.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    /// Transfer function of every hidden layer.
    pub activation: Activation,
    /// Hidden layers, input side first.
    pub hidden: Vec<Layer>,
    /// The linear output layer (one neuron).
    pub output: Layer,
}

/// `sum_i w_i x_i + b`, summed in index order (the same order everywhere, so a network and
/// its flat training form give identical numbers).
pub(crate) fn affine(w: &[f64], x: &[f64], b: f64) -> f64 {
    let mut s = 0.0;
    for (wi, xi) in w.iter().zip(x) {
        s += wi * xi;
    }
    s + b
}

impl Mlp {
    /// Output of neuron `j` of hidden layer `l`, recomputing the layers below (the fallback for
    /// layers too wide for the stack buffers).
    fn neuron(&self, l: usize, j: usize, x: &[f64]) -> f64 {
        let layer = &self.hidden[l];
        let mut s = 0.0;
        for (i, w) in layer.weights[j].iter().enumerate() {
            let input = if l == 0 {
                x[i]
            } else {
                self.neuron(l - 1, i, x)
            };
            s += w * input;
        }
        self.activation.apply(s + layer.biases[j])
    }
}

impl Map for Mlp {
    fn eval(&self, x: &[f64]) -> f64 {
        let out_w = &self.output.weights[0];
        let out_b = self.output.biases[0];
        if self.hidden.iter().any(|l| l.biases.len() > STACK) {
            let top = self.hidden.len() - 1;
            let mut s = 0.0;
            for (j, w) in out_w.iter().enumerate() {
                s += w * self.neuron(top, j, x);
            }
            return s + out_b;
        }
        let (mut one, mut two) = ([0.0; STACK], [0.0; STACK]);
        let (mut cur, mut next) = (&mut one, &mut two);
        let mut width = 0;
        for (l, layer) in self.hidden.iter().enumerate() {
            let input: &[f64] = if l == 0 { x } else { &cur[..width] };
            for (j, (w, &b)) in layer.weights.iter().zip(&layer.biases).enumerate() {
                next[j] = self.activation.apply(affine(w, input, b));
            }
            width = layer.biases.len();
            std::mem::swap(&mut cur, &mut next);
        }
        let input: &[f64] = if self.hidden.is_empty() {
            x
        } else {
            &cur[..width]
        };
        affine(out_w, input, out_b)
    }

    fn parameter_count(&self) -> usize {
        self.hidden
            .iter()
            .chain(std::iter::once(&self.output))
            .map(|l| l.biases.len() + l.weights.iter().map(Vec::len).sum::<usize>())
            .sum()
    }
}
