//! The five correlation tests of Billings and Voon on a model's residuals `e` and its input
//! `u`, with the textbook estimator (the air-motor reference, sections 3 and 8).
//!
//! | name       | function                                       | lags        |
//! |------------|------------------------------------------------|-------------|
//! | `phi_ee`   | `E[e(t-tau) e(t)]` = delta(tau)                | -L..L, tau = 0 not judged |
//! | `phi_ue`   | `E[u(t-tau) e(t)]` = 0                         | -L..L       |
//! | `phi_u2e`  | `E[u2'(t-tau) e(t)]` = 0                       | -L..L       |
//! | `phi_u2e2` | `E[u2'(t-tau) e2'(t)]` = 0                     | -L..L       |
//! | `phi_eeu`  | `E[e(t) e(t-1-tau) u(t-1-tau)]` = 0            | 0..L        |
//!
//! **Estimator.** Only the samples whose `used` flag is true count (a prediction's `used` mask
//! drops the first `max_lag` samples of every segment); `N` is their number.
//!
//! 1. Means are removed over the whole record (all used samples of all segments):
//!    `e' = e - mean(e)`, `u' = u - mean(u)`.
//! 2. The derived signals, each made zero-mean over the whole record as well (the textbook
//!    removes the means of both signals of every test): `u2' = u'^2 - mean(u'^2)`,
//!    `e2' = e'^2 - mean(e'^2)` and `(e'u')' = e'u' - mean(e'u')`. Note that `u` is centred
//!    *before* squaring: the tests then do not depend on an offset or a scale of `u` (raw counts
//!    or the model's scaled input give the same values), and `u^2` of an input with a large
//!    offset, nearly an affine function of `u`, would only repeat `phi_ue`. For a zero-mean
//!    input this is the reference's `u^2 - mean(u^2)`.
//! 3. One global normalisation per test, no lag-by-lag normalisation:
//!    `r_ab(tau) = sum_t a(t-tau) b(t) / sqrt(sum_t a(t)^2 * sum_t b(t)^2)`, the numerator over
//!    the pairs of samples that are both used and in the same run, the energies over all `N`
//!    used samples. A *run* is a maximal stretch of consecutive used samples (and, with
//!    [`correlation_tests_segmented`], inside one segment): no product reaches across a gap or
//!    a segment boundary. Since every segment starts with `max_lag` unused samples, runs already
//!    end at segment boundaries for any model with a lag.
//! 4. Band `+-1.96 / sqrt(N)` (95%, not `1.96/sqrt(2N-1)`). A test passes when at most 5% of
//!    its `m` judged lags fall outside the band (`phi_ee`: the lags other than 0; `outside`
//!    lists judged lags only) **and** no judged value lies outside the simultaneous 95% band
//!    `+-z_m / sqrt(N)`, `z_m = Phi^-1(1 - 0.025 / m)` (Bonferroni; 3.23 for m = 40, 3.04 for
//!    m = 21). The second condition is an addition to the 5% rule: without it one large
//!    excursion (a single missing lag term, the commonest defect) passes, being one lag of 41.
//!
//! With `phi_ee` symmetric, its negative lags are copies of the positive ones. A test whose
//! two signals cannot be correlated because one has no energy after mean removal (a constant
//! input, `u2'` of a two-level input symmetric about its mean, a residual that is exactly zero;
//! "no energy" is at most `N (16 eps max|x|)^2`, the rounding level of the signal `x`) reports
//! zeros, `degenerate: true` and passes: it cannot detect anything. For any other two-level
//! input (a PRBS) `u'^2` is an affine function of `u'` and `phi_u2e` repeats `phi_ue` up to its
//! sign. Non-finite samples (or sums overflowing) make every value NaN (JSON `null`) and every
//! test fail; so does an empty record.
//!
//! Pass rule and chance: for a valid model the number of lags outside a 95% band is about
//! binomial(m, 0.05), so with L = 20 a perfectly white residual has ~2 lags outside on average
//! and fails the "at most 5%" rule (at most 2 of 40) about one time in three per test
//! (P[binomial(40, 0.05) > 2] = 0.32); the simultaneous band adds a few percent more. Read a
//! failed test together with its values, not as a verdict alone.
//!
//! Cost: two passes for the means and energies, then the five direct O(N L) lagged sums in
//! blocks of 1024 samples: the derived signals of a block (and its lag margins) are formed into
//! small buffers that stay in the L1 cache while all lags are summed, with 16 independent
//! accumulators per sum; no allocation inside the loops and none of the size of the record. On
//! x86_64 with AVX2 the same code runs compiled for AVX2 (detected at run time; identical
//! results).

use crate::data::Dataset;
use crate::model::LinearModel;
use crate::predict::Mode;
use crate::predict::linear::predict;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Lags `-L..L` of the tests unless told otherwise.
pub const DEFAULT_LAGS: usize = 20;

/// The names of the five tests, in order.
pub const TEST_NAMES: [&str; 5] = ["phi_ee", "phi_ue", "phi_u2e", "phi_u2e2", "phi_eeu"];

/// The fraction of judged lags allowed outside the band for a test to pass.
pub const MAX_OUTSIDE_FRACTION: f64 = 0.05;

/// One correlation function with its 95% band and verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorrelationTest {
    /// `phi_ee`, `phi_ue`, `phi_u2e`, `phi_u2e2` or `phi_eeu`.
    pub name: String,
    /// The lags tau of `values`.
    pub lags: Vec<i64>,
    /// The normalised correlation at each lag (NaN, JSON `null`, when not computable).
    #[serde(with = "super::nan_null::vec")]
    pub values: Vec<f64>,
    /// Half-width of the 95% band, `1.96 / sqrt(N)`.
    #[serde(with = "super::nan_null")]
    pub band: f64,
    /// Half-width of the simultaneous 95% band over the judged lags, `z_m / sqrt(N)`.
    #[serde(with = "super::nan_null", default = "nan")]
    pub simultaneous_band: f64,
    /// The judged lags whose value lies outside the band (never tau = 0 for `phi_ee`).
    pub outside: Vec<i64>,
    /// At most 5% of the judged lags outside the band, none outside the simultaneous band.
    pub pass: bool,
    /// One of the two signals has no energy after mean removal: values are 0, the test passes.
    #[serde(default)]
    pub degenerate: bool,
}

/// The five tests and their verdicts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorrelationReport {
    /// The five tests, in the order of [`TEST_NAMES`].
    pub tests: Vec<CorrelationTest>,
    /// The first three pass (the judgement for linear models).
    pub linear_pass: bool,
    /// All five pass (the judgement for nonlinear models).
    pub nonlinear_pass: bool,
    /// How the values were computed, in one sentence for the output.
    pub estimator: String,
}

impl CorrelationReport {
    /// The test named `name`, if there is one.
    pub fn test(&self, name: &str) -> Option<&CorrelationTest> {
        self.tests.iter().find(|t| t.name == name)
    }
}

/// The five tests on residuals `e` and input `u` over the used samples, lags `-L..L`
/// (`L = max_lag`, cut to N - 1). Runs of consecutive used samples are the stretches no
/// product reaches across (see the module documentation); never panics, samples beyond the
/// shortest of the three slices are ignored.
pub fn correlation_tests(u: &[f64], e: &[f64], used: &[bool], max_lag: usize) -> CorrelationReport {
    let n = u.len().min(e.len()).min(used.len());
    #[allow(clippy::single_range_in_vec_init)]
    let whole = [0..n];
    correlation_tests_segmented(u, e, used, &whole, max_lag)
}

/// As [`correlation_tests`], with runs also ending at the boundaries of `segments` (samples
/// outside every segment do not count): for models without any lag, whose `used` mask does
/// not mark segment starts.
pub fn correlation_tests_segmented(
    u: &[f64],
    e: &[f64],
    used: &[bool],
    segments: &[Range<usize>],
    max_lag: usize,
) -> CorrelationReport {
    let n = u.len().min(e.len()).min(used.len());
    let (u, e) = (&u[..n], &e[..n]);
    let runs = runs(&used[..n], segments);
    // Pass 1: the number of samples, the means of u and e, their largest magnitudes.
    let mut count = 0usize;
    let mut first = [0.0f64; 4];
    for r in &runs {
        count += r.len();
        let m = first_moments(&u[r.clone()], &e[r.clone()]);
        first[0] += m[0];
        first[1] += m[1];
        first[2] = first[2].max(m[2]);
        first[3] = first[3].max(m[3]);
    }
    let [sum_u, sum_e, max_u, max_e] = first;
    let lag = max_lag.min(count.saturating_sub(1));
    let estimator = estimator_sentence(count, runs.len(), lag);
    // A non-finite sample (or an overflow) makes a sum non-finite.
    if count == 0 || !(sum_u.is_finite() && sum_e.is_finite()) {
        let tests = TEST_NAMES.iter().map(|name| failed(name, lag)).collect();
        return CorrelationReport {
            tests,
            linear_pass: false,
            nonlinear_pass: false,
            estimator,
        };
    }
    let n_used = count as f64;
    let (mu, me) = (sum_u / n_used, sum_e / n_used);
    // Pass 2: the energies of u' and e', the means of the derived signals.
    let mut second = [0.0f64; 5];
    for r in &runs {
        let m = second_moments(&u[r.clone()], &e[r.clone()], mu, me);
        for k in 0..3 {
            second[k] += m[k];
        }
        second[3] = second[3].max(m[3]);
        second[4] = second[4].max(m[4]);
    }
    let [suu, see, seu, max_up, max_ep] = second;
    // An energy at the rounding level of its signal (sixteen ulps of its largest term per
    // sample) is no energy: a constant made "zero-mean" in floating point.
    let floor = |scale: f64| n_used * (16.0 * f64::EPSILON * scale).powi(2);
    let (floor_u, floor_e) = (floor(max_u), floor(max_e));
    let (floor_u2, floor_e2, floor_eu) = (
        floor(max_up * max_up),
        floor(max_ep * max_ep),
        floor(max_ep * max_up),
    );
    let means = Means {
        u: mu,
        e: me,
        u2: suu / n_used,
        e2: see / n_used,
        eu: seu / n_used,
    };
    // Pass 3: the lagged sums, block by block, and the energies of the derived signals.
    let sums = lagged_sums(u, e, &runs, &means, lag);
    let band = 1.96 / n_used.sqrt();
    let l = lag as i64;
    let sym: Vec<i64> = (-l..=l).collect();
    // (values, degenerate) of the energies (sa, sb) with their rounding floors (fa, fb).
    let normalise = |values: &[f64], (sa, fa): (f64, f64), (sb, fb): (f64, f64)| {
        let degenerate = !(sa > fa && sb > fb);
        let norm = (sa * sb).sqrt();
        let values: Vec<f64> = values
            .iter()
            .map(|v| if degenerate { 0.0 } else { v / norm })
            .collect();
        (values, degenerate)
    };
    // Energies with their floors.
    let (en_u, en_e) = ((suu, floor_u), (see, floor_e));
    let (en_u2, en_e2, en_eu) = (
        (sums.energy_u2, floor_u2),
        (sums.energy_e2, floor_e2),
        (sums.energy_eu, floor_eu),
    );
    let mut tests = Vec::with_capacity(5);
    // phi_ee is symmetric: shifts 0..L, mirrored.
    let mirrored: Vec<f64> = (-l..=l)
        .map(|k| sums.ee[k.unsigned_abs() as usize])
        .collect();
    let (values, degenerate) = normalise(&mirrored, en_e, en_e);
    tests.push(judge(
        "phi_ee",
        sym.clone(),
        values,
        band,
        degenerate,
        |tau| tau != 0,
    ));
    for (name, values, a, b) in [
        ("phi_ue", &sums.ue, en_u, en_e),
        ("phi_u2e", &sums.u2e, en_u2, en_e),
        ("phi_u2e2", &sums.u2e2, en_u2, en_e2),
    ] {
        let (values, degenerate) = normalise(values, a, b);
        tests.push(judge(name, sym.clone(), values, band, degenerate, |_| true));
    }
    let (values, degenerate) = normalise(&sums.eeu, en_eu, en_e);
    tests.push(judge(
        "phi_eeu",
        (0..=l).collect(),
        values,
        band,
        degenerate,
        |_| true,
    ));
    let linear_pass = tests[..3].iter().all(|t| t.pass);
    let nonlinear_pass = tests.iter().all(|t| t.pass);
    CorrelationReport {
        tests,
        linear_pass,
        nonlinear_pass,
        estimator,
    }
}

/// The five tests on the one-step-ahead residuals of `model` on `data` (raw units), with
/// segments respected: the tests that validate an identified model.
pub fn residual_correlation(
    model: &LinearModel,
    data: &Dataset,
    max_lag: usize,
) -> CorrelationReport {
    let p = predict(model, data, Mode::OneStep);
    let e = p.residuals(&data.y);
    correlation_tests_segmented(&data.u, &e, &p.used, &data.segments, max_lag)
}

/// The maximal runs of used samples inside the segments (clipped to the data, overlaps
/// skipped), as index ranges.
fn runs(used: &[bool], segments: &[Range<usize>]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut done = 0usize;
    for seg in segments {
        let (s, t) = (seg.start.max(done), seg.end.min(used.len()));
        if s >= t {
            continue;
        }
        done = t;
        let mut i = s;
        while i < t {
            match used[i..t].iter().position(|&b| b) {
                None => break,
                Some(k) => {
                    let start = i + k;
                    let len = used[start..t].iter().position(|&b| !b).unwrap_or(t - start);
                    out.push(start..start + len);
                    i = start + len;
                }
            }
        }
    }
    out
}

/// Lanes of the moment sums.
const MOMENT_LANES: usize = 4;

/// `[sum u, sum e, max |u|, max |e|]`, in lanes (vectorised).
fn first_moments(u: &[f64], e: &[f64]) -> [f64; 4] {
    let n = u.len().min(e.len());
    let (cu, ru) = u[..n].as_chunks::<MOMENT_LANES>();
    let (ce, re) = e[..n].as_chunks::<MOMENT_LANES>();
    let mut acc = [[0.0f64; MOMENT_LANES]; 4];
    for (x, y) in cu.iter().zip(ce) {
        for k in 0..MOMENT_LANES {
            acc[0][k] += x[k];
            acc[1][k] += y[k];
            acc[2][k] = acc[2][k].max(x[k].abs());
            acc[3][k] = acc[3][k].max(y[k].abs());
        }
    }
    let mut out = [
        acc[0].iter().sum(),
        acc[1].iter().sum(),
        acc[2].iter().fold(0.0f64, |m, &x| m.max(x)),
        acc[3].iter().fold(0.0f64, |m, &x| m.max(x)),
    ];
    for (x, y) in ru.iter().zip(re) {
        out[0] += x;
        out[1] += y;
        out[2] = out[2].max(x.abs());
        out[3] = out[3].max(y.abs());
    }
    out
}

/// With `u' = u - mu`, `e' = e - me`: `[sum u'^2, sum e'^2, sum e'u', max |u'|, max |e'|]`.
fn second_moments(u: &[f64], e: &[f64], mu: f64, me: f64) -> [f64; 5] {
    let n = u.len().min(e.len());
    let (cu, ru) = u[..n].as_chunks::<MOMENT_LANES>();
    let (ce, re) = e[..n].as_chunks::<MOMENT_LANES>();
    let mut acc = [[0.0f64; MOMENT_LANES]; 5];
    for (x, y) in cu.iter().zip(ce) {
        for k in 0..MOMENT_LANES {
            let (x, y) = (x[k] - mu, y[k] - me);
            acc[0][k] += x * x;
            acc[1][k] += y * y;
            acc[2][k] += y * x;
            acc[3][k] = acc[3][k].max(x.abs());
            acc[4][k] = acc[4][k].max(y.abs());
        }
    }
    let mut out = [
        acc[0].iter().sum(),
        acc[1].iter().sum(),
        acc[2].iter().sum(),
        acc[3].iter().fold(0.0f64, |m, &x| m.max(x)),
        acc[4].iter().fold(0.0f64, |m, &x| m.max(x)),
    ];
    for (x, y) in ru.iter().zip(re) {
        let (x, y) = (x - mu, y - me);
        out[0] += x * x;
        out[1] += y * y;
        out[2] += y * x;
        out[3] = out[3].max(x.abs());
        out[4] = out[4].max(y.abs());
    }
    out
}

/// Means over the used samples: of `u` and `e`, then of `u'^2`, `e'^2` and `e'u'`.
struct Means {
    u: f64,
    e: f64,
    u2: f64,
    e2: f64,
    eu: f64,
}

/// Unnormalised lagged sums of the five tests and the energies of the derived signals.
struct Sums {
    /// `sum e'(t-s) e'(t)`, s = 0..L.
    ee: Vec<f64>,
    /// `sum u'(t-s) e'(t)`, s = -L..L.
    ue: Vec<f64>,
    /// `sum u2'(t-s) e'(t)`, s = -L..L.
    u2e: Vec<f64>,
    /// `sum u2'(t-s) e2'(t)`, s = -L..L.
    u2e2: Vec<f64>,
    /// `sum (e'u')'(t-1-tau) e'(t)`, tau = 0..L.
    eeu: Vec<f64>,
    /// `sum u2'^2`.
    energy_u2: f64,
    /// `sum e2'^2`.
    energy_e2: f64,
    /// `sum (e'u')'^2`.
    energy_eu: f64,
}

/// Samples per block: the five derived signals of a block and its lag margins stay in the L1
/// (or at worst L2) cache while all lags are summed.
const BLOCK: usize = 1024;

/// Pass 3: for every block of every run the derived signals are formed into small buffers
/// (the block and up to L + 1 samples before and L after it, inside the run), then all lagged
/// products whose later sample `t` lies in the block are summed. No allocation in the loop.
fn lagged_sums(u: &[f64], e: &[f64], runs: &[Range<usize>], m: &Means, lag: usize) -> Sums {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has just been seen to support AVX2, the only requirement of the
        // function. It runs the same operations in the same order as the portable code (plain
        // multiplies and adds, no FMA): the results are identical, bit for bit.
        return unsafe { lagged_sums_avx2(u, e, runs, m, lag) };
    }
    lagged_sums_body::<LANES>(u, e, runs, m, lag)
}

/// [`lagged_sums`] compiled for AVX2: the same 16 lanes in four 4-wide registers instead of
/// eight 2-wide ones (about 20% faster at N = 1e5: the sums are then bound by the loads).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn lagged_sums_avx2(u: &[f64], e: &[f64], runs: &[Range<usize>], m: &Means, lag: usize) -> Sums {
    lagged_sums_body::<LANES>(u, e, runs, m, lag)
}

/// The body of [`lagged_sums`] with `LANES` accumulators per sum, inlined into each variant.
#[inline(always)]
fn lagged_sums_body<const LANES: usize>(
    u: &[f64],
    e: &[f64],
    runs: &[Range<usize>],
    m: &Means,
    lag: usize,
) -> Sums {
    let mut s = Sums {
        ee: vec![0.0; lag + 1],
        ue: vec![0.0; 2 * lag + 1],
        u2e: vec![0.0; 2 * lag + 1],
        u2e2: vec![0.0; 2 * lag + 1],
        eeu: vec![0.0; lag + 1],
        energy_u2: 0.0,
        energy_e2: 0.0,
        energy_eu: 0.0,
    };
    let block = BLOCK.max(4 * lag);
    let width = block + 2 * lag + 1;
    let mut buf = vec![0.0; 5 * width];
    let (be, rest) = buf.split_at_mut(width);
    let (bu, rest) = rest.split_at_mut(width);
    let (bu2, rest) = rest.split_at_mut(width);
    let (be2, beu) = rest.split_at_mut(width);
    let l = lag as i64;
    for run in runs {
        let (rs, re) = (run.start, run.end);
        let mut t0 = rs;
        while t0 < re {
            let t1 = t0.saturating_add(block).min(re);
            let w0 = t0.saturating_sub(lag + 1).max(rs);
            let w1 = t1.saturating_add(lag).min(re);
            let w = w1 - w0;
            for (k, (u, e)) in u[w0..w1].iter().zip(&e[w0..w1]).enumerate() {
                let (u, e) = (u - m.u, e - m.e);
                bu[k] = u;
                be[k] = e;
                bu2[k] = u * u - m.u2;
                be2[k] = e * e - m.e2;
                beu[k] = e * u - m.eu;
            }
            let core = (t0 - w0)..(t1 - w0);
            s.energy_u2 += dot::<LANES>(&bu2[core.clone()], &bu2[core.clone()]);
            s.energy_e2 += dot::<LANES>(&be2[core.clone()], &be2[core.clone()]);
            s.energy_eu += dot::<LANES>(&beu[core.clone()], &beu[core]);
            // The pairs (t - shift, t), t in [t0, t1), both in the run, in window coordinates:
            // (start of the earlier sample, start of the later one, length).
            let pairs = |shift: i64| -> Option<(usize, usize, usize)> {
                let k = shift.unsigned_abs() as usize;
                let (lo, hi) = if shift >= 0 {
                    (t0.max(rs.saturating_add(k)), t1)
                } else {
                    (t0, t1.min(re.saturating_sub(k)))
                };
                if lo >= hi {
                    return None;
                }
                let a = if shift >= 0 { lo - k } else { lo + k };
                Some((a - w0, lo - w0, hi - lo))
            };
            let (be, bu, bu2, be2, beu) = (&be[..w], &bu[..w], &bu2[..w], &be2[..w], &beu[..w]);
            for shift in -l..=l {
                if let Some((a, b, len)) = pairs(shift) {
                    let k = (shift + l) as usize;
                    let (ra, rb) = (a..a + len, b..b + len);
                    s.ue[k] += dot::<LANES>(&bu[ra.clone()], &be[rb.clone()]);
                    s.u2e[k] += dot::<LANES>(&bu2[ra.clone()], &be[rb.clone()]);
                    s.u2e2[k] += dot::<LANES>(&bu2[ra], &be2[rb]);
                }
            }
            for shift in 0..=l {
                if let Some((a, b, len)) = pairs(shift) {
                    s.ee[shift as usize] += dot::<LANES>(&be[a..a + len], &be[b..b + len]);
                }
                // phi_eeu at tau = shift: the earlier sample is t - 1 - tau.
                if let Some((a, b, len)) = pairs(shift + 1) {
                    s.eeu[shift as usize] += dot::<LANES>(&beu[a..a + len], &be[b..b + len]);
                }
            }
            t0 = t1;
        }
    }
    s
}

/// NaN, the serde default of a missing number.
fn nan() -> f64 {
    f64::NAN
}

/// The sentence that says how the tests were computed.
fn estimator_sentence(n: usize, runs: usize, lag: usize) -> String {
    format!(
        "Billings-Voon correlation tests on the N = {n} used samples ({runs} run(s) of consecutive \
         samples; no product spans a gap or a segment boundary), lags -{lag}..{lag} (phi_eeu 0..{lag}): \
         means of e and u removed over the whole record, u2' = u'^2, e2' = e'^2 and e'u' each made \
         zero-mean too; r(tau) = sum a(t-tau) b(t) / sqrt(sum a^2 * sum b^2), one global \
         normalisation per test (not lag by lag); 95% band +-1.96/sqrt(N); a test passes with at \
         most 5% of its m judged lags outside the band (phi_ee: tau != 0) and none outside the \
         simultaneous 95% band +-z_m/sqrt(N), z_m = Phi^-1(1 - 0.025/m) (Bonferroni)."
    )
}

/// A test that could not be computed.
fn failed(name: &str, lag: usize) -> CorrelationTest {
    let l = lag as i64;
    let lags: Vec<i64> = if name == "phi_eeu" {
        (0..=l).collect()
    } else {
        (-l..=l).collect()
    };
    CorrelationTest {
        name: name.to_owned(),
        values: vec![f64::NAN; lags.len()],
        outside: lags
            .iter()
            .copied()
            .filter(|&t| name != "phi_ee" || t != 0)
            .collect(),
        lags,
        band: f64::NAN,
        simultaneous_band: f64::NAN,
        pass: false,
        degenerate: false,
    }
}

/// The verdict of one test; `judged` says which lags count.
fn judge(
    name: &str,
    lags: Vec<i64>,
    values: Vec<f64>,
    band: f64,
    degenerate: bool,
    judged: impl Fn(i64) -> bool,
) -> CorrelationTest {
    let count = lags.iter().filter(|&&t| judged(t)).count();
    let outside: Vec<i64> = lags
        .iter()
        .zip(&values)
        .filter(|&(&t, &v)| judged(t) && beyond(v, band))
        .map(|(&t, _)| t)
        .collect();
    // band = 1.96 / sqrt(N): the simultaneous band scales with the same 1 / sqrt(N).
    let simultaneous_band = band / 1.96 * normal_quantile(1.0 - 0.025 / count.max(1) as f64);
    let spike = lags
        .iter()
        .zip(&values)
        .any(|(&t, &v)| judged(t) && beyond(v, simultaneous_band));
    let pass = outside.len() as f64 <= MAX_OUTSIDE_FRACTION * count as f64 && !spike;
    CorrelationTest {
        name: name.to_owned(),
        lags,
        values,
        band,
        simultaneous_band,
        outside,
        pass,
        degenerate,
    }
}

/// `|v| > limit`, or `v` is NaN.
fn beyond(v: f64, limit: f64) -> bool {
    v.abs() > limit || v.is_nan()
}

/// The standard normal quantile `Phi^-1(p)`, `0 < p < 1`: Wichura's algorithm AS 241
/// (PPND16, Applied Statistics 37, 1988), about 1e-16 relative (what Python's
/// `statistics.NormalDist().inv_cdf` computes).
fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return if p <= 0.0 {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    let poly = |c: &[f64], x: f64| c.iter().rev().fold(0.0, |acc, &k| acc * x + k);
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        const A: [f64; 8] = [
            3.387_132_872_796_366_6,
            1.331_416_678_917_843_8e2,
            1.971_590_950_306_551_3e3,
            1.373_169_376_550_946e4,
            4.592_195_393_154_987e4,
            6.726_577_092_700_87e4,
            3.343_057_558_358_813e4,
            2.509_080_928_730_122_7e3,
        ];
        const B: [f64; 8] = [
            1.0,
            4.231_333_070_160_091e1,
            6.871_870_074_920_579e2,
            5.394_196_021_424_751e3,
            2.121_379_430_158_659_7e4,
            3.930_789_580_009_271e4,
            2.872_908_573_572_194_3e4,
            5.226_495_278_852_545e3,
        ];
        return q * poly(&A, r) / poly(&B, r);
    }
    let r = (-(if q < 0.0 { p } else { 1.0 - p }).ln()).sqrt();
    let x = if r <= 5.0 {
        let r = r - 1.6;
        const C: [f64; 8] = [
            1.423_437_110_749_683_6,
            4.630_337_846_156_545,
            5.769_497_221_460_691,
            3.647_848_324_763_204_5,
            1.270_458_252_452_368_4,
            2.417_807_251_774_506e-1,
            2.272_384_498_926_918_4e-2,
            7.745_450_142_783_414e-4,
        ];
        const D: [f64; 8] = [
            1.0,
            2.053_191_626_637_759,
            1.676_384_830_183_803_8,
            6.897_673_349_851e-1,
            1.481_039_764_274_800_8e-1,
            1.519_866_656_361_645_7e-2,
            5.475_938_084_995_345e-4,
            1.050_750_071_644_416_8e-9,
        ];
        poly(&C, r) / poly(&D, r)
    } else {
        let r = r - 5.0;
        const E: [f64; 8] = [
            6.657_904_643_501_103,
            5.463_784_911_164_114,
            1.784_826_539_917_291_3,
            2.965_605_718_285_049e-1,
            2.653_218_952_657_612_4e-2,
            1.242_660_947_388_078_4e-3,
            2.711_555_568_743_487_6e-5,
            2.010_334_399_292_288_1e-7,
        ];
        const F: [f64; 8] = [
            1.0,
            5.998_322_065_558_879e-1,
            1.369_298_809_227_358e-1,
            1.487_536_129_085_061_5e-2,
            7.868_691_311_456_133e-4,
            1.846_318_317_510_054_8e-5,
            1.421_511_758_316_446e-7,
            2.044_263_103_389_939_7e-15,
        ];
        poly(&E, r) / poly(&F, r)
    };
    if q < 0.0 { -x } else { x }
}

/// Accumulators per sum: 16 measured fastest (8 leaves SSE2 adds latency-bound, 32 spills).
const LANES: usize = 16;

/// `sum a b` over the common length, with `LANES` independent accumulators so that the adds
/// do not form one long dependency chain (the compiler keeps them in SIMD registers). Fused
/// kernels (several sums sharing a signal) measured slower: their accumulators spill.
#[inline(always)]
fn dot<const LANES: usize>(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (ca, ra) = a[..n].as_chunks::<LANES>();
    let (cb, rb) = b[..n].as_chunks::<LANES>();
    let mut acc = [0.0f64; LANES];
    for (x, y) in ca.iter().zip(cb) {
        for ((s, x), y) in acc.iter_mut().zip(x).zip(y) {
            *s += x * y;
        }
    }
    let mut sum: f64 = acc.iter().sum();
    for (x, y) in ra.iter().zip(rb) {
        sum += x * y;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, prbs};

    /// The estimator written out directly, lag by lag, for any mask (the reference).
    fn naive(
        u: &[f64],
        e: &[f64],
        used: &[bool],
        segments: &[Range<usize>],
        lag: usize,
    ) -> Vec<Vec<f64>> {
        // Run index of every used sample in a segment (None: not counted).
        let mut run = vec![None; used.len()];
        let mut id = 0;
        for seg in segments {
            let mut inside = false;
            for i in seg.clone() {
                if used[i] {
                    run[i] = Some(id);
                    inside = true;
                } else if inside {
                    id += 1;
                    inside = false;
                }
            }
            id += 1;
        }
        let idx: Vec<usize> = (0..used.len()).filter(|&i| run[i].is_some()).collect();
        let n = idx.len() as f64;
        let mean = |f: &dyn Fn(usize) -> f64| idx.iter().map(|&i| f(i)).sum::<f64>() / n;
        let (mu, me) = (mean(&|i| u[i]), mean(&|i| e[i]));
        let up = |i: usize| u[i] - mu;
        let ep = |i: usize| e[i] - me;
        let (mu2, me2, meu) = (
            mean(&|i| up(i) * up(i)),
            mean(&|i| ep(i) * ep(i)),
            mean(&|i| ep(i) * up(i)),
        );
        let u2 = |i: usize| up(i) * up(i) - mu2;
        let e2 = |i: usize| ep(i) * ep(i) - me2;
        let eu = |i: usize| ep(i) * up(i) - meu;
        let r = |a: &dyn Fn(usize) -> f64, b: &dyn Fn(usize) -> f64, s: i64| {
            let mut sum = 0.0;
            for &t in &idx {
                let p = t as i64 - s;
                if p >= 0
                    && (p as usize) < used.len()
                    && run[p as usize].is_some()
                    && run[p as usize] == run[t]
                {
                    sum += a(p as usize) * b(t);
                }
            }
            let sa: f64 = idx.iter().map(|&i| a(i) * a(i)).sum();
            let sb: f64 = idx.iter().map(|&i| b(i) * b(i)).sum();
            sum / (sa * sb).sqrt()
        };
        let l = lag as i64;
        vec![
            (-l..=l).map(|s| r(&ep, &ep, s)).collect(),
            (-l..=l).map(|s| r(&up, &ep, s)).collect(),
            (-l..=l).map(|s| r(&u2, &ep, s)).collect(),
            (-l..=l).map(|s| r(&u2, &e2, s)).collect(),
            (0..=l).map(|tau| r(&eu, &ep, tau + 1)).collect(),
        ]
    }

    fn white(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng::new(seed);
        (0..n).map(|_| rng.normal()).collect()
    }

    #[test]
    fn blocked_sums_equal_the_direct_estimator_with_gaps_and_segments() {
        let n = 5000;
        let mut rng = Rng::new(3);
        let u: Vec<f64> = (0..n)
            .map(|_| 3.0 + rng.normal() + 0.5 * rng.normal().powi(2))
            .collect();
        let e: Vec<f64> = (0..n)
            .map(|t: usize| 0.1 + rng.normal() + 0.3 * u[t.saturating_sub(2)])
            .collect();
        let mut used = vec![true; n];
        for t in [0, 1, 2, 1500, 1501, 3000, 3001, 3002, 3003, 4999] {
            used[t] = false;
        }
        let segments = [0..2200, 2200..2205, 2205..n];
        for (segs, lag) in [
            (std::iter::once(0..n).collect(), 20),
            (segments.to_vec(), 20),
            (segments.to_vec(), 7),
        ] {
            let report = correlation_tests_segmented(&u, &e, &used, &segs, lag);
            let want = naive(&u, &e, &used, &segs, lag);
            for (test, want) in report.tests.iter().zip(&want) {
                assert_eq!(test.values.len(), want.len());
                for (got, want) in test.values.iter().zip(want) {
                    assert!((got - want).abs() < 1e-13, "{}: {got} vs {want}", test.name);
                }
            }
            assert!((report.tests[0].values[lag] - 1.0).abs() < 1e-14);
            let used_n = used.iter().filter(|&&b| b).count();
            assert!((report.tests[0].band - 1.96 / (used_n as f64).sqrt()).abs() < 1e-15);
        }
    }

    #[test]
    fn dispatched_sums_equal_the_portable_ones_bit_for_bit() {
        let (n, lag) = (10_000, 20);
        let u: Vec<f64> = white(n, 30).iter().map(|x| x * x + 0.3 * x).collect();
        let e = white(n, 31);
        let runs = runs(&vec![true; n], &[0..4000, 4000..n]);
        let m = Means {
            u: 1.0,
            e: 0.01,
            u2: 2.0,
            e2: 1.0,
            eu: 0.1,
        };
        let (a, b) = (
            lagged_sums(&u, &e, &runs, &m, lag),
            lagged_sums_body::<LANES>(&u, &e, &runs, &m, lag),
        );
        for (x, y) in [
            (&a.ee, &b.ee),
            (&a.ue, &b.ue),
            (&a.u2e, &b.u2e),
            (&a.u2e2, &b.u2e2),
            (&a.eeu, &b.eeu),
        ] {
            assert!(x.iter().zip(y).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        assert_eq!(a.energy_eu.to_bits(), b.energy_eu.to_bits());
    }

    #[test]
    fn white_noise_passes_and_the_band_is_calibrated() {
        let n = 100_000;
        let e = white(n, 1);
        let u = white(n, 2);
        let report = correlation_tests(&u, &e, &vec![true; n], DEFAULT_LAGS);
        let names: Vec<&str> = report.tests.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, TEST_NAMES);
        let ee = &report.tests[0];
        assert_eq!(ee.lags, (-20..=20).collect::<Vec<i64>>());
        assert!(ee.pass, "{:?}", ee.outside);
        assert!(!ee.outside.contains(&0));
        assert!(report.estimator.contains("1.96/sqrt(N)"));
        let worst = ee.values.iter().enumerate().filter(|(k, _)| *k != 20);
        assert!(worst.map(|(_, v)| v.abs()).fold(0.0, f64::max) < ee.simultaneous_band);
        // (The other four may fail by chance: see the module documentation.)
        // Over many independent records about 5% of the judged lags fall outside the band.
        let (mut outside, mut judged) = (0usize, 0usize);
        for seed in 0..50 {
            let e = white(2000, 100 + seed);
            let u = white(2000, 500 + seed);
            let r = correlation_tests(&u, &e, &[true; 2000], 20);
            outside += r.tests.iter().map(|t| t.outside.len()).sum::<usize>();
            judged += 40 + 41 * 3 + 21;
        }
        let rate = outside as f64 / judged as f64;
        assert!((0.035..0.065).contains(&rate), "{rate}");
    }

    #[test]
    fn coloured_residual_fails_phi_ee() {
        let w = white(10_000, 4);
        let e: Vec<f64> = (0..w.len())
            .map(|t| w[t] + if t > 0 { 0.5 * w[t - 1] } else { 0.0 })
            .collect();
        let u = white(10_000, 5);
        let report = correlation_tests(&u, &e, &[true; 10_000], 20);
        let ee = &report.tests[0];
        assert!(!ee.pass && !report.linear_pass);
        assert!((ee.values[21] - 0.4).abs() < 0.03 && (ee.values[19] - 0.4).abs() < 0.03);
        assert!(ee.outside.contains(&1) && ee.outside.contains(&-1));
    }

    #[test]
    fn residual_correlated_with_the_input_fails_phi_ue() {
        let n = 10_000;
        let u = prbs(n, 12);
        let w = white(n, 6);
        let e: Vec<f64> = (0..n)
            .map(|t| w[t] + if t >= 3 { 0.3 * u[t - 3] } else { 0.0 })
            .collect();
        let report = correlation_tests(&u, &e, &vec![true; n], 20);
        let ue = &report.tests[1];
        assert!(!ue.pass && !report.linear_pass);
        assert!(ue.outside.contains(&3), "{:?}", ue.outside);
        assert!(ue.values[23] > ue.simultaneous_band);
        // Two levels: u'^2 is affine in u', phi_u2e repeats phi_ue up to the sign.
        for (a, b) in ue.values.iter().zip(&report.tests[2].values) {
            assert!((a.abs() - b.abs()).abs() < 1e-12);
        }
    }

    #[test]
    fn balanced_two_level_input_makes_the_quadratic_tests_degenerate() {
        // Exactly as many +1 as -1: u' = u, u'^2 = 1, u2' = 0.
        let n = 6000;
        let u: Vec<f64> = (0..n)
            .map(|t| if (t / 3) % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let report = correlation_tests(&u, &white(n, 9), &vec![true; n], 20);
        for t in &report.tests[2..4] {
            assert!(
                t.degenerate && t.pass && t.values.iter().all(|&v| v == 0.0),
                "{}",
                t.name
            );
        }
        assert!(!report.tests[0].degenerate && !report.tests[1].degenerate);
    }

    #[test]
    fn one_large_excursion_fails_through_the_simultaneous_band() {
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-15);
        assert!((normal_quantile(1.0 - 0.025 / 40.0) - 3.227_218_425_963_163).abs() < 1e-12);
        assert!((normal_quantile(1e-10) + 6.361_340_902_404_056).abs() < 1e-12);
        let lags: Vec<i64> = (-20..=20).collect();
        let mut values = vec![0.0; 41];
        values[25] = 0.02;
        let t = judge("phi_ue", lags.clone(), values.clone(), 0.01, false, |_| {
            true
        });
        assert_eq!(t.outside, [5]);
        assert!(
            !t.pass && (t.simultaneous_band - 0.01 / 1.96 * 3.234_276_754_284_397).abs() < 1e-12
        );
        values[25] = 0.015;
        values[26] = -0.011;
        assert!(
            judge("phi_ue", lags.clone(), values.clone(), 0.01, false, |_| {
                true
            })
            .pass
        );
        values[27] = 0.011;
        assert!(!judge("phi_ue", lags, values, 0.01, false, |_| true).pass);
    }

    #[test]
    fn quadratic_nonlinearity_fails_phi_u2e() {
        let n = 20_000;
        let u: Vec<f64> = white(n, 7).iter().map(|x| 5.0 + x).collect();
        let w = white(n, 8);
        let e: Vec<f64> = (0..n)
            .map(|t| {
                w[t] + if t >= 1 {
                    0.4 * ((u[t - 1] - 5.0).powi(2) - 1.0)
                } else {
                    0.0
                }
            })
            .collect();
        let report = correlation_tests(&u, &e, &vec![true; n], 20);
        assert!(
            report.tests[0].pass && report.tests[1].pass,
            "{:?}",
            &report.tests[..2]
        );
        let u2e = &report.tests[2];
        assert!(!u2e.pass && u2e.outside.contains(&1));
        assert!(!report.linear_pass && !report.nonlinear_pass);
        // Offset and scale of u do not matter.
        let scaled: Vec<f64> = u.iter().map(|x| (x - 900.0) / 150.0).collect();
        let again = correlation_tests(&scaled, &e, &vec![true; n], 20);
        for (a, b) in report.tests.iter().zip(&again.tests) {
            for (x, y) in a.values.iter().zip(&b.values) {
                assert!((x - y).abs() < 1e-10, "{}", a.name);
            }
        }
    }

    #[test]
    fn armax_one_step_residuals_are_white_and_arx_ones_are_not() {
        let m = crate::testing::armax();
        let n = 20_000;
        let u = prbs(n, 4);
        let mut rng = Rng::new(21);
        let e: Vec<f64> = (0..n).map(|_| 0.3 * rng.normal()).collect();
        let y = crate::predict::linear::simulate(&m, &u, &e);
        let data = Dataset::new(u.clone(), y.clone()).expect("data");
        let p = predict(&m, &data, Mode::OneStep);
        let report = correlation_tests(&u, &p.residuals(&y), &p.used, 20);
        assert!(report.tests[0].pass, "{:?}", report.tests[0]);
        // An ARX predictor on the same data leaves coloured residuals.
        let mut as_arx = m.clone();
        as_arx.c.clear();
        as_arx.orders.nc = 0;
        let p = predict(&as_arx, &data, Mode::OneStep);
        let report = correlation_tests(&u, &p.residuals(&y), &p.used, 20);
        assert!(!report.tests[0].pass);
    }

    #[test]
    fn residual_correlation_uses_the_one_step_residuals_segment_by_segment() {
        use crate::model::{ModelKind, Orders};
        // y(t) = 0.5 y(t-1) + u(t-1) + e(t), two experiments joined.
        let orders = Orders {
            na: 1,
            nb: 1,
            nc: 0,
            nf: 0,
            nk: 1,
        };
        let m = LinearModel::new(
            ModelKind::Arx,
            orders,
            vec![-0.5],
            vec![1.0],
            vec![],
            vec![],
        );
        let parts: Vec<Dataset> = (0..2)
            .map(|k| {
                let (u, w) = (prbs(3000, 3 + k), white(3000, 40 + u64::from(k)));
                let mut y = vec![0.0; u.len()];
                for t in 1..u.len() {
                    y[t] = 0.5 * y[t - 1] + u[t - 1] + 0.1 * w[t];
                }
                Dataset::new(u, y).expect("data")
            })
            .collect();
        let data = Dataset::join(parts);
        let report = residual_correlation(&m, &data, 20);
        assert!(
            report.estimator.contains("N = 5998 used samples (2 run(s)"),
            "{}",
            report.estimator
        );
        let p = predict(&m, &data, Mode::OneStep);
        let direct = correlation_tests(&data.u, &p.residuals(&data.y), &p.used, 20);
        assert_eq!(direct, report);
        assert!(report.tests[0].pass && report.tests[1].values.iter().all(|v| v.abs() < 0.06));
    }

    #[test]
    fn odd_inputs_never_panic() {
        let r = correlation_tests(&[], &[], &[], 20);
        assert!(!r.linear_pass && r.tests.iter().all(|t| t.lags == [0] && !t.pass));
        let r = correlation_tests(&[1.0, 2.0, 3.0], &[0.5, f64::NAN, 1.0], &[true; 3], 20);
        assert!(!r.nonlinear_pass && r.tests[0].values.iter().all(|v| v.is_nan()));
        let text = serde_json::to_string(&r).expect("json");
        let back: CorrelationReport = serde_json::from_str(&text).expect("json");
        assert!(back.tests[0].values[0].is_nan());
        let r = correlation_tests(&[1.0; 50], &[0.0; 40], &[true; 60], usize::MAX);
        assert_eq!(r.tests[0].lags.len(), 2 * 39 + 1);
        assert!(r.tests.iter().all(|t| t.degenerate && t.pass));
        // A constant that is not exactly zero-mean in floating point is still a constant.
        let r = correlation_tests(&[0.1; 30], &white(30, 3), &[true; 30], 5);
        assert!(r.tests[1].degenerate && r.tests[1].values.iter().all(|&v| v == 0.0));
        let r = correlation_tests_segmented(
            &[1.0; 9],
            &[1.0; 9],
            &[true; 9],
            &[Range { start: 7, end: 3 }, 0..100, 2..4],
            3,
        );
        assert_eq!(r.tests.len(), 5);
    }
}
