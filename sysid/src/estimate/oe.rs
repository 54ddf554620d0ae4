//! Output-error models `y(t) = B(q)/F(q) u(t-nk) + e(t)` by prediction-error minimisation.
//!
//! Start: an ARX fit of orders (na = nf, nb, nk) gives B and F = A; two instrumental-variable
//! steps follow (instruments: the previous estimate's noise-free simulated output in place of
//! the measured one, which makes the estimate consistent for this structure). The candidate
//! with the lowest output-error cost, F stabilised, starts [`super::pem`]'s Levenberg-Marquardt,
//! which keeps F's roots inside the unit circle (reflection, see there). The simulated output
//! restarts at every segment from the measured output over the segment's first
//! `max(nk + nb - 1, nf)` samples, which are not in the cost. Covariance `sigma^2 (J'J)^-1`
//! from the QR of the Jacobian at the optimum, noise variance `SSE / (N - p)`.

use super::IdentifyError;
use super::pem::{self, Report, Structure};
use crate::data::Dataset;
use crate::model::{LinearModel, ModelKind, Orders};

/// Instrumental-variable refinements of the ARX start.
const IV_STEPS: usize = 2;

/// Fits an output-error model (orders nb, nf, nk; na and nc must be 0).
pub fn fit(data: &Dataset, orders: Orders) -> Result<LinearModel, IdentifyError> {
    fit_with_report(data, orders).map(|(model, _)| model)
}

/// Fits an output-error model and says how the iteration went.
pub fn fit_with_report(
    data: &Dataset,
    orders: Orders,
) -> Result<(LinearModel, Report), IdentifyError> {
    let what = format!("OE({}, {}, {})", orders.nb, orders.nf, orders.nk);
    if orders.na != 0 || orders.nc != 0 {
        return Err(IdentifyError(format!(
            "{what}: an output-error model has no A or C polynomial (na = {}, nc = {}); use ARMAX or ARX",
            orders.na, orders.nc
        )));
    }
    let st = Structure {
        na: 0,
        nb: orders.nb,
        nc: 0,
        nf: orders.nf,
        nk: orders.nk,
    };
    let n = pem::check(data, &st, &what)?;
    let start = start(data, &st, n, &what)?;
    let est = pem::minimise(data, &st, &start, n, &what)?;
    let [_, rb, _, rf] = st.ranges();
    let orders = Orders {
        na: 0,
        nc: 0,
        ..orders
    };
    let mut model = LinearModel::new(
        ModelKind::Oe,
        orders,
        Vec::new(),
        est.theta[rb].to_vec(),
        Vec::new(),
        est.theta[rf].to_vec(),
    );
    model.covariance = est.covariance;
    model.noise_variance = est.noise_variance;
    Ok((model, est.report))
}

/// The starting point `[b, f]`: ARX, then instrumental variables, whichever has the lower cost.
fn start(data: &Dataset, st: &Structure, n: usize, what: &str) -> Result<Vec<f64>, IdentifyError> {
    let (m, p, nf, nb) = (st.max_lag(), st.params(), st.nf, st.nb);
    // ARX layout [a (= f), b]; OE layout [b, f].
    let arx_name = |j: usize| {
        if j < nf {
            format!("f{}", j + 1)
        } else {
            format!("b{}", j - nf + 1)
        }
    };
    let to_oe = |arx: &[f64]| -> Vec<f64> { arx[nf..].iter().chain(&arx[..nf]).copied().collect() };
    let (phi, target) = pem::regressors(data, nf, nb, st.nk, m, n, None);
    let arx = pem::least_squares(phi.clone(), n, p, target.clone(), arx_name, what)?;
    let mut theta = to_oe(&arx.theta);
    pem::stabilize_theta(st, &mut theta);
    let mut e = Vec::new();
    let mut best_sse = pem::evaluate(data, st, &theta, n, &mut e, None);
    let mut best = theta.clone();
    if nf == 0 {
        return Ok(best);
    }
    for _ in 0..IV_STEPS {
        // Instruments: the simulated output (y over each segment's first m samples, as in the cost).
        let mut x = data.y.clone();
        let mut row = 0;
        for seg in data.segments.iter().filter(|s| s.len() > m) {
            let rows = seg.len() - m;
            for ((xt, yt), et) in x[seg.start + m..seg.end]
                .iter_mut()
                .zip(&data.y[seg.start + m..seg.end])
                .zip(&e[row..row + rows])
            {
                *xt = yt - et;
            }
            row += rows;
        }
        let simulated = Dataset {
            u: data.u.clone(),
            y: x,
            segments: data.segments.clone(),
        };
        let (z, _) = pem::regressors(&simulated, nf, nb, st.nk, m, n, None);
        // Z' Phi theta = Z' y, a square p x p system (column-major).
        let mut zphi = vec![0.0; p * p];
        for j in 0..p {
            for i in 0..p {
                zphi[j * p + i] = z[i * n..(i + 1) * n]
                    .iter()
                    .zip(&phi[j * n..(j + 1) * n])
                    .map(|(a, b)| a * b)
                    .sum();
            }
        }
        let zy: Vec<f64> = (0..p)
            .map(|i| {
                z[i * n..(i + 1) * n]
                    .iter()
                    .zip(&target)
                    .map(|(a, b)| a * b)
                    .sum()
            })
            .collect();
        let Ok(iv) = pem::least_squares(zphi, p, p, zy, arx_name, what) else {
            break;
        };
        theta = to_oe(&iv.theta);
        pem::stabilize_theta(st, &mut theta);
        let sse = pem::evaluate(data, st, &theta, n, &mut e, None);
        if !sse.is_finite() {
            break;
        }
        if sse < best_sse {
            (best, best_sse) = (theta.clone(), sse);
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, binary, simulate};

    const ORDERS: Orders = Orders {
        na: 0,
        nb: 2,
        nc: 0,
        nf: 2,
        nk: 1,
    };

    fn data(seed: u64, n: usize, b: &[f64], f: &[f64], sigma: f64) -> Dataset {
        let mut rng = Rng::from_state(seed);
        let u = binary(&mut rng, n, 2);
        let clean = simulate(&[], b, &[], f, 1, &u, &vec![0.0; n]);
        let y = clean.iter().map(|v| v + sigma * rng.normal()).collect();
        Dataset::new(u, y).expect("data")
    }

    #[test]
    fn recovers_oe_221() {
        let (b, f) = ([1.0, 0.5], [-1.5, 0.7]);
        let d = data(11, 2000, &b, &f, 0.5);
        let (m, report) = fit_with_report(&d, ORDERS).expect("oe");
        eprintln!("truth b {b:?} f {f:?}\nOE {:?} {report:?}", m.parameters());
        assert!(report.converged);
        assert_eq!(
            (m.kind, m.orders, m.a.len(), m.c.len()),
            (ModelKind::Oe, ORDERS, 0, 0)
        );
        for (p, t) in m.parameters().iter().zip(b.iter().chain(&f)) {
            assert!(
                p.std > 0.0 && (p.value - t).abs() <= 3.5 * p.std,
                "{} = {} +- {}, truth {t}",
                p.name,
                p.value,
                p.std
            );
        }
        assert!(
            (m.noise_variance - 0.25).abs() < 0.03,
            "{}",
            m.noise_variance
        );
    }

    #[test]
    fn f_stays_stable_near_the_unit_circle() {
        // Poles at radius sqrt(0.95) = 0.975, lightly damped; heavy noise.
        let (b, f) = ([0.1, 0.05], [-1.9, 0.95]);
        let d = data(12, 2000, &b, &f, 1.0);
        let m = fit(&d, ORDERS).expect("oe");
        eprintln!("lightly damped: b {:?} f {:?}", m.b, m.f);
        assert!(pem::is_stable(&m.f, 1.0), "{:?}", m.f);
        assert!(
            (m.f[0] - f[0]).abs() < 0.02 && (m.f[1] - f[1]).abs() < 0.02,
            "{:?}",
            m.f
        );
    }

    #[test]
    fn segments_fir_and_errors() {
        let (b, f) = ([1.0, 0.5], [-1.5, 0.7]);
        let (d1, d2) = (data(13, 800, &b, &f, 0.3), data(14, 600, &b, &f, 0.3));
        let x = fit(&Dataset::join(vec![d1.clone(), d2.clone()]), ORDERS).expect("joined");
        let y = fit(&Dataset::join(vec![d2, d1]), ORDERS).expect("swapped");
        for (p, q) in x.b.iter().chain(&x.f).zip(y.b.iter().chain(&y.f)) {
            assert!((p - q).abs() < 1e-7, "{p} vs {q}");
        }
        // nf = 0 is a FIR model: linear least squares, reached at once.
        let d = data(15, 1000, &[1.0, 0.5, 0.25], &[], 0.1);
        let fir = fit(
            &d,
            Orders {
                nf: 0,
                nb: 3,
                ..ORDERS
            },
        )
        .expect("fir");
        assert!(
            fir.b
                .iter()
                .zip([1.0, 0.5, 0.25])
                .all(|(e, t)| (e - t).abs() < 0.03),
            "{:?}",
            fir.b
        );
        let err = |o: Orders| fit(&d, o).expect_err("should fail").0;
        assert!(err(Orders { na: 1, ..ORDERS }).contains("no A or C"));
        assert!(err(Orders { nc: 1, ..ORDERS }).contains("no A or C"));
        assert!(err(Orders { nb: 0, ..ORDERS }).contains("nb = 0"));
        assert!(
            fit(&d.slice(0..10), ORDERS)
                .expect_err("short")
                .0
                .contains("too little data")
        );
    }
}
