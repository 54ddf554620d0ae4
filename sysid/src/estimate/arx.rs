//! ARX models by linear least squares.
//!
//! The model `A(q) y(t) = B(q) u(t - nk) + e(t)` (the convention of [`crate::model`]) is linear
//! in its parameters: `y(t) = phi(t)' theta + e(t)` with
//!
//! ```text
//! phi(t) = [-y(t-1) .. -y(t-na), u(t-nk) .. u(t-nk-nb+1)]     theta = [a1 .. a_na, b1 .. b_nb]
//! ```
//!
//! A row `phi(t)` is formed only for the `t` whose every lag lies inside `t`'s own segment of
//! the [`Dataset`], so no regressor reaches across joined experiments.
//!
//! The least-squares problem `min |Phi theta - Y|` is solved through a Householder QR
//! factorisation of the augmented matrix `[Phi | Y]`, never through the normal equations
//! (which square the condition number). The factorisation is accumulated block by block
//! (`BLOCK` rows at a time are folded into the `(p+1) x (p+1)` triangular factor with
//! Householder reflections, the sequential "tall-skinny QR" of Golub and Van Loan 5.2/12.5),
//! so the regression matrix is never stored and a million samples stay in cache; the block is
//! filled column by column (each column of `Phi` is a shifted copy of `-y` or `u`), and on
//! x86-64 with AVX2 the fold runs 4-wide with the same rounding as the portable code (no fused
//! multiply-add, the same summation order: bitwise the same result). The result is
//!
//! ```text
//! [Phi | Y] = Q [R  z; 0 rho],   theta = R^-1 z (back-substitution),   SSE = rho^2,
//! sigma^2 = SSE / (N - p),       cov(theta) = sigma^2 (R' R)^-1 = sigma^2 R^-1 R^-T
//! ```
//!
//! with the covariance formed from `R^-1` (not from an inverted normal matrix). The singular
//! values of `R` (those of `Phi`) decide rank deficiency with the tolerance
//! `max(N, p) * eps * s_max` (numpy's `matrix_rank` rule); a rank-deficient regression is an
//! error that names the dependent parameters and the likely cause (e.g. a constant input).

use super::IdentifyError;
use crate::data::Dataset;
use crate::model::{LinearModel, ModelKind, Orders};
use nalgebra::{DMatrix, DVector, SVD};

/// Rows folded into the triangular factor at a time (a block of `(p+1) x BLOCK` stays in cache).
const BLOCK: usize = 256;

/// Up to this many columns of `[Phi | Y]` the fold fuses each reflector's application with the
/// next one's dot products (a stack array of dots); wider regressions use plain passes.
const MAX_FUSED: usize = 64;

/// Iteration budget of the small SVD of `R` (it never needs more than a few per singular value).
const SVD_ITERATIONS: usize = 10_000;

/// Components of the null vector at least this large (unit norm) are named as dependent.
const NULL_COMPONENT: f64 = 0.1;

/// A least-squares ARX fit with the figures order selection and diagnostics need.
#[derive(Debug, Clone, PartialEq)]
pub struct ArxFit {
    /// The model: `kind = Arx`, parameters, covariance, noise variance.
    pub model: LinearModel,
    /// Number of regression rows `N` (samples used).
    pub samples: usize,
    /// Sum of squared one-step residuals on those rows.
    pub sse: f64,
    /// Condition number of the regression matrix `s_max / s_min`.
    pub condition: f64,
}

/// The longest lag an ARX structure reaches back: `max(na, nk + nb - 1)` (`na` without B).
pub fn max_lag(orders: Orders) -> usize {
    let input = if orders.nb == 0 {
        0
    } else {
        orders.nk.saturating_add(orders.nb - 1)
    };
    orders.na.max(input)
}

/// `ARX(na=.., nb=.., nk=..)`, the model's name in messages.
pub fn label(orders: Orders) -> String {
    format!("ARX(na={}, nb={}, nk={})", orders.na, orders.nb, orders.nk)
}

/// Names of the parameters in regressor order: `a1 .. a_na, b1 .. b_nb`.
pub fn parameter_names(orders: Orders) -> Vec<String> {
    (1..=orders.na)
        .map(|i| format!("a{i}"))
        .chain((1..=orders.nb).map(|i| format!("b{i}")))
        .collect()
}

/// The times `t` with a regressor when each segment's regression starts `first_lag` samples in.
pub(crate) fn times(data: &Dataset, first_lag: usize) -> impl Iterator<Item = usize> + '_ {
    let n = data.u.len().min(data.y.len());
    data.segments
        .iter()
        .flat_map(move |seg| seg.start.saturating_add(first_lag)..seg.end.min(n))
}

/// Writes `phi(t)` into `out[..na + nb]`; `t` must be at least `max_lag(orders)`.
#[inline]
pub(crate) fn fill_row(data: &Dataset, orders: Orders, t: usize, out: &mut [f64]) {
    let (ya, ub) = out.split_at_mut(orders.na);
    for (i, slot) in ya.iter_mut().enumerate() {
        *slot = -data.y[t - 1 - i];
    }
    for (j, slot) in ub[..orders.nb].iter_mut().enumerate() {
        *slot = data.u[t - orders.nk - j];
    }
}

/// The regression `(Phi, Y)`: one row `phi(t)` per `t` whose lags all lie inside its segment.
pub fn regressors(data: &Dataset, orders: Orders) -> (DMatrix<f64>, DVector<f64>) {
    regressors_from(data, orders, 0)
}

/// As [`regressors`], every segment's rows starting at least `first_lag` samples into it.
pub fn regressors_from(
    data: &Dataset,
    orders: Orders,
    first_lag: usize,
) -> (DMatrix<f64>, DVector<f64>) {
    let first = first_lag.max(max_lag(orders));
    let p = orders.na.saturating_add(orders.nb);
    let rows = times(data, first).count();
    if rows == 0 {
        return (DMatrix::zeros(0, p.min(data.len())), DVector::zeros(0));
    }
    // A row exists, so every lag is shorter than the data and p <= 2 * len.
    let mut phi = DMatrix::zeros(rows, p);
    let mut y = DVector::zeros(rows);
    let mut row = vec![0.0; p];
    for (r, t) in times(data, first).enumerate() {
        fill_row(data, orders, t, &mut row);
        for (c, &v) in row.iter().enumerate() {
            phi[(r, c)] = v;
        }
        y[r] = data.y[t];
    }
    (phi, y)
}

/// Least-squares ARX estimate by Householder QR (see the module notes).
pub fn fit(data: &Dataset, orders: Orders) -> Result<LinearModel, IdentifyError> {
    fit_from(data, orders, 0).map(|f| f.model)
}

/// As [`fit`], on the rows of [`regressors_from`], with the sample count, SSE and condition.
pub fn fit_from(data: &Dataset, orders: Orders, first_lag: usize) -> Result<ArxFit, IdentifyError> {
    let first = first_lag.max(max_lag(orders));
    let tri = factor(data, orders, first)?;
    tri.solve(data, orders, first)
}

/// Checks the orders and the data's shape; the error says what is wrong.
pub(crate) fn check(data: &Dataset, orders: Orders) -> Result<(), IdentifyError> {
    let name = label(orders);
    if orders.nc != 0 || orders.nf != 0 {
        return Err(IdentifyError(format!(
            "{name}: ARX has no C or F polynomial (nc = {}, nf = {} must be 0)",
            orders.nc, orders.nf
        )));
    }
    if orders.na == 0 && orders.nb == 0 {
        return Err(IdentifyError(format!(
            "{name}: na = nb = 0, there is nothing to estimate"
        )));
    }
    if max_lag(orders) >= data.u.len() || orders.na.saturating_add(orders.nb) >= data.u.len() {
        return Err(IdentifyError(format!(
            "{name}: too few samples: {} samples for lags up to {} and {} parameters",
            data.u.len(),
            max_lag(orders),
            orders.na.saturating_add(orders.nb)
        )));
    }
    if data.u.len() != data.y.len() {
        return Err(IdentifyError(format!(
            "{name}: the input has {} samples, the output {}",
            data.u.len(),
            data.y.len()
        )));
    }
    if let Some(seg) = data
        .segments
        .iter()
        .find(|s| s.start > s.end || s.end > data.u.len())
    {
        return Err(IdentifyError(format!(
            "{name}: segment {}..{} does not lie inside the {} samples",
            seg.start,
            seg.end,
            data.u.len()
        )));
    }
    Ok(())
}

/// The triangular factor of `[Phi | Y]` for `orders`, rows from `first` samples into each segment.
pub(crate) fn factor(
    data: &Dataset,
    orders: Orders,
    first: usize,
) -> Result<Triangular, IdentifyError> {
    check(data, orders)?;
    let p = orders.na + orders.nb;
    let rows = times(data, first).count();
    if rows <= p {
        let lag = first;
        return Err(IdentifyError(format!(
            "{}: too few samples: {rows} regression rows (samples at least {lag} into their \
             segment) for {p} parameters; least squares with a noise estimate needs more than {p}",
            label(orders)
        )));
    }
    let mut tri = Triangular::new(p);
    let n = data.u.len().min(data.y.len());
    for seg in &data.segments {
        let mut t = seg.start.saturating_add(first);
        let end = seg.end.min(n);
        while t < end {
            let m = (BLOCK - tri.fill).min(end - t);
            tri.push_rows(data, orders, t, m);
            t += m;
        }
    }
    tri.flush();
    Ok(tri)
}

/// The upper-triangular factor `[R z; 0 rho]` of `[Phi | Y]`, accumulated block by block.
#[derive(Debug, Clone)]
pub(crate) struct Triangular {
    /// Number of parameters `p`.
    p: usize,
    /// `(p+1) x (p+1)`, row-major, upper triangular.
    r: Vec<f64>,
    /// `BLOCK` rows of `[Phi | Y]` not yet folded in, column-major (`p+1` columns of `BLOCK`).
    block: Vec<f64>,
    /// Rows in `block`.
    fill: usize,
    /// Rows folded in or pending.
    rows: usize,
}

impl Triangular {
    /// An empty factor for `p` parameters.
    fn new(p: usize) -> Self {
        let w = p + 1;
        Triangular {
            p,
            r: vec![0.0; w * w],
            block: vec![0.0; w * BLOCK],
            fill: 0,
            rows: 0,
        }
    }

    /// Adds the `m` rows `t0 .. t0 + m` (all inside one segment, lags included, `m` at most
    /// the free rows of the block), column by column: column `i` of `Phi` is a shifted copy
    /// of `-y` or `u`.
    fn push_rows(&mut self, data: &Dataset, orders: Orders, t0: usize, m: usize) {
        let f = self.fill;
        for i in 0..orders.na {
            let src = &data.y[t0 - 1 - i..t0 - 1 - i + m];
            for (d, s) in self.block[i * BLOCK + f..i * BLOCK + f + m]
                .iter_mut()
                .zip(src)
            {
                *d = -s;
            }
        }
        for j in 0..orders.nb {
            let c = orders.na + j;
            let src = &data.u[t0 - orders.nk - j..t0 - orders.nk - j + m];
            self.block[c * BLOCK + f..c * BLOCK + f + m].copy_from_slice(src);
        }
        let c = self.p;
        self.block[c * BLOCK + f..c * BLOCK + f + m].copy_from_slice(&data.y[t0..t0 + m]);
        self.fill += m;
        self.rows += m;
        if self.fill == BLOCK {
            self.flush();
        }
    }

    /// Folds the pending rows into `R` with one Householder reflection per column: the stacked
    /// `[R; block]` becomes `[R'; 0]` (see [`fold`]); on x86-64 with AVX2 the same code is
    /// compiled for 4-wide vectors (no FMA contraction, the same summation order: the result is
    /// bitwise the same either way).
    fn flush(&mut self) {
        let m = self.fill;
        if m == 0 {
            return;
        }
        let w = self.p + 1;
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2 (checked just above), the only requirement of
                // `fold_avx2`.
                unsafe { fold_avx2(&mut self.r, &mut self.block, w, m) };
                self.fill = 0;
                return;
            }
        }
        fold::<Scalar>(&mut self.r, &mut self.block, w, m);
        self.fill = 0;
    }

    /// `R` (p x p) as a matrix.
    fn r_matrix(&self) -> DMatrix<f64> {
        let w = self.p + 1;
        DMatrix::from_fn(
            self.p,
            self.p,
            |i, j| if j >= i { self.r[i * w + j] } else { 0.0 },
        )
    }

    /// Residual sum of squares `rho^2`.
    pub(crate) fn sse(&self) -> f64 {
        let rho = self.r[self.p * (self.p + 2)];
        rho * rho
    }

    /// Number of regression rows.
    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    /// Singular values of `R` (descending) and the right singular vector of the smallest.
    fn singular(&self, name: &str) -> Result<(Vec<f64>, Vec<f64>), IdentifyError> {
        if self.r.iter().any(|v| !v.is_finite()) {
            return Err(IdentifyError(format!(
                "{name}: the least-squares factorisation overflowed (data too large or not finite)"
            )));
        }
        let svd = SVD::try_new(self.r_matrix(), false, true, f64::EPSILON, SVD_ITERATIONS)
            .ok_or_else(|| IdentifyError(format!("{name}: the SVD of R did not converge")))?;
        let s: Vec<f64> = svd.singular_values.iter().copied().collect();
        let null = svd
            .v_t
            .as_ref()
            .map(|vt| vt.row(self.p - 1).iter().copied().collect())
            .unwrap_or_default();
        Ok((s, null))
    }

    /// Whether the regression is rank deficient, and its condition number.
    pub(crate) fn rank_deficient(&self, name: &str) -> Result<(bool, f64), IdentifyError> {
        let (s, _) = self.singular(name)?;
        let (smax, smin) = (
            s.first().copied().unwrap_or(0.0),
            s.last().copied().unwrap_or(0.0),
        );
        let tol = self.rows.max(self.p) as f64 * f64::EPSILON * smax;
        Ok((smax == 0.0 || smin <= tol, smax / smin))
    }

    /// The estimate, its covariance and noise variance; an error if the rank is deficient.
    fn solve(&self, data: &Dataset, orders: Orders, first: usize) -> Result<ArxFit, IdentifyError> {
        let name = label(orders);
        let p = self.p;
        let w = p + 1;
        let (s, null) = self.singular(&name)?;
        let (smax, smin) = (
            s.first().copied().unwrap_or(0.0),
            s.last().copied().unwrap_or(0.0),
        );
        let tol = self.rows.max(p) as f64 * f64::EPSILON * smax;
        if smax == 0.0 {
            return Err(IdentifyError(format!(
                "{name}: every regressor is zero (input and output are zero on the samples used)"
            )));
        }
        if smin <= tol {
            let rank = s.iter().filter(|&&v| v > tol).count();
            return Err(IdentifyError(format!(
                "{name} cannot be estimated: the regressors are linearly dependent (numerical \
                 rank {rank} of {p}, singular values {smax:.3e} .. {smin:.3e}); {}",
                diagnose(data, orders, first, &null)
            )));
        }
        // theta = R^-1 z by back-substitution.
        let mut theta = vec![0.0; p];
        for i in (0..p).rev() {
            let row = &self.r[i * w..i * w + w];
            let mut acc = row[p];
            for (rij, tj) in row[i + 1..p].iter().zip(&theta[i + 1..]) {
                acc -= rij * tj;
            }
            theta[i] = acc / row[i];
        }
        // R^-1 (upper triangular), column by column.
        let mut rinv = vec![0.0; p * p];
        for c in 0..p {
            for i in (0..=c).rev() {
                let mut acc = if i == c { 1.0 } else { 0.0 };
                for j in i + 1..=c {
                    acc -= self.r[i * w + j] * rinv[j * p + c];
                }
                rinv[i * p + c] = acc / self.r[i * w + i];
            }
        }
        let sse = self.sse();
        let sigma2 = sse / (self.rows - p) as f64;
        let mut cov = vec![vec![0.0; p]; p];
        for i in 0..p {
            for j in i..p {
                let mut acc = 0.0;
                for k in j..p {
                    acc += rinv[i * p + k] * rinv[j * p + k];
                }
                cov[i][j] = sigma2 * acc;
                cov[j][i] = cov[i][j];
            }
        }
        let b = theta.split_off(orders.na);
        let mut model = LinearModel::new(ModelKind::Arx, orders, theta, b, Vec::new(), Vec::new());
        model.covariance = Some(cov);
        model.noise_variance = sigma2;
        Ok(ArxFit {
            model,
            samples: self.rows,
            sse,
            condition: smax / smin,
        })
    }
}

/// [`fold`] compiled with AVX2 enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn fold_avx2(r: &mut [f64], block: &mut [f64], w: usize, m: usize) {
    fold::<avx2::Avx2>(r, block, w, m)
}

/// Folds `m` rows of `block` (column-major, `w` columns of `BLOCK`) into the row-major `w x w`
/// upper-triangular `r`: reflector `k` (LAPACK `dlarfg`: `beta = -sign(alpha) |(alpha, x)|`,
/// `tau = (beta - alpha) / beta`, `v = x / (alpha - beta)`, kept unscaled as `x`) maps
/// `(r_kk, column k)` to `(beta, 0)` and is applied to the later columns. One fused pass per
/// later column and reflector applies reflector `k` and accumulates the dot product with the
/// next reflector, so each column is read once per reflector.
#[inline(always)]
fn fold<K: Kernels>(r: &mut [f64], block: &mut [f64], w: usize, m: usize) {
    // Squared norm of the current reflector's column and its dots with the later columns.
    let mut dots = [0.0f64; MAX_FUSED];
    let fused = w <= MAX_FUSED;
    let mut fresh = true;
    let mut xx = 0.0;
    for k in 0..w {
        let (head, tail) = block.split_at_mut((k + 1) * BLOCK);
        let x = &head[k * BLOCK..k * BLOCK + m];
        if fresh || !fused {
            xx = K::dot(x, x);
            if fused {
                for (j, dj) in dots.iter_mut().enumerate().take(w).skip(k + 1) {
                    let start = (j - k - 1) * BLOCK;
                    *dj = K::dot(x, &tail[start..start + m]);
                }
            }
        }
        if xx == 0.0 {
            fresh = true;
            continue;
        }
        let alpha = r[k * w + k];
        let norm = (alpha * alpha + xx).sqrt();
        let beta = if alpha >= 0.0 { -norm } else { norm };
        let tau = (beta - alpha) / beta;
        let scale = 1.0 / (alpha - beta);
        r[k * w + k] = beta;
        if k + 1 == w {
            break;
        }
        if !fused {
            for j in k + 1..w {
                let start = (j - k - 1) * BLOCK;
                let col = &mut tail[start..start + m];
                let s = r[k * w + j] + scale * K::dot(x, col);
                let ts = tau * s;
                r[k * w + j] -= ts;
                K::axpy_dot(col, ts * scale, x, None);
            }
            continue;
        }
        // Column k+1: apply reflector k and take the squared norm (the next reflector).
        let (next, rest) = tail.split_at_mut(BLOCK);
        let next = &mut next[..m];
        let s = r[k * w + k + 1] + scale * dots[k + 1];
        let ts = tau * s;
        r[k * w + k + 1] -= ts;
        xx = K::axpy_dot(next, ts * scale, x, None);
        // Later columns: apply reflector k, dot with the next reflector's column.
        for j in k + 2..w {
            let start = (j - k - 2) * BLOCK;
            let col = &mut rest[start..start + m];
            let s = r[k * w + j] + scale * dots[j];
            let ts = tau * s;
            r[k * w + j] -= ts;
            dots[j] = K::axpy_dot(col, ts * scale, x, Some(next));
        }
        fresh = false;
    }
}

/// The vector kernels of [`fold`]: eight partial sums, element `8c + i` into sum `i`, added
/// pairwise at the end, products and sums rounded separately (no fused multiply-add), so every
/// implementation gives bitwise the same result.
trait Kernels {
    /// `a . b`.
    fn dot(a: &[f64], b: &[f64]) -> f64;
    /// `c -= s x`, then `z . c` (or `c . c` without `z`) of the updated `c`.
    fn axpy_dot(c: &mut [f64], s: f64, x: &[f64], z: Option<&[f64]>) -> f64;
}

/// The eight partial sums added pairwise.
#[inline(always)]
fn sum8(acc: &[f64; 8]) -> f64 {
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]))
}

/// Portable kernels.
struct Scalar;

impl Kernels for Scalar {
    #[inline(always)]
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        let n = a.len().min(b.len());
        let body = n - n % 8;
        let mut acc = [0.0f64; 8];
        for (x, y) in a[..body].chunks_exact(8).zip(b[..body].chunks_exact(8)) {
            for i in 0..8 {
                acc[i] += x[i] * y[i];
            }
        }
        let mut tail = 0.0;
        for (x, y) in a[body..n].iter().zip(&b[body..n]) {
            tail += x * y;
        }
        sum8(&acc) + tail
    }

    #[inline(always)]
    fn axpy_dot(c: &mut [f64], s: f64, x: &[f64], z: Option<&[f64]>) -> f64 {
        let n = c.len().min(x.len());
        let body = n - n % 8;
        let mut acc = [0.0f64; 8];
        let mut tail = 0.0;
        match z {
            Some(z) => {
                for ((c8, x8), z8) in c[..body]
                    .chunks_exact_mut(8)
                    .zip(x[..body].chunks_exact(8))
                    .zip(z[..body].chunks_exact(8))
                {
                    for i in 0..8 {
                        c8[i] -= s * x8[i];
                        acc[i] += z8[i] * c8[i];
                    }
                }
                for i in body..n {
                    c[i] -= s * x[i];
                    tail += z[i] * c[i];
                }
            }
            None => {
                for (c8, x8) in c[..body].chunks_exact_mut(8).zip(x[..body].chunks_exact(8)) {
                    for i in 0..8 {
                        c8[i] -= s * x8[i];
                        acc[i] += c8[i] * c8[i];
                    }
                }
                for i in body..n {
                    c[i] -= s * x[i];
                    tail += c[i] * c[i];
                }
            }
        }
        sum8(&acc) + tail
    }
}

/// AVX2 kernels (two 4-wide accumulators hold the eight partial sums).
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Kernels, Scalar, sum8};
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd,
        _mm256_storeu_pd, _mm256_sub_pd,
    };

    /// Marker for the AVX2 implementation; only used inside `#[target_feature(enable = "avx2")]`
    /// code (`fold_avx2`), where every intrinsic below is available.
    pub(super) struct Avx2;

    /// The eight partial sums of two accumulators.
    #[inline(always)]
    fn total(lo: __m256d, hi: __m256d) -> f64 {
        let mut acc = [0.0f64; 8];
        let (a, b) = acc.split_at_mut(4);
        // SAFETY: `a` and `b` are 4 f64 each, the width of an unaligned 256-bit store; AVX is
        // enabled in every caller (`fold_avx2`).
        unsafe {
            _mm256_storeu_pd(a.as_mut_ptr(), lo);
            _mm256_storeu_pd(b.as_mut_ptr(), hi);
        }
        sum8(&acc)
    }

    impl Kernels for Avx2 {
        #[inline(always)]
        fn dot(a: &[f64], b: &[f64]) -> f64 {
            let n = a.len().min(b.len());
            let body = n - n % 8;
            // SAFETY: every load reads 4 f64 inside a chunk of 8 of `a` or `b`; AVX2 is enabled
            // in every caller (`fold_avx2`).
            let (lo, hi) = unsafe {
                let (mut lo, mut hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
                for (x, y) in a[..body].chunks_exact(8).zip(b[..body].chunks_exact(8)) {
                    let (px, py) = (x.as_ptr(), y.as_ptr());
                    lo = _mm256_add_pd(lo, _mm256_mul_pd(_mm256_loadu_pd(px), _mm256_loadu_pd(py)));
                    hi = _mm256_add_pd(
                        hi,
                        _mm256_mul_pd(_mm256_loadu_pd(px.add(4)), _mm256_loadu_pd(py.add(4))),
                    );
                }
                (lo, hi)
            };
            total(lo, hi) + Scalar::dot(&a[body..n], &b[body..n])
        }

        #[inline(always)]
        fn axpy_dot(c: &mut [f64], s: f64, x: &[f64], z: Option<&[f64]>) -> f64 {
            let n = c.len().min(x.len());
            let body = n - n % 8;
            // SAFETY: every load and store touches 4 f64 inside a chunk of 8 of `c`, `x` or `z`
            // (`z` is read only when given, and is as long as `c`); AVX2 is enabled in every
            // caller (`fold_avx2`).
            let (lo, hi) = unsafe {
                let sv = _mm256_set1_pd(s);
                let (mut lo, mut hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
                let zs = z.map(|z| &z[..body]);
                for (k, (c8, x8)) in c[..body]
                    .chunks_exact_mut(8)
                    .zip(x[..body].chunks_exact(8))
                    .enumerate()
                {
                    let (pc, px) = (c8.as_mut_ptr(), x8.as_ptr());
                    let c0 =
                        _mm256_sub_pd(_mm256_loadu_pd(pc), _mm256_mul_pd(sv, _mm256_loadu_pd(px)));
                    let c1 = _mm256_sub_pd(
                        _mm256_loadu_pd(pc.add(4)),
                        _mm256_mul_pd(sv, _mm256_loadu_pd(px.add(4))),
                    );
                    _mm256_storeu_pd(pc, c0);
                    _mm256_storeu_pd(pc.add(4), c1);
                    let (z0, z1) = match zs {
                        Some(z) => {
                            let pz = z[8 * k..8 * k + 8].as_ptr();
                            (_mm256_loadu_pd(pz), _mm256_loadu_pd(pz.add(4)))
                        }
                        None => (c0, c1),
                    };
                    lo = _mm256_add_pd(lo, _mm256_mul_pd(z0, c0));
                    hi = _mm256_add_pd(hi, _mm256_mul_pd(z1, c1));
                }
                (lo, hi)
            };
            let rest = Scalar::axpy_dot(&mut c[body..n], s, &x[body..n], z.map(|z| &z[body..n]));
            total(lo, hi) + rest
        }
    }
}

/// Why the regressors are dependent: the parameters of the null direction and the likely cause.
fn diagnose(data: &Dataset, orders: Orders, first: usize, null: &[f64]) -> String {
    let names = parameter_names(orders);
    let involved: Vec<&str> = names
        .iter()
        .zip(null)
        .filter(|(_, v)| v.abs() >= NULL_COMPONENT)
        .map(|(n, _)| n.as_str())
        .collect();
    let only_b = !involved.is_empty() && involved.iter().all(|n| n.starts_with('b'));
    // The samples the regression reads: each used segment from `first - max_lag` on.
    let lag = max_lag(orders);
    let mut u_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y_range = u_range;
    for seg in &data.segments {
        if seg.start.saturating_add(first) >= seg.end {
            continue;
        }
        for i in seg.start + first - lag..seg.end {
            u_range = (u_range.0.min(data.u[i]), u_range.1.max(data.u[i]));
            y_range = (y_range.0.min(data.y[i]), y_range.1.max(data.y[i]));
        }
    }
    let dependent = format!("dependent: {}", involved.join(", "));
    let cause = if orders.nb > 0 && u_range.0 == u_range.1 {
        format!(
            "the input is constant (u = {}) on the samples used: it does not excite the system",
            u_range.0
        )
    } else if orders.na > 0 && y_range.0 == y_range.1 {
        format!(
            "the output is constant (y = {}) on the samples used",
            y_range.0
        )
    } else if only_b {
        format!(
            "the input is not persistently exciting of order nb = {} (it holds its level too \
             long or repeats): use a richer input or a smaller nb",
            orders.nb
        )
    } else {
        "the structure is over-parameterised for the data (A and B share a factor, e.g. \
         noise-free data of a lower order) or the input does not excite the system enough"
            .to_owned()
    };
    format!("{dependent}; {cause}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, random_binary as prbs, simulate_arx as simulate};

    const A: [f64; 2] = [-1.5, 0.7];
    const B: [f64; 2] = [1.0, 0.5];

    fn orders(na: usize, nb: usize, nk: usize) -> Orders {
        Orders {
            na,
            nb,
            nk,
            ..Orders::default()
        }
    }

    #[test]
    fn noise_free_recovers_the_parameters() {
        let mut rng = Rng::from_state(1);
        let u = prbs(&mut rng, 1000, 3);
        let y = simulate(&A, &B, 1, &u, 0.0, &mut rng);
        let m = fit(&Dataset::new(u, y).expect("data"), orders(2, 2, 1)).expect("fit");
        assert_eq!(m.kind, ModelKind::Arx);
        for (est, tru) in m.a.iter().chain(&m.b).zip(A.iter().chain(&B)) {
            assert!((est - tru).abs() < 1e-10, "{est} vs {tru}");
        }
        assert!(m.noise_variance < 1e-20);
    }

    #[test]
    fn delay_convention_nk_2() {
        let mut rng = Rng::from_state(2);
        let u = prbs(&mut rng, 500, 2);
        let y = simulate(&[-0.5], &[2.0, 1.0], 2, &u, 0.0, &mut rng);
        let data = Dataset::new(u.clone(), y.clone()).expect("data");
        let m = fit(&data, orders(1, 2, 2)).expect("fit");
        assert!(
            (m.a[0] + 0.5).abs() < 1e-10
                && (m.b[0] - 2.0).abs() < 1e-10
                && (m.b[1] - 1.0).abs() < 1e-10
        );
        // Row for t = 2 (the first with all lags): [-y(1), u(0), u(-1)] does not exist, so
        // rows start at t = 3: [-y(2), u(1), u(0)].
        let (phi, yy) = regressors(&data, orders(1, 2, 2));
        assert_eq!(phi.nrows(), 497);
        assert_eq!(
            (phi[(0, 0)], phi[(0, 1)], phi[(0, 2)], yy[0]),
            (-y[2], u[1], u[0], y[3])
        );
    }

    #[test]
    fn noisy_estimate_within_a_few_sigma_and_matches_svd() {
        let mut rng = Rng::from_state(3);
        let u = prbs(&mut rng, 4000, 4);
        let y = simulate(&A, &B, 1, &u, 0.1, &mut rng);
        let data = Dataset::new(u, y).expect("data");
        let fit = fit_from(&data, orders(2, 2, 1), 0).expect("fit");
        let m = &fit.model;
        let cov = m.covariance.as_ref().expect("covariance");
        for (k, (est, tru)) in m.a.iter().chain(&m.b).zip(A.iter().chain(&B)).enumerate() {
            let std = cov[k][k].sqrt();
            assert!(
                (est - tru).abs() < 4.0 * std,
                "{k}: {est} vs {tru} (std {std})"
            );
        }
        assert!(
            (m.noise_variance - 0.01).abs() < 0.001,
            "{}",
            m.noise_variance
        );
        // Same as an SVD solution of the explicit regression.
        let (phi, yy) = regressors(&data, orders(2, 2, 1));
        let svd = phi.clone().svd(true, true);
        let theta = svd.solve(&yy, 1e-12).expect("svd solve");
        for (k, est) in m.a.iter().chain(&m.b).enumerate() {
            assert!((est - theta[k]).abs() < 1e-12 * (1.0 + theta[k].abs()));
        }
        let resid = &yy - &phi * &theta;
        assert!((fit.sse - resid.norm_squared()).abs() < 1e-9 * fit.sse);
        // Covariance vs sigma^2 (Phi' Phi)^-1 (cross-check only: the code never forms it).
        let inv = (phi.transpose() * &phi).try_inverse().expect("invertible");
        for i in 0..4 {
            for j in 0..4 {
                let c = m.noise_variance * inv[(i, j)];
                assert!((cov[i][j] - c).abs() < 1e-8 * cov[i][i].abs().max(cov[j][j].abs()));
                assert_eq!(cov[i][j], cov[j][i]);
            }
        }
        assert!(m.parameters().iter().all(|p| p.significant));
    }

    #[test]
    fn covariance_matches_monte_carlo_spread() {
        let mut rng = Rng::from_state(4);
        let u = prbs(&mut rng, 400, 3);
        let (runs, p) = (400, 4);
        let mut estimates = Vec::new();
        let mut predicted = vec![0.0; p];
        for _ in 0..runs {
            let y = simulate(&A, &B, 1, &u, 0.2, &mut rng);
            let m = fit(&Dataset::new(u.clone(), y).expect("data"), orders(2, 2, 1)).expect("fit");
            let cov = m.covariance.clone().expect("covariance");
            for (k, pk) in predicted.iter_mut().enumerate() {
                *pk += cov[k][k] / runs as f64;
            }
            estimates.push([m.a[0], m.a[1], m.b[0], m.b[1]]);
        }
        for k in 0..p {
            let mean = estimates.iter().map(|e| e[k]).sum::<f64>() / runs as f64;
            let var =
                estimates.iter().map(|e| (e[k] - mean).powi(2)).sum::<f64>() / (runs - 1) as f64;
            let ratio = var / predicted[k];
            // 400 runs: the sample variance is within ~15% (2 sigma of a chi-square); the ARX
            // estimate's finite-sample covariance is asymptotic, allow 25%.
            assert!(
                (0.75..1.25).contains(&ratio),
                "parameter {k}: MC {var:.3e} vs predicted {:.3e}",
                predicted[k]
            );
        }
    }

    #[test]
    fn segments_are_never_crossed() {
        let mut rng = Rng::from_state(5);
        let u1 = prbs(&mut rng, 300, 3);
        let y1 = simulate(&A, &B, 1, &u1, 0.05, &mut rng);
        let u2 = prbs(&mut rng, 200, 3);
        let y2 = simulate(&A, &B, 1, &u2, 0.05, &mut rng);
        let d1 = Dataset::new(u1, y1).expect("d1");
        let d2 = Dataset::new(u2, y2).expect("d2");
        let joined = Dataset::join(vec![d1.clone(), d2.clone()]);
        let o = orders(2, 3, 1);
        let (p1, y1) = regressors(&d1, o);
        let (p2, y2) = regressors(&d2, o);
        let (pj, yj) = regressors(&joined, o);
        assert_eq!(pj.nrows(), p1.nrows() + p2.nrows());
        assert_eq!(pj.rows(0, p1.nrows()), p1.rows(0, p1.nrows()));
        assert_eq!(pj.rows(p1.nrows(), p2.nrows()), p2.rows(0, p2.nrows()));
        assert_eq!(
            yj.as_slice(),
            [y1.as_slice(), y2.as_slice()].concat().as_slice()
        );
        // The joined fit is the least-squares solution of the two regressions stacked.
        let stacked = DMatrix::from_fn(pj.nrows(), pj.ncols(), |r, c| pj[(r, c)]);
        let theta = stacked.svd(true, true).solve(&yj, 1e-12).expect("svd");
        let m = fit(&joined, o).expect("fit");
        for (k, est) in m.a.iter().chain(&m.b).enumerate() {
            assert!((est - theta[k]).abs() < 1e-12);
        }
        // A segment too short for the lags contributes no row.
        let short = Dataset::join(vec![
            d1.clone(),
            Dataset::new(vec![1.0; 3], vec![2.0; 3]).expect("d"),
        ]);
        assert_eq!(regressors(&short, o).0.nrows(), p1.nrows());
    }

    #[test]
    fn rank_deficiency_is_explained() {
        let u = vec![1.0; 200];
        let mut rng = Rng::from_state(6);
        let y = simulate(&A, &B, 1, &u, 0.1, &mut rng);
        let err =
            fit(&Dataset::new(u, y).expect("data"), orders(2, 2, 1)).expect_err("constant input");
        assert!(
            err.0.contains("linearly dependent") && err.0.contains("input is constant"),
            "{err}"
        );
        assert!(err.0.contains("b1") && err.0.contains("b2"), "{err}");
        // Noise-free data of order 2 fitted with order 3: A and B share a factor.
        let u = prbs(&mut rng, 500, 3);
        let y = simulate(&A, &B, 1, &u, 0.0, &mut rng);
        let err = fit(&Dataset::new(u, y).expect("data"), orders(3, 3, 1)).expect_err("overfit");
        assert!(err.0.contains("over-parameterised"), "{err}");
        // A PRBS that holds every level for 2 samples cannot separate b1..b3 from ... itself.
        let u: Vec<f64> = (0..400)
            .map(|t| if (t / 2) % 3 == 0 { 1.0 } else { -1.0 })
            .collect();
        let y = simulate(&[], &[1.0, 0.5, 0.25], 1, &u, 0.1, &mut rng);
        let err = fit(&Dataset::new(u, y).expect("data"), orders(0, 7, 1)).expect_err("poor input");
        assert!(err.0.contains("persistently exciting"), "{err}");
    }

    #[test]
    fn bad_requests_are_errors_not_panics() {
        let d = Dataset::new(vec![1.0, 2.0, 3.0, 4.0], vec![0.0, 1.0, 0.0, 2.0]).expect("data");
        assert!(
            fit(&d, orders(0, 0, 1))
                .expect_err("empty")
                .0
                .contains("na = nb = 0")
        );
        assert!(
            fit(&d, orders(2, 2, 1))
                .expect_err("short")
                .0
                .contains("too few samples")
        );
        assert!(
            fit(
                &d,
                Orders {
                    na: 1,
                    nb: 1,
                    nc: 1,
                    nk: 1,
                    nf: 0
                }
            )
            .is_err()
        );
        let bad = Dataset {
            u: vec![1.0; 5],
            y: vec![1.0; 5],
            segments: std::iter::once(0..9).collect(),
        };
        assert!(
            fit(&bad, orders(1, 1, 1))
                .expect_err("segment")
                .0
                .contains("segment")
        );
        let _ = regressors(&bad, orders(1, 1, 1));
        let zero = Dataset::new(vec![0.0; 50], vec![0.0; 50]).expect("zero");
        assert!(
            fit(&zero, orders(1, 1, 1))
                .expect_err("zero")
                .0
                .contains("zero")
        );
        let huge = Dataset::new(vec![1e300; 50], (0..50).map(|i| 1e300 * i as f64).collect())
            .expect("big");
        assert!(fit(&huge, orders(1, 1, 1)).is_err());
        assert!(fit(&d, orders(usize::MAX, 1, usize::MAX)).is_err());
    }

    #[test]
    fn kernels_agree_bitwise_and_wide_regressions_work() {
        let mut rng = Rng::from_state(8);
        let (w, m) = (7, BLOCK - 3);
        let block: Vec<f64> = (0..w * BLOCK).map(|_| rng.normal()).collect();
        let r0: Vec<f64> = (0..w * w)
            .map(|i| if i % (w + 1) == 0 { 1.0 } else { 0.0 })
            .collect();
        let (mut r1, mut b1) = (r0.clone(), block.clone());
        fold::<Scalar>(&mut r1, &mut b1, w, m);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let (mut r2, mut b2) = (r0.clone(), block.clone());
            // SAFETY: AVX2 is available (checked just above).
            unsafe { fold_avx2(&mut r2, &mut b2, w, m) };
            assert_eq!(r1, r2);
        }
        // More columns than the fused fold handles (plain passes), against an SVD solution.
        let u: Vec<f64> = (0..3000).map(|_| rng.normal()).collect();
        let b: Vec<f64> = (0..70).map(|j| 0.9f64.powi(j)).collect();
        let y = simulate(&[], &b, 1, &u, 0.01, &mut rng);
        let data = Dataset::new(u, y).expect("data");
        let o = orders(0, 70, 1);
        let (phi, yy) = regressors(&data, o);
        let theta = phi.svd(true, true).solve(&yy, 1e-12).expect("svd");
        let m = fit(&data, o).expect("fit");
        for (k, est) in m.b.iter().enumerate() {
            assert!((est - theta[k]).abs() < 1e-11, "{k}: {est} vs {}", theta[k]);
        }
    }

    #[test]
    fn blocks_do_not_change_the_answer() {
        // More rows than one block, a partial last block, and a one-row remainder.
        let mut rng = Rng::from_state(7);
        for n in [BLOCK + 3, 3 * BLOCK + 2, 5 * BLOCK + 4] {
            let u = prbs(&mut rng, n, 3);
            let y = simulate(&A, &B, 1, &u, 0.1, &mut rng);
            let data = Dataset::new(u, y).expect("data");
            let (phi, yy) = regressors(&data, orders(2, 2, 1));
            let theta = phi.svd(true, true).solve(&yy, 1e-12).expect("svd");
            let m = fit(&data, orders(2, 2, 1)).expect("fit");
            for (k, est) in m.a.iter().chain(&m.b).enumerate() {
                assert!((est - theta[k]).abs() < 1e-12, "n = {n}");
            }
        }
    }
}
