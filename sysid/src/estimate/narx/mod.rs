//! Training of nonlinear NARX / NARMAX models (their saved form and the regressor convention:
//! [`crate::model::narx`]). Training works on a [`Design`]
//! (the regressor matrix of an estimation set, built segment by segment so that no regressor
//! reaches across a join) and reports its run as [`Training`](crate::model::narx::Training). Randomness comes only from
//! [`Context::rng`], seeded by the spec's `seed`, so a model is reproducible bit for bit; one
//! file per network: rbf (random / OLS / k-means / LM centres, growth), ols (Chen-Cowan-Grant
//! forward selection, shared by rbf and poly), rrbf (parallel training, recurrent
//! sensitivities), grnn, mlp (LM, Adam, early stopping), anfis (grid / subtractive / FCM, hybrid
//! learning), poly (FROLS); [`fit`] turns a spec into a trained model (NARMAX passes).

pub mod anfis;
pub mod fit;
pub mod grnn;
pub mod mlp;
pub mod ols;
pub mod poly;
pub mod rbf;
pub mod rrbf;

use super::IdentifyError;
use crate::data::Dataset;
use crate::model::narx::{Lags, Map};
use crate::util::progress::Progress;
use airmotor_rng::SplitMix64 as Rng;
use nalgebra::{DMatrix, DVector};

/// Regressors and targets of one data set: row `r` of `x` predicts `y[r]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Regressor matrix, one row per predicted sample, [`Lags::width`] columns.
    pub x: DMatrix<f64>,
    /// Targets.
    pub y: DVector<f64>,
    /// The sample index (in the data set) of each row.
    pub rows: Vec<usize>,
}

impl Design {
    /// The design of `data` for `lags`; `e` are residuals for the NARMAX terms (ignored, and
    /// may be empty, when `lags.ne == 0`). Rows start `max_lag` samples into every segment.
    pub fn build(data: &Dataset, lags: &Lags, e: &[f64]) -> Result<Design, IdentifyError> {
        if lags.width() == 0 {
            return Err(IdentifyError(
                "the model has no regressors: give ny or nu at least 1".into(),
            ));
        }
        if lags.ne > 0 && e.len() != data.len() {
            return Err(IdentifyError(format!(
                "NARMAX terms need {} residuals, got {}",
                data.len(),
                e.len()
            )));
        }
        let n0 = lags.max_lag();
        let rows: Vec<usize> = data
            .segments
            .iter()
            .flat_map(|s| (s.start + n0).min(s.end)..s.end)
            .collect();
        let d = lags.width();
        if rows.len() <= d {
            return Err(IdentifyError(format!(
                "{} usable samples are too few for {d} regressors (max lag {n0})",
                rows.len()
            )));
        }
        let mut x = DMatrix::zeros(rows.len(), d);
        let mut buf = vec![0.0; d];
        for (r, &t) in rows.iter().enumerate() {
            lags.fill(&data.y, &data.u, e, t, &mut buf);
            for (c, v) in buf.iter().enumerate() {
                x[(r, c)] = *v;
            }
        }
        let y = DVector::from_iterator(rows.len(), rows.iter().map(|&t| data.y[t]));
        Ok(Design { x, y, rows })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// The rows in `range` (e.g. the validation tail for early stopping).
    pub fn slice(&self, range: std::ops::Range<usize>) -> Design {
        let x = self.x.rows(range.start, range.len()).into_owned();
        let y = self.y.rows(range.start, range.len()).into_owned();
        Design {
            x,
            y,
            rows: self.rows[range].to_vec(),
        }
    }
}

#[cfg(test)]
impl Design {
    /// `n` rows of `d` regressors from a generator that fills a row and returns its target
    /// (for the networks' tests).
    pub(crate) fn generate(n: usize, d: usize, mut row: impl FnMut(&mut [f64]) -> f64) -> Design {
        let mut x = DMatrix::zeros(n, d);
        let mut y = DVector::zeros(n);
        let mut buf = vec![0.0; d];
        for r in 0..n {
            y[r] = row(&mut buf);
            for (c, v) in buf.iter().enumerate() {
                x[(r, c)] = *v;
            }
        }
        Design {
            x,
            y,
            rows: (0..n).collect(),
        }
    }
}

/// What a trainer may use besides its data: the seeded generator and the progress sink.
pub struct Context<'a> {
    /// The only source of randomness.
    pub rng: Rng,
    /// Where epochs are reported.
    pub progress: &'a mut dyn Progress,
}

impl<'a> Context<'a> {
    /// A context with a seed.
    pub fn new(seed: u64, progress: &'a mut dyn Progress) -> Context<'a> {
        Context {
            rng: Rng::new(seed),
            progress,
        }
    }
}

/// The `key=value` pairs of a model spec, with typed, checked access; each network declares
/// its keys and reads them through this.
#[derive(Debug, Clone, PartialEq)]
pub struct Keys {
    /// The whole spec (for messages).
    pub spec: String,
    /// The pairs as written (later ones win).
    pub pairs: Vec<(String, String)>,
}

impl Keys {
    /// The raw value of `key`, if given.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.pairs
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// A number, or `default` when absent.
    pub fn parse<T: std::str::FromStr>(&self, key: &str, default: T) -> Result<T, IdentifyError> {
        match self.get(key) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|_| {
                IdentifyError(format!(
                    "model `{}`: {key}={v} is not a valid {}",
                    self.spec,
                    std::any::type_name::<T>()
                ))
            }),
        }
    }

    /// A number that must satisfy `ok`, said as `what` when it does not (e.g. "> 0").
    pub fn checked<T: std::str::FromStr + Copy + std::fmt::Display>(
        &self,
        key: &str,
        default: T,
        ok: impl Fn(T) -> bool,
        what: &str,
    ) -> Result<T, IdentifyError> {
        let v = self.parse(key, default)?;
        if ok(v) {
            Ok(v)
        } else {
            Err(IdentifyError(format!(
                "model `{}`: {key}={v} must be {what}",
                self.spec
            )))
        }
    }

    /// One of `choices` (the first is the default).
    pub fn choice<'c>(&self, key: &str, choices: &[&'c str]) -> Result<&'c str, IdentifyError> {
        match self.get(key) {
            None => Ok(choices[0]),
            Some(v) => choices.iter().copied().find(|c| *c == v).ok_or_else(|| {
                IdentifyError(format!(
                    "model `{}`: {key}={v}; use {}",
                    self.spec,
                    choices.join(", ")
                ))
            }),
        }
    }

    /// A list of positive integers written with `+` or `;` between them (e.g. `hidden=10+5`),
    /// or a single one; `default` when absent.
    pub fn list(&self, key: &str, default: &[usize]) -> Result<Vec<usize>, IdentifyError> {
        match self.get(key) {
            None => Ok(default.to_vec()),
            Some(v) => v
                .split(['+', ';'])
                .map(|p| {
                    p.trim()
                        .parse::<usize>()
                        .ok()
                        .filter(|&n| n > 0)
                        .ok_or_else(|| {
                            IdentifyError(format!(
                                "model `{}`: {key}={v}: `{p}` is not a positive integer",
                                self.spec
                            ))
                        })
                })
                .collect(),
        }
    }
}

/// Mean squared error of a map on a design.
pub fn mse(map: &dyn Map, design: &Design) -> f64 {
    let d = design.x.ncols();
    let mut row = vec![0.0; d];
    let mut sse = 0.0;
    for r in 0..design.len() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = design.x[(r, c)];
        }
        let e = design.y[r] - map.eval(&row);
        sse += e * e;
    }
    sse / design.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_rows_stay_inside_segments() {
        let a = Dataset::new(
            (0..6).map(f64::from).collect(),
            (10..16).map(f64::from).collect(),
        )
        .expect("a");
        let b = Dataset::new(vec![100.0; 4], vec![200.0; 4]).expect("b");
        let data = Dataset::join(vec![a, b]);
        let lags = Lags {
            ny: 2,
            nu: 1,
            nk: 1,
            ne: 0,
        };
        let d = Design::build(&data, &lags, &[]).expect("design");
        assert_eq!(d.rows, vec![2, 3, 4, 5, 8, 9]);
        assert_eq!(
            d.x.row(0).iter().copied().collect::<Vec<_>>(),
            vec![11.0, 10.0, 1.0]
        );
        assert_eq!(
            d.x.row(4).iter().copied().collect::<Vec<_>>(),
            vec![200.0, 200.0, 100.0]
        );
        assert_eq!(lags.names(), vec!["y(t-1)", "y(t-2)", "u(t-1)"]);
    }

    #[test]
    fn keys_are_checked() {
        let k = Keys {
            spec: "mlp:hidden=10+5,lr=x".into(),
            pairs: vec![("hidden".into(), "10+5".into()), ("lr".into(), "x".into())],
        };
        assert_eq!(k.list("hidden", &[10]).expect("list"), vec![10, 5]);
        assert!(
            k.parse::<f64>("lr", 0.1)
                .expect_err("lr")
                .0
                .contains("lr=x")
        );
        assert_eq!(
            k.choice("act", &["tansig", "logsig"]).expect("default"),
            "tansig"
        );
    }
}
