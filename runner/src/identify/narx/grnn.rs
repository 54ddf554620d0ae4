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
//! Numerically, both the prediction and the leave-one-out prediction subtract the smallest
//! squared distance in the exponent, `w_i = exp(-b^2 (d_i^2 - min_j d_j^2))`: the ratio is the
//! same, the nearest sample always weighs 1, and far from every sample the prediction becomes
//! the nearest sample's target instead of 0/0.

use super::{Context, Design, Keys, Map, Training, mse};
use crate::identify::IdentifyError;
use serde::{Deserialize, Serialize};

/// `radbas(0.8326) = 0.5`: the scale that makes a unit weigh one half at distance `spread`.
pub const HALF_WIDTH: f64 = 0.8326;

/// Number of grid points of the leave-one-out spread search.
pub const GRID_POINTS: usize = 30;

/// The smallest grid spread, as a multiple of the median nearest-neighbour distance.
pub const GRID_LOW: f64 = 0.1;

/// The largest grid spread, as a multiple of the median nearest-neighbour distance.
pub const GRID_HIGH: f64 = 100.0;

/// Golden-section iterations after the grid (the bracket of two grid steps shrinks by
/// 0.618 per iteration, to a relative width of about 1e-4).
pub const GOLDEN_ITERATIONS: usize = 18;

/// Up to this many rows the pairwise squared distances are kept (at most 32 MB).
pub const MAX_CACHED_ROWS: usize = 2048;

/// A trained GRNN: the training regressors, their targets and the common spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grnn {
    /// One radial-basis unit centre per training row (regressor vectors).
    pub samples: Vec<Vec<f64>>,
    /// The training target of each unit (the normalised layer's weights).
    pub targets: Vec<f64>,
    /// Distance at which a unit's weight is 0.5.
    pub spread: f64,
}

/// `b^2 = (0.8326 / spread)^2`, the factor of the squared distance in the exponent.
fn precision(spread: f64) -> f64 {
    let b = HALF_WIDTH / spread;
    b * b
}

/// The exponent `b^2 (d2 - min)` (0 at the minimum, also when `b^2` is infinite).
fn exponent(c: f64, d2: f64, min: f64) -> f64 {
    if d2 == min { 0.0 } else { c * (d2 - min) }
}

/// Squared Euclidean distance.
fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum()
}

impl Map for Grnn {
    /// One pass over the samples, rescaling the running sums whenever a nearer sample turns up
    /// (so the nearest weighs 1). NaN only for a network without samples (or a NaN input).
    fn eval(&self, x: &[f64]) -> f64 {
        let c = precision(self.spread);
        let (mut min, mut num, mut den) = (f64::INFINITY, 0.0, 0.0);
        for (s, &t) in self.samples.iter().zip(&self.targets) {
            let d2 = squared_distance(s, x);
            if d2 < min {
                let scale = if den > 0.0 {
                    (-exponent(c, min, d2)).exp()
                } else {
                    0.0
                };
                num = num * scale + t;
                den = den * scale + 1.0;
                min = d2;
            } else {
                let w = (-exponent(c, d2, min)).exp();
                num += w * t;
                den += w;
            }
        }
        num / den
    }

    /// Stored numbers: every centre and target, and the spread.
    fn parameter_count(&self) -> usize {
        self.samples.iter().map(|s| s.len() + 1).sum::<usize>() + 1
    }
}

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

/// The training rows prepared for leave-one-out: row-major regressors, targets, each row's
/// squared distance to its nearest other row and (up to [`MAX_CACHED_ROWS`] rows) all pairwise
/// squared distances.
struct Loo {
    n: usize,
    d: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    nearest: Vec<f64>,
    cached: Option<Vec<f64>>,
}

impl Loo {
    /// Prepares `design` (at least 2 rows, checked by the caller).
    fn new(design: &Design) -> Loo {
        let (n, d) = (design.len(), design.x.ncols());
        let mut x = Vec::with_capacity(n * d);
        for r in 0..n {
            x.extend(design.x.row(r).iter());
        }
        let y = design.y.iter().copied().collect();
        let mut loo = Loo {
            n,
            d,
            x,
            y,
            nearest: vec![f64::INFINITY; n],
            cached: None,
        };
        if n <= MAX_CACHED_ROWS {
            let mut m = vec![0.0; n * n];
            for i in 0..n {
                for j in i + 1..n {
                    let v = loo.distance(i, j);
                    m[i * n + j] = v;
                    m[j * n + i] = v;
                }
            }
            loo.cached = Some(m);
        }
        for i in 0..n {
            let mut best = f64::INFINITY;
            for j in (0..n).filter(|&j| j != i) {
                best = best.min(loo.get(i, j));
            }
            loo.nearest[i] = best;
        }
        loo
    }

    /// Squared distance between rows `i` and `j`, computed.
    fn distance(&self, i: usize, j: usize) -> f64 {
        let d = self.d;
        squared_distance(&self.x[i * d..(i + 1) * d], &self.x[j * d..(j + 1) * d])
    }

    /// Squared distance between rows `i` and `j`, from the cache when there is one.
    fn get(&self, i: usize, j: usize) -> f64 {
        match &self.cached {
            Some(m) => m[i * self.n + j],
            None => self.distance(i, j),
        }
    }

    /// Leave-one-out MSE: row `i` predicted by the GRNN of all the other rows.
    fn mse(&self, spread: f64) -> f64 {
        let c = precision(spread);
        let mut sse = 0.0;
        for i in 0..self.n {
            let min = self.nearest[i];
            let (mut num, mut den) = (0.0, 0.0);
            let mut add = |j: usize, d2: f64| {
                let e = exponent(c, d2, min);
                // exp(-e) is exactly 0 beyond this: skip the call.
                if e < 746.0 {
                    let w = (-e).exp();
                    num += w * self.y[j];
                    den += w;
                }
            };
            match &self.cached {
                Some(m) => {
                    let row = &m[i * self.n..(i + 1) * self.n];
                    for (j, &d2) in row.iter().enumerate() {
                        if j != i {
                            add(j, d2);
                        }
                    }
                }
                None => {
                    for j in (0..self.n).filter(|&j| j != i) {
                        add(j, self.distance(i, j));
                    }
                }
            }
            let e = self.y[i] - num / den;
            sse += e * e;
        }
        sse / self.n as f64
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
    let spread = match opts.spread {
        Spread::Fixed(s) => s,
        Spread::Loo => {
            let loo = Loo::new(design);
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
    let error = mse(&grnn, design);
    Ok((grnn, Training::direct(error)))
}

#[cfg(test)]
mod tests {
    use super::super::Quiet;
    use super::*;
    use crate::identify::rng::Rng;
    use nalgebra::{DMatrix, DVector};

    /// A design of `n` rows from a row generator.
    fn design(n: usize, d: usize, mut row: impl FnMut(&mut [f64]) -> f64) -> Design {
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

    /// Noisy `sin(3 x1) cos(2 x2)` on uniform points in [-1, 1]^2.
    fn smooth(n: usize, noise: f64, seed: u64) -> Design {
        let mut rng = Rng::new(seed);
        design(n, 2, |x| {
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
        assert_eq!(t.stop, super::super::Stop::Direct);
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
