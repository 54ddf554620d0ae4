//! Prediction-error machinery shared by ARMAX and OE: the one-step prediction errors of a
//! polynomial model and their exact analytic Jacobian, Householder least squares, a
//! Levenberg-Marquardt minimiser of the sum of squared prediction errors, and the
//! stabilisation of the C and F polynomials.
//!
//! Model (see [`crate::model`]): `A y(t) = B/F u(t-nk) + C e(t)`, so the prediction error is
//! `e(t) = (A y(t) - w(t)) / C` with the simulated input part `w = B/F u(t-nk)`.
//! Parameters are ordered a, b, c, f (the order of [`LinearModel`]'s covariance).
//!
//! Conventions, identical for the cost, the Jacobian, ELS and [`prediction_errors`]:
//! - every segment restarts: with `m` the longest lag, the first `m` samples of each segment
//!   only feed regressors; `e` is computed (and enters the cost) from sample `m` on, with
//!   `e = 0` and zero gradients before it;
//! - with an F polynomial (OE), the simulated output `w` is initialised to the measured `y`
//!   over those first `m` samples (fixed initial conditions, no gradient);
//! - the Jacobian `J = de/dtheta` is exact for these conventions: the raw regressor of each
//!   parameter filtered by `1/F` (b and f parameters) and by `1/C` (all), with zero initial
//!   state at each segment's sample `m`.
//!
//! Levenberg-Marquardt: each iteration takes the Householder QR of `J` once; trial steps
//! solve `min |R d + Q'e|^2 + lambda |D d|^2` (D = the largest column norms of J seen, i.e.
//! Marquardt's scale-invariant damping) by a small QR of `[R; sqrt(lambda) D]`. A trial whose C
//! or F has a root on or outside the unit circle has those roots reflected to `1/conj(z)`
//! (and radii above [`MAX_ROOT_RADIUS`] pulled in) before its cost is evaluated; it is taken
//! only if the cost decreases, otherwise lambda grows ten-fold (a shorter step). Converged
//! when the Gauss-Newton decrement `|Q'e|^2` (the gradient in the metric of `J'J`) falls below
//! `1e-12` of the cost, when an accepted step lowers the cost by less than `1e-12`
//! relatively, or when no step lowers it (lambda > 1e16). The descent is monotone, so the
//! result is never worse than the start; after [`MAX_LM_ITERATIONS`] the best point is kept
//! and the report says it did not converge. Covariance `sigma^2 (J'J)^-1 = sigma^2 R^-1 R^-T`
//! from the QR at the optimum (none when J is rank deficient there), with
//! `sigma^2 = SSE / (N - p)`.

use super::IdentifyError;
use crate::data::Dataset;
use crate::model::LinearModel;
use nalgebra::Complex;

/// Roots of C and F are kept at most this far from the origin (strictly inside the circle).
pub const MAX_ROOT_RADIUS: f64 = 0.9999;

/// Iteration limit of the Levenberg-Marquardt minimiser.
pub const MAX_LM_ITERATIONS: usize = 100;

/// How an iterative fit ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// `els`, `pem` (Levenberg-Marquardt) or `ls` (a linear problem solved at once).
    pub method: &'static str,
    /// Iterations taken (ELS regressions, or Levenberg-Marquardt Jacobian evaluations).
    pub iterations: usize,
    /// Whether the convergence criterion was met.
    pub converged: bool,
    /// Sum of squared one-step prediction errors at the estimate.
    pub sse: f64,
    /// Number of prediction errors in the cost.
    pub samples: usize,
    /// Why it stopped, in words.
    pub note: String,
}

/// Polynomial orders of a model `A y = B/F u(t-nk) + C e`, internal form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Structure {
    pub na: usize,
    pub nb: usize,
    pub nc: usize,
    pub nf: usize,
    pub nk: usize,
}

/// Orders above this are refused (they would only ever be a typing error).
pub(crate) const MAX_ORDER: usize = 100;

impl Structure {
    /// Number of parameters.
    pub fn params(&self) -> usize {
        self.na + self.nb + self.nc + self.nf
    }

    /// The longest lag any regressor reaches back.
    pub fn max_lag(&self) -> usize {
        let input = if self.nb == 0 {
            0
        } else {
            self.nk.saturating_add(self.nb - 1)
        };
        self.na.max(input).max(self.nc).max(self.nf)
    }

    /// Name of parameter `j` in the order a, b, c, f.
    pub fn name(&self, j: usize) -> String {
        let groups = [
            ("a", self.na),
            ("b", self.nb),
            ("c", self.nc),
            ("f", self.nf),
        ];
        let mut k = j;
        for (prefix, n) in groups {
            if k < n {
                return format!("{prefix}{}", k + 1);
            }
            k -= n;
        }
        format!("parameter {j}")
    }

    /// Index ranges of the a, b, c, f parameters in theta.
    pub fn ranges(&self) -> [std::ops::Range<usize>; 4] {
        let (a, b, c) = (self.na, self.na + self.nb, self.na + self.nb + self.nc);
        [0..a, a..b, b..c, c..self.params()]
    }
}

/// Checks data and orders; returns the number of prediction errors in the cost.
pub(crate) fn check(data: &Dataset, st: &Structure, what: &str) -> Result<usize, IdentifyError> {
    for (name, n) in [("na", st.na), ("nb", st.nb), ("nc", st.nc), ("nf", st.nf)] {
        if n > MAX_ORDER {
            return Err(IdentifyError(format!(
                "{what}: {name} = {n} is above the supported maximum {MAX_ORDER}"
            )));
        }
    }
    if st.nb == 0 {
        return Err(IdentifyError(format!(
            "{what}: nb = 0 leaves no input in the model; use nb >= 1"
        )));
    }
    if data.u.len() != data.y.len() {
        return Err(IdentifyError(format!(
            "{what}: the input has {} samples, the output {}",
            data.u.len(),
            data.y.len()
        )));
    }
    let m = st.max_lag();
    let mut usable = 0usize;
    let mut last_end = 0usize;
    for seg in &data.segments {
        if seg.start > seg.end || seg.end > data.len() || seg.start < last_end {
            return Err(IdentifyError(format!(
                "{what}: segment {}..{} does not lie in order within the {} samples",
                seg.start,
                seg.end,
                data.len()
            )));
        }
        last_end = seg.end;
        if let Some(i) = seg
            .clone()
            .find(|&i| !(data.u[i].is_finite() && data.y[i].is_finite()))
        {
            return Err(IdentifyError(format!("{what}: sample {i} is not finite")));
        }
        usable += seg.len().saturating_sub(m);
    }
    let p = st.params();
    if usable <= 2 * p {
        return Err(IdentifyError(format!(
            "{what}: too little data: {usable} usable samples (each of the {} segments loses its first {m}) \
             for {p} parameters; need more than {}",
            data.segments.len(),
            2 * p
        )));
    }
    Ok(usable)
}

/// The segments with their first sample in the cost (`start + m`), skipping short ones.
fn active_segments<'a>(
    data: &'a Dataset,
    m: usize,
) -> impl Iterator<Item = (usize, usize, usize)> + 'a {
    data.segments
        .iter()
        .filter(move |s| s.len() > m)
        .map(move |s| (s.start, s.start + m, s.end))
}

/// In-place recursion `x(i) -= sum_k coef[k] x(i-1-k)` over one segment's rows (zero before).
fn filter_in_place(x: &mut [f64], coef: &[f64]) {
    if coef.is_empty() {
        return;
    }
    for i in 0..x.len() {
        let mut acc = x[i];
        for (k, &c) in coef.iter().enumerate().take(i) {
            acc -= c * x[i - 1 - k];
        }
        x[i] = acc;
    }
}

/// Prediction errors at `theta` into `e` (`n` rows, segment after segment) and, if asked, the
/// Jacobian `de/dtheta` column-major (`n` x p) into `jac`. Returns the sum of squares.
pub(crate) fn evaluate(
    data: &Dataset,
    st: &Structure,
    theta: &[f64],
    n: usize,
    e: &mut Vec<f64>,
    jac: Option<&mut Vec<f64>>,
) -> f64 {
    let [ra, rb, rc, rf] = st.ranges();
    let (a, b, c, f) = (
        &theta[ra.clone()],
        &theta[rb.clone()],
        &theta[rc.clone()],
        &theta[rf.clone()],
    );
    let (nk, m) = (st.nk, st.max_lag());
    e.clear();
    e.resize(n, 0.0);
    let mut w: Vec<f64> = Vec::new();
    let mut row0 = 0usize;
    let mut segments = Vec::new();
    for (s, t0, end) in active_segments(data, m) {
        let (u, y) = (&data.u[s..end], &data.y[s..end]);
        let off = t0 - s;
        if !f.is_empty() {
            w.clear();
            w.extend_from_slice(&y[..off]);
        }
        for t in off..y.len() {
            let mut wt = 0.0;
            for (i, &bi) in b.iter().enumerate() {
                wt += bi * u[t - nk - i];
            }
            if !f.is_empty() {
                for (j, &fj) in f.iter().enumerate() {
                    wt -= fj * w[t - 1 - j];
                }
                w.push(wt);
            }
            let mut v = y[t] - wt;
            for (i, &ai) in a.iter().enumerate() {
                v += ai * y[t - 1 - i];
            }
            let r = row0 + t - off;
            for (k, &ck) in c.iter().enumerate() {
                if t - off > k {
                    v -= ck * e[r - 1 - k];
                }
            }
            e[r] = v;
        }
        if jac.is_some() && !f.is_empty() {
            // Keep the simulated output of this segment for the f columns.
            segments.push((s, t0, end, row0, std::mem::take(&mut w)));
        } else {
            segments.push((s, t0, end, row0, Vec::new()));
        }
        row0 += end - t0;
    }
    let sse = e.iter().map(|v| v * v).sum();
    let Some(jac) = jac else { return sse };
    let p = st.params();
    jac.clear();
    jac.resize(n * p, 0.0);
    for (s, t0, end, row0, w) in &segments {
        let (s, t0, end, row0) = (*s, *t0, *end, *row0);
        let len = end - t0;
        for j in 0..p {
            let col = &mut jac[j * n + row0..j * n + row0 + len];
            if ra.contains(&j) {
                let i = j - ra.start;
                for (r, x) in col.iter_mut().enumerate() {
                    *x = data.y[t0 + r - 1 - i];
                }
            } else if rb.contains(&j) {
                let i = j - rb.start;
                for (r, x) in col.iter_mut().enumerate() {
                    *x = -data.u[t0 + r - nk - i];
                }
                filter_in_place(col, f);
            } else if rc.contains(&j) {
                let k = j - rc.start;
                for (r, x) in col.iter_mut().enumerate() {
                    *x = if r > k { -e[row0 + r - 1 - k] } else { 0.0 };
                }
            } else {
                let i = j - rf.start;
                for (r, x) in col.iter_mut().enumerate() {
                    *x = w[t0 - s + r - 1 - i];
                }
                filter_in_place(col, f);
            }
            filter_in_place(col, c);
        }
    }
    sse
}

/// The one-step prediction errors of `model` on `data` under the conventions of this module
/// (first `max_lag` samples of each segment skipped, `e = 0` before), segment after segment.
pub fn prediction_errors(data: &Dataset, model: &LinearModel) -> Result<Vec<f64>, IdentifyError> {
    let st = Structure {
        na: model.a.len(),
        nb: model.b.len(),
        nc: model.c.len(),
        nf: model.f.len(),
        nk: model.orders.nk,
    };
    let n = check(data, &st, "prediction errors")?;
    let theta: Vec<f64> = model
        .a
        .iter()
        .chain(&model.b)
        .chain(&model.c)
        .chain(&model.f)
        .copied()
        .collect();
    let mut e = Vec::new();
    evaluate(data, &st, &theta, n, &mut e, None);
    Ok(e)
}

/// Householder QR of the column-major `n` x `p` matrix `a` in place (R in its upper triangle),
/// applying `Q'` to `rhs` (length `n`). Returns the column norms of the original matrix.
pub(crate) fn householder(a: &mut [f64], n: usize, p: usize, rhs: &mut [f64]) -> Vec<f64> {
    let norms: Vec<f64> = (0..p)
        .map(|j| {
            a[j * n..(j + 1) * n]
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    for k in 0..p.min(n) {
        let (head, tail) = a.split_at_mut((k + 1) * n);
        let v = &mut head[k * n + k..(k + 1) * n];
        let x0 = v[0];
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 || !norm.is_finite() {
            continue;
        }
        let alpha = if x0 >= 0.0 { -norm } else { norm };
        v[0] = x0 - alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            v[0] = alpha;
            continue;
        }
        let beta = 2.0 / vv;
        for j in 0..p - k - 1 {
            let col = &mut tail[j * n + k..(j + 1) * n];
            let s: f64 = v.iter().zip(col.iter()).map(|(a, b)| a * b).sum();
            let s = beta * s;
            for (x, vi) in col.iter_mut().zip(v.iter()) {
                *x -= s * vi;
            }
        }
        let r = &mut rhs[k..n];
        let s: f64 = beta * v.iter().zip(r.iter()).map(|(a, b)| a * b).sum::<f64>();
        for (x, vi) in r.iter_mut().zip(v.iter()) {
            *x -= s * vi;
        }
        v[0] = alpha;
        for x in v.iter_mut().skip(1) {
            *x = 0.0;
        }
    }
    norms
}

/// The p x p upper-triangular R (column-major) from a factored `n` x `p` matrix.
fn take_r(a: &[f64], n: usize, p: usize) -> Vec<f64> {
    let mut r = vec![0.0; p * p];
    for j in 0..p {
        for i in 0..=j.min(n.saturating_sub(1)) {
            r[j * p + i] = a[j * n + i];
        }
    }
    r
}

/// Solves `R x = q` by back-substitution (R column-major p x p); `None` on a zero pivot.
fn back_substitute(r: &[f64], p: usize, q: &[f64]) -> Option<Vec<f64>> {
    let mut x = q[..p].to_vec();
    for i in (0..p).rev() {
        let d = r[i * p + i];
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        let mut acc = x[i];
        for j in i + 1..p {
            acc -= r[j * p + i] * x[j];
        }
        x[i] = acc / d;
    }
    Some(x)
}

/// Whether R has a (numerically) dependent column: `|R_jj| <= 1e-10 |J_j|` or a zero column.
fn dependent_column(r: &[f64], p: usize, norms: &[f64]) -> Option<usize> {
    (0..p).find(|&j| !(norms[j] > 0.0 && r[j * p + j].abs() > 1e-10 * norms[j]))
}

/// A least-squares solution with its triangular factor.
pub(crate) struct LsSolution {
    /// Estimate.
    pub theta: Vec<f64>,
    /// R of the regressor matrix (column-major p x p).
    pub r: Vec<f64>,
}

/// `min |A x - b|` for the column-major `n` x `p` regressor matrix `a` (consumed).
pub(crate) fn least_squares(
    mut a: Vec<f64>,
    n: usize,
    p: usize,
    mut b: Vec<f64>,
    name: impl Fn(usize) -> String,
    what: &str,
) -> Result<LsSolution, IdentifyError> {
    if a.iter().chain(&b).any(|v| !v.is_finite()) {
        return Err(IdentifyError(format!(
            "{what}: the regressors are not finite (the data overflow)"
        )));
    }
    let norms = householder(&mut a, n, p, &mut b);
    let r = take_r(&a, n, p);
    if let Some(j) = dependent_column(&r, p, &norms) {
        return Err(IdentifyError(format!(
            "{what}: the regressor of {} is (nearly) a linear combination of the others: the input is not \
             persistently exciting for these orders, the data are constant or noise-free, or the orders are too high",
            name(j)
        )));
    }
    let theta = back_substitute(&r, p, &b)
        .ok_or_else(|| IdentifyError(format!("{what}: the least-squares problem is singular")))?;
    Ok(LsSolution { theta, r })
}

/// `sigma2 (R'R)^-1` as rows, or `None` when R is (nearly) singular.
pub(crate) fn covariance(r: &[f64], p: usize, norms: &[f64], sigma2: f64) -> Option<Vec<Vec<f64>>> {
    if dependent_column(r, p, norms).is_some() || !sigma2.is_finite() {
        return None;
    }
    // R^-1 column by column (upper triangular).
    let mut rinv = vec![0.0; p * p];
    for k in 0..p {
        let mut unit = vec![0.0; p];
        unit[k] = 1.0;
        let x = back_substitute(r, p, &unit)?;
        rinv[k * p..(k + 1) * p].copy_from_slice(&x);
    }
    // cov = sigma2 R^-1 R^-T: cov_ij = sigma2 sum_k Rinv_ik Rinv_jk.
    let cov: Vec<Vec<f64>> = (0..p)
        .map(|i| {
            (0..p)
                .map(|j| {
                    sigma2
                        * (0..p)
                            .map(|k| rinv[k * p + i] * rinv[k * p + j])
                            .sum::<f64>()
                })
                .collect()
        })
        .collect();
    cov.iter().flatten().all(|v| v.is_finite()).then_some(cov)
}

/// Whether every root of `z^n + c1 z^(n-1) + ... + cn` lies strictly inside `radius`
/// (Schur-Cohn / Jury step-down on the scaled polynomial).
pub(crate) fn is_stable(c: &[f64], radius: f64) -> bool {
    let mut a: Vec<f64> = c
        .iter()
        .enumerate()
        .map(|(k, &x)| x / radius.powi(k as i32 + 1))
        .collect();
    while let Some(&k) = a.last() {
        if k.is_nan() || k.abs() >= 1.0 {
            return false;
        }
        let m = a.len();
        let d = 1.0 - k * k;
        a = (0..m - 1).map(|j| (a[j] - k * a[m - 2 - j]) / d).collect();
    }
    true
}

/// Roots of the monic `z^n + c1 z^(n-1) + ... + cn` (Durand-Kerner), `None` if not converged.
fn roots(c: &[f64]) -> Option<Vec<Complex<f64>>> {
    let n = c.len();
    let eval = |z: Complex<f64>| {
        c.iter()
            .fold(Complex::new(1.0, 0.0), |acc, &ck| acc * z + ck)
    };
    match n {
        0 => return Some(Vec::new()),
        1 => return Some(vec![Complex::new(-c[0], 0.0)]),
        _ => {}
    }
    let radius = c[n - 1].abs().powf(1.0 / n as f64).max(0.5);
    let mut z: Vec<Complex<f64>> = (0..n)
        .map(|k| {
            Complex::from_polar(
                radius,
                2.0 * std::f64::consts::PI * k as f64 / n as f64 + 0.4,
            )
        })
        .collect();
    for _ in 0..2000 {
        let mut change = 0.0f64;
        for i in 0..n {
            let mut den = Complex::new(1.0, 0.0);
            for (j, &zj) in z.iter().enumerate() {
                if j != i {
                    den *= z[i] - zj;
                }
            }
            if den.norm() == 0.0 {
                den = Complex::new(1e-12, 0.0);
            }
            let step = eval(z[i]) / den;
            z[i] -= step;
            change = change.max(step.norm() / z[i].norm().max(1.0));
        }
        if !change.is_finite() {
            return None;
        }
        if change < 1e-14 {
            return Some(z);
        }
    }
    None
}

/// Makes `z^n + c1 z^(n-1) + ...` stable in place: roots outside the unit circle are
/// reflected to `1/conj(z)`, and roots with radius above [`MAX_ROOT_RADIUS`] are pulled in to
/// it. Returns whether the coefficients changed.
pub(crate) fn stabilize(c: &mut [f64]) -> bool {
    if c.iter().any(|v| !v.is_finite()) {
        c.iter_mut().for_each(|v| *v = 0.0);
        return true;
    }
    if is_stable(c, MAX_ROOT_RADIUS) {
        return false;
    }
    let pull = MAX_ROOT_RADIUS * (1.0 - 1e-6);
    if let Some(rs) = roots(c) {
        let moved: Vec<Complex<f64>> = rs
            .into_iter()
            .map(|z| {
                let z = if z.norm() > 1.0 {
                    Complex::new(1.0, 0.0) / z.conj()
                } else {
                    z
                };
                if z.norm() >= pull {
                    z * (pull / z.norm())
                } else {
                    z
                }
            })
            .collect();
        let mut poly = vec![Complex::new(1.0, 0.0)];
        for z in moved {
            let mut next = vec![Complex::new(0.0, 0.0); poly.len() + 1];
            for (i, &pc) in poly.iter().enumerate() {
                next[i] += pc;
                next[i + 1] -= pc * z;
            }
            poly = next;
        }
        let candidate: Vec<f64> = poly[1..].iter().map(|z| z.re).collect();
        if is_stable(&candidate, 1.0) && candidate.iter().all(|v| v.is_finite()) {
            c.copy_from_slice(&candidate);
            return true;
        }
    }
    // Root finding failed: shrink all roots radially until the polynomial is stable.
    for _ in 0..10_000 {
        for (k, v) in c.iter_mut().enumerate() {
            *v *= 0.9f64.powi(k as i32 + 1);
        }
        if is_stable(c, MAX_ROOT_RADIUS) {
            return true;
        }
    }
    c.iter_mut().for_each(|v| *v = 0.0);
    true
}

/// Stabilises the C and F parts of theta; returns whether anything changed.
pub(crate) fn stabilize_theta(st: &Structure, theta: &mut [f64]) -> bool {
    let [_, _, rc, rf] = st.ranges();
    let changed_c = stabilize(&mut theta[rc]);
    let changed_f = stabilize(&mut theta[rf]);
    changed_c || changed_f
}

/// Outcome of a minimisation: the estimate, its cost, covariance and report.
pub(crate) struct Estimate {
    /// Parameters in the order a, b, c, f.
    pub theta: Vec<f64>,
    /// `sigma^2 (J'J)^-1`, if J has full rank.
    pub covariance: Option<Vec<Vec<f64>>>,
    /// SSE / (N - p).
    pub noise_variance: f64,
    /// How it went.
    pub report: Report,
}

/// Minimises the sum of squared prediction errors by Levenberg-Marquardt from `theta0`.
pub(crate) fn minimise(
    data: &Dataset,
    st: &Structure,
    theta0: &[f64],
    n: usize,
    what: &str,
) -> Result<Estimate, IdentifyError> {
    let p = st.params();
    let mut theta = theta0.to_vec();
    stabilize_theta(st, &mut theta);
    let (mut e, mut jac, mut trial_e) = (Vec::new(), Vec::new(), Vec::new());
    let mut sse = evaluate(data, st, &theta, n, &mut e, Some(&mut jac));
    if !sse.is_finite() {
        return Err(IdentifyError(format!(
            "{what}: the prediction errors at the start are not finite"
        )));
    }
    let mut lambda: f64 = 1e-3;
    let mut scale = vec![0.0f64; p];
    let (mut iterations, mut converged) = (0usize, false);
    let mut note =
        format!("no convergence in {MAX_LM_ITERATIONS} iterations; the best point is kept");
    let mut stacked = vec![0.0; 2 * p * p];
    'outer: while iterations < MAX_LM_ITERATIONS {
        iterations += 1;
        let mut q = e.clone();
        let norms = householder(&mut jac, n, p, &mut q);
        let r = take_r(&jac, n, p);
        let biggest = norms.iter().cloned().fold(0.0, f64::max);
        for (d, &c) in scale.iter_mut().zip(&norms) {
            *d = d.max(c).max(1e-8 * biggest).max(f64::MIN_POSITIVE);
        }
        let decrement: f64 = q[..p].iter().map(|v| v * v).sum();
        if sse == 0.0 || decrement <= 1e-12 * sse {
            converged = true;
            note = format!(
                "Gauss-Newton decrement {:.1e} of the cost",
                if sse > 0.0 { decrement / sse } else { 0.0 }
            );
            break;
        }
        loop {
            // Trial step: min |R d + q|^2 + lambda |D d|^2 via QR of [R; sqrt(lambda) D].
            let m = 2 * p;
            stacked.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..p {
                stacked[j * m..j * m + p].copy_from_slice(&r[j * p..(j + 1) * p]);
                stacked[j * m + p + j] = lambda.sqrt() * scale[j];
            }
            let mut rhs: Vec<f64> = q[..p]
                .iter()
                .map(|v| -v)
                .chain(std::iter::repeat_n(0.0, p))
                .collect();
            householder(&mut stacked, m, p, &mut rhs);
            let small = take_r(&stacked, m, p);
            let step = back_substitute(&small, p, &rhs);
            let mut trial: Vec<f64> = match step {
                Some(d) => theta.iter().zip(&d).map(|(t, d)| t + d).collect(),
                None => theta.clone(),
            };
            stabilize_theta(st, &mut trial);
            let trial_sse = evaluate(data, st, &trial, n, &mut trial_e, None);
            if trial_sse.is_finite() && trial_sse < sse {
                let relative = (sse - trial_sse) / sse;
                theta = trial;
                sse = evaluate(data, st, &theta, n, &mut e, Some(&mut jac));
                lambda = (lambda * 0.1).max(1e-12);
                if relative < 1e-12 {
                    converged = true;
                    note = format!("relative cost decrease {relative:.1e}");
                    break 'outer;
                }
                break;
            }
            lambda *= 10.0;
            if lambda > 1e16 {
                converged = true;
                note = "no step lowers the cost further".to_owned();
                break 'outer;
            }
        }
    }
    // Covariance from the QR of J at the final point (J is current: it was evaluated there).
    let (mut jac_final, mut e_final) = (Vec::new(), Vec::new());
    let sse = evaluate(data, st, &theta, n, &mut e_final, Some(&mut jac_final));
    let norms = householder(&mut jac_final, n, p, &mut e_final);
    let r = take_r(&jac_final, n, p);
    let noise_variance = sse / (n - p) as f64;
    if !(noise_variance.is_finite() && theta.iter().all(|v| v.is_finite())) {
        return Err(IdentifyError(format!("{what}: the estimate is not finite")));
    }
    let covariance = covariance(&r, p, &norms, noise_variance);
    let report = Report {
        method: "pem",
        iterations,
        converged,
        sse,
        samples: n,
        note,
    };
    Ok(Estimate {
        theta,
        covariance,
        noise_variance,
        report,
    })
}

/// Column-major regressors `[-y(t-1..na), u(t-nk..), extra(t-1..nx)]` and target `y(t)` over
/// the cost's rows (first `m` samples of each segment skipped). `extra` is indexed like the
/// prediction errors (rows), with zeros before each segment's first row.
pub(crate) fn regressors(
    data: &Dataset,
    na: usize,
    nb: usize,
    nk: usize,
    m: usize,
    n: usize,
    extra: Option<(&[f64], usize)>,
) -> (Vec<f64>, Vec<f64>) {
    let nx = extra.map_or(0, |(_, k)| k);
    let p = na + nb + nx;
    let mut a = vec![0.0; n * p];
    let mut target = Vec::with_capacity(n);
    let mut row0 = 0;
    for (_, t0, end) in active_segments(data, m) {
        for t in t0..end {
            let r = row0 + t - t0;
            for i in 0..na {
                a[i * n + r] = -data.y[t - 1 - i];
            }
            for i in 0..nb {
                a[(na + i) * n + r] = data.u[t - nk - i];
            }
            if let Some((x, k)) = extra {
                for i in 0..k {
                    a[(na + nb + i) * n + r] = if t - t0 > i { x[r - 1 - i] } else { 0.0 };
                }
            }
            target.push(data.y[t]);
        }
        row0 += end - t0;
    }
    (a, target)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, binary, simulate};

    #[test]
    fn stability_test_and_reflection() {
        assert!(is_stable(&[-0.5], 1.0));
        assert!(!is_stable(&[-1.5], 1.0));
        // z^2 - 1.5 z + 0.7: complex pair of radius sqrt(0.7).
        assert!(is_stable(&[-1.5, 0.7], 1.0));
        assert!(!is_stable(&[-1.5, 0.7], 0.8));
        // (z - 2)(z - 0.5) = z^2 - 2.5 z + 1: reflect 2 -> 0.5, giving (z - 0.5)^2.
        let mut c = vec![-2.5, 1.0];
        assert!(stabilize(&mut c));
        assert!(
            (c[0] + 1.0).abs() < 1e-9 && (c[1] - 0.25).abs() < 1e-9,
            "{c:?}"
        );
        // A complex pair outside: radius 1.25 -> 0.8.
        let mut c = vec![-2.0 * 1.25 * 0.6, 1.25 * 1.25];
        assert!(stabilize(&mut c));
        assert!((c[1] - 0.64).abs() < 1e-9 && is_stable(&c, 1.0), "{c:?}");
        let mut c = vec![0.3, -0.1];
        assert!(!stabilize(&mut c));
        let mut c = vec![-1.0];
        assert!(stabilize(&mut c) && is_stable(&c, 1.0));
        let mut c = vec![f64::NAN, 1.0];
        assert!(stabilize(&mut c) && c == vec![0.0, 0.0]);
        let mut c: Vec<f64> = (0..12).map(|k| 3.0 * (-1.0f64).powi(k)).collect();
        assert!(stabilize(&mut c) && is_stable(&c, 1.0));
    }

    #[test]
    fn least_squares_matches_the_normal_equations() {
        let n = 50;
        let mut rng = Rng::from_state(7);
        let x: Vec<f64> = (0..2 * n).map(|_| rng.normal()).collect();
        let b: Vec<f64> = (0..n)
            .map(|i| 2.0 * x[i] - 0.5 * x[n + i] + 0.01 * rng.normal())
            .collect();
        let sol =
            least_squares(x.clone(), n, 2, b.clone(), |j| format!("x{j}"), "test").expect("ls");
        let (s11, s12, s22) = (0..n).fold((0.0, 0.0, 0.0), |(a, b, c), i| {
            (
                a + x[i] * x[i],
                b + x[i] * x[n + i],
                c + x[n + i] * x[n + i],
            )
        });
        let (g1, g2) = (0..n).fold((0.0, 0.0), |(a, c), i| {
            (a + x[i] * b[i], c + x[n + i] * b[i])
        });
        let det = s11 * s22 - s12 * s12;
        let expect = [(s22 * g1 - s12 * g2) / det, (s11 * g2 - s12 * g1) / det];
        assert!(
            (sol.theta[0] - expect[0]).abs() < 1e-12 && (sol.theta[1] - expect[1]).abs() < 1e-12
        );
        let mut dependent = x.clone();
        dependent[n..].copy_from_slice(&x[..n]);
        let err = least_squares(dependent, n, 2, b, |j| format!("x{j}"), "test")
            .err()
            .expect("rank");
        assert!(err.0.contains("linear combination"), "{err}");
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let mut rng = Rng::from_state(3);
        let u = binary(&mut rng, 300, 3);
        let noise: Vec<f64> = (0..300).map(|_| 0.1 * rng.normal()).collect();
        let y = simulate(&[-1.2, 0.5], &[1.0, 0.4], &[0.3], &[0.2], 1, &u, &noise);
        let mut data = Dataset::new(u, y).expect("data");
        data.segments = vec![0..140, 140..300];
        let st = Structure {
            na: 2,
            nb: 2,
            nc: 1,
            nf: 1,
            nk: 1,
        };
        let n = check(&data, &st, "test").expect("check");
        let theta = vec![-1.1, 0.45, 0.9, 0.5, 0.25, 0.15];
        let (mut e, mut jac) = (Vec::new(), Vec::new());
        evaluate(&data, &st, &theta, n, &mut e, Some(&mut jac));
        for j in 0..st.params() {
            let h = 1e-6;
            let (mut tp, mut tm) = (theta.clone(), theta.clone());
            tp[j] += h;
            tm[j] -= h;
            let (mut ep, mut em) = (Vec::new(), Vec::new());
            evaluate(&data, &st, &tp, n, &mut ep, None);
            evaluate(&data, &st, &tm, n, &mut em, None);
            for r in 0..n {
                let fd = (ep[r] - em[r]) / (2.0 * h);
                assert!(
                    (fd - jac[j * n + r]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{} row {r}: {fd} vs {}",
                    st.name(j),
                    jac[j * n + r]
                );
            }
        }
    }
}
