//! ARX order selection over a grid of `(na, nb, nk)` by the loss and the classical information
//! criteria, every candidate fitted by least squares on the *same* samples.
//!
//! With `N` regression rows, `p = na + nb` parameters and the loss `V = SSE / N`:
//!
//! ```text
//! FPE = V (N + p) / (N - p)          (Akaike's final prediction error)
//! AIC = N ln V + 2 p                 (Akaike's information criterion)
//! BIC = N ln V + p ln N              (Schwarz / Rissanen MDL)
//! ```
//!
//! Comparability: every candidate's regression starts, in every segment, at the largest lag of
//! the whole grid (not at its own), so all candidates are scored on the same `N` samples of the
//! same outputs; otherwise a model with shorter lags would be scored on more (and different)
//! data and the losses would not be comparable.

use super::IdentifyError;
use super::arx;
use crate::data::Dataset;
use crate::model::Orders;

/// One candidate structure and its scores.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrderRow {
    /// Order of A.
    pub na: usize,
    /// Number of B coefficients.
    pub nb: usize,
    /// Input delay (samples).
    pub nk: usize,
    /// `p = na + nb`.
    pub parameters: usize,
    /// `N`, the regression rows (the same for every row of one selection).
    pub samples: usize,
    /// `V = SSE / N`, the mean squared one-step residual.
    pub loss: f64,
    /// `FPE = V (N + p) / (N - p)`.
    pub fpe: f64,
    /// `AIC = N ln V + 2 p`.
    pub aic: f64,
    /// `BIC = N ln V + p ln N` (MDL).
    pub bic: f64,
    /// Whether the regressors were linearly dependent (over-parameterised); [`best`] skips it.
    pub rank_deficient: bool,
}

/// Which score [`best`] minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// The loss `V` (always prefers the largest model: for reference only).
    Loss,
    /// Akaike's final prediction error.
    Fpe,
    /// Akaike's information criterion.
    Aic,
    /// Schwarz's Bayesian criterion / Rissanen's MDL.
    Bic,
}

impl OrderRow {
    /// The row's value of `criterion`.
    pub fn score(&self, criterion: Criterion) -> f64 {
        match criterion {
            Criterion::Loss => self.loss,
            Criterion::Fpe => self.fpe,
            Criterion::Aic => self.aic,
            Criterion::Bic => self.bic,
        }
    }
}

/// Scores every `(na, nb, nk)` of the grid on the same samples (candidates with `nb = 0` once,
/// with the first `nk`; `na = nb = 0` skipped); rows in grid order.
pub fn select(
    data: &Dataset,
    na: &[usize],
    nb: &[usize],
    nk: &[usize],
) -> Result<Vec<OrderRow>, IdentifyError> {
    if na.is_empty() || nb.is_empty() || nk.is_empty() {
        return Err(IdentifyError(
            "order selection: na, nb and nk each need at least one candidate".to_owned(),
        ));
    }
    let mut candidates = Vec::new();
    for &a in na {
        for &b in nb {
            for (i, &k) in nk.iter().enumerate() {
                if b == 0 && (a == 0 || i > 0) {
                    continue;
                }
                let o = Orders {
                    na: a,
                    nb: b,
                    nk: k,
                    ..Orders::default()
                };
                if !candidates.contains(&o) {
                    candidates.push(o);
                }
            }
        }
    }
    if candidates.is_empty() {
        return Err(IdentifyError(
            "order selection: the grid holds only na = nb = 0 (nothing to estimate)".to_owned(),
        ));
    }
    let first = candidates
        .iter()
        .map(|&o| arx::max_lag(o))
        .max()
        .unwrap_or(0);
    let mut rows = Vec::with_capacity(candidates.len());
    for o in candidates {
        let tri = arx::factor(data, o, first)?;
        let name = arx::label(o);
        let (rank_deficient, _) = tri.rank_deficient(&name)?;
        let n = tri.rows();
        let p = o.na + o.nb;
        let (nf, pf) = (n as f64, p as f64);
        let loss = tri.sse() / nf;
        rows.push(OrderRow {
            na: o.na,
            nb: o.nb,
            nk: o.nk,
            parameters: p,
            samples: n,
            loss,
            fpe: loss * (nf + pf) / (nf - pf),
            aic: nf * loss.ln() + 2.0 * pf,
            bic: nf * loss.ln() + pf * nf.ln(),
            rank_deficient,
        });
    }
    Ok(rows)
}

/// The full-rank row with the smallest `criterion` (ties: fewer parameters, then grid order);
/// `None` if no row is full-rank with a finite or `-inf` score.
pub fn best(rows: &[OrderRow], criterion: Criterion) -> Option<&OrderRow> {
    rows.iter()
        .filter(|r| !r.rank_deficient && !r.score(criterion).is_nan())
        .min_by(|x, y| {
            x.score(criterion)
                .total_cmp(&y.score(criterion))
                .then(x.parameters.cmp(&y.parameters))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{Rng, random_binary as prbs, simulate_arx as simulate};

    #[test]
    fn picks_the_true_order_on_clean_data() {
        let mut rng = Rng::from_state(11);
        let u = prbs(&mut rng, 2000, 3);
        // ARX(2, 2, 2): a1 = -1.5, a2 = 0.7, b = [1.0, 0.5], delay 2; little noise.
        let y = simulate(&[-1.5, 0.7], &[1.0, 0.5], 2, &u, 0.01, &mut rng);
        let data = Dataset::new(u, y).expect("data");
        let rows = select(&data, &[1, 2, 3, 4], &[1, 2, 3], &[1, 2, 3]).expect("select");
        assert_eq!(rows.len(), 4 * 3 * 3);
        let n = rows[0].samples;
        assert!(
            rows.iter().all(|r| r.samples == n),
            "every candidate on the same samples"
        );
        // Largest lag of the grid: nk + nb - 1 = 3 + 3 - 1 = 5, or na = 4: 5. One segment.
        assert_eq!(n, 2000 - 5);
        // BIC (consistent) picks the true structure; FPE and AIC (asymptotically equivalent,
        // penalty 2 per parameter) may keep one superfluous parameter: here they pick
        // ARX(2, 3, 1), which contains the truth (b1 ~ 0), at practically the same loss.
        let b = best(&rows, Criterion::Bic).expect("best");
        assert_eq!((b.na, b.nb, b.nk), (2, 2, 2));
        for c in [Criterion::Fpe, Criterion::Aic] {
            let b = best(&rows, c).expect("best");
            let contains = b.na >= 2 && b.nk <= 2 && b.nk + b.nb >= 4;
            assert!(contains && b.parameters <= 5, "{c:?}: {b:?}");
        }
        // Formulas.
        let r = &rows[5];
        let (nf, pf) = (r.samples as f64, r.parameters as f64);
        assert!((r.fpe - r.loss * (nf + pf) / (nf - pf)).abs() < 1e-15);
        assert!((r.aic - (nf * r.loss.ln() + 2.0 * pf)).abs() < 1e-9);
        assert!((r.bic - (nf * r.loss.ln() + pf * nf.ln())).abs() < 1e-9);
        // The loss of the true structure on these rows equals a direct fit on the same rows.
        let t = rows
            .iter()
            .find(|r| (r.na, r.nb, r.nk) == (2, 2, 2))
            .expect("row");
        let direct = arx::fit_from(
            &data,
            Orders {
                na: 2,
                nb: 2,
                nk: 2,
                ..Orders::default()
            },
            5,
        )
        .expect("fit");
        assert!((t.loss - direct.sse / direct.samples as f64).abs() < 1e-15);
    }

    #[test]
    fn rank_deficient_candidates_are_flagged_and_skipped() {
        let mut rng = Rng::from_state(12);
        let u = prbs(&mut rng, 800, 3);
        let y = simulate(&[-1.5, 0.7], &[1.0, 0.5], 1, &u, 0.0, &mut rng);
        let data = Dataset::new(u, y).expect("data");
        let rows = select(&data, &[1, 2, 3], &[1, 2, 3], &[1]).expect("select");
        // Noise-free order-2 data: ARX(3, 3) has A and B with a common factor.
        let over = rows.iter().find(|r| (r.na, r.nb) == (3, 3)).expect("row");
        assert!(over.rank_deficient);
        assert_eq!(rows.iter().filter(|r| r.rank_deficient).count(), 1);
        // The best full-rank candidate fits exactly (the losses of exact fits are rounding
        // noise, so which exact fit wins is not meaningful).
        let b = best(&rows, Criterion::Bic).expect("best");
        assert!(
            !b.rank_deficient && b.na >= 2 && b.nb >= 2 && b.loss < 1e-20,
            "{b:?}"
        );
        assert!(best(&[], Criterion::Aic).is_none());
    }

    #[test]
    fn bad_grids_are_errors() {
        let d = Dataset::new(vec![1.0, -1.0, 1.0, 1.0, -1.0, 0.5], vec![0.0; 6]).expect("data");
        assert!(select(&d, &[], &[1], &[1]).is_err());
        assert!(select(&d, &[0], &[0], &[1]).is_err());
        assert!(
            select(&d, &[4], &[4], &[1])
                .expect_err("short")
                .0
                .contains("too few")
        );
    }
}
