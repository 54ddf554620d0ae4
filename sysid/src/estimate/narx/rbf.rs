//! Radial basis function network, spec `rbf:`: Gaussian units with a linear output layer,
//!
//! ```text
//! phi_i(x) = exp(-((0.8326 / spread_i) |x - c_i|)^2)       (0.5 at distance spread_i)
//! yhat(x)  = bias + sum_i w_i phi_i(x)
//! ```
//!
//! Centres are chosen by one of four strategies (`centres=`):
//!
//! - `random`: `units` training rows with distinct values, drawn with the context's generator;
//! - `ols` (default): orthogonal least squares ([`super::ols::forward_select`]) over the
//!   Gaussian responses centred on the training rows (all of them, or a random subset of
//!   `MAX_CANDIDATE_ENTRIES / N` rows on very long designs). The bias is always in the model
//!   and comes first: the candidates and the target are centred (made orthogonal to the
//!   constant column, which is the first Gram-Schmidt step against it), so `tol` and the
//!   error reduction ratios are fractions of the target's variance, and
//!   `bias = mean(y) - sum_i w_i mean(phi_i)`;
//! - `kmeans`: k-means++ seeding with the context's generator, then Lloyd iterations until no
//!   row changes cluster;
//! - `opt`: Levenberg-Marquardt on bias, weights, centres and log-spreads jointly (spreads
//!   stay positive), started from `init=kmeans|ols`, with the analytic Jacobian and
//!   Marquardt's scaling (the damping acts on the Jacobian's columns scaled by the largest norm
//!   each has had, More's safeguard). Each
//!   epoch takes one QR factorisation of the scaled Jacobian `J = Q R` and tries dampings on it
//!   (x10 on failure, /10 on success), each step the least-squares solution of the stacked
//!   `[R; sqrt(mu) I] d = [Q'e; 0]` (a second, small QR), never the normal equations.
//!   It stops at `epochs`, at the error `goal`, or when no damping lowers the error.
//!
//! For the first three the output layer (weights and bias) is the least-squares solution (OLS's
//! own back-substitution, or an SVD for `random` and `kmeans`). With `goal > 0` the network
//! grows one unit at a time (the next OLS term; or `random` / `kmeans` refitted with one unit
//! more, `random` extending the same draw) until the training MSE is at most `goal` or `units`
//! are reached; with `goal = 0` it has `units` units, so a 3-unit and a 5-unit model are
//! `units=3` and `units=5`.

use super::super::IdentifyError;
use super::ols::{self, OlsStop};
use super::{Context, Design, Keys, mse};
use crate::model::narx::rbf::{Rbf, SHARPNESS, dist2, gauss};
use crate::model::narx::{Map, Stop, Training};
use airmotor_rng::SplitMix64 as Rng;
use nalgebra::{DMatrix, DVector, SVD};
use serde::{Deserialize, Serialize};

/// The keys `rbf:` accepts besides the common ones.
pub const KEYS: &[&str] = &[
    "centres", "units", "spread", "goal", "init", "epochs", "tol",
];

/// OLS candidates are capped so that the candidate matrix holds at most this many entries.
const MAX_CANDIDATE_ENTRIES: usize = 8_000_000;

/// Iteration budget of an output-layer SVD (it never needs more than a few per singular value).
const SVD_ITERATIONS: usize = 100_000;

/// Lloyd iterations at most (k-means converges long before on any real design).
const MAX_LLOYD: usize = 1000;

/// Levenberg-Marquardt: the first damping, and the damping beyond which a step is given up.
const FIRST_DAMPING: f64 = 1e-3;
/// Beyond this damping no step lowered the error: training stops (no improvement).
const MAX_DAMPING: f64 = 1e12;

/// An accepted step that lowers the error by less than this fraction counts as no improvement.
const TINY_IMPROVEMENT: f64 = 1e-12;

/// How the centres are chosen (`centres=`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Centres {
    /// Orthogonal least squares over the training rows.
    Ols,
    /// Random training rows.
    Random,
    /// k-means clusters.
    Kmeans,
    /// Levenberg-Marquardt on everything, from `init`.
    Opt,
}

impl Centres {
    /// The key value.
    pub fn as_str(&self) -> &'static str {
        match self {
            Centres::Ols => "ols",
            Centres::Random => "random",
            Centres::Kmeans => "kmeans",
            Centres::Opt => "opt",
        }
    }
}

/// Where `centres=opt` starts (`init=`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Start {
    /// From k-means centres.
    Kmeans,
    /// From OLS-selected centres.
    Ols,
}

/// Options of `rbf:`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RbfOptions {
    /// Centre strategy (`centres=`, default `ols`).
    pub centres: Centres,
    /// Number of units, or the most units when growing (`units=`, default 10).
    pub units: usize,
    /// Spread of every unit (`spread=`, default 1; the start of `opt`).
    pub spread: f64,
    /// Training MSE goal; 0 means use `units` (`goal=`, default 0).
    pub goal: f64,
    /// Start of `opt` (`init=`, default `kmeans`).
    pub init: Start,
    /// Levenberg-Marquardt iterations of `opt` (`epochs=`, default 100).
    pub epochs: usize,
    /// OLS tolerance on the unexplained variance fraction (`tol=`, default 1e-4).
    pub tol: f64,
}

impl Default for RbfOptions {
    fn default() -> RbfOptions {
        RbfOptions {
            centres: Centres::Ols,
            units: 10,
            spread: 1.0,
            goal: 0.0,
            init: Start::Kmeans,
            epochs: 100,
            tol: 1e-4,
        }
    }
}

impl RbfOptions {
    /// Reads the keys of an `rbf:` spec.
    pub fn parse(keys: &Keys) -> Result<RbfOptions, IdentifyError> {
        let d = RbfOptions::default();
        let centres = match keys.choice("centres", &["ols", "random", "kmeans", "opt"])? {
            "random" => Centres::Random,
            "kmeans" => Centres::Kmeans,
            "opt" => Centres::Opt,
            _ => Centres::Ols,
        };
        let init = match keys.choice("init", &["kmeans", "ols"])? {
            "ols" => Start::Ols,
            _ => Start::Kmeans,
        };
        Ok(RbfOptions {
            centres,
            units: keys.checked("units", d.units, |v| v >= 1, ">= 1")?,
            spread: keys.checked("spread", d.spread, |v: f64| v.is_finite() && v > 0.0, "> 0")?,
            goal: keys.checked("goal", d.goal, |v: f64| v.is_finite() && v >= 0.0, ">= 0")?,
            init,
            epochs: keys.checked("epochs", d.epochs, |v| v >= 1, ">= 1")?,
            tol: keys.checked("tol", d.tol, |v: f64| (0.0..1.0).contains(&v), "in [0, 1)")?,
        })
    }
}

/// Trains an RBF network on `design` (see the module comment for the strategies).
pub fn fit(
    design: &Design,
    opts: &RbfOptions,
    ctx: &mut Context,
) -> Result<(Rbf, Training), IdentifyError> {
    let (n, d) = design.x.shape();
    check(design, opts)?;
    // Row-major copy of the regressors: distances read one row at a time.
    let mut xr = Vec::with_capacity(n * d);
    for r in 0..n {
        xr.extend(design.x.row(r).iter());
    }
    let rows = Rows { x: &xr, d };
    match opts.centres {
        Centres::Ols => fit_ols(&rows, design, opts, ctx),
        Centres::Random | Centres::Kmeans => fit_placed(&rows, design, opts, ctx),
        Centres::Opt => {
            let start = RbfOptions {
                centres: match opts.init {
                    Start::Ols => Centres::Ols,
                    Start::Kmeans => Centres::Kmeans,
                },
                goal: 0.0,
                ..opts.clone()
            };
            let (model, _) = match start.centres {
                Centres::Ols => fit_ols(&rows, design, &start, ctx)?,
                _ => fit_placed(&rows, design, &start, ctx)?,
            };
            let p = 1 + model.units() * (d + 2);
            if n < p {
                return Err(IdentifyError(format!(
                    "RBF network: {n} training rows are too few to optimise the {p} parameters \
                     of {} units on {d} regressors",
                    model.units()
                )));
            }
            levenberg_marquardt(model, &rows, design, opts, ctx)
        }
    }
}

/// The design's regressors, row-major.
struct Rows<'a> {
    /// `n * d` values.
    x: &'a [f64],
    /// Width.
    d: usize,
}

impl Rows<'_> {
    /// Row `r`.
    fn row(&self, r: usize) -> &[f64] {
        &self.x[r * self.d..(r + 1) * self.d]
    }

    /// Number of rows.
    fn len(&self) -> usize {
        self.x.len() / self.d
    }
}

/// Refuses designs and options the strategies cannot work with, in words.
fn check(design: &Design, opts: &RbfOptions) -> Result<(), IdentifyError> {
    let (n, d) = design.x.shape();
    if d == 0 {
        return Err(IdentifyError(
            "RBF network: the design has no regressors".into(),
        ));
    }
    if design.y.len() != n {
        return Err(IdentifyError(format!(
            "RBF network: {n} regressor rows but {} targets",
            design.y.len()
        )));
    }
    if !(opts.spread.is_finite() && opts.spread > 0.0) {
        return Err(IdentifyError(format!(
            "RBF network: spread={} must be > 0",
            opts.spread
        )));
    }
    if opts.units == 0 {
        return Err(IdentifyError("RBF network: units must be >= 1".into()));
    }
    if !(opts.goal.is_finite() && opts.goal >= 0.0) {
        return Err(IdentifyError(format!(
            "RBF network: goal={} must be >= 0",
            opts.goal
        )));
    }
    if n < opts.units + 1 {
        return Err(IdentifyError(format!(
            "RBF network: {n} training rows are too few for {} units (the units and the bias \
             need at least {} rows)",
            opts.units,
            opts.units + 1
        )));
    }
    for r in 0..n {
        if !design.y[r].is_finite() {
            return Err(IdentifyError(format!(
                "RBF network: target of training row {r} is not finite ({})",
                design.y[r]
            )));
        }
        for c in 0..d {
            if !design.x[(r, c)].is_finite() {
                return Err(IdentifyError(format!(
                    "RBF network: regressor {c} of training row {r} is not finite ({})",
                    design.x[(r, c)]
                )));
            }
        }
    }
    Ok(())
}

/// OLS centre selection over the training rows (see the module comment).
fn fit_ols(
    rows: &Rows,
    design: &Design,
    opts: &RbfOptions,
    ctx: &mut Context,
) -> Result<(Rbf, Training), IdentifyError> {
    let n = rows.len();
    let m = (MAX_CANDIDATE_ENTRIES / n).max(opts.units).min(n);
    let cand: Vec<usize> = if m == n {
        (0..n).collect()
    } else {
        ctx.rng.sample(n, m)
    };
    let s = opts.spread;
    let mut p = DMatrix::zeros(n, m);
    if m == n {
        // Symmetric: each pair once.
        for c in 0..n {
            for r in c..n {
                let v = gauss(dist2(rows.row(r), rows.row(c)), s);
                p[(r, c)] = v;
                p[(c, r)] = v;
            }
        }
    } else {
        for (j, &c) in cand.iter().enumerate() {
            let centre = rows.row(c);
            for (r, out) in p.column_mut(j).iter_mut().enumerate() {
                *out = gauss(dist2(rows.row(r), centre), s);
            }
        }
    }
    // The bias first: centre the candidates and the target.
    let means: Vec<f64> = (0..m).map(|j| p.column(j).mean()).collect();
    for (j, mean) in means.iter().enumerate() {
        p.column_mut(j).add_scalar_mut(-mean);
    }
    let ybar = design.y.mean();
    let yc = design.y.add_scalar(-ybar);
    let yy = yc.dot(&yc);
    let tolerance = if opts.goal > 0.0 {
        opts.goal * n as f64 / yy
    } else {
        opts.tol
    };
    let sel = ols::forward_select(
        &p,
        &yc,
        &OlsStop {
            tolerance,
            max_terms: opts.units,
        },
    )?;
    let bias = ybar
        - sel
            .terms
            .iter()
            .zip(&sel.weights)
            .map(|(&j, w)| w * means[j])
            .sum::<f64>();
    let model = Rbf {
        centres: sel
            .terms
            .iter()
            .map(|&j| rows.row(cand[j]).to_vec())
            .collect(),
        spreads: vec![s; sel.terms.len()],
        weights: sel.weights.clone(),
        bias,
    };
    ctx.progress.start("rbf ols centres", opts.units);
    let mut history = Vec::with_capacity(sel.err.len());
    let mut explained = 0.0;
    for (k, e) in sel.err.iter().enumerate() {
        explained += e;
        let step = (1.0 - explained).max(0.0) * yy / n as f64;
        history.push(step);
        ctx.progress.epoch(k + 1, step);
    }
    ctx.progress.finish();
    let error = mse(&model, design);
    let unexplained = 1.0 - explained;
    let stop = if yy == 0.0 || (opts.goal > 0.0 && error <= opts.goal) || unexplained < tolerance {
        Stop::Goal
    } else if sel.terms.len() >= opts.units {
        Stop::EpochLimit
    } else {
        Stop::NoImprovement
    };
    let training = Training {
        epochs: sel.terms.len(),
        error,
        stop,
        history,
    };
    Ok((model, training))
}

/// `random` and `kmeans` centres with a least-squares output layer, grown when `goal > 0`.
fn fit_placed(
    rows: &Rows,
    design: &Design,
    opts: &RbfOptions,
    ctx: &mut Context,
) -> Result<(Rbf, Training), IdentifyError> {
    let random = opts.centres == Centres::Random;
    let order = if random {
        distinct_rows(rows, opts.units, &mut ctx.rng)?
    } else {
        Vec::new()
    };
    let place = |k: usize, rng: &mut Rng| -> Result<Rbf, IdentifyError> {
        let centres = if random {
            order[..k].iter().map(|&r| rows.row(r).to_vec()).collect()
        } else {
            kmeans(rows, k, rng)?
        };
        output_layer(rows, design, centres, vec![opts.spread; k])
    };
    if opts.goal <= 0.0 {
        let model = place(opts.units, &mut ctx.rng)?;
        let error = mse(&model, design);
        return Ok((model, Training::direct(error)));
    }
    ctx.progress.start("rbf growth", opts.units);
    let mut history = Vec::new();
    let mut result = None;
    for k in 1..=opts.units {
        let model = place(k, &mut ctx.rng)?;
        let error = mse(&model, design);
        history.push(error);
        ctx.progress.epoch(k, error);
        let reached = error <= opts.goal;
        result = Some((model, error));
        if reached {
            break;
        }
    }
    ctx.progress.finish();
    let (model, error) = result.expect("units >= 1");
    let stop = if error <= opts.goal {
        Stop::Goal
    } else {
        Stop::EpochLimit
    };
    let training = Training {
        epochs: history.len(),
        error,
        stop,
        history,
    };
    Ok((model, training))
}

/// `k` rows with pairwise different values, in the order drawn (a partial Fisher-Yates
/// shuffle that passes over repeats of a value already drawn).
fn distinct_rows(rows: &Rows, k: usize, rng: &mut Rng) -> Result<Vec<usize>, IdentifyError> {
    let n = rows.len();
    let mut all: Vec<usize> = (0..n).collect();
    let mut out: Vec<usize> = Vec::with_capacity(k);
    let mut i = 0;
    while out.len() < k && i < n {
        let j = i + rng.below(n - i);
        all.swap(i, j);
        let r = all[i];
        i += 1;
        if out.iter().all(|&o| rows.row(o) != rows.row(r)) {
            out.push(r);
        }
    }
    if out.len() < k {
        return Err(too_few_distinct(out.len(), k));
    }
    Ok(out)
}

/// The error for a design with fewer distinct regressor vectors than units.
fn too_few_distinct(have: usize, k: usize) -> IdentifyError {
    IdentifyError(format!(
        "RBF network: the training rows hold only {have} distinct regressor vectors, fewer \
         than the {k} units"
    ))
}

/// k-means++ seeding (Arthur and Vassilvitskii 2007) and Lloyd iterations until no row
/// changes cluster; an emptied cluster moves to the row farthest from its centre.
fn kmeans(rows: &Rows, k: usize, rng: &mut Rng) -> Result<Vec<Vec<f64>>, IdentifyError> {
    let (n, d) = (rows.len(), rows.d);
    let mut centres: Vec<Vec<f64>> = vec![rows.row(rng.below(n)).to_vec()];
    let mut near: Vec<f64> = (0..n).map(|r| dist2(rows.row(r), &centres[0])).collect();
    while centres.len() < k {
        let total: f64 = near.iter().sum();
        if total <= 0.0 {
            return Err(too_few_distinct(centres.len(), k));
        }
        let mut target = rng.uniform() * total;
        let mut pick = (0..n).rev().find(|&r| near[r] > 0.0).expect("total > 0");
        for (r, &v) in near.iter().enumerate() {
            if v > 0.0 && target < v {
                pick = r;
                break;
            }
            target -= v;
        }
        let c = rows.row(pick).to_vec();
        for (r, v) in near.iter_mut().enumerate() {
            *v = v.min(dist2(rows.row(r), &c));
        }
        centres.push(c);
    }
    let mut assign = vec![usize::MAX; n];
    let mut dist = vec![0.0; n];
    for _ in 0..MAX_LLOYD {
        let mut changed = false;
        for r in 0..n {
            let x = rows.row(r);
            let (mut best, mut bd) = (0, f64::INFINITY);
            for (i, c) in centres.iter().enumerate() {
                let v = dist2(x, c);
                if v < bd {
                    (best, bd) = (i, v);
                }
            }
            dist[r] = bd;
            if assign[r] != best {
                assign[r] = best;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sums = vec![0.0; k * d];
        let mut counts = vec![0usize; k];
        for (r, &i) in assign.iter().enumerate() {
            counts[i] += 1;
            for (s, v) in sums[i * d..(i + 1) * d].iter_mut().zip(rows.row(r)) {
                *s += v;
            }
        }
        for i in 0..k {
            if counts[i] == 0 {
                // The row farthest from its centre, in a cluster that can spare it.
                let far = (0..n)
                    .filter(|&r| counts[assign[r]] > 1)
                    .max_by(|&a, &b| dist[a].total_cmp(&dist[b]).then(b.cmp(&a)))
                    .expect("k <= distinct rows");
                counts[assign[far]] -= 1;
                counts[i] = 1;
                assign[far] = i;
                dist[far] = 0.0;
                centres[i] = rows.row(far).to_vec();
            } else {
                let c = counts[i] as f64;
                for (o, s) in centres[i].iter_mut().zip(&sums[i * d..(i + 1) * d]) {
                    *o = s / c;
                }
            }
        }
    }
    Ok(centres)
}

/// The least-squares weights and bias for fixed centres and spreads (SVD of `[1 Phi]`, the
/// minimum-norm solution if units coincide).
fn output_layer(
    rows: &Rows,
    design: &Design,
    centres: Vec<Vec<f64>>,
    spreads: Vec<f64>,
) -> Result<Rbf, IdentifyError> {
    let (n, k) = (rows.len(), centres.len());
    let mut h = DMatrix::from_element(n, k + 1, 1.0);
    for (i, (c, &s)) in centres.iter().zip(&spreads).enumerate() {
        for (r, out) in h.column_mut(i + 1).iter_mut().enumerate() {
            *out = gauss(dist2(rows.row(r), c), s);
        }
    }
    let theta = lstsq(h, &design.y)?;
    Ok(Rbf {
        centres,
        spreads,
        weights: theta.iter().skip(1).copied().collect(),
        bias: theta[0],
    })
}

/// `argmin |a x - b|` by SVD, singular values below `max(rows, cols) eps s_max` dropped.
fn lstsq(a: DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>, IdentifyError> {
    let scale = a.nrows().max(a.ncols()) as f64 * f64::EPSILON;
    let svd = SVD::try_new(a, true, true, f64::EPSILON, SVD_ITERATIONS).ok_or_else(|| {
        IdentifyError("RBF network: the output layer's SVD did not converge".into())
    })?;
    let cut = scale * svd.singular_values.max();
    svd.solve(b, cut)
        .map_err(|e| IdentifyError(format!("RBF network: least squares failed: {e}")))
}

/// The parameter vector `[bias, weights, centres unit by unit, ln(spreads)]`.
fn pack(m: &Rbf) -> Vec<f64> {
    let mut t = vec![m.bias];
    t.extend(&m.weights);
    for c in &m.centres {
        t.extend(c);
    }
    t.extend(m.spreads.iter().map(|s| s.ln()));
    t
}

/// The network of a parameter vector from [`pack`].
fn unpack(t: &[f64], k: usize, d: usize) -> Rbf {
    Rbf {
        bias: t[0],
        weights: t[1..1 + k].to_vec(),
        centres: t[1 + k..1 + k + k * d]
            .chunks_exact(d)
            .map(<[f64]>::to_vec)
            .collect(),
        spreads: t[1 + k + k * d..].iter().map(|v| v.exp()).collect(),
    }
}

/// Sum of squared residuals of `m` on the rows (infinite if the network overflowed).
fn sse(m: &Rbf, rows: &Rows, y: &DVector<f64>) -> f64 {
    let s: f64 = (0..rows.len())
        .map(|r| {
            let e = y[r] - m.eval(rows.row(r));
            e * e
        })
        .sum();
    if s.is_finite() { s } else { f64::INFINITY }
}

/// The Jacobian of the network output with respect to [`pack`]'s parameters, one row per
/// training row.
fn jacobian(m: &Rbf, rows: &Rows) -> DMatrix<f64> {
    let (n, d, k) = (rows.len(), rows.d, m.units());
    let mut j = DMatrix::zeros(n, 1 + k * (d + 2));
    for r in 0..n {
        let x = rows.row(r);
        j[(r, 0)] = 1.0;
        for i in 0..k {
            let c = &m.centres[i];
            let b = SHARPNESS / m.spreads[i];
            let d2 = dist2(c, x);
            // Responses below 1e-150 are flushed to 0: nothing they add is visible, and
            // subnormal products would slow every pass over the Jacobian.
            let phi = match (-(b * b) * d2).exp() {
                v if v < 1e-150 => 0.0,
                v => v,
            };
            j[(r, 1 + i)] = phi;
            // d phi / d c = 2 b^2 phi (x - c);  d phi / d ln(s) = 2 b^2 d2 phi.
            let g = 2.0 * m.weights[i] * b * b * phi;
            for (l, (xl, cl)) in x.iter().zip(c).enumerate() {
                j[(r, 1 + k + i * d + l)] = g * (xl - cl);
            }
            j[(r, 1 + k + k * d + i)] = g * d2;
        }
    }
    j
}

/// Levenberg-Marquardt from `start` (see the module comment).
fn levenberg_marquardt(
    start: Rbf,
    rows: &Rows,
    design: &Design,
    opts: &RbfOptions,
    ctx: &mut Context,
) -> Result<(Rbf, Training), IdentifyError> {
    let (n, d, k) = (rows.len(), rows.d, start.units());
    let nf = n as f64;
    let y = &design.y;
    let mut theta = pack(&start);
    let mut model = start;
    let mut cost = sse(&model, rows, y);
    let mut history = Vec::new();
    let mut damping = FIRST_DAMPING;
    let mut diag = vec![0.0f64; theta.len()];
    let goal_met = |c: f64| opts.goal > 0.0 && c / nf <= opts.goal;
    let mut stop = if goal_met(cost) {
        Stop::Goal
    } else {
        Stop::EpochLimit
    };
    ctx.progress.start("rbf opt", opts.epochs);
    while stop != Stop::Goal && history.len() < opts.epochs {
        let mut jac = jacobian(&model, rows);
        let resid = DVector::from_iterator(n, (0..n).map(|r| y[r] - model.eval(rows.row(r))));
        // Marquardt's scaling with More's safeguard: each parameter is scaled by the largest
        // norm its Jacobian column has had (so a column that fades, e.g. a unit whose weight
        // nears 0, cannot turn a small scaled step into a huge one), floored at 1e-8 of the
        // largest scale.
        for (dj, c) in diag.iter_mut().zip(jac.column_iter()) {
            *dj = dj.max(c.norm());
        }
        let top = diag.iter().copied().fold(0.0, f64::max);
        let scale: Vec<f64> = diag
            .iter()
            .map(|&v| if top > 0.0 { v.max(1e-8 * top) } else { 1.0 })
            .collect();
        for (mut c, s) in jac.column_iter_mut().zip(&scale) {
            c /= *s;
        }
        // J_s = Q R once per epoch; each damping then solves the small stacked problem
        // min |R d - Q'e|^2 + mu |d|^2 by the QR of [R; sqrt(mu) I] (no normal equations).
        let qr = jac.qr();
        let mut z = resid;
        qr.q_tr_mul(&mut z);
        let p = scale.len();
        let r = qr.r();
        let mut accepted = None;
        while damping <= MAX_DAMPING {
            let mut stacked = DMatrix::zeros(2 * p, p);
            stacked.view_mut((0, 0), (p, p)).copy_from(&r);
            for i in 0..p {
                stacked[(p + i, i)] = damping.sqrt();
            }
            let mut rhs = DVector::zeros(2 * p);
            rhs.rows_mut(0, p).copy_from(&z.rows(0, p));
            let small = stacked.qr();
            small.q_tr_mul(&mut rhs);
            let Some(delta) = small
                .r()
                .solve_upper_triangular(&rhs.rows(0, p).into_owned())
            else {
                damping *= 10.0;
                continue;
            };
            let trial: Vec<f64> = theta
                .iter()
                .zip(delta.iter().zip(&scale))
                .map(|(t, (dl, s))| t + dl / s)
                .collect();
            let m = unpack(&trial, k, d);
            let c = sse(&m, rows, y);
            if c < cost {
                accepted = Some((trial, m, c));
                damping = (damping / 10.0).max(1e-15);
                break;
            }
            damping *= 10.0;
        }
        let Some((trial, m, c)) = accepted else {
            stop = Stop::NoImprovement;
            break;
        };
        let gain = cost - c;
        (theta, model, cost) = (trial, m, c);
        history.push(cost / nf);
        ctx.progress.epoch(history.len(), cost / nf);
        if goal_met(cost) {
            stop = Stop::Goal;
        } else if gain <= TINY_IMPROVEMENT * (cost + gain) {
            stop = Stop::NoImprovement;
            break;
        }
    }
    ctx.progress.finish();
    let training = Training {
        epochs: history.len(),
        error: mse(&model, design),
        stop,
        history,
    };
    Ok((model, training))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::progress::Quiet;

    /// `n` rows of `y = sin(2 x1) cos(1.5 x2) + 0.3 x2^2` on uniform `x` in [-1, 1]^2.
    fn design(n: usize, seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        let x = DMatrix::from_fn(n, 2, |_, _| rng.range(-1.0, 1.0));
        let y = DVector::from_fn(n, |r, _| {
            (2.0 * x[(r, 0)]).sin() * (1.5 * x[(r, 1)]).cos() + 0.3 * x[(r, 1)].powi(2)
        });
        Design {
            x,
            y,
            rows: (0..n).collect(),
        }
    }

    /// MSE of the linear least-squares fit `y ~ 1 + x`.
    fn linear_mse(d: &Design) -> f64 {
        let n = d.len();
        let a = DMatrix::from_fn(n, 3, |r, c| if c == 0 { 1.0 } else { d.x[(r, c - 1)] });
        let w = lstsq(a.clone(), &d.y).expect("ls");
        let e = &d.y - a * w;
        e.dot(&e) / n as f64
    }

    /// The options of `rbf:<pairs>`.
    fn options(pairs: &str) -> RbfOptions {
        let pairs = pairs
            .split(',')
            .filter(|p| !p.is_empty())
            .map(|p| {
                let (k, v) = p.split_once('=').expect("k=v");
                (k.to_string(), v.to_string())
            })
            .collect();
        RbfOptions::parse(&Keys {
            spec: format!("rbf:{pairs:?}"),
            pairs,
        })
        .expect("options")
    }

    /// `fit` with a seed.
    fn train(d: &Design, pairs: &str, seed: u64) -> (Rbf, Training) {
        let mut quiet = Quiet;
        let mut ctx = Context::new(seed, &mut quiet);
        fit(d, &options(pairs), &mut ctx).expect("fit")
    }

    #[test]
    fn eval_follows_the_documented_formula() {
        let m = Rbf {
            centres: vec![vec![1.0, 2.0], vec![-1.0, 0.5]],
            spreads: vec![0.7, 2.0],
            weights: vec![2.0, 0.0],
            bias: 0.5,
        };
        // At distance `spread` from the first centre its unit gives 0.5 (to 0.8326's digits).
        let x = [1.0 + 0.7 * 0.6, 2.0 + 0.7 * 0.8];
        assert!(
            (m.eval(&x) - (0.5 + 2.0 * 0.5)).abs() < 1e-4,
            "{}",
            m.eval(&x)
        );
        assert!((m.eval(&[1.0, 2.0]) - 2.5).abs() < 1e-15);
        let m2 = Rbf {
            weights: vec![2.0, -3.0],
            ..m.clone()
        };
        let x = [0.3, -0.4];
        let by_hand: f64 = 0.5
            + (0..2)
                .map(|i| {
                    let dist = ((x[0] - m2.centres[i][0]).powi(2)
                        + (x[1] - m2.centres[i][1]).powi(2))
                    .sqrt();
                    m2.weights[i] * (-((0.8326 / m2.spreads[i]) * dist).powi(2)).exp()
                })
                .sum::<f64>();
        assert!((m2.eval(&x) - by_hand).abs() < 1e-14);
        assert_eq!(m2.parameter_count(), 1 + 2 * 4);
        let json = serde_json::to_string(&m2).expect("json");
        assert!(json.starts_with("{\"centres\":[[1.0,2.0],"), "{json}");
        assert!(json.contains("\"spreads\"") && json.contains("\"bias\":0.5"));
        assert_eq!(serde_json::from_str::<Rbf>(&json).expect("back"), m2);
    }

    #[test]
    fn every_strategy_beats_a_linear_fit() {
        let d = design(200, 1);
        let linear = linear_mse(&d);
        for pairs in [
            "centres=random,units=10",
            "centres=ols,units=10",
            "centres=kmeans,units=10",
            "centres=opt,units=5,epochs=20",
            "centres=opt,init=ols,units=5,epochs=20",
        ] {
            let (m, t) = train(&d, pairs, 3);
            assert!(
                t.error < 0.1 * linear,
                "{pairs}: {} vs linear {linear}",
                t.error
            );
            assert_eq!(t.error, mse(&m, &d), "{pairs}");
            // It generalises: fresh rows of the same map.
            let fresh = design(200, 2);
            assert!(mse(&m, &fresh) < 0.2 * linear_mse(&fresh), "{pairs}");
        }
    }

    #[test]
    fn ols_output_layer_is_the_least_squares_one_with_the_bias_first() {
        let d = design(150, 4);
        let (m, t) = train(&d, "units=6", 1);
        assert_eq!(m.units(), 6);
        assert_eq!(t.stop, Stop::EpochLimit);
        assert_eq!(t.history.len(), 6);
        let rows: Vec<f64> = (0..d.len())
            .flat_map(|r| [d.x[(r, 0)], d.x[(r, 1)]])
            .collect();
        let rows = Rows { x: &rows, d: 2 };
        let ls = output_layer(&rows, &d, m.centres.clone(), m.spreads.clone()).expect("ls");
        assert!((ls.bias - m.bias).abs() < 1e-9, "{} {}", ls.bias, m.bias);
        for (a, b) in ls.weights.iter().zip(&m.weights) {
            assert!((a - b).abs() < 1e-9, "{:?} {:?}", ls.weights, m.weights);
        }
        // The last growth step's MSE (from the ERRs) is the model's MSE.
        assert!((t.history[5] - t.error).abs() < 1e-12);
        // Centres are training rows.
        for c in &m.centres {
            assert!((0..d.len()).any(|r| d.x[(r, 0)] == c[0] && d.x[(r, 1)] == c[1]));
        }
    }

    #[test]
    fn three_and_five_units_are_one_setting_each() {
        let d = design(120, 5);
        for c in ["random", "ols", "kmeans", "opt"] {
            for k in [3, 5] {
                let (m, _) = train(&d, &format!("centres={c},units={k},epochs=3"), 1);
                assert_eq!(m.units(), k, "{c}");
                assert_eq!(m.spreads.len(), k);
                assert_eq!(m.weights.len(), k);
            }
        }
    }

    #[test]
    fn growth_stops_at_the_goal() {
        let d = design(200, 6);
        for c in ["ols", "random", "kmeans"] {
            let (m, t) = train(&d, &format!("centres={c},units=30,goal=0.002"), 7);
            assert_eq!(t.stop, Stop::Goal, "{c}: {t:?}");
            assert!(t.error <= 0.002, "{c}: {}", t.error);
            assert_eq!(t.epochs, m.units(), "{c}");
            assert_eq!(t.history.len(), m.units(), "{c}");
            assert!(m.units() > 1 && m.units() < 30, "{c}: {}", m.units());
            // One unit fewer had not reached the goal.
            assert!(t.history[m.units() - 2] > 0.002, "{c}: {:?}", t.history);
            // A goal out of reach stops at the unit limit.
            let (m, t) = train(&d, &format!("centres={c},units=3,goal=1e-9"), 7);
            assert_eq!((t.stop, m.units()), (Stop::EpochLimit, 3), "{c}");
        }
    }

    #[test]
    fn the_seed_decides_random_and_kmeans_centres() {
        let d = design(150, 8);
        for c in ["random", "kmeans", "opt"] {
            let spec = format!("centres={c},units=5,epochs=5");
            let (a, ta) = train(&d, &spec, 11);
            let (b, tb) = train(&d, &spec, 11);
            assert_eq!(a, b, "{c}");
            assert_eq!(ta, tb, "{c}");
            let bits = |m: &Rbf| -> Vec<u64> { pack(m).iter().map(|v| v.to_bits()).collect() };
            assert_eq!(bits(&a), bits(&b), "{c}");
            let (e, _) = train(&d, &spec, 12);
            assert_ne!(a.centres, e.centres, "{c}");
        }
    }

    #[test]
    fn opt_lowers_the_error_of_its_start() {
        let d = design(150, 9);
        for init in ["kmeans", "ols"] {
            let (start, ts) = train(&d, &format!("centres={init},units=4"), 2);
            let (m, t) = train(&d, &format!("centres=opt,init={init},units=4,epochs=15"), 2);
            assert!(
                t.error < 0.5 * ts.error,
                "{init}: {} vs start {}",
                t.error,
                ts.error
            );
            assert!(t.epochs >= 1 && t.epochs <= 15);
            assert_eq!(t.history.len(), t.epochs);
            assert!(t.history.windows(2).all(|w| w[1] < w[0]), "{:?}", t.history);
            assert!(m.spreads.iter().all(|&s| s > 0.0));
            assert_ne!(m.spreads, start.spreads);
            assert!(matches!(t.stop, Stop::EpochLimit | Stop::NoImprovement));
        }
        // Seven regressors, ten units from k-means: a unit's columns fade as its weight nears
        // 0; the scaling keeps every epoch making progress (this once stopped after one).
        let mut rng = Rng::new(3);
        let x = DMatrix::from_fn(300, 7, |_, _| rng.range(-1.0, 1.0));
        let y = DVector::from_fn(300, |r, _| {
            (2.0 * x[(r, 0)]).sin() * x[(r, 3)] + 0.3 * x[(r, 1)]
        });
        let wide = Design {
            x,
            y,
            rows: (0..300).collect(),
        };
        let (_, ts) = train(&wide, "centres=kmeans", 1);
        let (_, t) = train(&wide, "centres=opt,epochs=6", 1);
        assert_eq!((t.stop, t.epochs), (Stop::EpochLimit, 6), "{t:?}");
        assert!(
            t.error < 0.5 * ts.error,
            "{} vs start {}",
            t.error,
            ts.error
        );
        // A goal stops it.
        let (_, t) = train(&d, "centres=opt,units=4,epochs=100,goal=0.003", 2);
        assert_eq!(t.stop, Stop::Goal, "{t:?}");
        assert!(t.error <= 0.003 && t.epochs < 100);
    }

    #[test]
    fn the_jacobian_matches_finite_differences() {
        let d = design(20, 10);
        let rows: Vec<f64> = (0..d.len())
            .flat_map(|r| [d.x[(r, 0)], d.x[(r, 1)]])
            .collect();
        let rows = Rows { x: &rows, d: 2 };
        let m = Rbf {
            centres: vec![vec![0.1, -0.2], vec![0.5, 0.4]],
            spreads: vec![0.8, 1.3],
            weights: vec![1.5, -0.7],
            bias: 0.2,
        };
        let j = jacobian(&m, &rows);
        let t = pack(&m);
        for p in 0..t.len() {
            let h = 1e-6;
            let (mut up, mut dn) = (t.clone(), t.clone());
            up[p] += h;
            dn[p] -= h;
            let (mu, md) = (unpack(&up, 2, 2), unpack(&dn, 2, 2));
            for r in 0..rows.len() {
                let fd = (mu.eval(rows.row(r)) - md.eval(rows.row(r))) / (2.0 * h);
                assert!(
                    (fd - j[(r, p)]).abs() < 1e-7,
                    "param {p} row {r}: {fd} {}",
                    j[(r, p)]
                );
            }
        }
    }

    #[test]
    fn options_have_defaults_and_are_checked() {
        assert_eq!(options(""), RbfOptions::default());
        let o = options("centres=opt,init=ols,units=3,spread=0.5,goal=0.01,epochs=7,tol=1e-6");
        assert_eq!(
            o,
            RbfOptions {
                centres: Centres::Opt,
                units: 3,
                spread: 0.5,
                goal: 0.01,
                init: Start::Ols,
                epochs: 7,
                tol: 1e-6,
            }
        );
        for bad in [
            "spread=0",
            "spread=-1",
            "units=0",
            "centres=grid",
            "goal=-1",
            "tol=1",
        ] {
            let (k, v) = bad.split_once('=').expect("k=v");
            let keys = Keys {
                spec: format!("rbf:{bad}"),
                pairs: vec![(k.into(), v.into())],
            };
            let e = RbfOptions::parse(&keys).expect_err(bad);
            assert!(e.0.contains(bad), "{bad}: {e}");
            assert!(KEYS.contains(&k));
        }
    }

    #[test]
    fn bad_designs_are_refused_in_words() {
        let d = design(5, 1);
        let mut quiet = Quiet;
        let mut ctx = Context::new(1, &mut quiet);
        let e = fit(&d, &options("units=5"), &mut ctx).expect_err("rows");
        assert!(
            e.0.contains("5 training rows are too few for 5 units"),
            "{e}"
        );
        let mut nan = design(30, 1);
        nan.x[(7, 1)] = f64::NAN;
        let e = fit(&nan, &options("units=3"), &mut ctx).expect_err("nan");
        assert!(e.0.contains("regressor 1 of training row 7"), "{e}");
        let bad = RbfOptions {
            spread: 0.0,
            ..RbfOptions::default()
        };
        let e = fit(&design(30, 1), &bad, &mut ctx).expect_err("spread");
        assert!(e.0.contains("spread=0"), "{e}");
        // Fewer distinct regressor vectors than units.
        let mut same = design(30, 1);
        for r in 0..30 {
            same.x[(r, 0)] = (r % 2) as f64;
            same.x[(r, 1)] = 0.0;
        }
        for c in ["random", "kmeans"] {
            let e = fit(&same, &options(&format!("centres={c},units=3")), &mut ctx)
                .expect_err("distinct");
            assert!(e.0.contains("only 2 distinct"), "{c}: {e}");
        }
        // OLS skips the repeated rows and stops at what they can explain.
        let (m, _) = fit(&same, &options("units=3"), &mut ctx).expect("ols");
        assert!(m.units() <= 2);
        let e = fit(&same, &options("centres=opt,units=3"), &mut ctx).expect_err("opt");
        assert!(e.0.contains("only 2 distinct"), "{e}");
    }
}
