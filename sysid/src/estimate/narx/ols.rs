//! Orthogonal least squares forward selection (Chen, Cowan and Grant 1989): out of the columns
//! of a candidate matrix `P` (N rows, M candidates), pick one term at a time, each time the
//! candidate with the largest error reduction ratio
//!
//! ```text
//! ERR_j = <w_j, r>^2 / (<w_j, w_j> <y, y>)
//! ```
//!
//! where `w_j` is candidate `j` made orthogonal to the terms already selected and `r` is `y`
//! made orthogonal to them (so ERR sums to the fraction of `<y, y>` that the selected terms
//! explain). The orthogonalisation is modified Gram-Schmidt applied eagerly: once a term `q`
//! is selected, every remaining candidate is reduced against it once,
//! `w_j -= (<q, w_j> / <q, q>) q`, and its norm and its product with the reduced target are
//! recomputed in the same pass (never downdated), so the cost is `O(N M terms)`.
//!
//! Speed: columns are contiguous (nalgebra is column-major). The reduction pass goes over row
//! blocks of `BLOCK` rows, each block of every live candidate in turn, so `q`, `r` stay in L1
//! and only the candidates stream from memory; sums run in `LANES` independent accumulators
//! (vectorised, each lane summing its rows in row order, so blocking changes no bit). The same
//! pass also forms the products `<q', w_j>` with the predicted next term `q'` (the arg-max of
//! the downdated ERRs, exact in exact arithmetic): when the exact ERRs from the pass pick the
//! same term, as they nearly always do, the next step needs no separate pass for its
//! coefficients; otherwise it makes one. Either way the numbers are bit for bit those of the
//! plain two-pass algorithm. Large problems split the candidates between the available cores;
//! each column is always summed by one thread in one order, so the result does not depend on
//! the number of threads.
//!
//! A candidate whose reduced norm falls to `DEPENDENT` of its original norm (or that is zero)
//! is numerically a combination of the selected terms and is skipped from then on. The
//! weights of the selected original columns solve the unit upper-triangular system
//! `A theta = g` of the Gram-Schmidt coefficients by back-substitution (never the normal
//! equations).

use super::super::IdentifyError;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A candidate is dependent when `|w_j|^2 <= DEPENDENT |p_j|^2` (its norm fell by 1e8).
const DEPENDENT: f64 = 1e-16;

/// A term whose ERR is at most this adds nothing that rounding could tell from zero.
const NOTHING: f64 = f64::EPSILON;

/// Below this many matrix entries per pass the work stays on one thread (spawning costs more).
const PARALLEL_WORK: usize = 200_000;

/// Accumulators per reduction (a multiple of the vector width, to hide the add latency; more
/// would spill the 16 SSE registers in the fused pass).
const LANES: usize = 4;

/// Rows per block of the reduction pass (a multiple of `LANES`): the blocks of `q`, `r` and
/// the next term stay in L1 while every candidate's block streams past them.
const BLOCK: usize = 2048;

/// When forward selection stops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OlsStop {
    /// Stop once the unexplained fraction `1 - sum(ERR)` is below this.
    pub tolerance: f64,
    /// Stop once this many terms are selected.
    pub max_terms: usize,
}

/// The selected terms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Selection {
    /// Candidate column indices, in selection order.
    pub terms: Vec<usize>,
    /// The error reduction ratio of each term (same order).
    pub err: Vec<f64>,
    /// Least-squares weights of the selected original columns (same order).
    pub weights: Vec<f64>,
}

/// Selects columns of `p` that explain `y` by forward selection on the error reduction ratio;
/// stops when `1 - sum(ERR) < stop.tolerance`, when `stop.max_terms` are selected, or when no
/// remaining (independent) candidate adds anything. A zero `y` selects nothing.
pub fn forward_select(
    p: &DMatrix<f64>,
    y: &DVector<f64>,
    stop: &OlsStop,
) -> Result<Selection, IdentifyError> {
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get().min(8));
    select(p, y, stop, threads, true)
}

/// [`forward_select`] on up to `threads` threads (the result does not depend on the number);
/// `lookahead` lets each reduction pass also prepare the next term (one pass per term instead
/// of two; the same result).
fn select(
    p: &DMatrix<f64>,
    y: &DVector<f64>,
    stop: &OlsStop,
    threads: usize,
    lookahead: bool,
) -> Result<Selection, IdentifyError> {
    let (n, m) = p.shape();
    if y.len() != n {
        return Err(IdentifyError(format!(
            "OLS selection: the candidate matrix has {n} rows but the target has {} samples",
            y.len()
        )));
    }
    if n == 0 {
        return Err(IdentifyError("OLS selection: no samples".into()));
    }
    if stop.tolerance.is_nan() {
        return Err(IdentifyError("OLS selection: the tolerance is NaN".into()));
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(IdentifyError(format!(
            "OLS selection: target sample {i} is not finite ({})",
            y[i]
        )));
    }
    let cols = p.as_slice();
    if let Some(k) = cols.iter().position(|v| !v.is_finite()) {
        return Err(IdentifyError(format!(
            "OLS selection: candidate {} is not finite at row {} ({})",
            k / n,
            k % n,
            cols[k]
        )));
    }
    let y = y.as_slice();
    let yy = dot(y, y);
    let max_terms = stop.max_terms.min(m).min(n);
    let mut out = Selection {
        terms: Vec::new(),
        err: Vec::new(),
        weights: Vec::new(),
    };
    if yy == 0.0 || max_terms == 0 {
        return Ok(out);
    }

    // Per candidate: original squared norm, current squared norm, product with the residual.
    let first = {
        let jobs: Vec<(usize, &[f64])> = cols.chunks_exact(n).enumerate().collect();
        let split = if n * m >= PARALLEL_WORK { threads } else { 1 };
        parallel(jobs, split, |share| {
            share.into_iter().map(|(j, c)| (j, dot2(c, c, y))).collect()
        })
    };
    let nn0: Vec<f64> = first.iter().map(|(_, (a, _))| *a).collect();
    let mut nn = nn0.clone();
    let mut dr: Vec<f64> = first.iter().map(|(_, (_, b))| *b).collect();
    let mut alive: Vec<bool> = nn0.iter().map(|&v| v > 0.0).collect();

    let mut r = y.to_vec(); // y reduced against the terms selected so far
    let mut q = vec![0.0; n]; // the term just selected, reduced
    let mut qn = vec![0.0; n]; // the predicted next term, reduced
    let mut c = vec![0.0; m]; // <q, w_j> of the live candidates
    let mut w: Vec<f64> = Vec::new(); // the reduced candidates, allocated at the first reduction
    let mut g = Vec::new(); // coefficient of each term on the residual
    let mut coef: Vec<Vec<f64>> = Vec::new(); // coef[k][j]: candidate j against term k
    let mut explained = 0.0;
    let mut predicted = None;
    while let Some(s) = choose(&mut alive, &nn, &dr, &nn0) {
        let err = dr[s] * dr[s] / nn[s] / yy;
        if err <= NOTHING {
            break;
        }
        alive[s] = false;
        out.terms.push(s);
        out.err.push(err);
        let gs = dr[s] / nn[s];
        g.push(gs);
        explained += err;
        if out.terms.len() >= max_terms || 1.0 - explained < stop.tolerance {
            break;
        }
        let live = alive.iter().filter(|&&a| a).count();
        let split = if n * live >= PARALLEL_WORK {
            threads
        } else {
            1
        };
        let from_p = w.is_empty();

        // q = the reduced column s, and its products with the live candidates: known from the
        // last pass if it predicted s, otherwise one more pass.
        if predicted == Some(s) {
            std::mem::swap(&mut q, &mut qn);
        } else {
            let src: &[f64] = if from_p { cols } else { &w };
            q.copy_from_slice(&src[s * n..(s + 1) * n]);
            let jobs: Vec<(usize, &[f64])> = src
                .chunks_exact(n)
                .enumerate()
                .filter(|(j, _)| alive[*j])
                .collect();
            let q = &q;
            let dots = parallel(jobs, split, |share| {
                share.into_iter().map(|(j, wj)| (j, dot(q, wj))).collect()
            });
            for (j, v) in dots {
                c[j] = v;
            }
        }
        for (ri, qi) in r.iter_mut().zip(&q) {
            *ri -= gs * qi;
        }
        let qq = nn[s];
        let mut a = vec![0.0; m];
        for j in 0..m {
            if alive[j] {
                a[j] = c[j] / qq;
            }
        }

        // The next term, predicted from downdated norms and products (exact in exact
        // arithmetic); the pass below computes the candidates' products with it, and the
        // exact values decide.
        predicted = None;
        if lookahead && out.terms.len() + 1 < max_terms {
            let pnn: Vec<f64> = (0..m).map(|j| nn[j] - a[j] * c[j]).collect();
            let pdr: Vec<f64> = (0..m).map(|j| dr[j] - a[j] * dr[s]).collect();
            let mut live_now = alive.clone();
            predicted = choose(&mut live_now, &pnn, &pdr, &nn0);
        }
        if let Some(t) = predicted {
            let src: &[f64] = if from_p { cols } else { &w };
            for ((o, x), y) in qn.iter_mut().zip(&src[t * n..(t + 1) * n]).zip(&q) {
                *o = x - a[t] * y;
            }
        }

        // The reduction: w_j -= a_j q for every live candidate, with its new norm, product
        // with the residual and (when predicted) product with the next term.
        if from_p {
            w = vec![0.0; n * m];
        }
        let jobs: Vec<Job> = w
            .chunks_exact_mut(n)
            .zip(cols.chunks_exact(n))
            .enumerate()
            .filter(|(j, _)| alive[*j])
            .map(|(j, (w, pj))| Job {
                j,
                src: from_p.then_some(pj),
                w,
                a: a[j],
            })
            .collect();
        let (q, r, qn) = (&q, &r, &qn);
        let look = predicted.is_some();
        let done = parallel(jobs, split, |share| {
            if look {
                reduce::<true>(share, q, r, qn)
            } else {
                reduce::<false>(share, q, r, q)
            }
        });
        for (j, [v, d, e]) in done {
            nn[j] = v;
            dr[j] = d;
            c[j] = e;
        }
        coef.push(a);
    }

    // Back-substitution: theta_k = g_k - sum_{l > k} coef[k][terms[l]] theta_l.
    let k = out.terms.len();
    let mut theta = vec![0.0; k];
    for i in (0..k).rev() {
        let mut v = g[i];
        for l in i + 1..k {
            v -= coef[i][out.terms[l]] * theta[l];
        }
        theta[i] = v;
    }
    out.weights = theta;
    Ok(out)
}

/// Runs `f` over `jobs` split into up to `threads` contiguous shares, one thread each; the
/// results in job order.
fn parallel<J: Send, R: Send>(
    mut jobs: Vec<J>,
    threads: usize,
    f: impl Fn(Vec<J>) -> Vec<R> + Sync,
) -> Vec<R> {
    if threads <= 1 || jobs.len() < 2 {
        return f(jobs);
    }
    let share = jobs.len().div_ceil(threads);
    let mut parts = Vec::new();
    while jobs.len() > share {
        let tail = jobs.split_off(jobs.len() - share);
        parts.push(tail);
    }
    let f = &f;
    std::thread::scope(|scope| {
        let handles: Vec<_> = parts
            .into_iter()
            .map(|part| scope.spawn(move || f(part)))
            .collect();
        let mut out = f(jobs);
        for h in handles.into_iter().rev() {
            out.extend(h.join().expect("an OLS worker thread panicked"));
        }
        out
    })
}

/// Sum of the lanes in a fixed order.
fn fold(acc: [f64; LANES]) -> f64 {
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `<a, b>`.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, ta) = a.as_chunks::<LANES>();
    let (cb, tb) = b.as_chunks::<LANES>();
    let mut acc = [0.0; LANES];
    for (x, y) in ca.iter().zip(cb) {
        for l in 0..LANES {
            acc[l] += x[l] * y[l];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ta.iter().zip(tb) {
        tail += x * y;
    }
    fold(acc) + tail
}

/// `(<a, b>, <a, c>)` in one pass.
fn dot2(a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64) {
    let (ca, ta) = a.as_chunks::<LANES>();
    let (cb, tb) = b.as_chunks::<LANES>();
    let (cc, tc) = c.as_chunks::<LANES>();
    let (mut s, mut t) = ([0.0; LANES], [0.0; LANES]);
    for ((x, y), z) in ca.iter().zip(cb).zip(cc) {
        for l in 0..LANES {
            s[l] += x[l] * y[l];
            t[l] += x[l] * z[l];
        }
    }
    let (mut s0, mut t0) = (0.0, 0.0);
    for ((x, y), z) in ta.iter().zip(tb).zip(tc) {
        s0 += x * y;
        t0 += x * z;
    }
    (fold(s) + s0, fold(t) + t0)
}

/// The candidate with the largest `dr^2 / nn` among the live ones (the first on ties); marks
/// the live candidates that became dependent as dead.
fn choose(alive: &mut [bool], nn: &[f64], dr: &[f64], nn0: &[f64]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for j in 0..alive.len() {
        if alive[j] {
            if nn[j] <= DEPENDENT * nn0[j] {
                alive[j] = false;
                continue;
            }
            let e = dr[j] * dr[j] / nn[j];
            if best.is_none_or(|(_, b)| e > b) {
                best = Some((j, e));
            }
        }
    }
    best.map(|(j, _)| j)
}

/// One candidate of a reduction pass.
struct Job<'a> {
    /// Candidate index.
    j: usize,
    /// Its original column on the first reduction (then `w` is written from it).
    src: Option<&'a [f64]>,
    /// Its reduced column, updated in place.
    w: &'a mut [f64],
    /// Its coefficient on the term `q`.
    a: f64,
}

/// Lane sums `[<w, w>, <w, r>, <w, qn>]` of one candidate.
type Sums = [[f64; LANES]; 3];

/// `w = x - a q` over one block (`x` is `w` itself when `src` is `None`), accumulated.
#[inline(always)]
fn reduce_block<const LOOK: bool>(
    src: Option<&[f64]>,
    w: &mut [f64],
    q: &[f64],
    r: &[f64],
    qn: &[f64],
    a: f64,
    sums: &mut Sums,
) {
    let [mut s, mut t, mut e] = *sums;
    let (cw, _) = w.as_chunks_mut::<LANES>();
    let (cq, _) = q.as_chunks::<LANES>();
    let (cr, _) = r.as_chunks::<LANES>();
    let (cn, _) = qn.as_chunks::<LANES>();
    let mut lanes = |x: &[f64; LANES],
                     o: &mut [f64; LANES],
                     y: &[f64; LANES],
                     z: &[f64; LANES],
                     u: &[f64; LANES]| {
        for l in 0..LANES {
            let v = x[l] - a * y[l];
            o[l] = v;
            s[l] += v * v;
            t[l] += v * z[l];
            if LOOK {
                e[l] += v * u[l];
            }
        }
    };
    match src {
        Some(p) => {
            let (cp, _) = p.as_chunks::<LANES>();
            for ((((o, x), y), z), u) in cw.iter_mut().zip(cp).zip(cq).zip(cr).zip(cn) {
                lanes(x, o, y, z, u);
            }
        }
        None => {
            for (((o, y), z), u) in cw.iter_mut().zip(cq).zip(cr).zip(cn) {
                let x = *o;
                lanes(&x, o, y, z, u);
            }
        }
    }
    *sums = [s, t, e];
}

/// The reduction pass over a share of candidates: `w_j = src_j - a_j q`, returning for each
/// `(j, [<w, w>, <w, r>, <w, qn>])` (the last 0 unless `LOOK`). Row blocks go over all the
/// candidates in turn; each lane sums its rows in row order, so the sums are those of one
/// unblocked pass (and of [`dot`]).
fn reduce<const LOOK: bool>(
    mut jobs: Vec<Job>,
    q: &[f64],
    r: &[f64],
    qn: &[f64],
) -> Vec<(usize, [f64; 3])> {
    let n = q.len();
    let body = n - n % LANES;
    let mut sums = vec![[[0.0; LANES]; 3]; jobs.len()];
    let mut b0 = 0;
    while b0 < body {
        let b1 = (b0 + BLOCK).min(body);
        let (qb, rb, nb) = (&q[b0..b1], &r[b0..b1], &qn[b0..b1]);
        for (job, acc) in jobs.iter_mut().zip(&mut sums) {
            let src = job.src.map(|p| &p[b0..b1]);
            reduce_block::<LOOK>(src, &mut job.w[b0..b1], qb, rb, nb, job.a, acc);
        }
        b0 = b1;
    }
    jobs.into_iter()
        .zip(sums)
        .map(|(job, [s, t, e])| {
            let (mut s0, mut t0, mut e0) = (0.0, 0.0, 0.0);
            for i in body..n {
                let x = job.src.map_or(job.w[i], |p| p[i]);
                let v = x - job.a * q[i];
                job.w[i] = v;
                s0 += v * v;
                t0 += v * r[i];
                if LOOK {
                    e0 += v * qn[i];
                }
            }
            (job.j, [fold(s) + s0, fold(t) + t0, fold(e) + e0])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use airmotor_rng::SplitMix64 as Rng;
    use nalgebra::SVD;

    /// Least squares of `y` on the columns `terms` of `p` by SVD: (weights, SSE).
    fn svd_ls(p: &DMatrix<f64>, y: &DVector<f64>, terms: &[usize]) -> (Vec<f64>, f64) {
        let a = p.select_columns(terms);
        let svd = SVD::new(a.clone(), true, true);
        let w = svd.solve(y, 1e-14).expect("svd solve");
        let e = y - &a * &w;
        (w.iter().copied().collect(), e.dot(&e))
    }

    /// Candidates 1, x1, x2, x3 and the six products x_i x_j (i <= j) of uniform inputs.
    fn poly(n: usize, seed: u64) -> DMatrix<f64> {
        let mut rng = Rng::new(seed);
        let x: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                [
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ]
            })
            .collect();
        let mut p = DMatrix::zeros(n, 10);
        for (r, v) in x.iter().enumerate() {
            let mut c = 0;
            p[(r, c)] = 1.0;
            for vi in v {
                c += 1;
                p[(r, c)] = *vi;
            }
            for i in 0..3 {
                for j in i..3 {
                    c += 1;
                    p[(r, c)] = v[i] * v[j];
                }
            }
        }
        p
    }

    #[test]
    fn picks_the_true_terms_with_least_squares_weights() {
        let p = poly(400, 1);
        let mut rng = Rng::new(2);
        // y = 0.5 + 2 x1 - 0.8 x2 x3 + 0.3 x1^2 + noise: columns 0, 1, 8, 4.
        let y = DVector::from_iterator(
            400,
            (0..400).map(|r| {
                0.5 + 2.0 * p[(r, 1)] - 0.8 * p[(r, 8)] + 0.3 * p[(r, 4)] + 0.01 * rng.normal()
            }),
        );
        let stop = OlsStop {
            tolerance: 1e-3,
            max_terms: 10,
        };
        let s = forward_select(&p, &y, &stop).expect("select");
        let mut t = s.terms.clone();
        t.sort_unstable();
        assert_eq!(t, vec![0, 1, 4, 8], "{s:?}");
        let (w, sse) = svd_ls(&p, &y, &s.terms);
        for (a, b) in s.weights.iter().zip(&w) {
            assert!((a - b).abs() <= 1e-9, "{:?} vs {w:?}", s.weights);
        }
        let explained: f64 = s.err.iter().sum();
        let yy = y.dot(&y);
        assert!(
            (explained - (1.0 - sse / yy)).abs() < 1e-12,
            "{explained} {sse} {yy}"
        );
        assert!((s.weights[s.terms.iter().position(|&j| j == 1).unwrap()] - 2.0).abs() < 0.01);
    }

    #[test]
    fn stops_at_the_tolerance_and_at_max_terms() {
        let p = poly(300, 3);
        // Noise-free y on three terms: after them the unexplained fraction is ~1e-30.
        let y = DVector::from_iterator(
            300,
            (0..300).map(|r| p[(r, 2)] - 0.5 * p[(r, 5)] + 0.25 * p[(r, 9)]),
        );
        let all = OlsStop {
            tolerance: 1e-12,
            max_terms: 10,
        };
        let s = forward_select(&p, &y, &all).expect("select");
        assert_eq!(s.terms.len(), 3, "{s:?}");
        assert!(1.0 - s.err.iter().sum::<f64>() < 1e-12);
        // A loose tolerance stops as soon as the unexplained fraction is below it.
        let loose = OlsStop {
            tolerance: 0.5,
            max_terms: 10,
        };
        let s1 = forward_select(&p, &y, &loose).expect("select");
        let sum: f64 = s1.err.iter().sum();
        assert!(
            1.0 - sum < 0.5 && 1.0 - (sum - s1.err.last().unwrap()) >= 0.5,
            "{s1:?}"
        );
        assert!(s1.terms.len() < 3);
        let two = OlsStop {
            tolerance: 0.0,
            max_terms: 2,
        };
        let s2 = forward_select(&p, &y, &two).expect("select");
        assert_eq!(s2.terms.len(), 2);
        assert_eq!(s2.terms[..], s.terms[..2]);
    }

    #[test]
    fn dependent_candidates_are_skipped() {
        let mut rng = Rng::new(4);
        let n = 200;
        let mut p = DMatrix::zeros(n, 7);
        for r in 0..n {
            let (a, b, c) = (rng.normal(), rng.normal(), rng.normal());
            // a, a again, 2a, b, a + b, c, and a zero column.
            for (k, v) in [a, a, 2.0 * a, b, a + b, c, 0.0].into_iter().enumerate() {
                p[(r, k)] = v;
            }
        }
        let y = DVector::from_iterator(
            n,
            (0..n).map(|r| p[(r, 0)] + 0.5 * p[(r, 3)] + 0.2 * p[(r, 5)] + 0.1 * rng.normal()),
        );
        let stop = OlsStop {
            tolerance: 0.0,
            max_terms: 7,
        };
        let s = forward_select(&p, &y, &stop).expect("select");
        // The rank is 3: three terms, then nothing independent is left.
        assert_eq!(s.terms.len(), 3, "{s:?}");
        assert!(!s.terms.contains(&6));
        let (w, _) = svd_ls(&p, &y, &s.terms);
        for (a, b) in s.weights.iter().zip(&w) {
            assert!((a - b).abs() <= 1e-9, "{:?} vs {w:?}", s.weights);
        }
        assert!(s.weights.iter().all(|w| w.abs() < 10.0));
    }

    #[test]
    fn threads_do_not_change_the_result() {
        let mut rng = Rng::new(5);
        let (n, m) = (20_003, 12);
        let p = DMatrix::from_fn(n, m, |_, _| rng.normal());
        let y = DVector::from_fn(n, |r, _| p[(r, 3)] - 0.3 * p[(r, 7)] + 0.5 * rng.normal());
        let stop = OlsStop {
            tolerance: 0.0,
            max_terms: 6,
        };
        let one = select(&p, &y, &stop, 1, true).expect("one");
        let two = select(&p, &y, &stop, 2, true).expect("two");
        let three = select(&p, &y, &stop, 3, false).expect("three");
        assert_eq!(one, two);
        assert_eq!(one, three);
        assert_eq!(&one.terms[..2], &[3, 7]);
        let (w, _) = svd_ls(&p, &y, &one.terms);
        for (a, b) in one.weights.iter().zip(&w) {
            assert!((a - b).abs() <= 1e-9);
        }
    }

    #[test]
    fn each_term_is_the_one_that_lowers_the_sse_most() {
        // ERR greedy = SSE greedy: each step adds the candidate whose least-squares refit
        // leaves the smallest residual, and its ERR is the drop in SSE over <y, y>.
        let mut rng = Rng::new(6);
        let (n, m) = (301, 15);
        let base = DMatrix::from_fn(n, 4, |_, _| rng.normal());
        // Correlated candidates: random mixtures of four sources plus a little noise.
        let mix = DMatrix::from_fn(4, m, |_, _| rng.normal());
        let p = &base * &mix + DMatrix::from_fn(n, m, |_, _| 0.3 * rng.normal());
        let y = DVector::from_fn(n, |r, _| p[(r, 2)] - 0.7 * p[(r, 9)] + 0.4 * rng.normal());
        let stop = OlsStop {
            tolerance: 0.0,
            max_terms: 8,
        };
        let s = forward_select(&p, &y, &stop).expect("select");
        assert_eq!(s.terms.len(), 8);
        let yy = y.dot(&y);
        let mut chosen: Vec<usize> = Vec::new();
        let mut sse = yy;
        for (k, &t) in s.terms.iter().enumerate() {
            let (best, best_sse) = (0..m)
                .filter(|j| !chosen.contains(j))
                .map(|j| {
                    let mut c = chosen.clone();
                    c.push(j);
                    (j, svd_ls(&p, &y, &c).1)
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("candidates");
            assert_eq!(t, best, "step {k}: {:?}", s.terms);
            assert!(((sse - best_sse) / yy - s.err[k]).abs() < 1e-12, "step {k}");
            chosen.push(t);
            sse = best_sse;
        }
    }

    #[test]
    fn bad_input_is_refused_in_words() {
        let p = DMatrix::from_element(5, 2, 1.0);
        let stop = OlsStop {
            tolerance: 0.0,
            max_terms: 2,
        };
        let e = forward_select(&p, &DVector::zeros(4), &stop).expect_err("rows");
        assert!(e.0.contains("5 rows") && e.0.contains("4 samples"), "{e}");
        let mut q = p.clone();
        q[(3, 1)] = f64::NAN;
        let e = forward_select(&q, &DVector::from_element(5, 1.0), &stop).expect_err("nan");
        assert!(e.0.contains("candidate 1") && e.0.contains("row 3"), "{e}");
        let none = forward_select(&p, &DVector::zeros(5), &stop).expect("zero target");
        assert!(none.terms.is_empty() && none.weights.is_empty());
    }
}
