//! Recurrent (extended) RBF network, spec `rrbf:`: an [`Rbf`] whose regressor is made of tapped
//! delay lines on the input and on the network's own FED-BACK outputs,
//!
//! ```text
//! yhat(t) = f( yhat(t-1) .. yhat(t-ny),  u(t-nk) .. u(t-nk-nu+1) )
//! ```
//!
//! (the parallel, output-error form; NARMAX residual lags are refused), trained for free run:
//! the cost is the sum of squared free-run (simulation) errors `y(t) - yhat(t)` over the data.
//!
//! Free run, as for the linear models in `validate::predict`: at the start of every segment the
//! first `max_lag` samples are not predicted (`yhat = y` there, outside the cost); from then on
//! the measured output is never read again. A segment no longer than `max_lag` is all
//! initialisation.
//!
//! Training starts from a series-parallel RBF (`init=ols` or `init=kmeans`: [`rbf::fit`] on the
//! measured-output design; `init=rows`: `units` design rows drawn with the context's generator
//! as centres, the common `spread`, output weights and bias by least squares) and runs
//! Levenberg-Marquardt on all parameters `theta = [bias, weights, centres (unit by unit),
//! ln(spreads)]`. The Jacobian of the simulated output is exact (dynamic backpropagation, in its
//! forward form, real-time recurrent learning):
//!
//! ```text
//! dyhat(t)/dtheta = df/dtheta + sum_{k=1..ny} df/dx_k * dyhat(t-k)/dtheta
//! ```
//!
//! with zero sensitivity for the initial samples of each segment. Each epoch linearises once
//! and tries steps `delta` minimising `|J delta - e|^2 + mu |delta|^2`, solved by the
//! Householder QR of `[J; sqrt(mu) I]` (never the normal equations). A step is taken only if
//! the simulation stays finite and its error falls; otherwise mu grows ten-fold and the step is
//! shortened. An accepted step divides mu by ten. The descent is monotone: the result is never
//! worse in free run than the start. Stops: the MSE reaches `goal` ([`Stop::Goal`]), `epochs`
//! epochs ([`Stop::EpochLimit`]), or no step lowers the error (mu above 1e10) or an accepted step
//! lowers it by less than 1e-10 relatively ([`Stop::NoImprovement`]).

use super::rbf::{self, RbfOptions};
use super::{Context, Design, Keys};
use crate::data::Dataset;
use crate::estimate::IdentifyError;
use crate::model::narx::rbf::Rbf;
use crate::model::narx::{Lags, Map, Stop, Training};
use crate::predict::narx::free_run;
use nalgebra::{DMatrix, DVector};

/// The keys of an `rrbf:` spec (besides the common ny, nu, nk, ne, seed, name).
pub const KEYS: &[&str] = &["units", "spread", "epochs", "goal", "init"];

/// The radial basis constant: a unit's output is 0.5 at distance `spread` from its centre.
const RADBAS: f64 = 0.8326;

/// Damping of the first Levenberg-Marquardt trial.
const MU_START: f64 = 1e-3;

/// Damping above which no step is deemed to lower the error.
const MU_MAX: f64 = 1e10;

/// Damping is never lowered below this.
const MU_MIN: f64 = 1e-12;

/// An accepted step lowering the error by less than this fraction ends training.
const MIN_RELATIVE_DECREASE: f64 = 1e-10;

/// A simulated output beyond this many times (1 + the largest measured |y|) counts as blown up.
const BLOW_UP: f64 = 1e6;

/// How the starting (series-parallel) network is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Init {
    /// [`rbf::fit`] with orthogonal-least-squares centre selection (`init=ols`).
    Ols,
    /// [`rbf::fit`] with k-means centres (`init=kmeans`).
    Kmeans,
    /// Random design rows as centres, least-squares output layer (`init=rows`).
    Rows,
}

impl Init {
    /// The spec word.
    pub fn as_str(self) -> &'static str {
        match self {
            Init::Ols => "ols",
            Init::Kmeans => "kmeans",
            Init::Rows => "rows",
        }
    }
}

/// Options of an `rrbf:` model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrbfOptions {
    /// Number of Gaussian units (`units`, default 5).
    pub units: usize,
    /// Starting spread of every unit (`spread`, default 1.0).
    pub spread: f64,
    /// Most Levenberg-Marquardt epochs (`epochs`, default 50).
    pub epochs: usize,
    /// Free-run MSE at which training stops (`goal`, default 0).
    pub goal: f64,
    /// The starting network (`init`, default `ols`).
    pub init: Init,
}

impl Default for RrbfOptions {
    fn default() -> RrbfOptions {
        RrbfOptions {
            units: 5,
            spread: 1.0,
            epochs: 50,
            goal: 0.0,
            init: Init::Ols,
        }
    }
}

impl RrbfOptions {
    /// Reads and checks the options of a spec.
    pub fn parse(keys: &Keys) -> Result<RrbfOptions, IdentifyError> {
        let d = RrbfOptions::default();
        let init = match keys.choice("init", &["ols", "kmeans", "rows"])? {
            "kmeans" => Init::Kmeans,
            "rows" => Init::Rows,
            _ => Init::Ols,
        };
        Ok(RrbfOptions {
            units: keys.checked("units", d.units, |v| v >= 1, ">= 1")?,
            spread: keys.checked("spread", d.spread, |v: f64| v.is_finite() && v > 0.0, "> 0")?,
            epochs: keys.parse("epochs", d.epochs)?,
            goal: keys.checked("goal", d.goal, |v: f64| v.is_finite() && v >= 0.0, ">= 0")?,
            init,
        })
    }

    /// The options of the series-parallel [`rbf::fit`] that starts training.
    fn rbf_keys(&self) -> Keys {
        let pairs = vec![
            ("units".to_string(), self.units.to_string()),
            ("spread".to_string(), self.spread.to_string()),
            ("centres".to_string(), self.init.as_str().to_string()),
        ];
        let spec = format!(
            "rbf:units={},spread={},centres={}",
            self.units,
            self.spread,
            self.init.as_str()
        );
        Keys { spec, pairs }
    }
}

/// Number of trainable parameters of a network with `units` units on `width` regressors.
fn parameter_len(units: usize, width: usize) -> usize {
    1 + units * (width + 2)
}

/// The parameter vector `[bias, weights, centres unit by unit, ln(spreads)]`.
fn pack(model: &Rbf) -> Vec<f64> {
    let mut theta = vec![model.bias];
    theta.extend_from_slice(&model.weights);
    for c in &model.centres {
        theta.extend_from_slice(c);
    }
    theta.extend(model.spreads.iter().map(|s| s.ln()));
    theta
}

/// The network of a parameter vector (the inverse of [`pack`]).
fn unpack(theta: &[f64], units: usize, width: usize) -> Rbf {
    let w0 = 1;
    let c0 = w0 + units;
    let s0 = c0 + units * width;
    Rbf {
        centres: (0..units)
            .map(|i| theta[c0 + i * width..c0 + (i + 1) * width].to_vec())
            .collect(),
        spreads: theta[s0..s0 + units].iter().map(|s| s.exp()).collect(),
        weights: theta[w0..c0].to_vec(),
        bias: theta[0],
    }
}

/// The network output at `x` with its partial derivatives: `d_theta` (the layout of [`pack`])
/// and `d_x` (per regressor), both overwritten.
fn eval_with_partials(model: &Rbf, x: &[f64], d_theta: &mut [f64], d_x: &mut [f64]) -> f64 {
    let units = model.weights.len();
    let width = x.len();
    let c0 = 1 + units;
    let s0 = c0 + units * width;
    d_theta[0] = 1.0;
    d_x.iter_mut().for_each(|v| *v = 0.0);
    let mut out = model.bias;
    for i in 0..units {
        let b = RADBAS / model.spreads[i];
        let a = b * b;
        let c = &model.centres[i];
        let r2: f64 = x.iter().zip(c).map(|(v, ci)| (v - ci) * (v - ci)).sum();
        let phi = (-a * r2).exp();
        let wphi = model.weights[i] * phi;
        out += wphi;
        d_theta[1 + i] = phi;
        for j in 0..width {
            let g = 2.0 * a * (x[j] - c[j]) * wphi;
            d_theta[c0 + i * width + j] = g;
            d_x[j] -= g;
        }
        // a = (RADBAS / exp(s))^2, so da/ds = -2a and d phi/ds = 2 a r2 phi.
        d_theta[s0 + i] = 2.0 * a * r2 * wphi;
    }
    out
}

/// One free run over the data.
struct Run {
    /// Simulated output, every sample (measured y on the initial samples).
    yhat: Vec<f64>,
    /// The samples in the cost, segment after segment.
    rows: Vec<usize>,
    /// Sum of squared free-run errors over `rows` (infinite if the simulation blew up).
    sse: f64,
    /// `dyhat/dtheta` row by row (rows x parameters, row-major), when asked for.
    sens: Vec<f64>,
}

/// Simulates `model` on `data` in free run; with `sensitivities`, also the exact recurrent
/// derivatives of every simulated sample in the cost.
fn run(model: &Rbf, data: &Dataset, lags: &Lags, sensitivities: bool) -> Run {
    let width = lags.width();
    let units = model.weights.len();
    let p = parameter_len(units, width);
    let limit = BLOW_UP * (1.0 + data.y.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    let mut rows = Vec::new();
    let mut sens = Vec::new();
    let mut sse = 0.0;
    let mut d_theta = vec![0.0; p];
    let mut d_x = vec![0.0; width];
    let simulated = free_run(lags, &data.u, &data.y, &data.segments, |t, first, x| {
        let v = if sensitivities {
            let v = eval_with_partials(model, x, &mut d_theta, &mut d_x);
            let r = rows.len();
            sens.extend_from_slice(&d_theta);
            // Fed-back outputs: x_k = yhat(t-k), k = 1..ny (columns 0..ny).
            for k in 1..=lags.ny {
                if t - k >= first && d_x[k - 1] != 0.0 {
                    let g = d_x[k - 1];
                    let (past, now) = sens.split_at_mut(r * p);
                    let prev = &past[(r - k) * p..(r - k + 1) * p];
                    for (s, q) in now.iter_mut().zip(prev) {
                        *s += g * q;
                    }
                }
            }
            v
        } else {
            model.eval(x)
        };
        rows.push(t);
        if !v.is_finite() || v.abs() > limit {
            return None;
        }
        let e = data.y[t] - v;
        sse += e * e;
        Some(v)
    });
    Run {
        yhat: simulated.outputs,
        rows,
        sse: if simulated.stopped_at.is_some() {
            f64::INFINITY
        } else {
            sse
        },
        sens,
    }
}

/// The free-run (model predicted) output of a recurrent RBF on `data`: measured `y` on the first
/// `max_lag` samples of every segment, the network fed with its own past outputs after that.
pub fn simulate(model: &Rbf, data: &Dataset, lags: &Lags) -> Vec<f64> {
    run(model, data, lags, false).yhat
}

/// Checks the data and lags; returns the number of samples in the cost.
fn check(data: &Dataset, lags: &Lags, params: usize) -> Result<usize, IdentifyError> {
    if lags.ne != 0 {
        return Err(IdentifyError(format!(
            "recurrent RBF: ne = {} residual lags are not supported (the model runs on its own \
             outputs); use ne = 0",
            lags.ne
        )));
    }
    if lags.width() == 0 {
        return Err(IdentifyError(
            "recurrent RBF: the model has no regressors: give ny or nu at least 1".into(),
        ));
    }
    if data.u.len() != data.y.len() {
        return Err(IdentifyError(format!(
            "recurrent RBF: the input has {} samples, the output {}",
            data.u.len(),
            data.y.len()
        )));
    }
    let mut last = 0;
    for seg in &data.segments {
        if seg.start < last || seg.start > seg.end || seg.end > data.len() {
            return Err(IdentifyError(format!(
                "recurrent RBF: segment {}..{} does not lie in order within the {} samples",
                seg.start,
                seg.end,
                data.len()
            )));
        }
        last = seg.end;
    }
    if let Some(i) = (0..data.len()).find(|&i| !(data.u[i].is_finite() && data.y[i].is_finite())) {
        return Err(IdentifyError(format!(
            "recurrent RBF: sample {i} is not finite"
        )));
    }
    let n0 = lags.max_lag();
    let usable: usize = data
        .segments
        .iter()
        .map(|s| s.len().saturating_sub(n0))
        .sum();
    if usable <= params {
        return Err(IdentifyError(format!(
            "recurrent RBF: {usable} usable samples (each segment loses its first {n0}) are too \
             few for {params} parameters"
        )));
    }
    Ok(usable)
}

/// Checks that a starting network fits the lags.
fn check_model(model: &Rbf, width: usize) -> Result<(), IdentifyError> {
    let units = model.weights.len();
    if units == 0 || model.centres.len() != units || model.spreads.len() != units {
        return Err(IdentifyError(format!(
            "recurrent RBF: the starting network has {} weights, {} centres and {} spreads",
            units,
            model.centres.len(),
            model.spreads.len()
        )));
    }
    if model.centres.iter().any(|c| c.len() != width) {
        return Err(IdentifyError(format!(
            "recurrent RBF: the starting network's centres do not have {width} coordinates"
        )));
    }
    if model.spreads.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(IdentifyError(
            "recurrent RBF: the starting network has a spread that is not positive".into(),
        ));
    }
    let finite = model.bias.is_finite()
        && model.weights.iter().all(|w| w.is_finite())
        && model.centres.iter().flatten().all(|c| c.is_finite());
    if !finite {
        return Err(IdentifyError(
            "recurrent RBF: the starting network has a parameter that is not finite".into(),
        ));
    }
    Ok(())
}

/// The series-parallel start of `init=rows`: `units` distinct design rows as centres (drawn
/// with `ctx.rng`), every spread `spread`, output weights and bias by least squares.
fn rows_start(
    design: &Design,
    opts: &RrbfOptions,
    ctx: &mut Context,
) -> Result<Rbf, IdentifyError> {
    let picks = ctx.rng.sample(design.len(), opts.units);
    let mut model = Rbf {
        centres: picks
            .iter()
            .map(|&r| design.x.row(r).iter().copied().collect())
            .collect(),
        spreads: vec![opts.spread; picks.len()],
        weights: vec![0.0; picks.len()],
        bias: 0.0,
    };
    let (n, d) = (design.len(), design.x.ncols());
    let mut a = DMatrix::zeros(n, picks.len() + 1);
    let mut d_theta = vec![0.0; parameter_len(picks.len(), d)];
    let mut d_x = vec![0.0; d];
    let mut x = vec![0.0; d];
    for r in 0..n {
        for (c, v) in x.iter_mut().enumerate() {
            *v = design.x[(r, c)];
        }
        eval_with_partials(&model, &x, &mut d_theta, &mut d_x);
        for c in 0..=picks.len() {
            a[(r, c)] = d_theta[c];
        }
    }
    let sol = a
        .svd(true, true)
        .solve(&design.y, 1e-12)
        .map_err(|e| IdentifyError(format!("recurrent RBF: starting least squares: {e}")))?;
    model.bias = sol[0];
    for (w, s) in model.weights.iter_mut().zip(sol.iter().skip(1)) {
        *w = *s;
    }
    Ok(model)
}

/// Solves `min |J delta - e|^2 + mu |delta|^2` by the Householder QR of `[J; sqrt(mu) I]`,
/// `J` given row-major (`n` x `p`).
fn damped_step(jac: &[f64], e: &[f64], p: usize, mu: f64) -> Option<Vec<f64>> {
    let n = e.len();
    let root = mu.sqrt();
    let aug = DMatrix::from_fn(n + p, p, |r, c| {
        if r < n {
            jac[r * p + c]
        } else if r - n == c {
            root
        } else {
            0.0
        }
    });
    let mut rhs = DVector::from_fn(n + p, |r, _| if r < n { e[r] } else { 0.0 });
    let qr = aug.qr();
    qr.q_tr_mul(&mut rhs);
    let top = rhs.rows(0, p).into_owned();
    let delta = qr.r().solve_upper_triangular(&top)?;
    delta
        .iter()
        .all(|v| v.is_finite())
        .then(|| delta.iter().copied().collect())
}

/// Trains `start` for free run on `data` by Levenberg-Marquardt (see the top of this file).
pub fn train(
    start: Rbf,
    data: &Dataset,
    lags: &Lags,
    opts: &RrbfOptions,
    ctx: &mut Context,
) -> Result<(Rbf, Training), IdentifyError> {
    let width = lags.width();
    check_model(&start, width)?;
    let units = start.weights.len();
    let p = parameter_len(units, width);
    let count = check(data, lags, p)? as f64;
    let mut theta = pack(&start);
    let mut current = run(&start, data, lags, true);
    if !current.sse.is_finite() {
        return Err(IdentifyError(
            "recurrent RBF: the free run of the starting network is not finite".into(),
        ));
    }
    let mut mu = MU_START;
    let mut history = Vec::new();
    let mut stop = Stop::EpochLimit;
    ctx.progress.start("rrbf", opts.epochs);
    if current.sse / count <= opts.goal {
        stop = Stop::Goal;
    }
    let mut epoch = 0;
    while stop == Stop::EpochLimit && epoch < opts.epochs {
        epoch += 1;
        let e: Vec<f64> = current
            .rows
            .iter()
            .map(|&t| data.y[t] - current.yhat[t])
            .collect();
        let before = current.sse;
        let mut accepted = false;
        while mu <= MU_MAX {
            let trial_theta = damped_step(&current.sens, &e, p, mu).map(|d| {
                theta
                    .iter()
                    .zip(&d)
                    .map(|(t, s)| t + s)
                    .collect::<Vec<f64>>()
            });
            if let Some(tt) = trial_theta.filter(|tt| tt.iter().all(|v| v.is_finite())) {
                let model = unpack(&tt, units, width);
                let trial = run(&model, data, lags, true);
                if trial.sse.is_finite() && trial.sse < before {
                    theta = tt;
                    current = trial;
                    mu = (mu / 10.0).max(MU_MIN);
                    accepted = true;
                    break;
                }
            }
            mu *= 10.0;
        }
        let mse = current.sse / count;
        history.push(mse);
        ctx.progress.epoch(epoch, mse);
        if !accepted || (before - current.sse) < MIN_RELATIVE_DECREASE * before {
            stop = Stop::NoImprovement;
        } else if mse <= opts.goal {
            stop = Stop::Goal;
        }
    }
    ctx.progress.finish();
    let model = unpack(&theta, units, width);
    Ok((
        model,
        Training {
            epochs: epoch,
            error: current.sse / count,
            stop,
            history,
        },
    ))
}

/// Fits a recurrent RBF to `data`: a series-parallel start (see [`Init`]) on the
/// measured-output design, then free-run Levenberg-Marquardt training ([`train`]). The
/// reported error is the free-run MSE.
pub fn fit(
    data: &Dataset,
    lags: &Lags,
    opts: &RrbfOptions,
    ctx: &mut Context,
) -> Result<(Rbf, Training), IdentifyError> {
    check(data, lags, parameter_len(opts.units, lags.width()))?;
    let design = Design::build(data, lags, &[])?;
    let start = match opts.init {
        Init::Rows => rows_start(&design, opts, ctx)?,
        Init::Ols | Init::Kmeans => {
            let rbf_opts = RbfOptions::parse(&opts.rbf_keys())?;
            rbf::fit(&design, &rbf_opts, ctx)?.0
        }
    };
    train(start, data, lags, opts, ctx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::progress::Quiet;
    use airmotor_rng::SplitMix64 as Rng;

    fn lags(ny: usize, nu: usize) -> Lags {
        Lags {
            ny,
            nu,
            nk: 1,
            ne: 0,
        }
    }

    /// A random multi-level input held for 1 to 5 samples.
    fn steps(rng: &mut Rng, n: usize) -> Vec<f64> {
        let mut u = Vec::with_capacity(n);
        while u.len() < n {
            let v = rng.range(-1.0, 1.0);
            let hold = 1 + rng.below(5);
            u.extend(std::iter::repeat_n(v, hold));
        }
        u.truncate(n);
        u
    }

    /// x(t) = 0.8 x(t-1) + 0.4 tanh(2 u(t-1)), y = x + white output noise.
    fn output_noise_plant(n: usize, noise: f64, seed: u64) -> Dataset {
        let mut rng = Rng::new(seed);
        let u = steps(&mut rng, n);
        let mut x = vec![0.0; n];
        for t in 1..n {
            x[t] = 0.8 * x[t - 1] + 0.4 * (2.0 * u[t - 1]).tanh();
        }
        let y = x.iter().map(|v| v + noise * rng.normal()).collect();
        Dataset::new(u, y).expect("data")
    }

    fn random_rbf(rng: &mut Rng, units: usize, width: usize) -> Rbf {
        Rbf {
            centres: (0..units)
                .map(|_| (0..width).map(|_| rng.range(-1.0, 1.0)).collect())
                .collect(),
            spreads: (0..units).map(|_| rng.range(0.8, 1.6)).collect(),
            weights: (0..units).map(|_| rng.range(-1.0, 1.0)).collect(),
            bias: 0.1,
        }
    }

    fn free_run_mse(model: &Rbf, data: &Dataset, lags: &Lags) -> f64 {
        let r = run(model, data, lags, false);
        r.sse / r.rows.len() as f64
    }

    #[test]
    fn recurrent_jacobian_matches_finite_differences() {
        let mut rng = Rng::new(11);
        let lg = lags(2, 2);
        let a = Dataset::new(
            steps(&mut rng, 60),
            (0..60).map(|_| rng.range(-1.0, 1.0)).collect(),
        )
        .expect("a");
        let b = Dataset::new(
            steps(&mut rng, 40),
            (0..40).map(|_| rng.range(-1.0, 1.0)).collect(),
        )
        .expect("b");
        let data = Dataset::join(vec![a, b]);
        let model = random_rbf(&mut rng, 3, lg.width());
        let theta = pack(&model);
        assert_eq!(unpack(&theta, 3, lg.width()), model);
        let p = theta.len();
        let exact = run(&model, &data, &lg, true);
        let n = exact.rows.len();
        assert_eq!(n, 100 - 2 * lg.max_lag());
        let mut worst: f64 = 0.0;
        let mut largest: f64 = 0.0;
        let mut static_gap: f64 = 0.0;
        let (mut d_theta, mut d_x, mut x) = (vec![0.0; p], vec![0.0; lg.width()], vec![0.0; 4]);
        for j in 0..p {
            let h = 1e-6 * theta[j].abs().max(1.0);
            let (mut up, mut down) = (theta.clone(), theta.clone());
            up[j] += h;
            down[j] -= h;
            let yu = simulate(&unpack(&up, 3, lg.width()), &data, &lg);
            let yd = simulate(&unpack(&down, 3, lg.width()), &data, &lg);
            for (r, &t) in exact.rows.iter().enumerate() {
                let fd = (yu[t] - yd[t]) / (2.0 * h);
                let an = exact.sens[r * p + j];
                worst = worst.max((fd - an).abs());
                largest = largest.max(fd.abs());
                // The static (series-parallel) derivative, ignoring the recurrence.
                lg.fill(&exact.yhat, &data.u, &[], t, &mut x);
                eval_with_partials(&model, &x, &mut d_theta, &mut d_x);
                static_gap = static_gap.max((d_theta[j] - fd).abs());
            }
        }
        assert!(largest > 0.1, "{largest}");
        assert!(worst <= 1e-6 * largest, "worst {worst} of {largest}");
        assert!(
            static_gap > 1e-2 * largest,
            "the recurrence should matter: {static_gap}"
        );
    }

    #[test]
    fn simulation_respects_segments() {
        let mut rng = Rng::new(5);
        let lg = lags(2, 1);
        let model = random_rbf(&mut rng, 4, lg.width());
        let parts: Vec<Dataset> = [30, 2, 25]
            .iter()
            .map(|&n| {
                Dataset::new(
                    steps(&mut rng, n),
                    (0..n).map(|_| rng.range(-1.0, 1.0)).collect(),
                )
                .expect("part")
            })
            .collect();
        let data = Dataset::join(parts.clone());
        let joined = simulate(&model, &data, &lg);
        let separate: Vec<f64> = parts
            .iter()
            .flat_map(|p| simulate(&model, p, &lg))
            .collect();
        assert_eq!(joined, separate);
        for seg in &data.segments {
            let init = seg.start..(seg.start + lg.max_lag()).min(seg.end);
            for t in init {
                assert_eq!(joined[t], data.y[t]);
            }
        }
        // After the initial samples the measured output is never read again.
        let mut changed = data.clone();
        for t in 2..30 {
            changed.y[t] += 1.0;
        }
        let again = simulate(&model, &changed, &lg);
        assert_eq!(&again[2..], &joined[2..]);
        // Changing the initial samples of the last segment changes only that segment.
        let mut start = data.clone();
        start.y[32] += 0.5;
        let moved = simulate(&model, &start, &lg);
        assert_eq!(&moved[..32], &joined[..32]);
        assert_ne!(&moved[34..], &joined[34..]);
    }

    fn rows_opts(epochs: usize) -> RrbfOptions {
        RrbfOptions {
            units: 5,
            spread: 1.0,
            epochs,
            goal: 0.0,
            init: Init::Rows,
        }
    }

    #[test]
    fn free_run_training_beats_the_series_parallel_start() {
        let lg = lags(1, 1);
        let est = output_noise_plant(500, 0.15, 21);
        let test = output_noise_plant(500, 0.15, 22);
        let opts = rows_opts(40);
        let mut quiet = Quiet;
        let mut ctx = Context::new(3, &mut quiet);
        let design = Design::build(&est, &lg, &[]).expect("design");
        let start = rows_start(&design, &opts, &mut ctx).expect("start");
        let (model, training) = train(start.clone(), &est, &lg, &opts, &mut ctx).expect("train");
        let (before, after) = (
            free_run_mse(&start, &est, &lg),
            free_run_mse(&model, &est, &lg),
        );
        let (before_test, after_test) = (
            free_run_mse(&start, &test, &lg),
            free_run_mse(&model, &test, &lg),
        );
        assert!(after < 0.8 * before, "estimation {before} -> {after}");
        assert!(
            after_test < before_test,
            "test {before_test} -> {after_test}"
        );
        assert!((training.error - after).abs() < 1e-12 * after);
        assert_eq!(training.history.len(), training.epochs);
        assert!(training.history.windows(2).all(|w| w[1] <= w[0]));
        assert!(training.epochs >= 1 && training.epochs <= 40);
        // The noise floor is 0.15^2: the free run should be close to it.
        assert!(after < 2.0 * 0.15 * 0.15, "{after}");
    }

    #[test]
    fn goal_stops_training_on_an_exactly_representable_plant() {
        let mut rng = Rng::new(8);
        let lg = lags(1, 1);
        let truth = Rbf {
            centres: vec![vec![-0.5, -0.5], vec![0.5, 0.5], vec![0.0, -0.8]],
            spreads: vec![1.2, 1.0, 0.9],
            weights: vec![0.6, 0.5, -0.4],
            bias: 0.05,
        };
        let u = steps(&mut rng, 300);
        let mut data = Dataset::new(u, vec![0.0; 300]).expect("data");
        data.y = simulate(&truth, &data, &lg);
        let mut start = truth.clone();
        start.weights.iter_mut().for_each(|w| *w *= 1.1);
        start.centres[0][0] += 0.1;
        start.spreads[2] *= 0.9;
        let opts = RrbfOptions {
            units: 3,
            goal: 1e-12,
            ..rows_opts(100)
        };
        let mut quiet = Quiet;
        let mut ctx = Context::new(0, &mut quiet);
        let (model, training) = train(start, &data, &lg, &opts, &mut ctx).expect("train");
        assert_eq!(training.stop, Stop::Goal, "{training:?}");
        assert!(training.error <= 1e-12);
        assert!(free_run_mse(&model, &data, &lg) <= 1e-12);
    }

    #[test]
    fn same_seed_same_model_and_options_checked() {
        let lg = lags(2, 1);
        let data = output_noise_plant(200, 0.1, 4);
        let opts = rows_opts(5);
        let go = |seed| {
            let mut quiet = Quiet;
            let mut ctx = Context::new(seed, &mut quiet);
            fit(&data, &lg, &opts, &mut ctx).expect("fit")
        };
        assert_eq!(go(9), go(9));
        assert_ne!(go(9).0, go(10).0);
        let keys = |pairs: &[(&str, &str)]| Keys {
            spec: "rrbf:test".into(),
            pairs: pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        };
        assert_eq!(
            RrbfOptions::parse(&keys(&[])).expect("default"),
            RrbfOptions::default()
        );
        let o = RrbfOptions::parse(&keys(&[
            ("units", "3"),
            ("spread", "0.5"),
            ("epochs", "7"),
            ("goal", "0.01"),
            ("init", "kmeans"),
        ]))
        .expect("given");
        assert_eq!(
            (o.units, o.spread, o.epochs, o.goal, o.init),
            (3, 0.5, 7, 0.01, Init::Kmeans)
        );
        assert!(RrbfOptions::parse(&keys(&[("units", "0")])).is_err());
        assert!(RrbfOptions::parse(&keys(&[("spread", "-1")])).is_err());
        assert!(RrbfOptions::parse(&keys(&[("init", "random")])).is_err());
        let narmax = Lags { ne: 1, ..lg };
        let mut quiet = Quiet;
        let mut ctx = Context::new(0, &mut quiet);
        let err = fit(&data, &narmax, &opts, &mut ctx).expect_err("ne");
        assert!(err.0.contains("ne = 1"), "{err}");
    }

    #[test]
    fn fit_from_the_series_parallel_rbf_improves_its_free_run() {
        let lg = lags(1, 1);
        let data = output_noise_plant(400, 0.15, 31);
        let design = Design::build(&data, &lg, &[]).expect("design");
        for init in [Init::Ols, Init::Kmeans] {
            let opts = RrbfOptions {
                init,
                ..rows_opts(20)
            };
            let mut quiet = Quiet;
            let mut ctx = Context::new(2, &mut quiet);
            let start = rbf::fit(
                &design,
                &RbfOptions::parse(&opts.rbf_keys()).expect("keys"),
                &mut ctx,
            )
            .expect("rbf")
            .0;
            let mut quiet = Quiet;
            let mut ctx = Context::new(2, &mut quiet);
            let (model, training) = fit(&data, &lg, &opts, &mut ctx).expect("fit");
            let before = free_run_mse(&start, &data, &lg);
            assert!(
                training.error < before,
                "{init:?}: {before} -> {}",
                training.error
            );
            assert!((free_run_mse(&model, &data, &lg) - training.error).abs() < 1e-12);
        }
    }
}
