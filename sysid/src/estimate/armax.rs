//! ARMAX `A(q) y(t) = B(q) u(t-nk) + C(q) e(t)` by extended least squares (ELS) or by
//! prediction-error minimisation (PEM, Levenberg-Marquardt with the analytic gradient).
//!
//! **ELS** (pseudo-linear regression): iteration 0 is ARX least squares (C = 1); each further
//! iteration computes the one-step prediction errors `e = (A y - B u(t-nk)) / C` of the previous
//! estimate (C stabilised first, see [`super::pem`]) and solves least squares (Householder QR)
//! on the regressors `[-y(t-1..na), u(t-nk..), e(t-1..nc)]`. The iteration is a fixed-point
//! iteration `theta <- theta + alpha (LS(theta) - theta)`: alpha starts at 1 and halves (down
//! to [`MIN_RELAXATION`]) whenever the fixed-point residual `|LS(theta) - theta| / |LS(theta)|`
//! grows, which tames the oscillation plain ELS shows on some data (seen with a C whose root
//! lies outside the circle) without moving the fixed point. It stops when that residual falls
//! below [`ELS_TOLERANCE`]; if that does not happen within [`ELS_MAX_ITERATIONS`],
//! `fit(.., Els)` returns an error that says so (ELS has no cost guarantee, so an unconverged
//! iterate is not offered as a result) and suggests PEM.
//! Covariance: `sigma^2 (Phi' Phi)^-1` of the last regression, `sigma^2 = SSE / (N - p)` of the
//! prediction errors. It treats the residual regressors as known, so it understates the
//! uncertainty of a and c somewhat (by ~20 % on the tests' data); PEM's covariance is the
//! asymptotically correct one.
//!
//! **PEM** starts from the ELS iterate with the lowest cost after at most
//! [`PEM_START_ITERATIONS`] ELS iterations (converged or not; iteration 0 is the ARX fit) and
//! minimises the sum of squared prediction errors with [`super::pem`]'s Levenberg-Marquardt,
//! keeping C's roots inside the unit circle (from the ARX fit with C = 1 if an ELS regression
//! fails). The descent is monotone: its cost is never above its start's.
//!
//! Both restart the prediction errors at every segment and skip each segment's first
//! `max(na, nk + nb - 1, nc)` samples in the cost.

use super::IdentifyError;
use super::pem::{self, Report, Structure};
use crate::data::Dataset;
use crate::model::{LinearModel, ModelKind, Orders};

/// ELS stops when the fixed-point residual `|LS(theta) - theta| / |LS(theta)|` falls below this.
pub const ELS_TOLERANCE: f64 = 1e-8;

/// ELS gives up (with an error) after this many iterations.
pub const ELS_MAX_ITERATIONS: usize = 500;

/// The smallest under-relaxation factor of an oscillating ELS iteration.
pub const MIN_RELAXATION: f64 = 1.0 / 64.0;

/// ELS iterations used to start PEM.
pub const PEM_START_ITERATIONS: usize = 20;

/// How to estimate an ARMAX model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ArmaxMethod {
    /// Extended least squares (iterated regression on the previous residuals).
    Els,
    /// Prediction-error minimisation by Levenberg-Marquardt, started from ELS.
    #[default]
    Pem,
}

impl std::str::FromStr for ArmaxMethod {
    type Err = IdentifyError;

    /// `els` or `pem`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "els" => Ok(ArmaxMethod::Els),
            "pem" => Ok(ArmaxMethod::Pem),
            other => Err(IdentifyError(format!(
                "ARMAX method `{other}`: use els or pem"
            ))),
        }
    }
}

/// Fits an ARMAX model (orders na, nb, nc, nk; nf must be 0).
pub fn fit(
    data: &Dataset,
    orders: Orders,
    method: ArmaxMethod,
) -> Result<LinearModel, IdentifyError> {
    fit_with_report(data, orders, method).map(|(model, _)| model)
}

/// Fits an ARMAX model and says how the iteration went.
pub fn fit_with_report(
    data: &Dataset,
    orders: Orders,
    method: ArmaxMethod,
) -> Result<(LinearModel, Report), IdentifyError> {
    let what = format!(
        "ARMAX({}, {}, {}, {})",
        orders.na, orders.nb, orders.nc, orders.nk
    );
    if orders.nf != 0 {
        return Err(IdentifyError(format!(
            "{what}: ARMAX has no F polynomial (nf = {}); use OE",
            orders.nf
        )));
    }
    let st = Structure {
        na: orders.na,
        nb: orders.nb,
        nc: orders.nc,
        nf: 0,
        nk: orders.nk,
    };
    let n = pem::check(data, &st, &what)?;
    let (theta, covariance, noise_variance, report) = match method {
        ArmaxMethod::Els => {
            let els = els(data, &st, n, ELS_MAX_ITERATIONS, &what)?;
            if !els.report.converged {
                return Err(IdentifyError(format!(
                    "{what}: extended least squares did not converge in {} iterations (last fixed-point residual \
                     {:.1e}); use method=pem",
                    els.report.iterations, els.last_change
                )));
            }
            (els.theta, els.covariance, els.noise_variance, els.report)
        }
        ArmaxMethod::Pem => {
            // A later ELS regression can fail where ARX does not (e.g. residuals that are
            // all rounding noise): start from ARX (C = 1) then.
            let start = match els(data, &st, n, PEM_START_ITERATIONS, &what) {
                Ok(start) => start,
                Err(_) => els(data, &st, n, 0, &what)?,
            };
            let est = pem::minimise(data, &st, &start.best, n, &what)?;
            (est.theta, est.covariance, est.noise_variance, est.report)
        }
    };
    let [ra, rb, rc, _] = st.ranges();
    let mut model = LinearModel::new(
        ModelKind::Armax,
        orders,
        theta[ra].to_vec(),
        theta[rb].to_vec(),
        theta[rc].to_vec(),
        Vec::new(),
    );
    model.covariance = covariance;
    model.noise_variance = noise_variance;
    Ok((model, report))
}

/// What ELS produced.
struct Els {
    /// The last iterate.
    theta: Vec<f64>,
    /// The iterate with the lowest prediction-error cost.
    best: Vec<f64>,
    covariance: Option<Vec<Vec<f64>>>,
    noise_variance: f64,
    last_change: f64,
    report: Report,
}

/// Extended least squares, at most `max_iterations` regressions after the ARX one.
fn els(
    data: &Dataset,
    st: &Structure,
    n: usize,
    max_iterations: usize,
    what: &str,
) -> Result<Els, IdentifyError> {
    let (m, p) = (st.max_lag(), st.params());
    let name = |j: usize| st.name(j);
    let (phi, target) = pem::regressors(data, st.na, st.nb, st.nk, m, n, None);
    let arx = pem::least_squares(phi, n, st.na + st.nb, target, name, what)?;
    let mut theta = arx.theta.clone();
    theta.resize(p, 0.0);
    let mut r = arx.r;
    let mut e = Vec::new();
    let mut sse = pem::evaluate(data, st, &theta, n, &mut e, None);
    let (mut best, mut best_sse) = (theta.clone(), sse);
    let (mut iterations, mut converged, mut last_change) = (0usize, st.nc == 0, 0.0);
    let mut relaxation = 1.0;
    while !converged && iterations < max_iterations {
        iterations += 1;
        let (phi, target) = pem::regressors(data, st.na, st.nb, st.nk, m, n, Some((&e, st.nc)));
        let sol = pem::least_squares(phi, n, p, target, name, what)?;
        // The fixed-point residual |LS(theta) - theta| / |LS(theta)|: zero at the ELS solution.
        let diff = sol
            .theta
            .iter()
            .zip(&theta)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        let size = sol.theta.iter().map(|v| v * v).sum::<f64>().sqrt();
        let change = if size > 0.0 { diff / size } else { diff };
        if iterations > 1 && change > last_change {
            // The plain iteration oscillates: under-relax (same fixed point, smaller steps).
            relaxation = f64::max(relaxation * 0.5, MIN_RELAXATION);
        }
        last_change = change;
        for (t, s) in theta.iter_mut().zip(&sol.theta) {
            *t += relaxation * (s - *t);
        }
        pem::stabilize_theta(st, &mut theta);
        r = sol.r;
        sse = pem::evaluate(data, st, &theta, n, &mut e, None);
        if !sse.is_finite() {
            return Err(IdentifyError(format!(
                "{what}: extended least squares diverged (non-finite residuals)"
            )));
        }
        if sse < best_sse {
            (best, best_sse) = (theta.clone(), sse);
        }
        converged = last_change < ELS_TOLERANCE;
    }
    let noise_variance = sse / (n - p) as f64;
    // R of the last regression (ARX's when C = 1); QR keeps the regressors' column norms.
    let covariance = if r.len() == p * p {
        full_rank_covariance(&r, p, noise_variance)
    } else {
        None
    };
    let note = if converged {
        format!("fixed-point residual {last_change:.1e} after {iterations} iterations")
    } else {
        format!("fixed-point residual still {last_change:.1e} after {iterations} iterations")
    };
    let report = Report {
        method: "els",
        iterations,
        converged,
        sse,
        samples: n,
        note,
    };
    Ok(Els {
        theta,
        best,
        covariance,
        noise_variance,
        last_change,
        report,
    })
}

/// `sigma2 (R'R)^-1` from the R of a regression (R's column norms are the regressors').
fn full_rank_covariance(r: &[f64], p: usize, sigma2: f64) -> Option<Vec<Vec<f64>>> {
    let norms: Vec<f64> = (0..p)
        .map(|j| {
            (0..p)
                .map(|i| r[j * p + i] * r[j * p + i])
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    pem::covariance(r, p, &norms, sigma2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, binary, simulate};

    const A: [f64; 2] = [-1.5, 0.7];
    const B: [f64; 2] = [1.0, 0.5];
    const ORDERS: Orders = Orders {
        na: 2,
        nb: 2,
        nc: 1,
        nf: 0,
        nk: 1,
    };

    fn data(seed: u64, n: usize, c: &[f64], sigma: f64) -> Dataset {
        let mut rng = Rng::from_state(seed);
        let u = binary(&mut rng, n, 1);
        let e: Vec<f64> = (0..n).map(|_| sigma * rng.normal()).collect();
        let y = simulate(&A, &B, c, &[], 1, &u, &e);
        Dataset::new(u, y).expect("data")
    }

    fn theta(m: &LinearModel) -> Vec<f64> {
        m.a.iter().chain(&m.b).chain(&m.c).copied().collect()
    }

    /// Asserts every parameter lies within `k` standard deviations of the truth.
    fn assert_within(m: &LinearModel, truth: &[f64], k: f64) {
        for (p, t) in m.parameters().iter().zip(truth) {
            assert!(
                p.std.is_finite() && p.std > 0.0,
                "{}: std {}",
                p.name,
                p.std
            );
            assert!(
                (p.value - t).abs() <= k * p.std,
                "{} = {} +- {}, truth {t}",
                p.name,
                p.value,
                p.std
            );
        }
    }

    fn sse(d: &Dataset, m: &LinearModel) -> f64 {
        pem::prediction_errors(d, m)
            .expect("errors")
            .iter()
            .map(|e| e * e)
            .sum()
    }

    #[test]
    fn recovers_armax_2211_by_els_and_pem() {
        let d = data(1, 2000, &[0.5], 0.3);
        let truth = [A[0], A[1], B[0], B[1], 0.5];
        let (pem, pem_report) = fit_with_report(&d, ORDERS, ArmaxMethod::Pem).expect("pem");
        let (els, els_report) = fit_with_report(&d, ORDERS, ArmaxMethod::Els).expect("els");
        eprintln!(
            "truth {truth:?}\nPEM   {:?} {pem_report:?}\nELS   {:?} {els_report:?}",
            pem.parameters(),
            els.parameters()
        );
        assert!(pem_report.converged && els_report.converged);
        assert_eq!(
            (pem.kind, pem.orders, pem.f.len()),
            (ModelKind::Armax, ORDERS, 0)
        );
        assert_within(&pem, &truth, 3.5);
        assert_within(&els, &truth, 3.5);
        // ELS and PEM agree within a standard deviation (ELS is not the cost minimum).
        for ((p, q), s) in theta(&pem).iter().zip(theta(&els)).zip(pem.parameters()) {
            assert!((p - q).abs() < s.std, "{}: PEM {p} ELS {q}", s.name);
        }
        // PEM's cost is not worse than ELS's; the noise variance is SSE/(N - p).
        let (s_pem, s_els) = (sse(&d, &pem), sse(&d, &els));
        assert!(s_pem <= s_els * (1.0 + 1e-12), "PEM {s_pem} ELS {s_els}");
        assert!((pem.noise_variance - s_pem / (2000.0 - 2.0 - 5.0)).abs() < 1e-12);
        assert!(
            (pem.noise_variance - 0.09).abs() < 0.01,
            "{}",
            pem.noise_variance
        );
        // Deterministic.
        assert_eq!(fit(&d, ORDERS, ArmaxMethod::Pem).expect("again"), pem);
    }

    #[test]
    fn c_stays_inside_the_unit_circle() {
        // C = 1 + q^-1 has its root on the circle; C = 1 - 1.25 q^-1 outside (the invertible
        // equivalent is 1 - 0.8 q^-1); c1 near 1 pushes ELS and LM to the boundary.
        for (c1, expect) in [(1.0, 1.0), (-1.25, -0.8), (0.97, 0.97)] {
            let d = data(2, 2000, &[c1], 0.3);
            for method in [ArmaxMethod::Pem, ArmaxMethod::Els] {
                let (m, report) = fit_with_report(&d, ORDERS, method).expect("fit");
                eprintln!(
                    "true c1 {c1}: {method:?} c1 = {:.4}, a = {:.4?}, {report:?}",
                    m.c[0], m.a
                );
                assert!(m.c[0].abs() < 1.0, "{method:?}: c1 {}", m.c[0]);
                let tolerance = if method == ArmaxMethod::Pem {
                    0.05
                } else {
                    0.1
                };
                assert!(
                    (m.c[0] - expect).abs() < tolerance,
                    "{method:?}: c1 {} vs {expect}",
                    m.c[0]
                );
                assert!(
                    (m.a[0] - A[0]).abs() < 0.05 && (m.b[0] - B[0]).abs() < 0.05,
                    "{m:?}"
                );
            }
        }
        // Over-parameterised C (nc = 2) on the non-invertible data: still stable.
        let d = data(3, 2000, &[-1.25], 0.3);
        let m = fit(&d, Orders { nc: 2, ..ORDERS }, ArmaxMethod::Pem).expect("nc = 2");
        assert!(pem::is_stable(&m.c, 1.0), "{:?}", m.c);
    }

    #[test]
    fn segments_are_respected() {
        let (d1, d2) = (data(4, 900, &[0.5], 0.3), data(5, 700, &[0.5], 0.3));
        // Garbage between the experiments, in a segment too short to enter any regressor.
        let junk = Dataset::new(vec![1e3, -1e3], vec![5e3, -5e3]).expect("junk");
        let joined = Dataset::join(vec![d1.clone(), junk.clone(), d2.clone()]);
        let swapped = Dataset::join(vec![d2.clone(), d1.clone()]);
        let a = fit(&joined, ORDERS, ArmaxMethod::Pem).expect("joined");
        let b = fit(&swapped, ORDERS, ArmaxMethod::Pem).expect("swapped");
        for (x, y) in theta(&a).iter().zip(theta(&b)) {
            assert!((x - y).abs() < 1e-7, "{x} vs {y}");
        }
        assert_eq!(
            pem::prediction_errors(&joined, &a).expect("e").len(),
            900 + 700 - 2 * 2
        );
        // The same samples as one segment: the garbage reaches the regressors and ruins the fit.
        let mut one = joined.clone();
        one.segments = std::iter::once(0..one.len()).collect();
        let c = fit(&one, ORDERS, ArmaxMethod::Pem).expect("one segment");
        assert!((c.a[0] - a.a[0]).abs() > 0.05, "{:?} vs {:?}", c.a, a.a);
    }

    #[test]
    fn clear_errors() {
        let d = data(6, 2000, &[0.5], 0.3);
        let err = |d: &Dataset, o: Orders| fit(d, o, ArmaxMethod::Pem).expect_err("should fail").0;
        let short = d.slice(0..12);
        assert!(
            err(&short, ORDERS).contains("too little data"),
            "{}",
            err(&short, ORDERS)
        );
        assert!(err(&d, Orders { nb: 0, ..ORDERS }).contains("nb = 0"));
        assert!(err(&d, Orders { nf: 1, ..ORDERS }).contains("no F polynomial"));
        assert!(err(&d, Orders { na: 1000, ..ORDERS }).contains("above the supported maximum"));
        assert!(
            err(
                &d,
                Orders {
                    nk: usize::MAX,
                    ..ORDERS
                }
            )
            .contains("too little data")
        );
        let constant = Dataset::new(vec![1.0; 2000], d.y.clone()).expect("constant");
        assert!(
            err(&constant, ORDERS).contains("persistently exciting"),
            "{}",
            err(&constant, ORDERS)
        );
        let zero = Dataset::new(d.u.clone(), vec![0.0; 2000]).expect("zero");
        assert!(err(&zero, ORDERS).contains("linear combination"));
        let mut nan = d.clone();
        nan.y[100] = f64::NAN;
        assert!(err(&nan, ORDERS).contains("sample 100 is not finite"));
        let mut bad = d.clone();
        bad.segments = std::iter::once(0..3000).collect();
        assert!(err(&bad, ORDERS).contains("segment"));
        assert!(
            "xyz".parse::<ArmaxMethod>().is_err()
                && "els".parse::<ArmaxMethod>() == Ok(ArmaxMethod::Els)
        );
        // Noise-free data and huge values: an answer or an error, never a panic.
        let clean = data(7, 500, &[0.5], 0.0);
        let _ = fit(&clean, ORDERS, ArmaxMethod::Pem);
        let _ = fit(&clean, ORDERS, ArmaxMethod::Els);
        let huge = Dataset::new(
            d.u.iter().map(|v| v * 1e300).collect(),
            d.y.iter().map(|v| v * 1e300).collect(),
        )
        .expect("huge");
        let _ = fit(&huge, ORDERS, ArmaxMethod::Pem);
    }

    #[test]
    fn pem_is_fast_on_ten_thousand_samples() {
        let d = data(8, 10_000, &[0.5], 0.3);
        let start = std::time::Instant::now();
        let (m, report) = fit_with_report(&d, ORDERS, ArmaxMethod::Pem).expect("pem");
        let elapsed = start.elapsed();
        eprintln!("PEM N = 1e4: {elapsed:?}, {report:?}, c1 = {}", m.c[0]);
        let limit = if cfg!(debug_assertions) { 5.0 } else { 0.1 };
        assert!(elapsed.as_secs_f64() < limit, "{elapsed:?}");
    }
}
