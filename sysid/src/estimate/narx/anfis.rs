//! ANFIS: a first-order Sugeno fuzzy inference system (Jang 1993) as a NARX map, spec `anfis:`.
//!
//! Rule `k` has one Gaussian membership function per input and a linear consequent:
//!
//! ```text
//! mu_ki(x_i) = exp(-0.5 ((x_i - c_ki) / sigma_ki)^2)      w_k = prod_i mu_ki(x_i)
//! f_k(x)     = sum_i p_ki x_i + r_k                        yhat = sum_k w_k f_k / sum_k w_k
//! ```
//!
//! Evaluation works in log space (the largest log firing strength is subtracted before `exp`),
//! so a point far from every centre still gives a finite value: the consequent of the rule
//! that fires most, instead of `0 / 0`.
//!
//! Training works on the inputs scaled to [-1, 1] over the training rows (each input by its own
//! range; a constant input is only shifted), so the step size means the same for any units; the
//! model is converted back to data units at the end. The outputs are not scaled.
//!
//! Premises (`partition=`):
//! - `grid`: `mfs` membership functions per input, evenly spaced over its range, sigmas so that
//!   neighbours cross at 0.5; one rule per combination (`mfs^d` rules, the first input varying
//!   slowest). The functions are shared among the rules of the grid and trained as shared
//!   parameters; the saved model repeats them in every rule.
//! - `subtractive`: Chiu's (1994) subtractive clustering of the joint input-output data scaled
//!   to the unit hypercube; `radius` is a fraction of each variable's range (as in MATLAB's
//!   `subclust`), squash radius `1.5 radius`, accept ratio 0.5, reject ratio 0.15; at most
//!   [`SUBTRACTIVE_MAX_ROWS`] evenly strided rows enter the O(N^2) potentials. Each cluster
//!   gives a rule: its input coordinates are the centres, `sigma = radius * range / sqrt(8)`.
//! - `fcm`: fuzzy c-means (m = 2) of the joint input-output data scaled to [-1, 1], started
//!   from `clusters` distinct rows drawn by the seeded generator, iterated until the objective
//!   changes by less than 1e-9 relatively (at most [`FCM_MAX_ITERATIONS`]); centres are the
//!   input coordinates, sigmas the fuzzy standard deviations per input (at least
//!   [`FCM_MIN_SIGMA`] of the scaled range).
//! - `auto` (default): `grid` when `mfs^d <= 81` rules, else `subtractive`.
//!
//! Hybrid learning (Jang), one epoch: forward pass and the consequents by least squares over
//! all rows (the design matrix rows are the normalised firing strengths times `[x, 1]`, solved
//! by Householder QR in a preallocated workspace; an SVD minimum-norm solution when a column
//! is dependent); then the analytic gradient of the MSE with respect to the premise centres and
//! sigmas (consequents held: they are optimal, so this is also the gradient of the error with
//! the consequents re-solved) and a step of length `step` along `-g / |g|`. Sigmas are kept at
//! least [`MIN_SIGMA`] (scaled units). Step size (Jang's rules, as in MATLAB's `anfis`): over
//! the five latest epoch errors counted from the last change, four consecutive decreases
//! multiply it by 1.1, and the pattern up, down, up, down (two up-down oscillations)
//! multiplies it by 0.9; the step after epoch `t` uses the size adapted with the errors up to
//! `t`.
//!
//! Stops: the training error reaches `goal` (that model is returned); the epoch limit; no
//! improvement (the best training error fell by less than [`STALL_TOLERANCE`] relatively over
//! [`STALL_EPOCHS`] epochs, or the gradient vanished); early stopping when `val > 0` (the
//! validation error on the last `val` fraction of the rows has not improved for
//! [`VAL_PATIENCE`] epochs). Otherwise the best parameters seen are returned (by validation
//! error when `val > 0`, else by training error). The error of an epoch is that of its forward
//! pass (premises before the step, consequents just solved), so an epoch limit of `E` means `E`
//! least-squares solves and `E - 1` premise steps.

use super::{Context, Design, Keys, mse};
use crate::estimate::IdentifyError;
use crate::model::narx::anfis::{Anfis, Partition, Rule, accumulate};
use crate::model::narx::{Stop, Training};
use nalgebra::{DMatrix, DVector};

/// The spec keys of `anfis:` (besides the common ny, nu, nk, ne, seed, name).
pub const KEYS: &[&str] = &[
    "mfs",
    "partition",
    "radius",
    "clusters",
    "epochs",
    "goal",
    "step",
    "val",
];

/// `partition=auto` uses a grid up to this many rules, subtractive clustering above.
pub const AUTO_GRID_RULES: usize = 81;

/// Smallest sigma during training, in units of the input range scaled to [-1, 1].
pub const MIN_SIGMA: f64 = 1e-3;

/// Smallest initial fuzzy c-means sigma, in units of the input range scaled to [-1, 1].
pub const FCM_MIN_SIGMA: f64 = 0.05;

/// Iteration limit of fuzzy c-means.
pub const FCM_MAX_ITERATIONS: usize = 200;

/// Subtractive clustering uses at most this many (evenly strided) rows.
pub const SUBTRACTIVE_MAX_ROWS: usize = 2000;

/// Epochs over which the best training error must improve (see [`STALL_TOLERANCE`]).
pub const STALL_EPOCHS: usize = 20;

/// Relative improvement of the best training error over [`STALL_EPOCHS`] below which training
/// stops for lack of improvement.
pub const STALL_TOLERANCE: f64 = 1e-6;

/// Epochs without a better validation error before early stopping.
pub const VAL_PATIENCE: usize = 10;

/// Step-size factor after four consecutive error decreases.
pub const STEP_INCREASE: f64 = 1.1;

/// Step-size factor after two consecutive up-down oscillations of the error.
pub const STEP_DECREASE: f64 = 0.9;

/// A least-squares column is dependent when QR leaves less than this fraction of its norm.
const RANK_TOLERANCE: f64 = 1e-10;

/// Which premise partition the spec asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartitionChoice {
    /// Grid when `mfs^d <= 81`, else subtractive clustering.
    Auto,
    /// Grid partition.
    Grid,
    /// Subtractive clustering.
    Subtractive,
    /// Fuzzy c-means.
    Fcm,
}

/// The options of `anfis:`.
#[derive(Debug, Clone, PartialEq)]
pub struct AnfisOptions {
    /// `mfs=3`: membership functions per input (grid).
    pub mfs: usize,
    /// `partition=auto|grid|subtractive|fcm`.
    pub partition: PartitionChoice,
    /// `radius=0.5`: subtractive clustering radius, a fraction of each variable's range.
    pub radius: f64,
    /// `clusters=N`: fuzzy c-means clusters (required for `partition=fcm`).
    pub clusters: Option<usize>,
    /// `epochs=100`: epoch limit (0: the initial premises with least-squares consequents).
    pub epochs: usize,
    /// `goal=0`: training MSE at which to stop.
    pub goal: f64,
    /// `step=0.01`: initial step size (length of the premise step, scaled input units).
    pub step: f64,
    /// `val=0`: fraction of the rows (the tail) held out for early stopping.
    pub val: f64,
}

impl Default for AnfisOptions {
    fn default() -> Self {
        AnfisOptions {
            mfs: 3,
            partition: PartitionChoice::Auto,
            radius: 0.5,
            clusters: None,
            epochs: 100,
            goal: 0.0,
            step: 0.01,
            val: 0.0,
        }
    }
}

impl AnfisOptions {
    /// Reads and checks the `anfis:` keys.
    pub fn parse(keys: &Keys) -> Result<AnfisOptions, IdentifyError> {
        let def = AnfisOptions::default();
        let partition = match keys.choice("partition", &["auto", "grid", "subtractive", "fcm"])? {
            "grid" => PartitionChoice::Grid,
            "subtractive" => PartitionChoice::Subtractive,
            "fcm" => PartitionChoice::Fcm,
            _ => PartitionChoice::Auto,
        };
        let clusters = match keys.get("clusters") {
            None => None,
            Some(_) => Some(keys.checked("clusters", 1usize, |c| c >= 1, "at least 1")?),
        };
        if partition == PartitionChoice::Fcm && clusters.is_none() {
            return Err(IdentifyError(format!(
                "model `{}`: partition=fcm needs the number of clusters, e.g. clusters=9",
                keys.spec
            )));
        }
        Ok(AnfisOptions {
            mfs: keys.checked("mfs", def.mfs, |m| m >= 1, "at least 1")?,
            partition,
            radius: keys.checked(
                "radius",
                def.radius,
                |r: f64| r > 0.0 && r.is_finite(),
                "a positive fraction of the range (e.g. 0.5)",
            )?,
            clusters,
            epochs: keys.parse("epochs", def.epochs)?,
            goal: keys.checked("goal", def.goal, |g: f64| g >= 0.0 && g.is_finite(), ">= 0")?,
            step: keys.checked("step", def.step, |s: f64| s > 0.0 && s.is_finite(), "> 0")?,
            val: keys.checked(
                "val",
                def.val,
                |v: f64| (0.0..0.9).contains(&v),
                "a fraction in [0, 0.9)",
            )?,
        })
    }

    /// The partition used for `d` inputs.
    pub fn resolve(&self, d: usize) -> Result<Partition, IdentifyError> {
        let grid_rules = u32::try_from(d).ok().and_then(|d| self.mfs.checked_pow(d));
        Ok(match self.partition {
            PartitionChoice::Auto => match grid_rules {
                Some(k) if k <= AUTO_GRID_RULES => Partition::Grid { mfs: self.mfs },
                _ => Partition::Subtractive {
                    radius: self.radius,
                },
            },
            PartitionChoice::Grid => {
                if grid_rules.is_none() {
                    return Err(IdentifyError(format!(
                        "ANFIS grid: {} membership functions on each of {d} inputs is too many rules; use partition=subtractive or fcm",
                        self.mfs
                    )));
                }
                Partition::Grid { mfs: self.mfs }
            }
            PartitionChoice::Subtractive => Partition::Subtractive {
                radius: self.radius,
            },
            PartitionChoice::Fcm => Partition::Fcm {
                clusters: self
                    .clusters
                    .ok_or_else(|| IdentifyError("ANFIS partition=fcm needs clusters=N".into()))?,
            },
        })
    }
}

/// Hybrid-learning state of one ANFIS on one set of training rows: premises, consequents,
/// step size and the preallocated workspace of an epoch (nothing is allocated per epoch except
/// in the rare SVD fallback).
#[derive(Debug, Clone)]
pub struct Hybrid {
    /// Rows.
    n: usize,
    /// Inputs.
    d: usize,
    /// Rules.
    k: usize,
    /// Membership functions (shared in a grid).
    m: usize,
    /// Consequent parameters `k (d + 1)`.
    p: usize,
    partition: Partition,
    /// Input scaling: `x' = (x - mid) / half`.
    mid: Vec<f64>,
    half: Vec<f64>,
    /// Scaled inputs, column-major `n x d`.
    x: Vec<f64>,
    y: Vec<f64>,
    /// The input of each membership function.
    mf_input: Vec<usize>,
    /// `rule_mf[k d + i]`: the membership function of rule `k` on input `i`.
    rule_mf: Vec<usize>,
    /// Premises `[c_0, sigma_0, c_1, sigma_1, ..]` per membership function (scaled units).
    theta: Vec<f64>,
    /// Consequents `[p_1 .. p_d, r]` per rule (scaled inputs).
    cons: Vec<f64>,
    step: f64,
    /// The latest epoch errors since the last step-size change (oldest first).
    recent: [f64; 5],
    since: usize,
    /// Whether the workspace holds the forward pass of the current premises.
    evaluated: bool,
    // Workspace.
    /// `z[q n + r] = (x - c_q) / sigma_q`.
    z: Vec<f64>,
    /// Normalised firing strengths, `wbar[k n + r]`.
    wbar: Vec<f64>,
    /// Per-row scratch (max log strength, then the gradient factor of one rule).
    tmp: Vec<f64>,
    /// Per-row sum of firing strengths.
    sum: Vec<f64>,
    /// Least-squares matrix, column-major `n x p` (destroyed by QR).
    a: Vec<f64>,
    rhs: Vec<f64>,
    norms: Vec<f64>,
    diag: Vec<f64>,
    /// Rule outputs `f[k n + r]`.
    f: Vec<f64>,
    yhat: Vec<f64>,
    e: Vec<f64>,
    /// Gradient with respect to each membership function's log value, per row.
    gq: Vec<f64>,
    /// Premise gradient (same layout as `theta`).
    grad: Vec<f64>,
}

impl Hybrid {
    /// The initial premises for `design` (clustering, if any, uses `ctx.rng`) and the
    /// workspace of an epoch.
    pub fn new(
        design: &Design,
        opts: &AnfisOptions,
        ctx: &mut Context,
    ) -> Result<Hybrid, IdentifyError> {
        let (n, d) = (design.x.nrows(), design.x.ncols());
        if d == 0 || n == 0 || design.y.len() != n {
            return Err(IdentifyError(
                "ANFIS needs at least one regressor and one training row".into(),
            ));
        }
        if design
            .x
            .iter()
            .chain(design.y.iter())
            .any(|v| !v.is_finite())
        {
            return Err(IdentifyError(
                "ANFIS: the training data are not finite".into(),
            ));
        }
        let partition = opts.resolve(d)?;
        if let Partition::Grid { mfs } = partition {
            // Refused before the grid is built (`resolve` checked that mfs^d fits).
            too_many_rules(partition, mfs.pow(d as u32), d, n)?;
        }
        let (mut mid, mut half) = (vec![0.0; d], vec![1.0; d]);
        let mut x = vec![0.0; n * d];
        for i in 0..d {
            let col = design.x.column(i);
            let (lo, hi) = (col.min(), col.max());
            mid[i] = 0.5 * (lo + hi);
            half[i] = if hi > lo { 0.5 * (hi - lo) } else { 1.0 };
            for (r, v) in col.iter().enumerate() {
                x[i * n + r] = (v - mid[i]) / half[i];
            }
        }
        let y: Vec<f64> = design.y.iter().copied().collect();
        let (mf_input, rule_mf, theta) = match partition {
            Partition::Grid { mfs } => grid(d, mfs),
            Partition::Subtractive { radius } => {
                let centres = subtractive(&joint(&x, &y, n, d, true), n, d + 1, radius);
                let sigma = radius / 2f64.sqrt();
                clusters(d, &centres, |_, _| sigma)
            }
            Partition::Fcm { clusters: c } => {
                if c > n {
                    return Err(IdentifyError(format!(
                        "ANFIS fcm: {c} clusters for {n} training rows"
                    )));
                }
                let (centres, sigmas) = fcm(&joint(&x, &y, n, d, false), n, d + 1, c, ctx);
                clusters(d, &centres, |j, i| sigmas[j * (d + 1) + i])
            }
        };
        let k = rule_mf.len() / d;
        let m = mf_input.len();
        let p = k * (d + 1);
        too_many_rules(partition, k, d, n)?;
        Ok(Hybrid {
            n,
            d,
            k,
            m,
            p,
            partition,
            mid,
            half,
            x,
            y,
            mf_input,
            rule_mf,
            theta,
            cons: vec![0.0; p],
            step: opts.step,
            recent: [0.0; 5],
            since: 0,
            evaluated: false,
            z: vec![0.0; m * n],
            wbar: vec![0.0; k * n],
            tmp: vec![0.0; n],
            sum: vec![0.0; n],
            a: vec![0.0; n * p],
            rhs: vec![0.0; n],
            norms: vec![0.0; p],
            diag: vec![0.0; p],
            f: vec![0.0; k * n],
            yhat: vec![0.0; n],
            e: vec![0.0; n],
            gq: vec![0.0; m * n],
            grad: vec![0.0; 2 * m],
        })
    }

    /// Number of rules.
    pub fn rules(&self) -> usize {
        self.k
    }

    /// The current step size.
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// One hybrid epoch: [`Hybrid::evaluate`] then [`Hybrid::descend`]; returns the training
    /// MSE of the forward pass.
    pub fn epoch(&mut self) -> f64 {
        let e = self.evaluate();
        self.descend();
        e
    }

    /// Forward pass: firing strengths of the current premises, consequents by least squares,
    /// the training MSE (returned and entered in the step-size history).
    pub fn evaluate(&mut self) -> f64 {
        self.forward();
        self.solve();
        let err = self.outputs();
        self.evaluated = true;
        self.recent.rotate_left(1);
        self.recent[4] = err;
        self.since += 1;
        err
    }

    /// Backward pass: adapts the step size (Jang's rules), computes the premise gradient and
    /// steps along it; returns the gradient norm (0 when there is nothing to descend).
    pub fn descend(&mut self) -> f64 {
        if !self.evaluated {
            self.evaluate();
        }
        self.adapt_step();
        let norm = self.gradient();
        if norm > 0.0 && norm.is_finite() {
            let s = self.step / norm;
            for (t, g) in self.theta.iter_mut().zip(&self.grad) {
                *t -= s * g;
            }
            for q in 0..self.m {
                self.theta[2 * q + 1] = self.theta[2 * q + 1].max(MIN_SIGMA);
            }
            self.evaluated = false;
        }
        norm
    }

    /// Jang's step-size rules over the five latest errors counted from the last change.
    fn adapt_step(&mut self) {
        if self.since < 5 {
            return;
        }
        let e = &self.recent;
        if e[0] > e[1] && e[1] > e[2] && e[2] > e[3] && e[3] > e[4] {
            self.step *= STEP_INCREASE;
            self.since = 1;
        } else if e[0] < e[1] && e[1] > e[2] && e[2] < e[3] && e[3] > e[4] {
            self.step *= STEP_DECREASE;
            self.since = 1;
        }
    }

    /// Normalised firing strengths of the current premises into `wbar` (and `z`).
    fn forward(&mut self) {
        let n = self.n;
        let Hybrid {
            x,
            theta,
            mf_input,
            rule_mf,
            z,
            wbar,
            tmp,
            sum,
            d,
            ..
        } = self;
        for (q, zq) in z.chunks_exact_mut(n).enumerate() {
            let xi = &x[mf_input[q] * n..(mf_input[q] + 1) * n];
            let (c, inv) = (theta[2 * q], 1.0 / theta[2 * q + 1]);
            for (zr, xr) in zq.iter_mut().zip(xi) {
                *zr = (xr - c) * inv;
            }
        }
        tmp.fill(f64::NEG_INFINITY);
        for (wk, mfs) in wbar.chunks_exact_mut(n).zip(rule_mf.chunks_exact(*d)) {
            wk.fill(0.0);
            for &q in mfs {
                for (w, zr) in wk.iter_mut().zip(&z[q * n..(q + 1) * n]) {
                    *w -= 0.5 * zr * zr;
                }
            }
            for (t, w) in tmp.iter_mut().zip(wk.iter()) {
                *t = t.max(*w);
            }
        }
        sum.fill(0.0);
        for wk in wbar.chunks_exact_mut(n) {
            for ((w, t), s) in wk.iter_mut().zip(tmp.iter()).zip(sum.iter_mut()) {
                *w = (*w - t).exp();
                *s += *w;
            }
        }
        for s in sum.iter_mut() {
            *s = 1.0 / *s;
        }
        for wk in wbar.chunks_exact_mut(n) {
            for (w, s) in wk.iter_mut().zip(sum.iter()) {
                *w *= s;
            }
        }
    }

    /// Writes the least-squares matrix (column `k (d+1) + i` = `wbar_k x_i`, column
    /// `k (d+1) + d` = `wbar_k`) into `a` (column-major `n x p`).
    fn build_design(n: usize, d: usize, x: &[f64], wbar: &[f64], a: &mut [f64]) {
        for (wk, block) in wbar.chunks_exact(n).zip(a.chunks_exact_mut(n * (d + 1))) {
            let (cols, last) = block.split_at_mut(n * d);
            for (col, xi) in cols.chunks_exact_mut(n).zip(x.chunks_exact(n)) {
                for ((c, w), v) in col.iter_mut().zip(wk).zip(xi) {
                    *c = w * v;
                }
            }
            last.copy_from_slice(wk);
        }
    }

    /// Consequents by least squares (Householder QR; SVD minimum norm on a dependent column).
    fn solve(&mut self) {
        let (n, d, p) = (self.n, self.d, self.p);
        Self::build_design(n, d, &self.x, &self.wbar, &mut self.a);
        self.rhs.copy_from_slice(&self.y);
        if qr_solve(
            &mut self.a,
            n,
            p,
            &mut self.rhs,
            &mut self.norms,
            &mut self.diag,
            &mut self.cons,
        ) {
            return;
        }
        let mut a = vec![0.0; n * p];
        Self::build_design(n, d, &self.x, &self.wbar, &mut a);
        let a = DMatrix::from_vec(n, p, a);
        let b = DVector::from_column_slice(&self.y);
        if let Some(sol) = svd_solve(a, &b) {
            self.cons.copy_from_slice(sol.as_slice());
        }
    }

    /// Rule outputs, prediction and residuals of the current consequents; returns the MSE.
    fn outputs(&mut self) -> f64 {
        let (n, d) = (self.n, self.d);
        self.yhat.fill(0.0);
        for ((fk, ck), wk) in self
            .f
            .chunks_exact_mut(n)
            .zip(self.cons.chunks_exact(d + 1))
            .zip(self.wbar.chunks_exact(n))
        {
            fk.fill(ck[d]);
            for (xi, pi) in self.x.chunks_exact(n).zip(ck) {
                for (fr, xr) in fk.iter_mut().zip(xi) {
                    *fr += pi * xr;
                }
            }
            for ((yh, fr), w) in self.yhat.iter_mut().zip(fk.iter()).zip(wk) {
                *yh += w * fr;
            }
        }
        let mut sse = 0.0;
        for ((e, y), yh) in self.e.iter_mut().zip(&self.y).zip(&self.yhat) {
            *e = y - yh;
            sse += *e * *e;
        }
        sse / n as f64
    }

    /// The gradient of the training MSE with respect to the premises (consequents held) into
    /// `grad`; returns its norm. Needs the forward pass of the current premises.
    fn gradient(&mut self) -> f64 {
        let n = self.n;
        let scale = -2.0 / n as f64;
        self.gq.fill(0.0);
        for (kk, (wk, fk)) in self
            .wbar
            .chunks_exact(n)
            .zip(self.f.chunks_exact(n))
            .enumerate()
        {
            // dE/d(log w_k) per row: -2/n e wbar_k (f_k - yhat).
            for ((((g, w), fr), yh), e) in self
                .tmp
                .iter_mut()
                .zip(wk)
                .zip(fk)
                .zip(&self.yhat)
                .zip(&self.e)
            {
                *g = scale * e * w * (fr - yh);
            }
            for &q in &self.rule_mf[kk * self.d..(kk + 1) * self.d] {
                for (acc, g) in self.gq[q * n..(q + 1) * n].iter_mut().zip(&self.tmp) {
                    *acc += g;
                }
            }
        }
        // d(log mu)/dc = z / sigma, d(log mu)/dsigma = z^2 / sigma.
        let mut norm2 = 0.0;
        for (q, (gq, zq)) in self
            .gq
            .chunks_exact(n)
            .zip(self.z.chunks_exact(n))
            .enumerate()
        {
            let (mut gc, mut gs) = (0.0, 0.0);
            for (g, z) in gq.iter().zip(zq) {
                let gz = g * z;
                gc += gz;
                gs += gz * z;
            }
            let inv = 1.0 / self.theta[2 * q + 1];
            self.grad[2 * q] = gc * inv;
            self.grad[2 * q + 1] = gs * inv;
            norm2 += (gc * inv).powi(2) + (gs * inv).powi(2);
        }
        norm2.sqrt()
    }

    /// The prediction for one scaled regressor row with premises `theta` and consequents
    /// `cons` (this structure's rules).
    fn eval_scaled(&self, theta: &[f64], cons: &[f64], row: &[f64]) -> f64 {
        let d = self.d;
        let mut top = f64::NEG_INFINITY;
        let (mut sw, mut swf) = (0.0, 0.0);
        for (mfs, ck) in self.rule_mf.chunks_exact(d).zip(cons.chunks_exact(d + 1)) {
            let mut lw = 0.0;
            let mut f = ck[d];
            for ((&q, xi), pi) in mfs.iter().zip(row).zip(ck) {
                let z = (xi - theta[2 * q]) / theta[2 * q + 1];
                lw -= 0.5 * z * z;
                f += pi * xi;
            }
            accumulate(lw, f, &mut top, &mut sw, &mut swf);
        }
        swf / sw
    }

    /// Scales the rows of `design` as the training inputs (row-major result).
    fn scale_rows(&self, design: &Design) -> Vec<f64> {
        let mut out = Vec::with_capacity(design.len() * self.d);
        for r in 0..design.len() {
            for i in 0..self.d {
                out.push((design.x[(r, i)] - self.mid[i]) / self.half[i]);
            }
        }
        out
    }

    /// MSE of the current premises and consequents on scaled rows (row-major) `xs`, targets `ys`.
    fn error_on(&self, xs: &[f64], ys: &[f64]) -> f64 {
        let sse: f64 = xs
            .chunks_exact(self.d)
            .zip(ys)
            .map(|(row, y)| (y - self.eval_scaled(&self.theta, &self.cons, row)).powi(2))
            .sum();
        sse / ys.len().max(1) as f64
    }

    /// The model of the current premises and consequents, in data units.
    pub fn model(&self) -> Anfis {
        self.model_of(&self.theta, &self.cons)
    }

    /// The model of premises `theta` and consequents `cons`, in data units.
    fn model_of(&self, theta: &[f64], cons: &[f64]) -> Anfis {
        let d = self.d;
        let rules = self
            .rule_mf
            .chunks_exact(d)
            .zip(cons.chunks_exact(d + 1))
            .map(|(mfs, ck)| {
                let centres = (0..d)
                    .map(|i| self.mid[i] + self.half[i] * theta[2 * mfs[i]])
                    .collect();
                let sigmas = (0..d)
                    .map(|i| self.half[i] * theta[2 * mfs[i] + 1])
                    .collect();
                let mut consequent: Vec<f64> = (0..d).map(|i| ck[i] / self.half[i]).collect();
                let r = ck[d] - (0..d).map(|i| consequent[i] * self.mid[i]).sum::<f64>();
                consequent.push(r);
                Rule {
                    centres,
                    sigmas,
                    consequent,
                }
            })
            .collect();
        Anfis {
            rules,
            partition: self.partition,
        }
    }
}

/// Refuses `k` rules on `d` inputs when their consequents outnumber the `n` training rows.
fn too_many_rules(partition: Partition, k: usize, d: usize, n: usize) -> Result<(), IdentifyError> {
    let p = k.saturating_mul(d + 1);
    if p <= n {
        return Ok(());
    }
    let hint = match partition {
        Partition::Grid { .. } => "use fewer membership functions (mfs=) or a cluster partition",
        Partition::Subtractive { .. } => "use a larger radius",
        Partition::Fcm { .. } => "use fewer clusters",
    };
    Err(IdentifyError(format!(
        "ANFIS with {k} rules on {d} inputs has {p} consequent parameters but only {n} training rows: {hint}"
    )))
}

/// Dot product with eight accumulators (so that it pipelines).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    let mut s = [0.0; 8];
    for (x, y) in ca.zip(cb) {
        for ((sj, xj), yj) in s.iter_mut().zip(x).zip(y) {
            *sj += xj * yj;
        }
    }
    let mut t = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

/// `min |A x - b|` by Householder QR of the column-major `n x p` matrix `a` (destroyed) with
/// `b` in `rhs` (destroyed); writes `x` into `sol` and returns true, or returns false (and
/// leaves `sol`) when a column is (nearly) dependent on the ones before it.
fn qr_solve(
    a: &mut [f64],
    n: usize,
    p: usize,
    rhs: &mut [f64],
    norms: &mut [f64],
    diag: &mut [f64],
    sol: &mut [f64],
) -> bool {
    if p > n {
        return false;
    }
    for (nj, col) in norms.iter_mut().zip(a.chunks_exact(n)) {
        *nj = dot(col, col).sqrt();
    }
    for kk in 0..p {
        let (head, tail) = a.split_at_mut((kk + 1) * n);
        let v = &mut head[kk * n + kk..];
        let norm = dot(v, v).sqrt();
        if !norm.is_finite() || norm <= RANK_TOLERANCE * norms[kk] {
            return false;
        }
        let alpha = if v[0] >= 0.0 { -norm } else { norm };
        v[0] -= alpha;
        // |v|^2 = 2 (norm^2 - alpha x0) = -2 alpha v0, so H = I - v v' / (-alpha v0).
        let beta = 1.0 / (-alpha * v[0]);
        for col in tail.chunks_exact_mut(n) {
            let c = &mut col[kk..];
            let s = beta * dot(v, c);
            for (ci, vi) in c.iter_mut().zip(v.iter()) {
                *ci -= s * vi;
            }
        }
        let r = &mut rhs[kk..];
        let s = beta * dot(v, r);
        for (ri, vi) in r.iter_mut().zip(v.iter()) {
            *ri -= s * vi;
        }
        diag[kk] = alpha;
    }
    for i in (0..p).rev() {
        let mut acc = rhs[i];
        for j in i + 1..p {
            acc -= a[j * n + i] * sol[j];
        }
        sol[i] = acc / diag[i];
    }
    true
}

/// Minimum-norm least squares by SVD (singular values below `max(n, p) eps s_max` dropped).
fn svd_solve(a: DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let (n, p) = a.shape();
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    let tol = smax * n.max(p) as f64 * f64::EPSILON;
    svd.solve(b, tol).ok()
}

/// Grid premises: membership functions `q = i mfs + j`, evenly spaced on [-1, 1], sigmas so
/// that neighbours cross at 0.5 (one function: centre 0, 0.5 at the ends); rule `k` takes the
/// digits of `k` in base `mfs`, first input most significant.
fn grid(d: usize, mfs: usize) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let halfgap = if mfs > 1 { 1.0 / (mfs - 1) as f64 } else { 1.0 };
    let sigma = halfgap / (2.0 * std::f64::consts::LN_2).sqrt();
    let mut mf_input = Vec::with_capacity(d * mfs);
    let mut theta = Vec::with_capacity(2 * d * mfs);
    for i in 0..d {
        for j in 0..mfs {
            mf_input.push(i);
            theta.push(if mfs > 1 {
                -1.0 + 2.0 * halfgap * j as f64
            } else {
                0.0
            });
            theta.push(sigma);
        }
    }
    let k = mfs.pow(d as u32);
    let mut rule_mf = vec![0; k * d];
    for kk in 0..k {
        let mut rest = kk;
        for i in (0..d).rev() {
            rule_mf[kk * d + i] = i * mfs + rest % mfs;
            rest /= mfs;
        }
    }
    (mf_input, rule_mf, theta)
}

/// Cluster premises: one membership function per rule and input, centre from the input
/// coordinates of a cluster (rows of `centres`, `d + 1` wide) and sigma `sigma(j, i)`.
fn clusters(
    d: usize,
    centres: &[f64],
    sigma: impl Fn(usize, usize) -> f64,
) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let k = centres.len() / (d + 1);
    let mut mf_input = Vec::with_capacity(k * d);
    let mut theta = Vec::with_capacity(2 * k * d);
    for j in 0..k {
        for i in 0..d {
            mf_input.push(i);
            theta.push(centres[j * (d + 1) + i]);
            theta.push(sigma(j, i));
        }
    }
    (mf_input, (0..k * d).collect(), theta)
}

/// The joint input-output points, row-major `n x (d + 1)`: inputs as scaled (on [-1, 1]) and
/// the output scaled to [-1, 1]; with `unit`, everything mapped further to [0, 1].
fn joint(x: &[f64], y: &[f64], n: usize, d: usize, unit: bool) -> Vec<f64> {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(*v), h.max(*v))
        });
    let (ymid, yhalf) = (0.5 * (lo + hi), if hi > lo { 0.5 * (hi - lo) } else { 1.0 });
    let mut out = Vec::with_capacity(n * (d + 1));
    for r in 0..n {
        for i in 0..d {
            out.push(x[i * n + r]);
        }
        out.push((y[r] - ymid) / yhalf);
    }
    if unit {
        for v in &mut out {
            *v = 0.5 * (*v + 1.0);
        }
    }
    out
}

/// Squared distance.
#[inline]
fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Chiu's subtractive clustering of the rows of `pts` (row-major `n x w`, in the unit
/// hypercube) with radius `ra`; returns the chosen centres in [-1, 1] coordinates (row-major,
/// `w` wide).
fn subtractive(pts: &[f64], n: usize, w: usize, ra: f64) -> Vec<f64> {
    const ACCEPT: f64 = 0.5;
    const REJECT: f64 = 0.15;
    let stride = n.div_ceil(SUBTRACTIVE_MAX_ROWS).max(1);
    let rows: Vec<&[f64]> = pts.chunks_exact(w).step_by(stride).collect();
    let alpha = 4.0 / (ra * ra);
    let rb = 1.5 * ra;
    let beta = 4.0 / (rb * rb);
    let mut pot: Vec<f64> = rows
        .iter()
        .map(|a| rows.iter().map(|b| (-alpha * dist2(a, b)).exp()).sum())
        .collect();
    let argmax = |pot: &[f64]| {
        pot.iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &v)| {
                if v > bv { (i, v) } else { (bi, bv) }
            })
    };
    let mut chosen: Vec<usize> = Vec::new();
    let (first, p1) = argmax(&pot);
    let accept = |k: usize, pk: f64, pot: &mut [f64], chosen: &mut Vec<usize>| {
        chosen.push(k);
        for (pi, row) in pot.iter_mut().zip(&rows) {
            *pi -= pk * (-beta * dist2(row, rows[k])).exp();
        }
    };
    accept(first, p1, &mut pot, &mut chosen);
    while chosen.len() < rows.len() {
        let (k, pk) = argmax(&pot);
        if pk <= 0.0 || pk < REJECT * p1 {
            break;
        }
        if pk > ACCEPT * p1 {
            accept(k, pk, &mut pot, &mut chosen);
            continue;
        }
        let dmin = chosen
            .iter()
            .map(|&c| dist2(rows[k], rows[c]))
            .fold(f64::INFINITY, f64::min)
            .sqrt();
        if dmin / ra + pk / p1 >= 1.0 {
            accept(k, pk, &mut pot, &mut chosen);
        } else {
            pot[k] = 0.0;
        }
    }
    chosen
        .iter()
        .flat_map(|&c| rows[c].iter().map(|v| 2.0 * v - 1.0))
        .collect()
}

/// Fuzzy c-means (m = 2) of the rows of `pts` (row-major `n x w`) into `c` clusters, started
/// from `c` distinct rows drawn by `ctx.rng`; returns the centres and the fuzzy standard
/// deviations per coordinate (both row-major `c x w`).
fn fcm(pts: &[f64], n: usize, w: usize, c: usize, ctx: &mut Context) -> (Vec<f64>, Vec<f64>) {
    let mut v: Vec<f64> = ctx
        .rng
        .sample(n, c)
        .iter()
        .flat_map(|&r| pts[r * w..(r + 1) * w].to_vec())
        .collect();
    let mut u = vec![0.0; c * n]; // u[j n + r]
    let mut d2 = vec![0.0; c];
    let mut last = f64::INFINITY;
    for _ in 0..FCM_MAX_ITERATIONS {
        let mut obj = 0.0;
        for (r, row) in pts.chunks_exact(w).enumerate() {
            let mut zeros = 0usize;
            for (j, dj) in d2.iter_mut().enumerate() {
                *dj = dist2(row, &v[j * w..(j + 1) * w]);
                if *dj == 0.0 {
                    zeros += 1;
                }
            }
            if zeros > 0 {
                for (j, dj) in d2.iter().enumerate() {
                    u[j * n + r] = if *dj == 0.0 { 1.0 / zeros as f64 } else { 0.0 };
                }
            } else {
                let s: f64 = d2.iter().map(|dj| 1.0 / dj).sum();
                for (j, dj) in d2.iter().enumerate() {
                    let uj = 1.0 / (dj * s);
                    u[j * n + r] = uj;
                    obj += uj * uj * dj;
                }
            }
        }
        for j in 0..c {
            let vj = &mut v[j * w..(j + 1) * w];
            vj.fill(0.0);
            let mut den = 0.0;
            for (r, row) in pts.chunks_exact(w).enumerate() {
                let u2 = u[j * n + r] * u[j * n + r];
                den += u2;
                for (a, b) in vj.iter_mut().zip(row) {
                    *a += u2 * b;
                }
            }
            if den > 0.0 {
                for a in vj.iter_mut() {
                    *a /= den;
                }
            }
        }
        let done = (last - obj).abs() <= 1e-9 * obj.max(f64::MIN_POSITIVE);
        last = obj;
        if done {
            break;
        }
    }
    let mut sig = vec![0.0; c * w];
    for j in 0..c {
        let mut den = 0.0;
        for (r, row) in pts.chunks_exact(w).enumerate() {
            let u2 = u[j * n + r] * u[j * n + r];
            den += u2;
            for i in 0..w {
                sig[j * w + i] += u2 * (row[i] - v[j * w + i]).powi(2);
            }
        }
        for s in &mut sig[j * w..(j + 1) * w] {
            *s = if den > 0.0 { (*s / den).sqrt() } else { 0.0 };
            *s = s.max(FCM_MIN_SIGMA);
        }
    }
    (v, sig)
}

/// Trains an ANFIS on `design` by hybrid learning (see the module comment).
pub fn fit(
    design: &Design,
    opts: &AnfisOptions,
    ctx: &mut Context,
) -> Result<(Anfis, Training), IdentifyError> {
    let n = design.len();
    let n_val = (opts.val * n as f64).round() as usize;
    if opts.val > 0.0 && (n_val == 0 || n_val >= n) {
        return Err(IdentifyError(format!(
            "ANFIS: val={} of {n} rows leaves no validation or no training rows",
            opts.val
        )));
    }
    let train = design.slice(0..n - n_val);
    let mut h = Hybrid::new(&train, opts, ctx)?;
    let (val_x, val_y) = if n_val > 0 {
        let v = design.slice(n - n_val..n);
        (h.scale_rows(&v), v.y.iter().copied().collect::<Vec<_>>())
    } else {
        (Vec::new(), Vec::new())
    };
    if opts.epochs == 0 {
        h.evaluate();
        let model = h.model();
        let error = mse(&model, &train);
        return Ok((model, Training::direct(error)));
    }
    ctx.progress.start("anfis", opts.epochs);
    let mut history = Vec::with_capacity(opts.epochs);
    let mut best_so_far: Vec<f64> = Vec::with_capacity(opts.epochs);
    let (mut best_theta, mut best_cons) = (h.theta.clone(), h.cons.clone());
    let mut best_score = f64::INFINITY;
    let mut val_since = 0usize;
    let mut stop = Stop::EpochLimit;
    let mut goal_met = false;
    for t in 0..opts.epochs {
        let err = h.evaluate();
        history.push(err);
        ctx.progress.epoch(t + 1, err);
        let prev_best = best_so_far.last().copied().unwrap_or(f64::INFINITY);
        best_so_far.push(prev_best.min(err));
        let score = if n_val > 0 {
            h.error_on(&val_x, &val_y)
        } else {
            err
        };
        if score < best_score {
            best_score = score;
            best_theta.copy_from_slice(&h.theta);
            best_cons.copy_from_slice(&h.cons);
            val_since = 0;
        } else {
            val_since += 1;
        }
        if err <= opts.goal {
            stop = Stop::Goal;
            goal_met = true;
            break;
        }
        if n_val > 0 && val_since >= VAL_PATIENCE {
            stop = Stop::EarlyStopping;
            break;
        }
        if t >= STALL_EPOCHS
            && best_so_far[t] >= best_so_far[t - STALL_EPOCHS] * (1.0 - STALL_TOLERANCE)
        {
            stop = Stop::NoImprovement;
            break;
        }
        if t + 1 == opts.epochs {
            break;
        }
        if h.descend() == 0.0 {
            stop = Stop::NoImprovement;
            break;
        }
    }
    ctx.progress.finish();
    let model = if goal_met {
        h.model()
    } else {
        h.model_of(&best_theta, &best_cons)
    };
    let error = mse(&model, &train);
    Ok((
        model,
        Training {
            epochs: history.len(),
            error,
            stop,
            history,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;
    use crate::model::narx::Lags;
    use crate::model::narx::Map;
    use crate::util::progress::Quiet;
    use airmotor_rng::SplitMix64 as Rng;

    /// `n` points uniform on [-1, 1]^2 with `y = sin(pi x1) x2`.
    fn static_map(n: usize, seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        let x = DMatrix::from_fn(n, 2, |_, _| rng.range(-1.0, 1.0));
        let y = DVector::from_fn(n, |r, _| {
            (std::f64::consts::PI * x[(r, 0)]).sin() * x[(r, 1)]
        });
        Design {
            x,
            y,
            rows: (0..n).collect(),
        }
    }

    /// A NARX system with a dead band in data units (counts-like offsets), driven by random
    /// levels held 1..=6 samples: `y(t) = 0.6 y(t-1) + db(u(t-1))`, `db(u) = sign(u)
    /// max(|u| - 0.4, 0)`, plus noise of std 0.01, then `u` and `y` shifted and scaled.
    fn dead_band(n: usize, seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        let mut u = Vec::with_capacity(n);
        while u.len() < n {
            let level = rng.range(-1.0, 1.0);
            let hold = 1 + rng.below(6);
            u.extend(std::iter::repeat_n(level, hold.min(n - u.len())));
        }
        let mut y = vec![0.0; n];
        for t in 1..n {
            let v: f64 = u[t - 1];
            let db = v.signum() * (v.abs() - 0.4).max(0.0);
            y[t] = 0.6 * y[t - 1] + db + 0.01 * rng.normal();
        }
        let u = u.iter().map(|v| 1000.0 + 300.0 * v).collect();
        let y = y.iter().map(|v| 800.0 + 500.0 * v).collect();
        let data = Dataset::new(u, y).expect("data");
        let lags = Lags {
            ny: 1,
            nu: 1,
            nk: 1,
            ne: 0,
        };
        Design::build(&data, &lags, &[]).expect("design")
    }

    /// MSE of the linear least-squares fit `y = x' a + b`.
    fn linear_mse(design: &Design) -> f64 {
        let (n, d) = design.x.shape();
        let a = DMatrix::from_fn(n, d + 1, |r, c| if c < d { design.x[(r, c)] } else { 1.0 });
        let sol = svd_solve(a.clone(), &design.y).expect("ls");
        (&design.y - a * sol).norm_squared() / n as f64
    }

    fn opts(partition: PartitionChoice) -> AnfisOptions {
        AnfisOptions {
            partition,
            clusters: Some(5),
            radius: 0.5,
            ..AnfisOptions::default()
        }
    }

    fn keys(spec: &str) -> Keys {
        let body = spec.split_once(':').map_or("", |(_, b)| b);
        Keys {
            spec: spec.into(),
            pairs: body
                .split(',')
                .filter(|p| !p.is_empty())
                .map(|p| {
                    let (k, v) = p.split_once('=').expect("pair");
                    (k.into(), v.into())
                })
                .collect(),
        }
    }

    /// The formula, written out directly (products of memberships, no log space).
    fn direct(model: &Anfis, x: &[f64]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for r in &model.rules {
            let w: f64 = (0..x.len())
                .map(|i| (-0.5 * ((x[i] - r.centres[i]) / r.sigmas[i]).powi(2)).exp())
                .product();
            let f: f64 =
                (0..x.len()).map(|i| r.consequent[i] * x[i]).sum::<f64>() + r.consequent[x.len()];
            num += w * f;
            den += w;
        }
        num / den
    }

    fn sample_model() -> Anfis {
        Anfis {
            rules: vec![
                Rule {
                    centres: vec![-1.0, 0.5],
                    sigmas: vec![0.7, 1.2],
                    consequent: vec![1.0, -2.0, 0.5],
                },
                Rule {
                    centres: vec![0.3, -0.4],
                    sigmas: vec![0.5, 0.9],
                    consequent: vec![-0.5, 0.25, 2.0],
                },
                Rule {
                    centres: vec![1.5, 1.0],
                    sigmas: vec![1.1, 0.4],
                    consequent: vec![0.0, 3.0, -1.0],
                },
            ],
            partition: Partition::Fcm { clusters: 3 },
        }
    }

    #[test]
    fn eval_equals_the_formula_and_stays_finite_far_away() {
        let m = sample_model();
        for x in [
            [0.0, 0.0],
            [-1.2, 0.4],
            [0.9, -1.3],
            [2.0, 1.5],
            [-0.1, 0.77],
        ] {
            let (a, b) = (m.eval(&x), direct(&m, &x));
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "{x:?}: {a} vs {b}"
            );
        }
        // Far away the direct formula is 0/0; the map gives the most-firing rule's consequent.
        let x = [60.0, -70.0];
        assert!(direct(&m, &x).is_nan());
        let y = m.eval(&x);
        assert!(y.is_finite());
        let best = m
            .rules
            .iter()
            .max_by(|a, b| {
                let lw = |r: &Rule| -> f64 {
                    (0..2)
                        .map(|i| -0.5 * ((x[i] - r.centres[i]) / r.sigmas[i]).powi(2))
                        .sum()
                };
                lw(a).total_cmp(&lw(b))
            })
            .expect("rules");
        let f = best.consequent[0] * x[0] + best.consequent[1] * x[1] + best.consequent[2];
        assert!((y - f).abs() <= 1e-9 * f.abs(), "{y} vs {f}");
        // Distances so large that their squares overflow still give a finite value.
        assert!(m.eval(&[1e200, -1e200]).is_finite());
        assert_eq!(m.parameter_count(), 2 * 2 * 3 + 3 * 3);
    }

    /// MSE of the trainer's rules with premises `theta` and its consequents, on its rows.
    fn error_at(h: &Hybrid, theta: &[f64]) -> f64 {
        let mut row = vec![0.0; h.d];
        let mut sse = 0.0;
        for r in 0..h.n {
            for (i, v) in row.iter_mut().enumerate() {
                *v = h.x[i * h.n + r];
            }
            sse += (h.y[r] - h.eval_scaled(theta, &h.cons, &row)).powi(2);
        }
        sse / h.n as f64
    }

    fn check_gradient(design: &Design, o: &AnfisOptions) {
        let mut quiet = Quiet;
        let mut ctx = Context::new(3, &mut quiet);
        let mut h = Hybrid::new(design, o, &mut ctx).expect("hybrid");
        // A few steps away from the symmetric start, then the gradient there.
        for _ in 0..3 {
            h.epoch();
        }
        let err = h.evaluate();
        assert!((err - error_at(&h, &h.theta)).abs() <= 1e-12 * err);
        let norm = h.gradient();
        assert!(norm > 0.0);
        let theta = h.theta.clone();
        let mut fd = vec![0.0; theta.len()];
        for (j, g) in fd.iter_mut().enumerate() {
            let step = 1e-6 * theta[j].abs().max(0.1);
            let (mut tp, mut tm) = (theta.clone(), theta.clone());
            tp[j] += step;
            tm[j] -= step;
            *g = (error_at(&h, &tp) - error_at(&h, &tm)) / (2.0 * step);
        }
        let diff: f64 = fd
            .iter()
            .zip(&h.grad)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            diff <= 1e-6 * norm,
            "{:?} vs {:?}: {diff} of {norm}",
            h.grad,
            fd
        );
        for (a, b) in fd.iter().zip(&h.grad) {
            assert!((a - b).abs() <= 1e-6 * norm, "{a} vs {b}");
        }
    }

    #[test]
    fn premise_gradient_equals_finite_differences_grid() {
        check_gradient(&static_map(200, 1), &opts(PartitionChoice::Grid));
    }

    #[test]
    fn premise_gradient_equals_finite_differences_clusters() {
        let d = static_map(200, 2);
        check_gradient(&d, &opts(PartitionChoice::Subtractive));
        check_gradient(&d, &opts(PartitionChoice::Fcm));
    }

    #[test]
    fn consequents_equal_svd_least_squares() {
        for o in [opts(PartitionChoice::Grid), opts(PartitionChoice::Fcm)] {
            let design = static_map(300, 4);
            let mut quiet = Quiet;
            let mut ctx = Context::new(5, &mut quiet);
            let mut h = Hybrid::new(&design, &o, &mut ctx).expect("hybrid");
            h.epoch();
            h.evaluate();
            // Firing strengths from the formula, not from the workspace.
            let (n, d, k) = (h.n, h.d, h.k);
            let mut a = DMatrix::zeros(n, h.p);
            for r in 0..n {
                let row: Vec<f64> = (0..d).map(|i| h.x[i * n + r]).collect();
                let w: Vec<f64> = (0..k)
                    .map(|kk| {
                        (0..d)
                            .map(|i| {
                                let q = h.rule_mf[kk * d + i];
                                (-0.5 * ((row[i] - h.theta[2 * q]) / h.theta[2 * q + 1]).powi(2))
                                    .exp()
                            })
                            .product()
                    })
                    .collect();
                let s: f64 = w.iter().sum();
                for kk in 0..k {
                    for i in 0..=d {
                        let v = if i < d { row[i] } else { 1.0 };
                        a[(r, kk * (d + 1) + i)] = w[kk] / s * v;
                    }
                }
            }
            let b = DVector::from_column_slice(&h.y);
            let sol = a.svd(true, true).solve(&b, 1e-14).expect("svd");
            let scale = sol.amax();
            for (x, y) in h.cons.iter().zip(sol.iter()) {
                assert!((x - y).abs() <= 1e-9 * scale, "{x} vs {y}");
            }
        }
    }

    #[test]
    fn dependent_columns_fall_back_to_svd() {
        // A constant second input makes its consequent columns copies of the constant ones.
        let mut design = static_map(200, 6);
        design.x.column_mut(1).fill(0.5);
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let (model, training) = fit(&design, &opts(PartitionChoice::Grid), &mut ctx).expect("fit");
        assert!(training.error.is_finite() && training.history.iter().all(|e| e.is_finite()));
        assert!(model.eval(&[0.3, 0.5]).is_finite());
    }

    #[test]
    fn training_fits_a_nonlinear_map_far_better_than_linear_least_squares() {
        let design = static_map(500, 7);
        let lin = linear_mse(&design);
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let o = AnfisOptions {
            epochs: 200,
            ..opts(PartitionChoice::Grid)
        };
        let (model, training) = fit(&design, &o, &mut ctx).expect("fit");
        let h = &training.history;
        let first = h[0];
        let last = training.error;
        eprintln!(
            "linear {lin:.3e}, anfis {first:.3e} -> {last:.3e} after {} epochs ({:?})",
            training.epochs, training.stop
        );
        assert!(last < 0.5 * first, "{first} -> {last}");
        assert!(last < 0.02 * lin, "{last} vs linear {lin}");
        // Monotone but for small zig-zags: no rise above 5 %, and every 10 epochs lower.
        for w in h.windows(2) {
            assert!(w[1] < 1.05 * w[0], "rise {} -> {}", w[0], w[1]);
        }
        for t in 0..h.len() - 10 {
            assert!(h[t + 10] < h[t], "epoch {t}: {} -> {}", h[t], h[t + 10]);
        }
        assert!((mse(&model, &design) - last).abs() <= 1e-12);
        assert_eq!(model.rules.len(), 9);
        // The grid is shared: every rule with the same first-input digit has the same MF.
        assert_eq!(model.rules[0].centres[0], model.rules[2].centres[0]);
        assert_eq!(model.rules[0].sigmas[1], model.rules[3].sigmas[1]);
    }

    #[test]
    fn every_partition_fits_a_dead_band_narx_system() {
        let design = dead_band(600, 11);
        let lin = linear_mse(&design);
        for o in [
            opts(PartitionChoice::Grid),
            opts(PartitionChoice::Subtractive),
            opts(PartitionChoice::Fcm),
        ] {
            let mut quiet = Quiet;
            let mut ctx = Context::new(2, &mut quiet);
            let (model, training) = fit(&design, &o, &mut ctx).expect("fit");
            eprintln!(
                "{:?}: {} rules, linear {lin:.3e}, anfis {:.3e} -> {:.3e} ({:?}, {} epochs)",
                model.partition,
                model.rules.len(),
                training.history[0],
                training.error,
                training.stop,
                training.epochs
            );
            // The noise variance is 25 (std 0.01 times the output scale 500).
            assert!(
                training.error < 0.05 * lin && training.error < 40.0,
                "{:?}: {} vs {lin}",
                o.partition,
                training.error
            );
            assert!(training.error <= training.history[0]);
        }
    }

    #[test]
    fn same_seed_gives_a_bit_identical_model() {
        let design = static_map(300, 8);
        let run = |seed| {
            let mut quiet = Quiet;
            let mut ctx = Context::new(seed, &mut quiet);
            fit(&design, &opts(PartitionChoice::Fcm), &mut ctx).expect("fit")
        };
        let (a, ta) = run(9);
        let (b, tb) = run(9);
        assert_eq!(a, b);
        assert_eq!(ta, tb);
        let json = serde_json::to_string(&a).expect("json");
        assert!(json.contains("\"kind\":\"fcm\""), "{json}");
        let back: Anfis = serde_json::from_str(&json).expect("parse");
        assert_eq!(back, a);
        let (c, _) = run(10);
        assert_ne!(a, c);
    }

    #[test]
    fn stops_at_the_goal_and_by_early_stopping() {
        let design = static_map(300, 12);
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let o = AnfisOptions {
            goal: 1.0,
            ..opts(PartitionChoice::Grid)
        };
        let (_, t) = fit(&design, &o, &mut ctx).expect("fit");
        assert_eq!((t.stop, t.epochs), (Stop::Goal, 1));

        // Noisy targets and many rules: the validation error turns up.
        let mut rng = Rng::new(3);
        let mut noisy = static_map(300, 13);
        for v in noisy.y.iter_mut() {
            *v += 0.3 * rng.normal();
        }
        let o = AnfisOptions {
            mfs: 6,
            val: 0.3,
            epochs: 500,
            step: 0.05,
            ..opts(PartitionChoice::Grid)
        };
        let (model, t) = fit(&noisy, &o, &mut ctx).expect("fit");
        eprintln!("{:?} after {} epochs", t.stop, t.epochs);
        assert_eq!(t.stop, Stop::EarlyStopping);
        assert!(t.epochs < 500);
        let train = noisy.slice(0..210);
        assert!((mse(&model, &train) - t.error).abs() <= 1e-12);
    }

    #[test]
    fn step_size_follows_jangs_rules() {
        let design = static_map(100, 1);
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let mut h = Hybrid::new(&design, &opts(PartitionChoice::Grid), &mut ctx).expect("h");
        let s0 = h.step_size();
        let feed = |h: &mut Hybrid, errs: &[f64]| {
            for &e in errs {
                h.recent.rotate_left(1);
                h.recent[4] = e;
                h.since += 1;
            }
            h.adapt_step();
        };
        // Four decreases but only four errors since the start: no change yet.
        feed(&mut h, &[5.0, 4.0, 3.0, 2.0]);
        assert_eq!(h.step_size(), s0);
        feed(&mut h, &[1.0]);
        assert!((h.step_size() - 1.1 * s0).abs() < 1e-15);
        // Right after a change the window restarts (the last error counts as its first).
        feed(&mut h, &[2.0, 1.0, 2.0]);
        assert!((h.step_size() - 1.1 * s0).abs() < 1e-15);
        // up, down, up, down over the five errors 1, 2, 1, 2, 1: decrease.
        feed(&mut h, &[1.0]);
        assert!((h.step_size() - 0.9 * 1.1 * s0).abs() < 1e-15);
        // Mixed pattern: no change.
        feed(&mut h, &[3.0, 2.5, 2.4, 2.6]);
        assert!((h.step_size() - 0.9 * 1.1 * s0).abs() < 1e-15);
    }

    #[test]
    fn options_parse_with_defaults_and_checks() {
        let o = AnfisOptions::parse(&keys("anfis:")).expect("defaults");
        assert_eq!(o, AnfisOptions::default());
        assert_eq!(o.resolve(4).expect("auto"), Partition::Grid { mfs: 3 });
        assert_eq!(
            o.resolve(5).expect("auto"),
            Partition::Subtractive { radius: 0.5 }
        );
        let o = AnfisOptions::parse(&keys("anfis:partition=fcm,clusters=4,epochs=7,val=0.2"))
            .expect("fcm");
        assert_eq!(o.resolve(3).expect("fcm"), Partition::Fcm { clusters: 4 });
        assert_eq!((o.epochs, o.val), (7, 0.2));
        for bad in [
            "anfis:partition=fcm",
            "anfis:mfs=0",
            "anfis:radius=-1",
            "anfis:step=0",
            "anfis:val=1",
            "anfis:partition=kmeans",
            "anfis:goal=x",
        ] {
            assert!(AnfisOptions::parse(&keys(bad)).is_err(), "{bad}");
        }
        let too_many = AnfisOptions {
            mfs: 10,
            partition: PartitionChoice::Grid,
            ..AnfisOptions::default()
        };
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let err = fit(&static_map(100, 1), &too_many, &mut ctx).expect_err("too many rules");
        assert!(err.0.contains("100 rules"), "{}", err.0);
    }
}
