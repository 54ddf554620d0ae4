//! GRNN, the general regression neural network (Specht 1991), spec `grnn:`: a radial-basis
//! layer with one Gaussian unit on every training sample and a normalised linear layer,
//!
//! ```text
//! w_i(x) = radbas(b ||x - samples[i]||) = exp(-(b ||x - samples[i]||)^2),  b = 0.8326 / spread
//! yhat(x) = sum_i w_i(x) targets[i] / sum_i w_i(x)
//! ```
//!
//! so a unit weighs 0.5 at distance `spread` from its sample. The only thing to choose is the
//! spread: given (`spread=S`), or by leave-one-out (`spread=loo`, the default) over a log grid
//! of [`GRID_POINTS`] values from [`GRID_LOW`] to [`GRID_HIGH`] times the median
//! nearest-neighbour distance, refined by golden-section search (in log spread) around the best
//! grid point. The pairwise squared distances are computed once and reused for every spread
//! (up to [`MAX_CACHED_ROWS`] rows; beyond that they are recomputed per spread to bound memory).
//!
//! Numerically, the prediction subtracts the smallest squared distance in the exponent,
//! `w_i = exp(-b^2 (d_i^2 - min_j d_j^2))`: the ratio is the same, the nearest sample always
//! weighs 1, and far from every sample the prediction becomes the nearest sample's target
//! instead of 0/0. The leave-one-out search (and the training error) evaluate the kernel for
//! all pairs of training rows at once: with one shift common to most rows the kernel stays
//! symmetric, so one exponential serves both rows of a pair; rows whose weights would
//! underflow or overflow with it keep their own shift (see `Loo::mse_body`). The
//! exponentials there are `exp_fast`, within about 1 ulp of `f64::exp`, vectorised (AVX-512
//! or AVX2 when the CPU has them, with the same bits as without).

use super::{Context, Design, Keys};
use crate::estimate::IdentifyError;
use crate::model::narx::Training;
use crate::model::narx::grnn::{Grnn, exponent, precision};

/// Number of grid points of the leave-one-out spread search.
pub const GRID_POINTS: usize = 30;

/// The smallest grid spread, as a multiple of the median nearest-neighbour distance.
pub const GRID_LOW: f64 = 0.1;

/// The largest grid spread, as a multiple of the median nearest-neighbour distance.
pub const GRID_HIGH: f64 = 100.0;

/// Golden-section iterations after the grid (the bracket of two grid steps shrinks by
/// 0.618 per iteration, to a relative width of about 1e-4).
pub const GOLDEN_ITERATIONS: usize = 18;

/// Up to this many rows the pairwise squared distances are kept (the upper triangle, at most
/// 16 MB).
pub const MAX_CACHED_ROWS: usize = 2048;

/// How the spread is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spread {
    /// A given spread (`spread=S`, S > 0).
    Fixed(f64),
    /// The spread of least leave-one-out MSE (`spread=loo`).
    Loo,
}

/// Options of `grnn:`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrnnOptions {
    /// `spread=S` or `spread=loo` (default `loo`).
    pub spread: Spread,
}

impl Default for GrnnOptions {
    fn default() -> GrnnOptions {
        GrnnOptions {
            spread: Spread::Loo,
        }
    }
}

impl GrnnOptions {
    /// The keys `grnn:` reads besides the common lag and seed keys.
    pub const KEYS: &[&str] = &["spread"];

    /// Reads `spread=S` (S > 0) or `spread=loo` (the default).
    pub fn parse(keys: &Keys) -> Result<GrnnOptions, IdentifyError> {
        let spread = match keys.get("spread") {
            None | Some("loo") => Spread::Loo,
            Some(_) => Spread::Fixed(keys.checked(
                "spread",
                1.0,
                |v: f64| v.is_finite() && v > 0.0,
                "a positive number or `loo`",
            )?),
        };
        Ok(GrnnOptions { spread })
    }
}

/// Below this argument [`exp_fast`] returns 0 (`exp` would give a subnormal number, under
/// 3.3e-308, negligible next to every sum it enters: see [`Loo::mse`]).
const EXP_LOW: f64 = -708.0;

/// The Taylor coefficients `1 / k!` of `exp` for `k = 0..=13`.
const INV_FACTORIALS: [f64; 14] = {
    let mut c = [1.0; 14];
    let mut f = 1.0;
    let mut k = 1;
    while k < 14 {
        f *= k as f64;
        c[k] = 1.0 / f;
        k += 1;
    }
    c
};

/// `exp(x)` for `x <= 709`, within about 1 ulp of `f64::exp` (tested below 2e-15 relative),
/// and 0 for `x < EXP_LOW` or NaN. Branch-free so that loops over it vectorise: `x = n ln 2 +
/// r` with `n` the nearest integer to `x / ln 2` (rounded by adding 1.5 * 2^52, which also
/// leaves `n` in the low bits), `|r| <= ln 2 / 2` by Cody-Waite (`ln 2` in two parts, so
/// `n ln2_hi` is exact), `exp(r)` by its Taylor polynomial of degree 13 (truncation under 1e-17
/// relative), and `2^n` built from the exponent bits. Plain multiplications and additions
/// only (no fused multiply-add), so the result is the same on every machine.
#[inline(always)]
fn exp_fast(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    let t = x * std::f64::consts::LOG2_E + SHIFT;
    let n = t - SHIFT;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = INV_FACTORIALS[13];
    for &c in INV_FACTORIALS[..13].iter().rev() {
        p = p * r + c;
    }
    // 2^n: the biased exponent n + 1023 (in 1..=2046 for EXP_LOW <= x <= 709) in place.
    let bits = t.to_bits().wrapping_sub(SHIFT.to_bits()).wrapping_add(1023) << 52;
    if x >= EXP_LOW {
        p * f64::from_bits(bits)
    } else {
        0.0
    }
}

/// The largest `|exponent|` of a weight's common shift in [`Loo::mse`]'s symmetric kernel:
/// weights stay within `exp(+-SYMMETRIC_RANGE)` of 1, far from overflow, and those flushed to
/// 0 below `exp(EXP_LOW)` are under `exp(-400)` of their row's sum.
const SYMMETRIC_RANGE: f64 = 300.0;

/// The largest `|target|` for the symmetric kernel (so `weight * target` cannot overflow).
const SYMMETRIC_TARGETS: f64 = 1e100;

/// Lanes of the row sums: every sum is split into this many partial sums in a fixed pattern
/// (element `k` of a run into lane `k % LANES`), added in a fixed order at the end, so the
/// loops vectorise and the result is the same on every machine and instruction set.
const LANES: usize = 8;

/// The total of a lane accumulator, in a fixed order.
#[inline(always)]
fn total(lanes: &[f64; LANES]) -> f64 {
    ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]))
        + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]))
}

/// Adds `sum w_j y_j` and `sum w_j` over `w` and `y` (same length) into the lanes `acc`.
#[inline(always)]
fn weighted_sums(w: &[f64], y: &[f64], acc: &mut [[f64; LANES]; 2]) {
    let ((wc, wr), (yc, yr)) = (w.as_chunks::<LANES>(), y.as_chunks::<LANES>());
    let [num, den] = acc;
    for (w, y) in wc.iter().zip(yc) {
        for k in 0..LANES {
            num[k] += w[k] * y[k];
            den[k] += w[k];
        }
    }
    for (k, (&w, &y)) in wr.iter().zip(yr).enumerate() {
        num[k] += w * y;
        den[k] += w;
    }
}

/// The training rows prepared for leave-one-out: column-major regressors, targets, each row's
/// squared distance to its nearest other row (and those sorted) and (up to [`MAX_CACHED_ROWS`]
/// rows) the pairwise squared distances of the upper triangle.
struct Loo {
    n: usize,
    /// Column-major regressors: column `k` is `x[k * n..(k + 1) * n]`.
    x: Vec<f64>,
    y: Vec<f64>,
    nearest: Vec<f64>,
    /// The finite values of `nearest`, ascending.
    sorted: Vec<f64>,
    /// Whether every `|target|` is at most [`SYMMETRIC_TARGETS`].
    moderate: bool,
    /// Row `i`'s squared distances to the rows `j > i`, row after row (from
    /// [`Loo::offset`]).
    cached: Option<Vec<f64>>,
}

/// Runs `$body` (a call of an `#[inline(always)]` method) compiled for the widest vector
/// instructions the CPU has: the same scalar operations in the same order (no fused
/// multiply-add, which Rust never contracts to), so the same bits, only more lanes at a time.
macro_rules! widest {
    ($avx512:ident, $avx2:ident, fn($($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f")]
        fn $avx512($($arg: $ty),*) -> $ret $body

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $avx2($($arg: $ty),*) -> $ret $body
    };
}

widest!(triangle_avx512, triangle_avx2, fn(loo: &mut Loo) -> () { loo.triangle_body() });
widest!(mse_avx512, mse_avx2, fn(loo: &Loo, spread: f64) -> f64 { loo.mse_body(spread) });
widest!(fitted_avx512, fitted_avx2, fn(loo: &Loo, spread: f64) -> f64 {
    loo.fitted_body(spread)
});

impl Loo {
    /// Prepares `design` (at least 2 rows, checked by the caller).
    fn new(design: &Design) -> Loo {
        let (n, d) = (design.len(), design.x.ncols());
        let mut x = Vec::with_capacity(n * d);
        for k in 0..d {
            x.extend(design.x.column(k).iter());
        }
        let y: Vec<f64> = design.y.iter().copied().collect();
        let moderate = y.iter().all(|v| v.abs() <= SYMMETRIC_TARGETS);
        let mut loo = Loo {
            n,
            x,
            y,
            nearest: vec![f64::INFINITY; n],
            sorted: Vec::new(),
            moderate,
            cached: None,
        };
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: this CPU has AVX-512F (just checked), all `triangle_avx512` needs.
                unsafe { triangle_avx512(&mut loo) };
            } else if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: this CPU has AVX2 (just checked), all `triangle_avx2` needs.
                unsafe { triangle_avx2(&mut loo) };
            } else {
                loo.triangle_body();
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        loo.triangle_body();
        loo.sorted = loo
            .nearest
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        loo.sorted.sort_by(f64::total_cmp);
        loo
    }

    /// The upper triangle of squared distances (kept up to [`MAX_CACHED_ROWS`] rows) and each
    /// row's nearest other row.
    #[inline(always)]
    fn triangle_body(&mut self) {
        let n = self.n;
        let keep = n <= MAX_CACHED_ROWS;
        let mut cache = Vec::with_capacity(if keep { n * (n - 1) / 2 } else { 0 });
        let mut row = vec![0.0; n];
        let mut nearest = vec![f64::INFINITY; n];
        for i in 0..n {
            let upper = &mut row[..n - 1 - i];
            self.distances(i, i + 1, upper);
            let mut best = [f64::INFINITY; LANES];
            let chunks = upper.chunks_exact(LANES);
            // `if v < b` (a plain vector minimum) is `b.min(v)` here: `b` is never NaN.
            for (k, &v) in chunks.remainder().iter().enumerate() {
                best[k] = if v < best[k] { v } else { best[k] };
            }
            for c in chunks {
                for k in 0..LANES {
                    best[k] = if c[k] < best[k] { c[k] } else { best[k] };
                }
            }
            for (b, &v) in nearest[i + 1..].iter_mut().zip(upper.iter()) {
                *b = if v < *b { v } else { *b };
            }
            nearest[i] = best.iter().fold(nearest[i], |a, &b| a.min(b));
            if keep {
                cache.extend_from_slice(upper);
            }
        }
        self.nearest = nearest;
        self.cached = keep.then_some(cache);
    }

    /// Where row `i`'s distances to the rows after it start in the cache.
    fn offset(&self, i: usize) -> usize {
        i * (2 * self.n - i - 1) / 2
    }

    /// Squared distances from row `i` to rows `from..from + out.len()`, into `out` (the same
    /// operations, in the same order, as [`squared_distance`]; vectorised over the rows).
    #[inline(always)]
    fn distances(&self, i: usize, from: usize, out: &mut [f64]) {
        let (blocks, tail) = out.as_chunks_mut::<LANES>();
        let done = blocks.len() * LANES;
        for (q, o) in blocks.iter_mut().enumerate() {
            let at = from + q * LANES;
            let mut acc = [0.0; LANES];
            for col in self.x.chunks_exact(self.n) {
                let xi = col[i];
                for (a, &xj) in acc.iter_mut().zip(&col[at..at + LANES]) {
                    let t = xi - xj;
                    *a += t * t;
                }
            }
            *o = acc;
        }
        for (k, o) in tail.iter_mut().enumerate() {
            *o = self.distance(i, from + done + k);
        }
    }

    /// The squared distance between rows `i` and `j` (the same as [`Loo::distances`]).
    #[inline(always)]
    fn distance(&self, i: usize, j: usize) -> f64 {
        let mut s = 0.0;
        for col in self.x.chunks_exact(self.n) {
            let t = col[i] - col[j];
            s += t * t;
        }
        s
    }

    /// The common shift of the symmetric kernel at precision `c`: the centre of the widest
    /// window of nearest-neighbour distances `m +- SYMMETRIC_RANGE / c` (NaN when there is
    /// none, which makes every row take the per-row form).
    fn shift(&self, c: f64) -> f64 {
        if !self.moderate || self.sorted.is_empty() {
            return f64::NAN;
        }
        let width = 2.0 * SYMMETRIC_RANGE / c;
        let s = &self.sorted;
        let (mut a, mut best) = (0, (0, 0));
        for b in 0..s.len() {
            while s[b] - s[a] > width {
                a += 1;
            }
            if b - a > best.1 - best.0 {
                best = (a, b);
            }
        }
        0.5 * (s[best.0] + s[best.1])
    }

    /// Leave-one-out MSE: row `i` predicted by the GRNN of all the other rows,
    /// `yhat_i = sum_j w_ij y_j / sum_j w_ij` over `j != i` (see [`Loo::mse_body`]).
    fn mse(&self, spread: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: this CPU has AVX-512F (just checked), all `mse_avx512` needs.
                return unsafe { mse_avx512(self, spread) };
            } else if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: this CPU has AVX2 (just checked), all `mse_avx2` needs.
                return unsafe { mse_avx2(self, spread) };
            }
        }
        self.mse_body(spread)
    }

    /// [`Loo::mse`] for any CPU.
    ///
    /// The kernel `exp(-c d_ij)` is symmetric, but a row's weights may all underflow, so each
    /// row's exponents need a shift; a common shift `m` keeps the symmetry:
    /// `w_ij = exp(-c (d_ij - m))`, the same ratio. A row `i` is *near* when its largest weight
    /// `exp(-c (nearest_i - m))` is within `exp(+-SYMMETRIC_RANGE)` of 1: then no weight of the
    /// row overflows, and the ones flushed to 0 (below `exp(EXP_LOW)`) are negligible next to
    /// the row's sum. For near rows `i < j` one exponential serves both rows (half the work).
    /// Every other (*far*) row `i` takes the per-row form `exp(-c (d_ij - nearest_i))` (its
    /// nearest weighs 1) over all `j`; the near rows before it have sent it sums that its own
    /// overwrite, and a near row adds the far rows before it itself. The rounding of
    /// `c (d_ij - m)` is of the order of the one that the distances carry anyway (a few ulps of
    /// `c d_ij`, in either form).
    #[inline(always)]
    fn mse_body(&self, spread: f64) -> f64 {
        let (n, c) = (self.n, precision(spread));
        let m = self.shift(c);
        let mut num = vec![0.0; n];
        let mut den = vec![0.0; n];
        let mut w = vec![0.0; n];
        let mut lower = vec![0.0; n];
        let mut scratch = vec![0.0; if self.cached.is_some() { 0 } else { n }];
        let mut far: Vec<usize> = Vec::new();
        for i in 0..n {
            let upper: &[f64] = match &self.cached {
                Some(cache) => &cache[self.offset(i)..self.offset(i + 1)],
                None => {
                    self.distances(i, i + 1, &mut scratch[..n - 1 - i]);
                    &scratch[..n - 1 - i]
                }
            };
            let yi = self.y[i];
            let mut acc = [[0.0; LANES]; 2];
            // NaN (no shift, or c infinite or NaN) is not near.
            if (c * (self.nearest[i] - m)).abs() <= SYMMETRIC_RANGE {
                let ws = &mut w[..n - 1 - i];
                let (nums, dens) = (&mut num[i + 1..], &mut den[i + 1..]);
                for (((w, &d), nu), de) in ws.iter_mut().zip(upper).zip(nums).zip(dens) {
                    let v = exp_fast(-(c * (d - m)));
                    *w = v;
                    *nu += v * yi;
                    *de += v;
                }
                weighted_sums(ws, &self.y[i + 1..], &mut acc);
                let (mut sn, mut sd) = (num[i] + total(&acc[0]), den[i] + total(&acc[1]));
                for &j in &far {
                    let w = exp_fast(-(c * (self.distance(i, j) - m)));
                    sn += w * self.y[j];
                    sd += w;
                }
                num[i] = sn;
                den[i] = sd;
            } else {
                let min = self.nearest[i];
                let lower = &mut lower[..i];
                self.distances(i, 0, lower);
                for d in lower.iter_mut() {
                    *d = exp_fast(-exponent(c, *d, min));
                }
                let ws = &mut w[..n - 1 - i];
                for (w, &d) in ws.iter_mut().zip(upper) {
                    *w = exp_fast(-exponent(c, d, min));
                }
                weighted_sums(lower, &self.y[..i], &mut acc);
                weighted_sums(ws, &self.y[i + 1..], &mut acc);
                num[i] = total(&acc[0]);
                den[i] = total(&acc[1]);
                far.push(i);
            }
        }
        let mut sse = 0.0;
        for ((&y, &nu), &de) in self.y.iter().zip(&num).zip(&den) {
            let e = y - nu / de;
            sse += e * e;
        }
        sse / n as f64
    }

    /// The resubstitution MSE of the GRNN of all the rows with `spread`: what
    /// [`super::mse`] of the trained [`Grnn`] gives, up to rounding (see
    /// [`Loo::fitted_body`]).
    fn fitted(&self, spread: f64) -> f64 {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: this CPU has AVX-512F (just checked), all `fitted_avx512` needs.
                return unsafe { fitted_avx512(self, spread) };
            } else if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: this CPU has AVX2 (just checked), all `fitted_avx2` needs.
                return unsafe { fitted_avx2(self, spread) };
            }
        }
        self.fitted_body(spread)
    }

    /// [`Loo::fitted`] for any CPU. Row `i` itself is its nearest sample (distance 0), so
    /// [`Grnn::eval`]'s shift is 0 for every row: the kernel `exp(-c d_ij)` is symmetric
    /// as it is, its diagonal weighs 1 (every sum is at least 1, every weight at most 1),
    /// and one exponential serves both rows of a pair.
    #[inline(always)]
    fn fitted_body(&self, spread: f64) -> f64 {
        let (n, c) = (self.n, precision(spread));
        let mut num = vec![0.0; n];
        let mut den = vec![0.0; n];
        let mut w = vec![0.0; n];
        let mut scratch = vec![0.0; if self.cached.is_some() { 0 } else { n }];
        for i in 0..n {
            let upper: &[f64] = match &self.cached {
                Some(cache) => &cache[self.offset(i)..self.offset(i + 1)],
                None => {
                    self.distances(i, i + 1, &mut scratch[..n - 1 - i]);
                    &scratch[..n - 1 - i]
                }
            };
            let yi = self.y[i];
            let ws = &mut w[..n - 1 - i];
            let (nums, dens) = (&mut num[i + 1..], &mut den[i + 1..]);
            for (((w, &d), nu), de) in ws.iter_mut().zip(upper).zip(nums).zip(dens) {
                let v = exp_fast(-exponent(c, d, 0.0));
                *w = v;
                *nu += v * yi;
                *de += v;
            }
            let mut acc = [[0.0; LANES]; 2];
            weighted_sums(ws, &self.y[i + 1..], &mut acc);
            num[i] += yi + total(&acc[0]);
            den[i] += 1.0 + total(&acc[1]);
        }
        let mut sse = 0.0;
        for ((&y, &nu), &de) in self.y.iter().zip(&num).zip(&den) {
            let e = y - nu / de;
            sse += e * e;
        }
        sse / n as f64
    }

    /// The median distance from a row to its nearest other row (a positive scale for the
    /// grid: the largest nearest-neighbour distance when more than half the rows repeat, 1
    /// when all rows are equal).
    fn scale(&self) -> f64 {
        let mut nn: Vec<f64> = self.nearest.iter().map(|v| v.sqrt()).collect();
        nn.sort_by(f64::total_cmp);
        let median = if nn.len() % 2 == 1 {
            nn[nn.len() / 2]
        } else {
            0.5 * (nn[nn.len() / 2 - 1] + nn[nn.len() / 2])
        };
        let largest = nn.last().copied().unwrap_or(0.0);
        if median > 0.0 {
            median
        } else if largest > 0.0 {
            largest
        } else {
            1.0
        }
    }
}

/// The grid of spreads for a median nearest-neighbour distance `scale`.
fn grid(scale: f64) -> Vec<f64> {
    let (lo, hi) = ((GRID_LOW * scale).ln(), (GRID_HIGH * scale).ln());
    (0..GRID_POINTS)
        .map(|k| (lo + (hi - lo) * k as f64 / (GRID_POINTS - 1) as f64).exp())
        .collect()
}

/// The spread search: every evaluated `(spread, loo mse)` and the index of the best.
fn search(loo: &Loo, ctx: &mut Context) -> (Vec<(f64, f64)>, usize) {
    let spreads = grid(loo.scale());
    ctx.progress.start(
        "grnn spread by leave-one-out",
        GRID_POINTS + GOLDEN_ITERATIONS + 2,
    );
    let mut tried: Vec<(f64, f64)> = Vec::new();
    fn eval(loo: &Loo, s: f64, tried: &mut Vec<(f64, f64)>, ctx: &mut Context) -> f64 {
        let v = loo.mse(s);
        tried.push((s, v));
        ctx.progress.epoch(tried.len(), v);
        v
    }
    for &s in &spreads {
        eval(loo, s, &mut tried, ctx);
    }
    let k = best(&tried);
    // Golden section on log(spread) over the two grid steps around the best grid point.
    let (mut a, mut b) = (
        spreads[k.saturating_sub(1)].ln(),
        spreads[(k + 1).min(GRID_POINTS - 1)].ln(),
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut p, mut q) = (b - g * (b - a), a + g * (b - a));
    let (mut fp, mut fq) = (
        eval(loo, p.exp(), &mut tried, ctx),
        eval(loo, q.exp(), &mut tried, ctx),
    );
    for _ in 0..GOLDEN_ITERATIONS {
        if fp <= fq {
            b = q;
            (q, fq) = (p, fp);
            p = b - g * (b - a);
            fp = eval(loo, p.exp(), &mut tried, ctx);
        } else {
            a = p;
            (p, fp) = (q, fq);
            q = a + g * (b - a);
            fq = eval(loo, q.exp(), &mut tried, ctx);
        }
    }
    ctx.progress.finish();
    let k = best(&tried);
    (tried, k)
}

/// Index of the least MSE (the first on ties; NaN never wins).
fn best(tried: &[(f64, f64)]) -> usize {
    let mut k = 0;
    for (i, &(_, v)) in tried.iter().enumerate() {
        if v < tried[k].1 || tried[k].1.is_nan() {
            k = i;
        }
    }
    k
}

/// Checks that `design` can train a GRNN.
fn check(design: &Design) -> Result<(), IdentifyError> {
    if design.len() < 2 {
        return Err(IdentifyError(format!(
            "grnn: {} training rows are too few (leave-one-out needs at least 2)",
            design.len()
        )));
    }
    if design.x.ncols() == 0 {
        return Err(IdentifyError("grnn: the model has no regressors".into()));
    }
    if design
        .x
        .iter()
        .chain(design.y.iter())
        .any(|v| !v.is_finite())
    {
        return Err(IdentifyError(
            "grnn: the training regressors or targets are not finite".into(),
        ));
    }
    Ok(())
}

/// The leave-one-out MSE of a GRNN with `spread` on `design`: each row predicted by the
/// network of all the other rows (pairwise distances computed afresh). NaN for fewer than 2
/// rows.
pub fn loo_mse(design: &Design, spread: f64) -> f64 {
    if design.len() < 2 {
        return f64::NAN;
    }
    Loo::new(design).mse(spread)
}

/// Trains a GRNN on `design`: stores the rows and chooses the spread. The training report is
/// a one-pass one (`Stop::Direct`) whose error is the resubstitution MSE on the training rows.
pub fn fit(
    design: &Design,
    opts: &GrnnOptions,
    ctx: &mut Context,
) -> Result<(Grnn, Training), IdentifyError> {
    check(design)?;
    let loo = Loo::new(design);
    let spread = match opts.spread {
        Spread::Fixed(s) => s,
        Spread::Loo => {
            let (tried, k) = search(&loo, ctx);
            tried[k].0
        }
    };
    let grnn = Grnn {
        samples: (0..design.len())
            .map(|r| design.x.row(r).iter().copied().collect())
            .collect(),
        targets: design.y.iter().copied().collect(),
        spread,
    };
    let error = loo.fitted(spread);
    Ok((grnn, Training::direct(error)))
}

#[cfg(test)]
mod tests {
    use super::super::mse;
    use super::*;
    use crate::model::narx::Map;
    use crate::model::narx::Stop;
    use crate::util::progress::Quiet;
    use airmotor_rng::SplitMix64 as Rng;

    /// Noisy `sin(3 x1) cos(2 x2)` on uniform points in [-1, 1]^2.
    fn smooth(n: usize, noise: f64, seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        Design::generate(n, 2, |x| {
            x[0] = rng.range(-1.0, 1.0);
            x[1] = rng.range(-1.0, 1.0);
            (3.0 * x[0]).sin() * (2.0 * x[1]).cos() + noise * rng.normal()
        })
    }

    #[test]
    fn eval_matches_the_formula() {
        let g = Grnn {
            samples: vec![
                vec![0.0, 0.0],
                vec![1.0, 0.5],
                vec![-0.3, 0.8],
                vec![0.2, -0.7],
            ],
            targets: vec![1.0, -2.0, 0.5, 3.0],
            spread: 0.6,
        };
        let b = 0.8326 / g.spread;
        for x in [[0.1, 0.2], [0.9, 0.4], [-1.0, 1.5], [0.0, 0.0], [2.0, -1.0]] {
            let (mut num, mut den) = (0.0, 0.0);
            for (s, t) in g.samples.iter().zip(&g.targets) {
                let dist = ((x[0] - s[0]).powi(2) + (x[1] - s[1]).powi(2)).sqrt();
                let w = (-(b * dist).powi(2)).exp();
                num += w * t;
                den += w;
            }
            let direct = num / den;
            assert!(
                (g.eval(&x) - direct).abs() < 1e-12,
                "{x:?}: {} vs {direct}",
                g.eval(&x)
            );
        }
        // A unit weighs one half at distance `spread`: x on the second sample (weight 1) and at
        // `spread` from the first (weight 0.5) predicts 1 * 0.5 / (1 + 0.5).
        let two = Grnn {
            samples: vec![vec![0.0], vec![0.5]],
            targets: vec![1.0, 0.0],
            spread: 0.5,
        };
        let half = (-(0.8326f64 * 0.8326)).exp();
        assert!((half - 0.5).abs() < 1e-4, "{half}");
        assert!((two.eval(&[0.5]) - half / (1.0 + half)).abs() < 1e-15);
        assert_eq!(two.parameter_count(), 5);
    }

    #[test]
    fn far_away_gives_the_nearest_target_not_nan() {
        let g = Grnn {
            samples: vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![3.0, 3.0]],
            targets: vec![1.0, 2.0, 7.0],
            spread: 0.01,
        };
        // The direct formula underflows to 0/0 here.
        let b = 0.8326 / g.spread;
        assert_eq!((-(b * 50.0f64).powi(2)).exp(), 0.0);
        assert_eq!(g.eval(&[50.0, 50.0]), 7.0);
        assert_eq!(g.eval(&[-40.0, -20.0]), 1.0);
        assert_eq!(g.eval(&[1.2, 0.9]), 2.0);
        assert!(g.eval(&[1e200, 1e200]).is_finite());
    }

    #[test]
    fn loo_mse_equals_brute_force() {
        let d = smooth(60, 0.1, 3);
        for spread in [0.02, 0.1, 0.3, 1.0, 10.0] {
            let mut sse = 0.0;
            for i in 0..d.len() {
                let others: Vec<usize> = (0..d.len()).filter(|&j| j != i).collect();
                let g = Grnn {
                    samples: others
                        .iter()
                        .map(|&j| d.x.row(j).iter().copied().collect())
                        .collect(),
                    targets: others.iter().map(|&j| d.y[j]).collect(),
                    spread,
                };
                let row: Vec<f64> = d.x.row(i).iter().copied().collect();
                sse += (d.y[i] - g.eval(&row)).powi(2);
            }
            let brute = sse / d.len() as f64;
            let fast = loo_mse(&d, spread);
            assert!(
                (fast - brute).abs() < 1e-12,
                "spread {spread}: {fast} vs {brute}"
            );
        }
        // The uncached path (distances recomputed) agrees with the cached one.
        let mut loo = Loo::new(&d);
        let cached = loo.mse(0.3);
        loo.cached = None;
        assert!((loo.mse(0.3) - cached).abs() < 1e-14);
    }

    /// Brute-force leave-one-out MSE through [`Grnn::eval`] (with `f64::exp`).
    fn brute_loo(d: &Design, spread: f64) -> f64 {
        let mut sse = 0.0;
        for i in 0..d.len() {
            let others: Vec<usize> = (0..d.len()).filter(|&j| j != i).collect();
            let g = Grnn {
                samples: others
                    .iter()
                    .map(|&j| d.x.row(j).iter().copied().collect())
                    .collect(),
                targets: others.iter().map(|&j| d.y[j]).collect(),
                spread,
            };
            let row: Vec<f64> = d.x.row(i).iter().copied().collect();
            sse += (d.y[i] - g.eval(&row)).powi(2);
        }
        sse / d.len() as f64
    }

    #[test]
    fn exp_fast_is_within_an_ulp_or_so_of_exp() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (fast, exact) = (exp_fast(x), x.exp());
            worst = worst.max(((fast - exact) / exact).abs());
        };
        // Dense over everything the kernels use, [EXP_LOW, SYMMETRIC_RANGE], and up to 709.
        let steps = 1 << 20;
        for k in 0..=steps {
            check(EXP_LOW + (709.0 - EXP_LOW) * k as f64 / steps as f64);
        }
        // Near the reduction's breakpoints n ln 2 +- ln 2 / 2 and near 0.
        for n in -1021..=1022 {
            for o in [-0.5, -0.5 + 1e-12, 0.0, 0.5 - 1e-12, 0.5] {
                let x = (n as f64 + o) * std::f64::consts::LN_2;
                if (EXP_LOW..=709.0).contains(&x) {
                    check(x);
                }
            }
        }
        for e in -300..0 {
            check(-(10f64.powi(e)));
            check(10f64.powi(e));
        }
        assert!(worst <= 2e-15, "max relative error {worst:e}");
        assert_eq!(exp_fast(0.0), 1.0);
        assert_eq!(exp_fast(-0.0), 1.0);
        assert_eq!(exp_fast(EXP_LOW - 1e-9), 0.0);
        assert_eq!(exp_fast(-1e300), 0.0);
        assert_eq!(exp_fast(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp_fast(f64::NAN), 0.0);
    }

    /// Two clusters far apart (relative to small spreads) and a few outliers, so that at
    /// small spreads some rows take the symmetric kernel and some the per-row form.
    fn clustered(seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        let mut k = 0;
        Design::generate(80, 2, |x| {
            k += 1;
            let (centre, width) = match k % 10 {
                0 => (5.0 * k as f64 / 80.0, 0.3),
                1..=5 => (0.0, 0.05),
                _ => (2.0, 0.01),
            };
            x[0] = centre + width * rng.normal();
            x[1] = width * rng.normal();
            x[0].sin() + 0.1 * rng.normal()
        })
    }

    #[test]
    fn symmetric_and_per_row_kernels_agree_with_brute_force() {
        for d in [smooth(70, 0.1, 11), clustered(12)] {
            let loo = Loo::new(&d);
            let scale = loo.scale();
            let mut mixed = 0;
            for f in [0.02, 0.05, 0.1, 0.3, 1.0, 3.0, 30.0] {
                let spread = f * scale;
                let c = precision(spread);
                let m = loo.shift(c);
                let near = loo
                    .nearest
                    .iter()
                    .filter(|&&v| (c * (v - m)).abs() <= SYMMETRIC_RANGE)
                    .count();
                if near > 0 && near < d.len() {
                    mixed += 1;
                }
                let (fast, brute) = (loo.mse(spread), brute_loo(&d, spread));
                assert!(
                    (fast - brute).abs() <= 1e-12 * brute.max(1.0),
                    "spread {spread} ({near} near): {fast} vs {brute}"
                );
                // Every row in the per-row form.
                let per_row = Loo {
                    moderate: false,
                    ..Loo::new(&d)
                };
                let slow = per_row.mse(spread);
                assert!(
                    (fast - slow).abs() <= 1e-13 * slow.max(1.0),
                    "{fast} vs {slow}"
                );
            }
            assert!(mixed > 0 || d.len() == 70, "no spread mixes the two forms");
        }
    }

    #[test]
    fn huge_targets_take_the_per_row_form() {
        let mut d = smooth(40, 0.1, 13);
        d.y *= 1e150;
        let loo = Loo::new(&d);
        assert!(!loo.moderate);
        for spread in [0.05, 0.3, 3.0] {
            let (fast, brute) = (loo.mse(spread), brute_loo(&d, spread));
            assert!(fast.is_finite());
            assert!((fast - brute).abs() <= 1e-12 * brute, "{fast} vs {brute}");
        }
    }

    #[test]
    fn wide_vector_paths_give_the_same_bits() {
        let d = clustered(14);
        let loo = Loo::new(&d);
        let mut plain = Loo {
            x: loo.x.clone(),
            y: loo.y.clone(),
            nearest: Vec::new(),
            sorted: loo.sorted.clone(),
            cached: None,
            ..loo
        };
        plain.triangle_body();
        let loo = Loo::new(&d);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&plain.nearest), bits(&loo.nearest));
        assert_eq!(
            bits(plain.cached.as_deref().expect("cached")),
            bits(loo.cached.as_deref().expect("cached"))
        );
        for spread in [0.001, 0.01, 0.1, 1.0, 10.0] {
            assert_eq!(loo.mse(spread).to_bits(), loo.mse_body(spread).to_bits());
            assert_eq!(
                loo.fitted(spread).to_bits(),
                loo.fitted_body(spread).to_bits()
            );
        }
    }

    #[test]
    fn fitted_equals_the_resubstitution_mse() {
        let mut d = clustered(15);
        // A repeated row (two units at distance 0).
        for c in 0..2 {
            d.x[(1, c)] = d.x[(0, c)];
        }
        let loo = Loo::new(&d);
        for spread in [1e-6, 0.003, 0.03, 0.3, 3.0, 300.0] {
            let g = Grnn {
                samples: (0..d.len())
                    .map(|r| d.x.row(r).iter().copied().collect())
                    .collect(),
                targets: d.y.iter().copied().collect(),
                spread,
            };
            let (fast, direct) = (loo.fitted(spread), mse(&g, &d));
            assert!(
                (fast - direct).abs() <= 1e-14 * direct.max(1e-3),
                "spread {spread}: {fast} vs {direct}"
            );
        }
    }

    #[test]
    fn loo_picks_an_interior_spread() {
        let d = smooth(300, 0.2, 5);
        let loo = Loo::new(&d);
        let spreads = grid(loo.scale());
        let (tried, k) = search(&loo, &mut Context::new(0, &mut Quiet));
        let (chosen, at) = tried[k];
        let (low, high) = (loo.mse(spreads[0]), loo.mse(spreads[GRID_POINTS - 1]));
        assert!(at <= low && at <= high, "{at} vs ends {low} {high}");
        assert!(
            chosen > spreads[0] && chosen < spreads[GRID_POINTS - 1],
            "{chosen}"
        );
        // Not a grid end, and clearly better than both (over-fitting vs the mean).
        assert!(
            at < 0.8 * low && at < 0.5 * high,
            "{at} vs ends {low} {high}"
        );
        // The noise variance is 0.04: a sensible smoother gets near it.
        assert!(at < 0.06, "{at}");
        let (g, t) = fit(
            &d,
            &GrnnOptions::default(),
            &mut Context::new(0, &mut Quiet),
        )
        .expect("fit");
        assert_eq!(g.spread, chosen);
        assert_eq!(t.stop, Stop::Direct);
        assert!((t.error - mse(&g, &d)).abs() < 1e-15);
    }

    #[test]
    fn beats_linear_least_squares_on_a_nonlinear_function() {
        let train = smooth(400, 0.05, 7);
        let test = smooth(200, 0.0, 8);
        let (g, _) = fit(
            &train,
            &GrnnOptions::default(),
            &mut Context::new(0, &mut Quiet),
        )
        .expect("fit");
        // Linear least squares with an intercept, by SVD.
        let lin = |d: &Design| d.x.clone().insert_column(2, 1.0);
        let theta = lin(&train)
            .svd(true, true)
            .solve(&train.y, 1e-12)
            .expect("ls");
        let ls = (lin(&test) * theta - &test.y).norm_squared() / test.len() as f64;
        let grnn = mse(&g, &test);
        assert!(grnn < 0.2 * ls, "grnn {grnn} vs linear {ls}");
    }

    #[test]
    fn options_parse_and_fixed_spread_is_kept() {
        let keys = |v: &str| Keys {
            spec: format!("grnn:spread={v}"),
            pairs: vec![("spread".into(), v.into())],
        };
        assert_eq!(
            GrnnOptions::parse(&keys("0.25")).expect("fixed").spread,
            Spread::Fixed(0.25)
        );
        assert_eq!(
            GrnnOptions::parse(&keys("loo")).expect("loo").spread,
            Spread::Loo
        );
        assert!(GrnnOptions::parse(&keys("0")).is_err());
        assert!(GrnnOptions::parse(&keys("-1")).is_err());
        assert!(GrnnOptions::parse(&keys("wide")).is_err());
        let d = smooth(20, 0.1, 1);
        let opts = GrnnOptions::parse(&keys("0.25")).expect("fixed");
        let (g, _) = fit(&d, &opts, &mut Context::new(0, &mut Quiet)).expect("fit");
        assert_eq!(g.spread, 0.25);
        assert_eq!(g.samples.len(), 20);
        assert!(fit(&d.slice(0..1), &opts, &mut Context::new(0, &mut Quiet)).is_err());
    }
}
