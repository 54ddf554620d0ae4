//! MLP, spec `mlp:`: a feed-forward network with one or two tansig / logsig hidden layers and
//! one linear output neuron, trained by Levenberg-Marquardt or Adam on the MSE.
//!
//! ```text
//! a1 = f(W1 x + b1),  [a2 = f(W2 a1 + b2)],  yhat = w_o a_last + b_o
//! tansig(n) = 2 / (1 + exp(-2n)) - 1  (= tanh, computed as tanh),  logsig(n) = 1 / (1 + exp(-n))
//! ```
//!
//! Keys (besides the common lag and seed keys): `hidden=10` or `hidden=10+5` (one or two hidden
//! layers; `+` or `;` separates the sizes because `,` separates the spec's keys),
//! `activation=tansig|logsig` (tansig), `train=auto|lm|adam` (auto), `epochs=N` (200 for LM,
//! 500 for Adam), `goal=MSE` (0), `val=F` (0.2), `patience=N` (10), `lr=` (1e-3), `batch=`
//! (64), `mu=` (1e-3).
//!
//! - Initialisation (from [`Context::rng`]): Nguyen-Widrow for every hidden layer (random
//!   weight directions of norm `beta = 0.7 S^(1/R)`, biases uniform in [-beta, beta], all
//!   doubled for logsig whose active region is twice as wide, then mapped from the layer's
//!   input range - the training columns' min..max for the first layer, the activation's range
//!   for the second - onto [-1, 1]); Glorot uniform weights for the output neuron, its bias the
//!   mean target.
//! - Levenberg-Marquardt: one epoch = the analytic Jacobian `d yhat / d w` (rows x weights,
//!   back-propagation per row), its Householder QR once, then trial steps from the small QR of
//!   `[R; sqrt(mu) I]` (no normal equations); a step is taken only if it lowers the training
//!   SSE, mu is divided by 10 after a success and multiplied by 10 after a failure; past
//!   [`MU_MAX`] no step lowers the error and training stops with `NoImprovement`.
//! - Adam: one epoch = one pass over the training rows in minibatches shuffled by
//!   [`Context::rng`], standard bias-corrected moments (0.9, 0.999, eps 1e-8) on the batch MSE.
//! - `train=auto` takes LM when training rows x weights <= [`LM_AUTO_LIMIT`] (the Jacobian
//!   then holds at most 8 MB: hidden=10 on 4 regressors has 61 weights, LM up to 16,393
//!   rows), Adam otherwise.
//! - Validation (`val=F > 0`): the last F of the rows (a contiguous tail, in time order) is held
//!   out; the validation MSE is checked after every epoch, and after `patience` epochs without
//!   a new minimum training stops with `EarlyStopping`. With validation on, the weights returned
//!   are those of the least validation MSE seen (the initial weights included) unless training
//!   stopped on the goal, when the goal-meeting weights are returned.
//! - Other stops: `Goal` (training MSE <= goal), `NoImprovement` (the training MSE has not
//!   fallen by a relative 1e-9 below its best for `patience` epochs, or no LM step lowers it),
//!   `EpochLimit`. `Training::history` is the training MSE after every epoch and
//!   `Training::error` the training MSE of the weights returned.

use super::{Context, Design, Keys};
use crate::estimate::IdentifyError;
use crate::estimate::pem::householder;
use crate::model::narx::mlp::{Activation, Layer, Mlp, affine};
use crate::model::narx::{Stop, Training};
use airmotor_rng::SplitMix64 as Rng;

/// `train=auto` uses Levenberg-Marquardt up to this many Jacobian entries (rows x weights).
pub const LM_AUTO_LIMIT: usize = 1_000_000;

/// Levenberg-Marquardt gives up (no step lowers the error) when mu exceeds this.
pub const MU_MAX: f64 = 1e10;

/// Relative decrease of the training MSE that counts as an improvement.
pub const IMPROVEMENT: f64 = 1e-9;

/// The training algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Train {
    /// LM for moderate problems (rows x weights <= [`LM_AUTO_LIMIT`]), Adam beyond.
    Auto,
    /// Levenberg-Marquardt.
    Lm,
    /// Adam on shuffled minibatches.
    Adam,
}

/// Options of `mlp:`.
#[derive(Debug, Clone, PartialEq)]
pub struct MlpOptions {
    /// Hidden-layer sizes (one or two layers), `hidden=10` or `hidden=10+5` (default 10).
    pub hidden: Vec<usize>,
    /// `activation=tansig|logsig` (default tansig).
    pub activation: Activation,
    /// `train=auto|lm|adam` (default auto).
    pub train: Train,
    /// `epochs=N`; `None`: 200 for LM, 500 for Adam.
    pub epochs: Option<usize>,
    /// `goal=MSE`: stop once the training MSE is at most this (default 0).
    pub goal: f64,
    /// `val=F`: the last fraction F of the rows is held out for early stopping (default 0.2; 0
    /// disables).
    pub val: f64,
    /// `patience=N`: epochs without improvement before stopping (default 10).
    pub patience: usize,
    /// `lr=`: Adam step size (default 1e-3).
    pub lr: f64,
    /// `batch=`: Adam minibatch rows (default 64).
    pub batch: usize,
    /// `mu=`: initial LM damping (default 1e-3).
    pub mu: f64,
}

impl Default for MlpOptions {
    fn default() -> MlpOptions {
        MlpOptions {
            hidden: vec![10],
            activation: Activation::Tansig,
            train: Train::Auto,
            epochs: None,
            goal: 0.0,
            val: 0.2,
            patience: 10,
            lr: 1e-3,
            batch: 64,
            mu: 1e-3,
        }
    }
}

/// Default LM epochs.
pub const LM_EPOCHS: usize = 200;

/// Default Adam epochs.
pub const ADAM_EPOCHS: usize = 500;

impl MlpOptions {
    /// The keys `mlp:` reads besides the common lag and seed keys.
    pub const KEYS: &[&str] = &[
        "hidden",
        "activation",
        "train",
        "epochs",
        "goal",
        "val",
        "patience",
        "lr",
        "batch",
        "mu",
    ];

    /// Reads the options (see the module comment for keys and defaults).
    pub fn parse(keys: &Keys) -> Result<MlpOptions, IdentifyError> {
        let d = MlpOptions::default();
        let hidden = keys.list("hidden", &d.hidden)?;
        if hidden.is_empty() || hidden.len() > 2 {
            return Err(IdentifyError(format!(
                "model `{}`: hidden= takes one or two layer sizes (e.g. hidden=10 or hidden=10+5), got {}",
                keys.spec,
                hidden.len()
            )));
        }
        if let Some(&h) = hidden.iter().find(|&&h| h > 10_000) {
            return Err(IdentifyError(format!(
                "model `{}`: a hidden layer of {h} neurons is too large (at most 10000)",
                keys.spec
            )));
        }
        let activation = match keys.choice("activation", &["tansig", "logsig"])? {
            "logsig" => Activation::Logsig,
            _ => Activation::Tansig,
        };
        let train = match keys.choice("train", &["auto", "lm", "adam"])? {
            "lm" => Train::Lm,
            "adam" => Train::Adam,
            _ => Train::Auto,
        };
        let epochs = match keys.get("epochs") {
            None => None,
            Some(_) => Some(keys.checked("epochs", 1usize, |v| v >= 1, "at least 1")?),
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        Ok(MlpOptions {
            hidden,
            activation,
            train,
            epochs,
            goal: keys.checked("goal", d.goal, |v: f64| v.is_finite() && v >= 0.0, ">= 0")?,
            val: keys.checked("val", d.val, |v: f64| (0.0..1.0).contains(&v), "in [0, 1)")?,
            patience: keys.checked("patience", d.patience, |v| v >= 1, "at least 1")?,
            lr: keys.checked("lr", d.lr, positive, "> 0")?,
            batch: keys.checked("batch", d.batch, |v| v >= 1, "at least 1")?,
            mu: keys.checked("mu", d.mu, positive, "> 0")?,
        })
    }
}

/// The network as one flat parameter vector, layer by layer, neuron by neuron: the neuron's
/// input weights, then its bias. `sizes` = inputs, hidden sizes..., 1.
#[derive(Debug, Clone, PartialEq)]
struct Net {
    sizes: Vec<usize>,
    activation: Activation,
    w: Vec<f64>,
}

/// Per-row work space: the activations and back-propagated sensitivities of the hidden layers.
struct Scratch {
    a: Vec<Vec<f64>>,
    delta: Vec<Vec<f64>>,
}

impl Net {
    /// Number of parameters of a network of these sizes.
    fn count(sizes: &[usize]) -> usize {
        sizes.windows(2).map(|s| (s[0] + 1) * s[1]).sum()
    }

    /// Number of hidden layers.
    fn depth(&self) -> usize {
        self.sizes.len() - 2
    }

    /// Work space for this network.
    fn scratch(&self) -> Scratch {
        let a: Vec<Vec<f64>> = self.sizes[1..self.sizes.len() - 1]
            .iter()
            .map(|&h| vec![0.0; h])
            .collect();
        Scratch {
            delta: a.clone(),
            a,
        }
    }

    /// The prediction for `x`, leaving the hidden activations in `s.a`.
    fn forward(&self, x: &[f64], s: &mut Scratch) -> f64 {
        let mut off = 0;
        for l in 0..self.depth() {
            let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
            let (below, rest) = s.a.split_at_mut(l);
            let input: &[f64] = if l == 0 { x } else { &below[l - 1] };
            for (j, a) in rest[0].iter_mut().enumerate() {
                let row = &self.w[off + j * (n_in + 1)..off + (j + 1) * (n_in + 1)];
                *a = self
                    .activation
                    .apply(affine(&row[..n_in], input, row[n_in]));
            }
            off += n_out * (n_in + 1);
        }
        let n_in = self.sizes[self.depth()];
        let input: &[f64] = if self.depth() == 0 {
            x
        } else {
            &s.a[self.depth() - 1]
        };
        affine(&self.w[off..off + n_in], input, self.w[off + n_in])
    }

    /// The prediction for `x` and its gradient `d yhat / d w` in `g` (back-propagation).
    fn gradient(&self, x: &[f64], s: &mut Scratch, g: &mut [f64]) -> f64 {
        let yhat = self.forward(x, s);
        let depth = self.depth();
        let mut offs = Vec::with_capacity(depth + 1);
        let mut off = 0;
        for l in 0..=depth {
            offs.push(off);
            off += (self.sizes[l] + 1) * self.sizes[l + 1];
        }
        // Output neuron: d yhat / d w_i = input_i, / d b = 1.
        let (n_in, o) = (self.sizes[depth], offs[depth]);
        {
            let input: &[f64] = if depth == 0 { x } else { &s.a[depth - 1] };
            g[o..o + n_in].copy_from_slice(input);
            g[o + n_in] = 1.0;
        }
        if depth == 0 {
            return yhat;
        }
        for (j, d) in s.delta[depth - 1].iter_mut().enumerate() {
            *d = self.w[o + j] * self.activation.slope(s.a[depth - 1][j]);
        }
        for l in (0..depth).rev() {
            let (n_in, n_out, o) = (self.sizes[l], self.sizes[l + 1], offs[l]);
            let input: &[f64] = if l == 0 { x } else { &s.a[l - 1] };
            let delta = &s.delta[l];
            for (j, &dj) in delta.iter().enumerate().take(n_out) {
                let row = &mut g[o + j * (n_in + 1)..o + (j + 1) * (n_in + 1)];
                for (gi, xi) in row.iter_mut().zip(input) {
                    *gi = dj * xi;
                }
                row[n_in] = dj;
            }
            if l > 0 {
                let (below, rest) = s.delta.split_at_mut(l);
                let delta = &rest[0];
                for (i, d) in below[l - 1].iter_mut().enumerate() {
                    let mut acc = 0.0;
                    for (j, dj) in delta.iter().enumerate() {
                        acc += self.w[o + j * (n_in + 1) + i] * dj;
                    }
                    *d = acc * self.activation.slope(s.a[l - 1][i]);
                }
            }
        }
        yhat
    }

    /// The network in its saved form.
    fn to_mlp(&self) -> Mlp {
        let mut off = 0;
        let mut layers = Vec::new();
        for s in self.sizes.windows(2) {
            let (n_in, n_out) = (s[0], s[1]);
            let mut layer = Layer {
                weights: Vec::with_capacity(n_out),
                biases: Vec::with_capacity(n_out),
            };
            for j in 0..n_out {
                let row = &self.w[off + j * (n_in + 1)..off + (j + 1) * (n_in + 1)];
                layer.weights.push(row[..n_in].to_vec());
                layer.biases.push(row[n_in]);
            }
            off += n_out * (n_in + 1);
            layers.push(layer);
        }
        let output = layers.pop().expect("an output layer");
        Mlp {
            activation: self.activation,
            hidden: layers,
            output,
        }
    }

    /// A seeded initial network for training rows `rows` (see the module comment).
    fn init(sizes: Vec<usize>, activation: Activation, rows: &Rows, rng: &mut Rng) -> Net {
        let mut w = Vec::with_capacity(Net::count(&sizes));
        let depth = sizes.len() - 2;
        for l in 0..depth {
            let (n_in, n_out) = (sizes[l], sizes[l + 1]);
            let ranges: Vec<(f64, f64)> = if l == 0 {
                rows.column_ranges()
            } else {
                vec![activation.range(); n_in]
            };
            let beta = 0.7 * (n_out as f64).powf(1.0 / n_in as f64);
            let gain = activation.gain();
            for _ in 0..n_out {
                let mut v: Vec<f64> = (0..n_in).map(|_| rng.range(-1.0, 1.0)).collect();
                let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm > 0.0 {
                    v.iter_mut().for_each(|x| *x *= beta / norm);
                } else {
                    v[0] = beta;
                }
                let mut bias = gain * rng.range(-beta, beta);
                // Map each input from [lo, hi] onto [-1, 1]: x' = (2 x - (hi + lo)) / (hi - lo).
                for (vi, &(lo, hi)) in v.iter_mut().zip(&ranges) {
                    let span = hi - lo;
                    let (scale, centre) = if span > 0.0 {
                        (2.0 / span, 0.5 * (hi + lo))
                    } else {
                        (1.0, lo)
                    };
                    let wi = gain * *vi * scale;
                    bias -= wi * centre;
                    *vi = wi;
                }
                w.extend_from_slice(&v);
                w.push(bias);
            }
        }
        let n_in = sizes[depth];
        let limit = (6.0 / (n_in as f64 + 1.0)).sqrt();
        for _ in 0..n_in {
            w.push(rng.range(-limit, limit));
        }
        w.push(rows.y.iter().sum::<f64>() / rows.y.len() as f64);
        Net {
            sizes,
            activation,
            w,
        }
    }
}

/// Rows of a design, row-major for cache-friendly passes.
struct Rows {
    d: usize,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Rows {
    /// The rows `range` of `design`.
    fn new(design: &Design, range: std::ops::Range<usize>) -> Rows {
        let d = design.x.ncols();
        let mut x = Vec::with_capacity(range.len() * d);
        for r in range.clone() {
            x.extend(design.x.row(r).iter());
        }
        Rows {
            d,
            x,
            y: design.y.as_slice()[range].to_vec(),
        }
    }

    /// Number of rows.
    fn len(&self) -> usize {
        self.y.len()
    }

    /// Row `r`.
    fn row(&self, r: usize) -> &[f64] {
        &self.x[r * self.d..(r + 1) * self.d]
    }

    /// min..max of every column.
    fn column_ranges(&self) -> Vec<(f64, f64)> {
        let mut out = vec![(f64::INFINITY, f64::NEG_INFINITY); self.d];
        for r in 0..self.len() {
            for (m, &v) in out.iter_mut().zip(self.row(r)) {
                *m = (m.0.min(v), m.1.max(v));
            }
        }
        out
    }

    /// The MSE of `net` on these rows.
    fn mse(&self, net: &Net, s: &mut Scratch) -> f64 {
        let mut sse = 0.0;
        for r in 0..self.len() {
            let e = self.y[r] - net.forward(self.row(r), s);
            sse += e * e;
        }
        sse / self.len() as f64
    }
}

/// Levenberg-Marquardt state.
struct Lm {
    mu: f64,
    jac: Vec<f64>,
    res: Vec<f64>,
    grad: Vec<f64>,
}

impl Lm {
    /// One epoch: Jacobian, QR, damped steps until one lowers the SSE; `false` when none does.
    fn step(&mut self, net: &mut Net, rows: &Rows, s: &mut Scratch) -> bool {
        let (n, p) = (rows.len(), net.w.len());
        self.jac.resize(n * p, 0.0);
        self.res.resize(n, 0.0);
        self.grad.resize(p, 0.0);
        let mut sse = 0.0;
        for r in 0..n {
            let yhat = net.gradient(rows.row(r), s, &mut self.grad);
            for (k, g) in self.grad.iter().enumerate() {
                self.jac[k * n + r] = *g;
            }
            let e = rows.y[r] - yhat;
            self.res[r] = e;
            sse += e * e;
        }
        // J = Q R; the Gauss-Newton problem min |J d - e| becomes min |R d - Q'e|.
        householder(&mut self.jac, n, p, &mut self.res);
        let m = n.min(p);
        let mut r_mat = vec![0.0; p * p];
        for j in 0..p {
            for i in 0..=j.min(m.saturating_sub(1)) {
                r_mat[j * p + i] = self.jac[j * n + i];
            }
        }
        let mut qe = vec![0.0; p];
        qe[..m].copy_from_slice(&self.res[..m]);
        let mut stacked = vec![0.0; 2 * p * p];
        let mut trial = net.clone();
        while self.mu <= MU_MAX {
            // min |R d - Q'e|^2 + mu |d|^2 by the QR of [R; sqrt(mu) I].
            let rows2 = 2 * p;
            stacked.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..p {
                stacked[j * rows2..j * rows2 + p].copy_from_slice(&r_mat[j * p..(j + 1) * p]);
                stacked[j * rows2 + p + j] = self.mu.sqrt();
            }
            let mut rhs: Vec<f64> = qe
                .iter()
                .copied()
                .chain(std::iter::repeat_n(0.0, p))
                .collect();
            householder(&mut stacked, rows2, p, &mut rhs);
            if let Some(d) = back_substitute(&stacked, rows2, p, &rhs) {
                for ((t, w), dk) in trial.w.iter_mut().zip(&net.w).zip(&d) {
                    *t = w + dk;
                }
                let trial_sse = rows.mse(&trial, s) * n as f64;
                if trial_sse.is_finite() && trial_sse < sse {
                    std::mem::swap(net, &mut trial);
                    self.mu = (self.mu * 0.1).max(1e-20);
                    return true;
                }
            }
            self.mu *= 10.0;
        }
        false
    }
}

/// Solves `R x = b` for the upper-triangular p x p top of the column-major `m` x `p` matrix `a`;
/// `None` on a zero or non-finite pivot or a non-finite solution.
fn back_substitute(a: &[f64], m: usize, p: usize, b: &[f64]) -> Option<Vec<f64>> {
    let mut x = b[..p].to_vec();
    for i in (0..p).rev() {
        let d = a[i * m + i];
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        let mut acc = x[i];
        for j in i + 1..p {
            acc -= a[j * m + i] * x[j];
        }
        x[i] = acc / d;
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Adam state.
struct Adam {
    lr: f64,
    batch: usize,
    t: i32,
    m: Vec<f64>,
    v: Vec<f64>,
    order: Vec<usize>,
    grad: Vec<f64>,
    g: Vec<f64>,
}

impl Adam {
    /// One epoch: a pass over the rows in shuffled minibatches.
    fn step(&mut self, net: &mut Net, rows: &Rows, s: &mut Scratch, rng: &mut Rng) -> bool {
        let (b1, b2, eps): (f64, f64, f64) = (0.9, 0.999, 1e-8);
        let p = net.w.len();
        self.order.clear();
        self.order.extend(0..rows.len());
        rng.shuffle(&mut self.order);
        self.m.resize(p, 0.0);
        self.v.resize(p, 0.0);
        self.grad.resize(p, 0.0);
        self.g.resize(p, 0.0);
        for chunk in self.order.chunks(self.batch) {
            self.grad.iter_mut().for_each(|v| *v = 0.0);
            let scale = -2.0 / chunk.len() as f64;
            for &r in chunk {
                let yhat = net.gradient(rows.row(r), s, &mut self.g);
                let e = rows.y[r] - yhat;
                for (acc, gk) in self.grad.iter_mut().zip(&self.g) {
                    *acc += scale * e * gk;
                }
            }
            self.t += 1;
            let (c1, c2) = (1.0 - b1.powi(self.t), 1.0 - b2.powi(self.t));
            for k in 0..p {
                let g = self.grad[k];
                self.m[k] = b1 * self.m[k] + (1.0 - b1) * g;
                self.v[k] = b2 * self.v[k] + (1.0 - b2) * g * g;
                net.w[k] -= self.lr * (self.m[k] / c1) / ((self.v[k] / c2).sqrt() + eps);
            }
        }
        true
    }
}

/// A training run with its validation record (for tests).
struct Run {
    net: Net,
    training: Training,
    /// Validation MSE of the initial weights, then after every epoch (empty without validation).
    #[cfg_attr(not(test), allow(dead_code))]
    val_history: Vec<f64>,
}

/// Checks the design and options, splits off the validation tail.
fn split(design: &Design, opts: &MlpOptions) -> Result<(Rows, Option<Rows>), IdentifyError> {
    let n = design.len();
    if design.x.ncols() == 0 {
        return Err(IdentifyError("mlp: the model has no regressors".into()));
    }
    if design
        .x
        .iter()
        .chain(design.y.iter())
        .any(|v| !v.is_finite())
    {
        return Err(IdentifyError(
            "mlp: the training regressors or targets are not finite".into(),
        ));
    }
    let n_val = if opts.val > 0.0 {
        ((opts.val * n as f64).round() as usize).max(1)
    } else {
        0
    };
    if n < 2 || n_val + 2 > n {
        return Err(IdentifyError(format!(
            "mlp: {n} rows are too few to hold out {n_val} for validation and train on at least 2"
        )));
    }
    let train = Rows::new(design, 0..n - n_val);
    let val = (n_val > 0).then(|| Rows::new(design, n - n_val..n));
    Ok((train, val))
}

/// Trains, returning the flat network and the validation record.
fn run(design: &Design, opts: &MlpOptions, ctx: &mut Context) -> Result<Run, IdentifyError> {
    let (train, val) = split(design, opts)?;
    let mut sizes = vec![design.x.ncols()];
    sizes.extend(&opts.hidden);
    sizes.push(1);
    let p = Net::count(&sizes);
    let lm = match opts.train {
        Train::Lm => true,
        Train::Adam => false,
        Train::Auto => train.len().saturating_mul(p) <= LM_AUTO_LIMIT,
    };
    let epochs = opts
        .epochs
        .unwrap_or(if lm { LM_EPOCHS } else { ADAM_EPOCHS });
    let mut net = Net::init(sizes, opts.activation, &train, &mut ctx.rng);
    let mut s = net.scratch();
    let mut lm_state = Lm {
        mu: opts.mu,
        jac: Vec::new(),
        res: Vec::new(),
        grad: Vec::new(),
    };
    let mut adam = Adam {
        lr: opts.lr,
        batch: opts.batch,
        t: 0,
        m: Vec::new(),
        v: Vec::new(),
        order: Vec::new(),
        grad: Vec::new(),
        g: Vec::new(),
    };
    let mut error = train.mse(&net, &mut s);
    let mut best_train = error;
    let mut val_history = Vec::new();
    let mut best_val = (f64::INFINITY, net.w.clone());
    if let Some(v) = &val {
        let e = v.mse(&net, &mut s);
        val_history.push(e);
        best_val.0 = e;
    }
    let (mut history, mut stale, mut fails) = (Vec::new(), 0usize, 0usize);
    let mut stop = Stop::EpochLimit;
    ctx.progress
        .start(if lm { "mlp (lm)" } else { "mlp (adam)" }, epochs);
    if error <= opts.goal {
        stop = Stop::Goal;
    }
    while stop != Stop::Goal && history.len() < epochs {
        let moved = if lm {
            lm_state.step(&mut net, &train, &mut s)
        } else {
            adam.step(&mut net, &train, &mut s, &mut ctx.rng)
        };
        if !moved {
            stop = Stop::NoImprovement;
            break;
        }
        error = train.mse(&net, &mut s);
        history.push(error);
        ctx.progress.epoch(history.len(), error);
        if !error.is_finite() {
            ctx.progress.finish();
            return Err(IdentifyError(format!(
                "mlp: training diverged at epoch {} (lower lr=)",
                history.len()
            )));
        }
        if error <= opts.goal {
            stop = Stop::Goal;
            break;
        }
        if let Some(v) = &val {
            let e = v.mse(&net, &mut s);
            val_history.push(e);
            if e < best_val.0 {
                best_val = (e, net.w.clone());
                fails = 0;
            } else {
                fails += 1;
                if fails >= opts.patience {
                    stop = Stop::EarlyStopping;
                    break;
                }
            }
        }
        if error < best_train * (1.0 - IMPROVEMENT) {
            best_train = error;
            stale = 0;
        } else {
            stale += 1;
            if stale >= opts.patience {
                stop = Stop::NoImprovement;
                break;
            }
        }
    }
    ctx.progress.finish();
    if val.is_some() && stop != Stop::Goal {
        net.w = best_val.1;
        error = train.mse(&net, &mut s);
    }
    Ok(Run {
        net,
        training: Training {
            epochs: history.len(),
            error,
            stop,
            history,
        },
        val_history,
    })
}

/// Trains an MLP on `design` (see the module comment for the algorithms and stops).
pub fn fit(
    design: &Design,
    opts: &MlpOptions,
    ctx: &mut Context,
) -> Result<(Mlp, Training), IdentifyError> {
    let run = run(design, opts, ctx)?;
    Ok((run.net.to_mlp(), run.training))
}

#[cfg(test)]
mod tests {
    use super::super::mse;
    use super::*;
    use crate::model::narx::Map;
    use crate::model::narx::mlp::STACK;
    use crate::util::progress::Quiet;

    /// `n` rows of the NARX system `y(t) = 0.5 y(t-1) + tanh(2 u(t-1)) - 0.3 y(t-1) u(t-2)
    /// + noise`, random multilevel input in [-1, 1], regressors [y(t-1), u(t-1), u(t-2)].
    fn narx(n: usize, noise: f64, seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        let (mut y1, mut u1, mut u2) = (0.0, 0.0, 0.0);
        Design::generate(n, 3, |x| {
            x.copy_from_slice(&[y1, u1, u2]);
            let y = 0.5 * y1 + (2.0 * u1).tanh() - 0.3 * y1 * u2 + noise * rng.normal();
            (y1, u2, u1) = (y, u1, rng.range(-1.0, 1.0));
            y
        })
    }

    /// MSE of linear least squares with an intercept (by SVD).
    fn linear_mse(d: &Design) -> f64 {
        let a = d.x.clone().insert_column(d.x.ncols(), 1.0);
        let theta = a.clone().svd(true, true).solve(&d.y, 1e-12).expect("ls");
        (a * theta - &d.y).norm_squared() / d.len() as f64
    }

    fn opts(hidden: &[usize], train: Train, epochs: usize, val: f64) -> MlpOptions {
        MlpOptions {
            hidden: hidden.to_vec(),
            train,
            epochs: Some(epochs),
            val,
            ..MlpOptions::default()
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let d = narx(20, 0.1, 1);
        let rows = Rows::new(&d, 0..20);
        for activation in [Activation::Tansig, Activation::Logsig] {
            for hidden in [vec![4], vec![4, 3]] {
                let mut sizes = vec![3];
                sizes.extend(&hidden);
                sizes.push(1);
                let net = Net::init(sizes, activation, &rows, &mut Rng::new(9));
                let mut s = net.scratch();
                let p = net.w.len();
                let mut g = vec![0.0; p];
                for r in [0, 7, 19] {
                    let x = rows.row(r);
                    let yhat = net.gradient(x, &mut s, &mut g);
                    assert_eq!(yhat, net.forward(x, &mut s));
                    let scale = g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    for (k, &gk) in g.iter().enumerate() {
                        let h = 1e-6 * net.w[k].abs().max(1.0);
                        let (mut up, mut down) = (net.clone(), net.clone());
                        up.w[k] += h;
                        down.w[k] -= h;
                        let fd = (up.forward(x, &mut s) - down.forward(x, &mut s)) / (2.0 * h);
                        assert!(
                            (gk - fd).abs() <= 1e-6 * gk.abs().max(scale * 1e-3),
                            "{activation:?} {hidden:?} row {r} w{k}: {gk} vs {fd}"
                        );
                    }
                }
                // The saved form evaluates to the same numbers.
                let mlp = net.to_mlp();
                assert_eq!(mlp.parameter_count(), p);
                for r in 0..20 {
                    assert_eq!(mlp.eval(rows.row(r)), net.forward(rows.row(r), &mut s));
                }
            }
        }
    }

    #[test]
    fn wide_layers_evaluate_without_the_stack_buffer() {
        let d = narx(10, 0.1, 2);
        let rows = Rows::new(&d, 0..10);
        let net = Net::init(
            vec![3, STACK + 1, 2, 1],
            Activation::Tansig,
            &rows,
            &mut Rng::new(1),
        );
        let mut s = net.scratch();
        let mlp = net.to_mlp();
        for r in 0..10 {
            let (a, b) = (mlp.eval(rows.row(r)), net.forward(rows.row(r), &mut s));
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn lm_fits_a_nonlinear_narx_far_better_than_linear() {
        let d = narx(400, 0.02, 3);
        let o = MlpOptions {
            val: 0.0,
            epochs: Some(100),
            ..MlpOptions::default()
        };
        let (mlp, t) = fit(&d, &o, &mut Context::new(1, &mut Quiet)).expect("fit");
        let (ours, linear) = (mse(&mlp, &d), linear_mse(&d));
        assert!(ours < 0.05 * linear, "mlp {ours} vs linear {linear}");
        assert!((t.error - ours).abs() < 1e-12 * linear);
        // LM is monotone.
        assert!(
            t.history.windows(2).all(|w| w[1] <= w[0]),
            "{:?}",
            t.history
        );
        assert_eq!(t.history.len(), t.epochs);
        // Unseen data from the same system.
        let test = narx(300, 0.02, 4);
        assert!(mse(&mlp, &test) < 0.1 * linear_mse(&test));
        // Two hidden layers, logsig, also fit.
        let o2 = MlpOptions {
            hidden: vec![6, 4],
            activation: Activation::Logsig,
            ..o
        };
        let (mlp2, _) = fit(&d, &o2, &mut Context::new(1, &mut Quiet)).expect("fit");
        assert!(mse(&mlp2, &d) < 0.05 * linear);
    }

    #[test]
    fn adam_lowers_the_error() {
        let d = narx(400, 0.02, 5);
        let o = MlpOptions {
            lr: 1e-2,
            batch: 32,
            ..opts(&[8], Train::Adam, 100, 0.0)
        };
        let run = run(&d, &o, &mut Context::new(2, &mut Quiet)).expect("fit");
        let h = &run.training.history;
        let start = {
            let rows = Rows::new(&d, 0..400);
            let init = Net::init(vec![3, 8, 1], Activation::Tansig, &rows, &mut Rng::new(2));
            rows.mse(&init, &mut init.scratch())
        };
        assert!(
            h[h.len() - 1] < 0.3 * start,
            "{} vs start {start}",
            h[h.len() - 1]
        );
        assert!(h[h.len() - 1] < 0.5 * h[0]);
        assert!(run.training.error < 0.3 * linear_mse(&d));
    }

    #[test]
    fn early_stopping_restores_the_best_validation_weights() {
        // Targets are pure noise: every epoch of fitting the training rows over-fits, and the
        // validation error soon rises.
        let mut rng = Rng::new(11);
        let d = Design::generate(60, 3, |x| {
            for v in x.iter_mut() {
                *v = rng.range(-1.0, 1.0);
            }
            rng.normal()
        });
        let o = MlpOptions {
            patience: 5,
            ..opts(&[20], Train::Lm, 500, 0.25)
        };
        let run = run(&d, &o, &mut Context::new(3, &mut Quiet)).expect("fit");
        assert_eq!(run.training.stop, Stop::EarlyStopping);
        let vh = &run.val_history;
        assert_eq!(vh.len(), run.training.epochs + 1);
        let (best, &least) = vh
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("history");
        assert_eq!(best + o.patience, run.training.epochs);
        let val = d.slice(45..60);
        let restored = run.net.to_mlp();
        assert_eq!(mse(&restored, &val), least);
        // The reported error is the training MSE of the restored weights.
        let train = d.slice(0..45);
        assert_eq!(run.training.error, mse(&restored, &train));
        if best > 0 {
            assert_eq!(run.training.error, run.training.history[best - 1]);
        }
        assert!(run.training.error > *run.training.history.last().expect("epochs"));
    }

    #[test]
    fn same_seed_same_weights_other_seed_different() {
        let d = narx(120, 0.05, 6);
        for train in [Train::Lm, Train::Adam] {
            let o = opts(&[5], train, 15, 0.2);
            let fit_with = |seed| fit(&d, &o, &mut Context::new(seed, &mut Quiet)).expect("fit");
            let (a, ta) = fit_with(7);
            let (b, tb) = fit_with(7);
            let (c, _) = fit_with(8);
            assert_eq!(a, b);
            assert_eq!(ta, tb);
            assert_ne!(a, c);
        }
    }

    #[test]
    fn goal_and_epoch_limit_stop() {
        let d = narx(200, 0.0, 7);
        let o = MlpOptions {
            goal: 1e-2,
            ..opts(&[6], Train::Lm, 200, 0.0)
        };
        let (_, t) = fit(&d, &o, &mut Context::new(1, &mut Quiet)).expect("fit");
        assert_eq!(t.stop, Stop::Goal);
        assert!(t.error <= 1e-2 && t.epochs < 200);
        let (_, t) = fit(
            &d,
            &opts(&[6], Train::Lm, 3, 0.0),
            &mut Context::new(1, &mut Quiet),
        )
        .expect("fit");
        assert_eq!(
            (t.stop, t.epochs, t.history.len()),
            (Stop::EpochLimit, 3, 3)
        );
    }

    #[test]
    fn options_parse() {
        let keys = |pairs: &[(&str, &str)]| Keys {
            spec: "mlp:test".into(),
            pairs: pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        };
        assert_eq!(
            MlpOptions::parse(&keys(&[])).expect("defaults"),
            MlpOptions::default()
        );
        let o = MlpOptions::parse(&keys(&[
            ("hidden", "10+5"),
            ("activation", "logsig"),
            ("train", "adam"),
            ("epochs", "30"),
            ("val", "0"),
        ]))
        .expect("parse");
        assert_eq!(o.hidden, vec![10, 5]);
        assert_eq!(o.activation, Activation::Logsig);
        assert_eq!((o.train, o.epochs, o.val), (Train::Adam, Some(30), 0.0));
        for bad in [
            ("hidden", "1+2+3"),
            ("activation", "relu"),
            ("val", "1"),
            ("lr", "0"),
            ("patience", "0"),
            ("epochs", "0"),
            ("mu", "-1"),
        ] {
            assert!(MlpOptions::parse(&keys(&[bad])).is_err(), "{bad:?}");
        }
        for k in MlpOptions::KEYS {
            assert!(!["ny", "nu", "nk", "ne", "seed", "name"].contains(k));
        }
    }
}
