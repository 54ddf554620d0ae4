//! Polynomial NARX by FROLS, Billings' forward-regression orthogonal least squares (spec
//! `poly:`): the model SysIdentPy builds, so the two can be compared term by term.
//!
//! ```text
//! y(t) = sum_k w_k prod_i x_i(t)^p_ki + e(t)
//! ```
//!
//! where `x` is the regressor vector of [`super::Lags`] (`y(t-1)..`, `u(t-nk)..`, `e(t-1)..`, in
//! that column order). The candidates are every monomial of the regressors of total degree at
//! most `degree`, the constant included, in the order of SysIdentPy's regressor codes: the
//! combinations with replacement of `(1, x_1, .., x_d)` taken `degree` at a time, in
//! lexicographic order, a factor `1` lowering the degree. For two regressors and degree 2
//! that is `1, x1, x2, x1^2, x1 x2, x2^2`; there are `C(d + degree, degree)` of them.
//! [`super::ols::forward_select`] picks terms one at a time by their error reduction ratio
//! (ERR) until `1 - sum(ERR) < tol` or `terms` terms are in, and the least-squares weights of
//! the chosen terms are the model.

use super::ols::{OlsStop, forward_select};
use super::{Context, Design, Keys, mse};
use crate::estimate::IdentifyError;
use crate::model::narx::Training;
use crate::model::narx::poly::{Polynomial, Term};
use nalgebra::{DMatrix, DVector};

/// The keys of a `poly:` spec (besides the common ny, nu, nk, ne, seed, name).
pub const KEYS: &[&str] = &["degree", "terms", "tol"];

/// More candidate columns than this are refused (degree or lags far too large).
pub const MAX_CANDIDATES: usize = 20_000;

/// Options of a `poly:` model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolyOptions {
    /// The highest total degree of a candidate term (`degree`, default 2).
    pub degree: usize,
    /// The most terms selected (`terms`, default 10).
    pub terms: usize,
    /// Selection stops when `1 - sum(ERR)` falls below this (`tol`, default 1e-4).
    pub tol: f64,
}

impl Default for PolyOptions {
    fn default() -> PolyOptions {
        PolyOptions {
            degree: 2,
            terms: 10,
            tol: 1e-4,
        }
    }
}

impl PolyOptions {
    /// Reads and checks the options of a spec.
    pub fn parse(keys: &Keys) -> Result<PolyOptions, IdentifyError> {
        let d = PolyOptions::default();
        Ok(PolyOptions {
            degree: keys.checked("degree", d.degree, |v| (1..=10).contains(&v), "1 to 10")?,
            terms: keys.checked("terms", d.terms, |v| v >= 1, ">= 1")?,
            tol: keys.checked("tol", d.tol, |v: f64| (0.0..1.0).contains(&v), "in [0, 1)")?,
        })
    }
}

/// All monomials of `width` regressors up to total degree `degree`, constant first, in the
/// order described at the top of this file; `C(width + degree, degree)` terms.
pub fn candidates(width: usize, degree: usize) -> Vec<Term> {
    let mut out = Vec::new();
    let mut powers = vec![0u32; width];
    push_combinations(0, degree, &mut powers, &mut out);
    out
}

/// Appends every non-decreasing sequence of `left` indices from `start..=width` (index 0 is the
/// factor `1`, index `k` the regressor `k - 1`), in lexicographic order.
fn push_combinations(start: usize, left: usize, powers: &mut [u32], out: &mut Vec<Term>) {
    if left == 0 {
        out.push(Term {
            powers: powers.to_vec(),
        });
        return;
    }
    for k in start..=powers.len() {
        if k > 0 {
            powers[k - 1] += 1;
        }
        push_combinations(k, left - 1, powers, out);
        if k > 0 {
            powers[k - 1] -= 1;
        }
    }
}

/// The number of candidates, `C(width + degree, degree)`, saturating (for the size check).
fn candidate_count(width: usize, degree: usize) -> usize {
    let mut c: u128 = 1;
    for i in 1..=degree as u128 {
        c = c * (width as u128 + i) / i;
        if c > usize::MAX as u128 {
            return usize::MAX;
        }
    }
    c as usize
}

/// The candidate matrix: column `k` is `terms[k]` evaluated on every row of the design.
fn candidate_matrix(design: &Design, terms: &[Term]) -> DMatrix<f64> {
    let d = design.x.ncols();
    let mut row = vec![0.0; d];
    let mut p = DMatrix::zeros(design.len(), terms.len());
    for r in 0..design.len() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = design.x[(r, c)];
        }
        for (k, t) in terms.iter().enumerate() {
            p[(r, k)] = t.eval(&row);
        }
    }
    p
}

/// Fits a polynomial NARX model to a design by FROLS (one pass: [`Training::direct`] with the
/// training MSE). The context is not used (the method has no randomness).
pub fn fit(
    design: &Design,
    opts: &PolyOptions,
    _ctx: &mut Context,
) -> Result<(Polynomial, Training), IdentifyError> {
    let width = design.x.ncols();
    if width == 0 || design.is_empty() {
        return Err(IdentifyError(
            "polynomial NARX: the design has no regressors or no rows".into(),
        ));
    }
    let count = candidate_count(width, opts.degree);
    if count > MAX_CANDIDATES {
        return Err(IdentifyError(format!(
            "polynomial NARX: {width} regressors at degree {} give {count} candidate terms, \
             more than the {MAX_CANDIDATES} supported; lower the degree or the lags",
            opts.degree
        )));
    }
    if let Some(r) = (0..design.len())
        .find(|&r| !design.y[r].is_finite() || design.x.row(r).iter().any(|v| !v.is_finite()))
    {
        return Err(IdentifyError(format!(
            "polynomial NARX: row {r} of the design is not finite"
        )));
    }
    let cands = candidates(width, opts.degree);
    let p = candidate_matrix(design, &cands);
    let y: DVector<f64> = design.y.clone();
    let stop = OlsStop {
        tolerance: opts.tol,
        max_terms: opts.terms.min(cands.len()),
    };
    let sel = forward_select(&p, &y, &stop)?;
    if sel.terms.len() != sel.weights.len() || sel.terms.iter().any(|&k| k >= cands.len()) {
        return Err(IdentifyError(format!(
            "polynomial NARX: the term selection returned {} terms and {} weights",
            sel.terms.len(),
            sel.weights.len()
        )));
    }
    let model = Polynomial {
        terms: sel.terms.iter().map(|&k| cands[k].clone()).collect(),
        weights: sel.weights,
        err: sel.err,
    };
    let error = mse(&model, design);
    Ok((model, Training::direct(error)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;
    use crate::model::narx::Map;
    use crate::model::narx::poly::term_name;
    use crate::model::narx::{Lags, Stop};
    use crate::util::progress::Quiet;
    use airmotor_rng::SplitMix64 as Rng;

    fn binomial(n: usize, k: usize) -> usize {
        (1..=k).fold(1, |c, i| c * (n + 1 - i) / i)
    }

    #[test]
    fn candidates_count_order_and_uniqueness() {
        for width in 1..6 {
            for degree in 1..5 {
                let c = candidates(width, degree);
                assert_eq!(
                    c.len(),
                    binomial(width + degree, degree),
                    "{width} {degree}"
                );
                assert_eq!(c.len(), candidate_count(width, degree));
                let mut seen = std::collections::HashSet::new();
                assert!(c.iter().all(|t| seen.insert(t.clone())), "duplicates");
                assert!(c.iter().all(|t| t.degree() as usize <= degree));
                assert!(c.iter().all(|t| t.powers.len() == width));
            }
        }
        let names: Vec<String> = vec!["a".into(), "b".into()];
        let order: Vec<String> = candidates(2, 2)
            .iter()
            .map(|t| term_name(t, &names))
            .collect();
        assert_eq!(order, vec!["1", "a", "b", "a^2", "a b", "b^2"]);
    }

    #[test]
    fn term_names() {
        let lags = Lags {
            ny: 2,
            nu: 2,
            nk: 1,
            ne: 0,
        };
        let names = lags.names();
        let t = Term {
            powers: vec![2, 0, 0, 1],
        };
        assert_eq!(term_name(&t, &names), "y(t-1)^2 u(t-2)");
        let c = Term { powers: vec![0; 4] };
        assert_eq!(term_name(&c, &names), "1");
        let v = Term {
            powers: vec![0, 1, 3, 0],
        };
        assert_eq!(term_name(&v, &names), "y(t-2) u(t-1)^3");
        assert_eq!(t.eval(&[3.0, 9.0, 9.0, 2.0]), 18.0);
        assert_eq!(c.eval(&[3.0, 9.0, 9.0, 2.0]), 1.0);
    }

    /// y = 0.5 y1 + 0.3 u1 + 0.2 u1^2 - 0.1 y1 u2 + noise, u uniform in [-1, 1].
    fn sparse_plant(n: usize, noise: f64, seed: u64) -> Dataset {
        let mut rng = Rng::new(seed);
        let u: Vec<f64> = (0..n).map(|_| rng.range(-1.0, 1.0)).collect();
        let mut y = vec![0.0; n];
        for t in 2..n {
            y[t] = 0.5 * y[t - 1] + 0.3 * u[t - 1] + 0.2 * u[t - 1] * u[t - 1]
                - 0.1 * y[t - 1] * u[t - 2]
                + noise * rng.normal();
        }
        Dataset::new(u, y).expect("data")
    }

    fn check_recovery(noise: f64, tol: f64, terms: usize, accuracy: f64) {
        let lags = Lags {
            ny: 1,
            nu: 2,
            nk: 1,
            ne: 0,
        };
        let data = sparse_plant(1000, noise, 3);
        let design = Design::build(&data, &lags, &[]).expect("design");
        let opts = PolyOptions {
            degree: 2,
            terms,
            tol,
        };
        let mut quiet = Quiet;
        let mut ctx = Context::new(0, &mut quiet);
        let (model, training) = fit(&design, &opts, &mut ctx).expect("fit");
        let names = lags.names();
        let mut found: Vec<(String, f64)> = model
            .terms
            .iter()
            .zip(&model.weights)
            .map(|(t, w)| (term_name(t, &names), *w))
            .collect();
        found.sort_by(|a, b| a.0.cmp(&b.0));
        let mut want = vec![
            ("y(t-1)".to_string(), 0.5),
            ("u(t-1)".to_string(), 0.3),
            ("u(t-1)^2".to_string(), 0.2),
            ("y(t-1) u(t-2)".to_string(), -0.1),
        ];
        want.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(
            found.iter().map(|f| &f.0).collect::<Vec<_>>(),
            want.iter().map(|w| &w.0).collect::<Vec<_>>(),
            "{found:?}"
        );
        for (f, w) in found.iter().zip(&want) {
            assert!(
                (f.1 - w.1).abs() < accuracy,
                "{} = {} (want {})",
                f.0,
                f.1,
                w.1
            );
        }
        assert_eq!(model.err.len(), 4);
        assert!(model.err.iter().all(|e| *e >= 0.0));
        assert!(model.err.iter().sum::<f64>() <= 1.0 + 1e-9);
        assert_eq!(training.stop, Stop::Direct);
        assert!((training.error - mse(&model, &design)).abs() < 1e-15);
        assert!(
            training.error < 2.0 * noise * noise + 1e-20,
            "{}",
            training.error
        );
    }

    #[test]
    fn frols_finds_the_sparse_plant_without_noise() {
        check_recovery(0.0, 1e-10, 10, 1e-9);
    }

    #[test]
    fn frols_finds_the_sparse_plant_with_noise() {
        check_recovery(0.001, 1e-10, 4, 1e-3);
    }

    #[test]
    fn options_are_checked_and_saved_model_round_trips() {
        let keys = |pairs: &[(&str, &str)]| Keys {
            spec: "poly:test".into(),
            pairs: pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        };
        assert_eq!(
            PolyOptions::parse(&keys(&[])).expect("default"),
            PolyOptions::default()
        );
        let o = PolyOptions::parse(&keys(&[("degree", "3"), ("terms", "4"), ("tol", "0.01")]))
            .expect("given");
        assert_eq!((o.degree, o.terms, o.tol), (3, 4, 0.01));
        assert!(PolyOptions::parse(&keys(&[("degree", "0")])).is_err());
        assert!(PolyOptions::parse(&keys(&[("terms", "0")])).is_err());
        assert!(PolyOptions::parse(&keys(&[("tol", "1.5")])).is_err());
        let m = Polynomial {
            terms: vec![Term { powers: vec![0, 1] }, Term { powers: vec![2, 0] }],
            weights: vec![0.25, -1.5],
            err: vec![0.7, 0.2],
        };
        assert_eq!(m.eval(&[2.0, 4.0]), 0.25 * 4.0 - 1.5 * 4.0);
        let json = serde_json::to_string(&m).expect("json");
        assert_eq!(serde_json::from_str::<Polynomial>(&json).expect("back"), m);
    }
}
