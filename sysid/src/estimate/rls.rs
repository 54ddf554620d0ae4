//! Recursive least squares with exponential forgetting on an ARX structure, in Bierman's UD
//! factorisation, and the textbook update kept to show why not.
//!
//! The estimator (the rig study's, forgetting factor `lambda`, default 0.95):
//!
//! ```text
//! e(t)  = y(t) - phi(t)' theta(t-1)                      (a-priori error)
//! K(t)  = P phi / (lambda + phi' P phi)
//! theta(t) = theta(t-1) + K(t) e(t)
//! P(t)  = (P - K phi' P) / lambda                        P(0) = delta I, theta(0) = 0
//! ```
//!
//! **The safe form used here: Bierman's UD factorisation** (G. J. Bierman, *Factorization
//! Methods for Discrete Sequential Estimation*, 1977; Ljung and Söderström, *Theory and
//! Practice of Recursive Identification*, 1983). `P = U D U'` with `U` unit upper triangular
//! and `D` diagonal is propagated instead of `P`:
//!
//! ```text
//! f = U' phi,  g = D f,  alpha_0 = lambda
//! for j = 1..n:   alpha_j = alpha_{j-1} + f_j g_j
//!                 d_j    <- d_j alpha_{j-1} / (alpha_j lambda)
//!                 mu_j    = -f_j / alpha_{j-1},   k_j = g_j
//!                 for i < j:  U_ij <- U_ij + k_i mu_j,   k_i <- k_i + U_ij(old) g_j
//! K = k / alpha_n,   theta <- theta + K e
//! ```
//!
//! `P` is symmetric by construction, and positive definite by construction: every `alpha_j >=
//! lambda > 0`, so every `d_j` is multiplied by a positive ratio. The textbook update
//! subtracts two nearly equal matrices; its rounding errors are of the order of `eps |P|`, so
//! once the condition number of `P` approaches `1/eps` (with `lambda < 1` it grows like
//! `lambda^-T` over a stretch of `T` poorly exciting samples) the computed `P` turns
//! asymmetric and indefinite, and the estimates jump. Measured here (the tests, 20,000
//! samples, lambda = 0.95): with a PRBS holding each level 1..8 samples the textbook `P` stays
//! positive definite in f64 (relative asymmetry ~1e-14, growing with the condition number);
//! holding 1..200 samples it gets a negative diagonal entry and its estimates jump by
//! hundreds, while the UD form stays positive definite with bounded estimates.
//!
//! One UD update costs about `1.5 n^2` multiply-adds and `n` divisions (independent of each
//! other: the `alpha_j` are formed first), no allocation; for `n <= 8` the kernel is compiled
//! once per size with `n` a constant (fully unrolled).
//!
//! Monitoring: `max_condition` is the largest condition number estimate of `P` seen: after
//! every update a cheap bound (UD: `d_max / d_min`, a lower bound because the UD pivots lie
//! between the extreme eigenvalues of `P`; textbook: the ratio of the extreme diagonal
//! entries), and every `COND_EVERY` updates and at the end the full value (UD: from the
//! largest singular values of `U D^1/2` and of its inverse, accurate at any condition number;
//! textbook: the eigenvalues of the symmetric part). `lost_definiteness`: UD, a `d_j <= 0` or
//! a non-finite entry; textbook, a diagonal entry `<= 0`, a non-finite entry, or an eigenvalue
//! of the symmetric part below `-n eps max|P|` (beyond the eigensolver's own error).
//!
//! The final model's noise variance is the exponentially weighted residual variance
//! `J / (N_eff - p)` (`J(t) = lambda J(t-1) + e(t) eps(t)` with the a-posteriori error
//! `eps = e lambda / (lambda + phi' P phi)`, `N_eff(t) = lambda N_eff(t-1) + 1`; `J / N_eff` when
//! `N_eff <= p`), and its covariance is `noise_variance * P`, the conventional RLS
//! covariance. For stationary regressors that is about `(1 + lambda)` times the covariance
//! of the exponentially weighted estimate: conservative by a factor of about 2 at 0.95.

use super::IdentifyError;
use super::arx;
use crate::data::Dataset;
use crate::model::{LinearModel, ModelKind, Orders};
use nalgebra::{DMatrix, SVD};

/// How often (updates) the exact condition number of `P` is computed.
const COND_EVERY: usize = 64;

/// Iteration budget of the SVD behind the exact condition number.
const SVD_ITERATIONS: usize = 10_000;

/// Options of an RLS run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RlsOptions {
    /// ARX structure (nc = nf = 0).
    pub orders: Orders,
    /// Forgetting factor in (0, 1].
    pub lambda: f64,
    /// Initial covariance `P0 = delta I` (> 0).
    pub delta: f64,
}

impl RlsOptions {
    /// Default forgetting factor (the rig study's).
    pub const LAMBDA: f64 = 0.95;
    /// Default initial covariance scale.
    pub const DELTA: f64 = 1e3;

    /// `orders` with `lambda = 0.95` and `delta = 1e3`.
    pub fn new(orders: Orders) -> Self {
        RlsOptions {
            orders,
            lambda: Self::LAMBDA,
            delta: Self::DELTA,
        }
    }
}

/// The outcome of an RLS run.
#[derive(Debug, Clone, PartialEq)]
pub struct RlsResult {
    /// `kind = Rls`, the final theta, covariance `noise_variance * P` (see the module notes).
    pub model: LinearModel,
    /// `theta` after each update (one per regression row), in the order a.., b...
    pub trajectory: Vec<Vec<f64>>,
    /// A-priori errors `y(t) - phi(t)' theta(t-1)`, one per update.
    pub errors: Vec<f64>,
    /// Integral of absolute error per sample: `sum |e(t)| * 1` (sample time taken as 1).
    pub iae: f64,
    /// Largest condition number estimate of `P` seen (see the module notes).
    pub max_condition: f64,
    /// Whether `P` ever stopped being positive definite (or finite).
    pub lost_definiteness: bool,
    /// Largest relative asymmetry `max|P - P'| / max|P|` seen (0 for the UD form).
    pub max_asymmetry: f64,
}

/// Bierman's UD-factorised RLS state for `n` parameters (allocation-free updates).
#[derive(Debug, Clone)]
pub struct UdRls {
    /// Number of parameters.
    n: usize,
    /// Forgetting factor.
    lambda: f64,
    /// `1 / lambda`.
    inv_lambda: f64,
    /// Estimate.
    theta: Vec<f64>,
    /// Strict upper part of `U`, packed by columns: column `j` is `U[0..j, j]` at `j(j-1)/2`.
    u: Vec<f64>,
    /// Diagonal of `D`.
    d: Vec<f64>,
    /// Scratch `f = U' phi`.
    f: Vec<f64>,
    /// Scratch `g = D f`.
    g: Vec<f64>,
    /// Scratch unnormalised gain (`P phi` at the end of an update).
    k: Vec<f64>,
    /// Scratch `alpha_0 .. alpha_n`.
    alphas: Vec<f64>,
    /// Scratch `1 / alpha_0 .. 1 / alpha_n`.
    inv: Vec<f64>,
    /// `lambda + phi' P phi` of the last update.
    alpha: f64,
}

/// Checks RLS options for `n` parameters.
fn check_options(lambda: f64, delta: f64) -> Result<(), IdentifyError> {
    if !(lambda > 0.0 && lambda <= 1.0) {
        return Err(IdentifyError(format!(
            "RLS: the forgetting factor {lambda} is not in (0, 1]"
        )));
    }
    if !(delta > 0.0 && delta.is_finite()) {
        return Err(IdentifyError(format!(
            "RLS: delta = {delta} must be positive and finite"
        )));
    }
    Ok(())
}

impl UdRls {
    /// `theta = 0`, `P = delta I`; an error for `lambda` outside (0, 1] or `delta <= 0`.
    pub fn new(n: usize, lambda: f64, delta: f64) -> Result<Self, IdentifyError> {
        check_options(lambda, delta)?;
        Ok(UdRls {
            n,
            lambda,
            inv_lambda: 1.0 / lambda,
            theta: vec![0.0; n],
            u: vec![0.0; n * n.saturating_sub(1) / 2],
            d: vec![delta; n],
            f: vec![0.0; n],
            g: vec![0.0; n],
            k: vec![0.0; n],
            alphas: vec![0.0; n + 1],
            inv: vec![0.0; n + 1],
            alpha: lambda,
        })
    }

    /// One update with regressor `x` (its first `n` entries) and output `y`; returns the
    /// a-priori error. Panics if `x` is shorter than `n` (a caller's bug, not data).
    #[inline]
    pub fn update(&mut self, x: &[f64], y: f64) -> f64 {
        // Small sizes get their own fully unrolled copy of the kernel (n a constant).
        match self.n {
            1 => self.step(1, x, y),
            2 => self.step(2, x, y),
            3 => self.step(3, x, y),
            4 => self.step(4, x, y),
            5 => self.step(5, x, y),
            6 => self.step(6, x, y),
            7 => self.step(7, x, y),
            8 => self.step(8, x, y),
            n => self.step(n, x, y),
        }
    }

    /// The update of [`UdRls::update`] for `n = self.n` (see the module notes for the algorithm).
    #[inline(always)]
    fn step(&mut self, n: usize, x: &[f64], y: f64) -> f64 {
        let x = &x[..n];
        let u = &mut self.u[..n * n.saturating_sub(1) / 2];
        let (d, f, g, k) = (
            &mut self.d[..n],
            &mut self.f[..n],
            &mut self.g[..n],
            &mut self.k[..n],
        );
        let (alphas, inv) = (&mut self.alphas[..n + 1], &mut self.inv[..n + 1]);
        let theta = &mut self.theta[..n];
        let mut e = y;
        for (t, xi) in theta.iter().zip(x) {
            e -= t * xi;
        }
        // f = U' x, g = D f.
        let mut off = 0;
        for j in 0..n {
            let mut fj = x[j];
            for (uij, xi) in u[off..off + j].iter().zip(x) {
                fj += uij * xi;
            }
            f[j] = fj;
            g[j] = d[j] * fj;
            off += j;
        }
        // alpha_j = alpha_{j-1} + f_j g_j, then all the reciprocals (independent divisions).
        alphas[0] = self.lambda;
        for j in 0..n {
            alphas[j + 1] = alphas[j] + f[j] * g[j];
        }
        inv[0] = self.inv_lambda;
        for j in 1..=n {
            inv[j] = 1.0 / alphas[j];
        }
        let mut off = 0;
        for j in 0..n {
            let (fj, gj) = (f[j], g[j]);
            d[j] *= alphas[j] * inv[j + 1] * self.inv_lambda;
            let mu = -fj * inv[j];
            for (uij, ki) in u[off..off + j].iter_mut().zip(k.iter_mut()) {
                let old = *uij;
                *uij = old + *ki * mu;
                *ki += old * gj;
            }
            k[j] = gj;
            off += j;
        }
        let s = e * inv[n];
        for (t, ki) in theta.iter_mut().zip(k.iter()) {
            *t += ki * s;
        }
        self.alpha = alphas[n];
        e
    }

    /// The current estimate.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// The diagonal `D` of `P = U D U'`.
    pub fn d(&self) -> &[f64] {
        &self.d
    }

    /// `U` (unit upper triangular) as a matrix.
    pub fn u_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| match i.cmp(&j) {
            std::cmp::Ordering::Equal => 1.0,
            std::cmp::Ordering::Less => self.u[j * (j - 1) / 2 + i],
            std::cmp::Ordering::Greater => 0.0,
        })
    }

    /// `P = U D U'` (exactly symmetric: both triangles from the same sums).
    pub fn p_matrix(&self) -> DMatrix<f64> {
        let u = self.u_matrix();
        let n = self.n;
        let mut p = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in i..n {
                let mut acc = 0.0;
                for m in j..n {
                    acc += u[(i, m)] * self.d[m] * u[(j, m)];
                }
                p[(i, j)] = acc;
                p[(j, i)] = acc;
            }
        }
        p
    }

    /// The cheap lower bound `d_max / d_min` of the condition number of `P`.
    pub fn condition_bound(&self) -> f64 {
        let (lo, hi) = self.d.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        hi / lo
    }

    /// The condition number of `P`: `(s_max(U D^1/2) s_max(D^-1/2 U^-1))^2`, from the largest
    /// singular values of the factor and of its inverse (both accurate however ill-conditioned
    /// `P` is, unlike the smallest singular value).
    pub fn condition(&self) -> f64 {
        let n = self.n;
        if n == 0 {
            return 1.0;
        }
        let u = self.u_matrix();
        // U^-1 (unit upper triangular) by back-substitution, column by column.
        let mut uinv = DMatrix::<f64>::identity(n, n);
        for c in 0..n {
            for i in (0..c).rev() {
                let mut acc = 0.0;
                for j in i + 1..=c {
                    acc -= u[(i, j)] * uinv[(j, c)];
                }
                uinv[(i, c)] = acc;
            }
        }
        let mut l = u;
        for (j, &dj) in self.d.iter().enumerate() {
            let s = dj.max(0.0).sqrt();
            l.column_mut(j).iter_mut().for_each(|v| *v *= s);
            uinv.row_mut(j).iter_mut().for_each(|v| *v /= s);
        }
        let largest = |m: DMatrix<f64>| {
            SVD::try_new_unordered(m, false, false, f64::EPSILON, SVD_ITERATIONS)
                .map(|svd| svd.singular_values.max())
                .unwrap_or(f64::INFINITY)
        };
        let k = largest(l) * largest(uinv);
        if k.is_nan() { f64::INFINITY } else { k * k }
    }

    /// `lambda + phi' P phi` of the last update.
    pub fn last_alpha(&self) -> f64 {
        self.alpha
    }
}

/// The textbook RLS state: full `P`, updated as `P = (P - K x' P) / lambda` (unsafe, kept to
/// show the trap).
#[derive(Debug, Clone)]
pub struct TextbookRls {
    /// Number of parameters.
    n: usize,
    /// Forgetting factor.
    lambda: f64,
    /// Estimate.
    theta: Vec<f64>,
    /// `P`, row-major.
    p: Vec<f64>,
    /// Scratch `P x`.
    px: Vec<f64>,
    /// Scratch `x' P`.
    xp: Vec<f64>,
    /// `lambda + x' P x` of the last update.
    alpha: f64,
}

impl TextbookRls {
    /// `theta = 0`, `P = delta I`.
    pub fn new(n: usize, lambda: f64, delta: f64) -> Result<Self, IdentifyError> {
        check_options(lambda, delta)?;
        let mut p = vec![0.0; n * n];
        for i in 0..n {
            p[i * n + i] = delta;
        }
        Ok(TextbookRls {
            n,
            lambda,
            theta: vec![0.0; n],
            p,
            px: vec![0.0; n],
            xp: vec![0.0; n],
            alpha: lambda,
        })
    }

    /// One textbook update; returns the a-priori error. Panics if `x` is shorter than `n`.
    #[inline]
    pub fn update(&mut self, x: &[f64], y: f64) -> f64 {
        let n = self.n;
        let x = &x[..n];
        let mut e = y;
        for (t, xi) in self.theta.iter().zip(x) {
            e -= t * xi;
        }
        let mut s = self.lambda;
        for i in 0..n {
            let row = &self.p[i * n..(i + 1) * n];
            self.px[i] = row.iter().zip(x).map(|(a, b)| a * b).sum();
            s += x[i] * self.px[i];
        }
        for j in 0..n {
            self.xp[j] = (0..n).map(|i| x[i] * self.p[i * n + j]).sum();
        }
        for i in 0..n {
            let ki = self.px[i] / s;
            for j in 0..n {
                self.p[i * n + j] = (self.p[i * n + j] - ki * self.xp[j]) / self.lambda;
            }
            self.theta[i] += ki * e;
        }
        self.alpha = s;
        e
    }

    /// The current estimate.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// `P` as it is (not symmetrised).
    pub fn p_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.n, self.n, &self.p)
    }
}

/// The relative asymmetry `max|P - P'| / max|P|` of a square matrix.
pub fn asymmetry(p: &DMatrix<f64>) -> f64 {
    let scale = p.amax();
    let skew = (p - p.transpose()).amax();
    if scale > 0.0 { skew / scale } else { skew }
}

/// Smallest eigenvalue of the symmetric part and its condition number `l_max / l_min`.
fn spectrum(p: &DMatrix<f64>) -> (f64, f64) {
    if p.iter().any(|v| !v.is_finite()) {
        return (f64::NAN, f64::INFINITY);
    }
    let sym = (p + p.transpose()) * 0.5;
    let e = sym.symmetric_eigenvalues();
    let (lo, hi) = (e.min(), e.max());
    (lo, if lo > 0.0 { hi / lo } else { f64::INFINITY })
}

/// What the run driver needs of an RLS state.
trait Recursive {
    /// One update, the a-priori error.
    fn step(&mut self, x: &[f64], y: f64) -> f64;
    /// Current estimate.
    fn estimate(&self) -> &[f64];
    /// `lambda + x' P x` of the last update.
    fn alpha(&self) -> f64;
    /// `P`.
    fn p(&self) -> DMatrix<f64>;
    /// Cheap per-update check: (still positive definite and finite, condition lower bound).
    fn quick(&self) -> (bool, f64);
    /// Full check: (positive definite, condition number, asymmetry).
    fn full(&self) -> (bool, f64, f64);
}

impl Recursive for UdRls {
    fn step(&mut self, x: &[f64], y: f64) -> f64 {
        self.update(x, y)
    }
    fn estimate(&self) -> &[f64] {
        &self.theta
    }
    fn alpha(&self) -> f64 {
        self.alpha
    }
    fn p(&self) -> DMatrix<f64> {
        self.p_matrix()
    }
    fn quick(&self) -> (bool, f64) {
        let ok = self.d.iter().all(|&v| v > 0.0 && v.is_finite())
            && self.u.iter().all(|v| v.is_finite());
        (ok, self.condition_bound())
    }
    fn full(&self) -> (bool, f64, f64) {
        let (ok, _) = self.quick();
        (ok, self.condition(), asymmetry(&self.p_matrix()))
    }
}

impl Recursive for TextbookRls {
    fn step(&mut self, x: &[f64], y: f64) -> f64 {
        self.update(x, y)
    }
    fn estimate(&self) -> &[f64] {
        &self.theta
    }
    fn alpha(&self) -> f64 {
        self.alpha
    }
    fn p(&self) -> DMatrix<f64> {
        self.p_matrix()
    }
    fn quick(&self) -> (bool, f64) {
        let n = self.n;
        let ok = (0..n).all(|i| self.p[i * n + i] > 0.0) && self.p.iter().all(|v| v.is_finite());
        let (lo, hi) = (0..n).fold((f64::INFINITY, 0.0f64), |(lo, hi), i| {
            let v = self.p[i * n + i];
            (lo.min(v), hi.max(v))
        });
        (ok, if ok { hi / lo } else { f64::INFINITY })
    }
    fn full(&self) -> (bool, f64, f64) {
        let p = self.p_matrix();
        let (lo, cond) = spectrum(&p);
        let (ok, _) = self.quick();
        // Indefinite beyond the eigensolver's own error (n eps l_max), or a diagonal <= 0.
        let tol = self.n as f64 * f64::EPSILON * p.amax();
        (ok && lo >= -tol, cond, asymmetry(&p))
    }
}

/// Checks the structure and counts the regression rows.
fn prepare(data: &Dataset, options: &RlsOptions) -> Result<usize, IdentifyError> {
    let o = options.orders;
    arx::check(data, o).map_err(|e| IdentifyError(format!("RLS: {e}")))?;
    check_options(options.lambda, options.delta)?;
    let rows = arx::times(data, arx::max_lag(o)).count();
    if rows == 0 {
        return Err(IdentifyError(format!(
            "RLS {}: no sample has all its lags inside its segment",
            arx::label(o)
        )));
    }
    Ok(rows)
}

/// Runs a state over every regression row (the rows of [`arx::regressors`], segment by segment).
fn drive<S: Recursive>(
    data: &Dataset,
    options: &RlsOptions,
    rows: usize,
    mut state: S,
) -> RlsResult {
    let o = options.orders;
    let p = o.na + o.nb;
    let lambda = options.lambda;
    let mut x = vec![0.0; p];
    let mut trajectory = Vec::with_capacity(rows);
    let mut errors = Vec::with_capacity(rows);
    let (mut iae, mut j, mut n_eff) = (0.0, 0.0, 0.0);
    let (mut max_condition, mut max_asymmetry, mut lost) = (0.0f64, 0.0f64, false);
    for (count, t) in arx::times(data, arx::max_lag(o)).enumerate() {
        arx::fill_row(data, o, t, &mut x);
        let e = state.step(&x, data.y[t]);
        let post = e * lambda / state.alpha();
        j = lambda * j + e * post;
        n_eff = lambda * n_eff + 1.0;
        iae += e.abs();
        errors.push(e);
        trajectory.push(state.estimate().to_vec());
        let (ok, bound) = state.quick();
        lost |= !ok;
        max_condition = max_condition.max(bound);
        if (count + 1) % COND_EVERY == 0 || count + 1 == rows {
            let (ok, cond, skew) = state.full();
            lost |= !ok;
            max_condition = max_condition.max(cond);
            max_asymmetry = max_asymmetry.max(skew);
        }
        if bound.is_nan() {
            max_condition = f64::INFINITY;
        }
    }
    let noise_variance = if n_eff > p as f64 {
        j / (n_eff - p as f64)
    } else {
        j / n_eff
    };
    let theta = state.estimate().to_vec();
    let pm = state.p();
    let covariance = (0..p)
        .map(|r| (0..p).map(|c| noise_variance * pm[(r, c)]).collect())
        .collect();
    let mut a = theta;
    let b = a.split_off(o.na);
    let mut model = LinearModel::new(ModelKind::Rls, o, a, b, Vec::new(), Vec::new());
    model.covariance = Some(covariance);
    model.noise_variance = noise_variance;
    RlsResult {
        model,
        trajectory,
        errors,
        iae,
        max_condition,
        lost_definiteness: lost,
        max_asymmetry,
    }
}

/// RLS with forgetting in the UD form over every regression row of `data`.
pub fn run(data: &Dataset, options: &RlsOptions) -> Result<RlsResult, IdentifyError> {
    let rows = prepare(data, options)?;
    let o = options.orders;
    let state = UdRls::new(o.na + o.nb, options.lambda, options.delta)?;
    Ok(drive(data, options, rows, state))
}

/// The same run with the textbook update `P = (P - K x' P) / lambda` (to show the trap).
pub fn textbook(data: &Dataset, options: &RlsOptions) -> Result<RlsResult, IdentifyError> {
    let rows = prepare(data, options)?;
    let o = options.orders;
    let state = TextbookRls::new(o.na + o.nb, options.lambda, options.delta)?;
    Ok(drive(data, options, rows, state))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, random_binary as prbs, simulate_arx as simulate};

    fn orders(na: usize, nb: usize) -> Orders {
        Orders {
            na,
            nb,
            nk: 1,
            ..Orders::default()
        }
    }

    #[test]
    fn ud_update_equals_the_covariance_recursion() {
        // Several updates of UD against the exact formula, in a well-conditioned regime.
        let mut rng = Rng::from_state(21);
        let n = 5;
        let mut ud = UdRls::new(n, 0.9, 10.0).expect("ud");
        let mut p = DMatrix::<f64>::identity(n, n) * 10.0;
        let mut theta = nalgebra::DVector::<f64>::zeros(n);
        for _ in 0..30 {
            let x = nalgebra::DVector::from_fn(n, |_, _| rng.normal());
            let y = rng.normal();
            let e = y - x.dot(&theta);
            let px = &p * &x;
            let s = 0.9 + x.dot(&px);
            let k = &px / s;
            theta += &k * e;
            p = (&p - &k * px.transpose()) / 0.9;
            p = (&p + p.transpose()) * 0.5;
            let e_ud = ud.update(x.as_slice(), y);
            assert!((e - e_ud).abs() < 1e-9 * (1.0 + e.abs()));
            assert!((ud.last_alpha() - s).abs() < 1e-9 * s);
        }
        let pu = ud.p_matrix();
        assert!((&pu - &p).amax() < 1e-9 * p.amax());
        for (a, b) in ud.theta().iter().zip(theta.iter()) {
            assert!((a - b).abs() < 1e-9);
        }
        let cond = ud.condition();
        let (_, exact) = spectrum(&pu);
        assert!(
            (cond - exact).abs() < 1e-6 * exact && ud.condition_bound() <= cond * (1.0 + 1e-12)
        );
    }

    #[test]
    fn converges_and_tracks_a_parameter_change() {
        let mut rng = Rng::from_state(22);
        let u = prbs(&mut rng, 4000, 3);
        let (a1, a2) = ([-1.5, 0.7], [-1.2, 0.5]);
        let b = [1.0, 0.5];
        let mut y = simulate(&a1, &b, 1, &u[..2000], 0.01, &mut rng);
        // Continue with the changed system from the same state.
        for t in 2000..4000 {
            let v = 0.01 * rng.normal() - a2[0] * y[t - 1] - a2[1] * y[t - 2]
                + b[0] * u[t - 1]
                + b[1] * u[t - 2];
            y.push(v);
        }
        let data = Dataset::new(u, y).expect("data");
        let r = run(&data, &RlsOptions::new(orders(2, 2))).expect("rls");
        assert_eq!(r.trajectory.len(), 4000 - 2);
        assert_eq!(r.errors.len(), 4000 - 2);
        let at = |t: usize| &r.trajectory[t - 2];
        for (k, tru) in [a1[0], a1[1], b[0], b[1]].iter().enumerate() {
            assert!(
                (at(1999)[k] - tru).abs() < 0.02,
                "before the change, {k}: {:?}",
                at(1999)
            );
        }
        // Forgetting at 0.95 (memory ~ 20 samples): re-converged 200 samples after the change.
        for (k, tru) in [a2[0], a2[1], b[0], b[1]].iter().enumerate() {
            assert!(
                (at(2200)[k] - tru).abs() < 0.02,
                "after the change, {k}: {:?}",
                at(2200)
            );
            assert!(
                (r.model
                    .a
                    .iter()
                    .chain(&r.model.b)
                    .nth(k)
                    .copied()
                    .unwrap_or(f64::NAN)
                    - tru)
                    .abs()
                    < 0.02
            );
        }
        assert!(!r.lost_definiteness);
        assert_eq!(r.max_asymmetry, 0.0);
        assert!((r.iae - r.errors.iter().map(|e| e.abs()).sum::<f64>()).abs() < 1e-9);
        assert_eq!(r.model.kind, ModelKind::Rls);
        let cov = r.model.covariance.as_ref().expect("cov");
        assert!(
            cov[0][0] > 0.0 && r.model.noise_variance > 0.5e-4 && r.model.noise_variance < 2e-4,
            "{}",
            r.model.noise_variance
        );
    }

    #[test]
    fn lambda_one_equals_batch_least_squares() {
        // With lambda = 1 and a huge delta, RLS is ordinary least squares (up to delta^-1).
        let mut rng = Rng::from_state(23);
        let u = prbs(&mut rng, 1000, 3);
        let y = simulate(&[-1.5, 0.7], &[1.0, 0.5], 1, &u, 0.1, &mut rng);
        let data = Dataset::new(u, y).expect("data");
        let opts = RlsOptions {
            orders: orders(2, 2),
            lambda: 1.0,
            delta: 1e8,
        };
        let r = run(&data, &opts).expect("rls");
        let m = arx::fit(&data, orders(2, 2)).expect("arx");
        for (a, b) in r
            .model
            .a
            .iter()
            .chain(&r.model.b)
            .zip(m.a.iter().chain(&m.b))
        {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
        assert!((r.model.noise_variance / m.noise_variance - 1.0).abs() < 1e-3);
    }

    #[test]
    fn bad_options_are_errors() {
        let d = Dataset::new(vec![1.0; 10], vec![1.0; 10]).expect("d");
        for (lambda, delta) in [
            (0.0, 1.0),
            (1.5, 1.0),
            (f64::NAN, 1.0),
            (0.9, 0.0),
            (0.9, f64::INFINITY),
        ] {
            let o = RlsOptions {
                orders: orders(1, 1),
                lambda,
                delta,
            };
            assert!(run(&d, &o).is_err() && textbook(&d, &o).is_err());
        }
        assert!(run(&d, &RlsOptions::new(orders(0, 0))).is_err());
        let short = Dataset::new(vec![1.0; 2], vec![1.0; 2]).expect("d");
        assert!(run(&short, &RlsOptions::new(orders(2, 2))).is_err());
    }

    /// Runs UD and textbook RLS (lambda = 0.95) on 20,000 samples of the 2nd-order ARX system
    /// with noise 0.05 driven by a PRBS holding each level for 1..=`hold` samples; returns both
    /// results and each one's parameter error after every update (max over the parameters).
    fn trap(hold: usize, seed: u64) -> [(RlsResult, Vec<f64>); 2] {
        let mut rng = Rng::from_state(seed);
        let u = prbs(&mut rng, 20_000, hold);
        let truth = [-1.5, 0.7, 1.0, 0.5];
        let y = simulate(&truth[..2], &truth[2..], 1, &u, 0.05, &mut rng);
        let data = Dataset::new(u, y).expect("data");
        let opts = RlsOptions::new(orders(2, 2));
        let errors = |r: &RlsResult| -> Vec<f64> {
            let dev = |t: &Vec<f64>| {
                t.iter()
                    .zip(&truth)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            };
            r.trajectory.iter().map(dev).collect()
        };
        let safe = run(&data, &opts).expect("ud");
        let plain = textbook(&data, &opts).expect("textbook");
        let (es, ep) = (errors(&safe), errors(&plain));
        [(safe, es), (plain, ep)]
    }

    fn median(v: &[f64]) -> f64 {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        s[s.len() / 2]
    }

    fn max(v: &[f64]) -> f64 {
        v.iter().copied().fold(0.0, f64::max)
    }

    /// The trap of the rig study, part 1: a PRBS holding its level for 1..=8 samples. Honest
    /// result: in f64 the textbook form does *not* lose definiteness here (it keeps P's
    /// condition number near 1e6); its P is no longer symmetric (relative asymmetry ~5e-15,
    /// growing with the condition number), the UD form's is exactly symmetric.
    #[test]
    fn textbook_drifts_from_symmetry_on_a_fast_prbs() {
        let [(safe, es), (plain, ep)] = trap(8, 24);
        eprintln!(
            "hold <= 8: UD asym {:e} cond {:.2e} median err {:.2e}; textbook asym {:.2e} cond {:.2e} lost {} median err {:.2e}",
            safe.max_asymmetry,
            safe.max_condition,
            median(&es),
            plain.max_asymmetry,
            plain.max_condition,
            plain.lost_definiteness,
            median(&ep)
        );
        assert!(!safe.lost_definiteness && safe.max_asymmetry == 0.0);
        assert!(plain.max_asymmetry > 0.0);
        // UD tracks: the final estimate and 99% of the estimates after the first 500 samples.
        assert!(
            es.last().copied().unwrap_or(f64::NAN) < 0.05,
            "{:?}",
            safe.trajectory.last()
        );
        let close = es[500..].iter().filter(|&&e| e < 0.1).count() as f64 / (es.len() - 500) as f64;
        assert!(close > 0.99, "{close}");
    }

    /// Part 2: a PRBS holding its level for 1..=200 samples (excitation poor in long
    /// stretches, P's condition number up to ~1e20), over twelve seeds. The textbook P gets a
    /// negative diagonal entry (indefinite, unambiguously) in nearly every one and is never
    /// exactly symmetric; the UD form stays symmetric positive definite in all. Honest about
    /// the estimates: with forgetting, both forms' estimates can wander far during the long
    /// unexcited stretches (UD's too, up to 1e4 on one seed): what UD guarantees is P, and the
    /// textbook form's estimates are the worse ones on nearly every seed.
    #[test]
    fn textbook_loses_definiteness_on_a_slow_prbs() {
        let seeds = 1..=12u64;
        let (mut lost, mut worse) = (0, 0);
        for seed in seeds.clone() {
            let [(safe, es), (plain, ep)] = trap(200, seed);
            eprintln!(
                "hold <= 200, seed {seed}: UD lost {} asym {:e} cond {:.2e} median err {:.3} max \
                 err {:.3}; textbook lost {} asym {:.2e} median err {:.3} max err {:.1}",
                safe.lost_definiteness,
                safe.max_asymmetry,
                safe.max_condition,
                median(&es),
                max(&es),
                plain.lost_definiteness,
                plain.max_asymmetry,
                median(&ep),
                max(&ep)
            );
            assert!(
                !safe.lost_definiteness && safe.max_asymmetry == 0.0,
                "seed {seed}"
            );
            assert!(plain.max_asymmetry > 0.0, "seed {seed}");
            assert!(median(&es) < 0.15, "seed {seed}");
            lost += usize::from(plain.lost_definiteness);
            worse += usize::from(max(&ep) > max(&es));
        }
        let n = seeds.count();
        assert!(
            lost >= n - 2,
            "textbook lost definiteness on {lost} of {n} seeds"
        );
        assert!(
            worse >= n - 2,
            "textbook estimates worse on {worse} of {n} seeds"
        );
    }
}
