//! One identification study on one data set: split into estimation and test halves, scale,
//! estimate every requested model, validate each on both sets (one-step-ahead and free-run
//! fits, the correlation tests), and return the whole report as data (JSON-ready).

pub mod spec;

use crate::data::{Dataset, Scaling, mean_removal, unit_range};
use crate::estimate::narx::{self, Keys};
use crate::estimate::{IdentifyError, armax, arx, oe, order, rls};
use crate::model::narx::{Lags, Training};
use crate::model::{DELAY_CONVENTION, Identified, ModelKind, Orders, Parameter};
use crate::predict::{Mode, Predictor};
use crate::util::progress::{Progress, Quiet};
use crate::validate::correlation::{CorrelationTest, correlation_tests};
use crate::validate::metrics::{Metrics, metrics};
use serde::{Deserialize, Serialize};
use spec::{Estimator, Method, ModelSpec};
use std::collections::BTreeMap;

/// How the data is prepared.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudyOptions {
    /// Fraction of the samples used for estimation (the rest tests); default 0.5.
    pub split: f64,
    /// Scale input and output to [-1, 1] (from the estimation set); the scaling is stored in the model.
    pub normalize: bool,
    /// Remove the estimation set's means (when not normalising).
    pub remove_offset: bool,
    /// Lags -L..L of the correlation tests.
    pub lags: usize,
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            split: 0.5,
            normalize: false,
            remove_offset: false,
            lags: 20,
        }
    }
}

/// Fits of one prediction mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetReport {
    /// One-step-ahead prediction.
    pub osa: Metrics,
    /// Model predicted output (free run).
    pub mpo: Metrics,
}

/// RLS extras: the parameter trajectories and the integral of absolute error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RlsReport {
    /// Parameters after each update.
    pub trajectory: Vec<Vec<f64>>,
    /// Sum of |a-priori error| over the updates.
    pub iae: f64,
    /// Largest condition number of P seen.
    pub max_condition: f64,
    /// Whether P ever stopped being positive definite.
    pub lost_definiteness: bool,
}

/// One identified model with its validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelReport {
    /// Name (for criteria: `identify.<name>....`).
    pub name: String,
    /// Estimator.
    pub kind: ModelKind,
    /// The spec it came from.
    pub spec: String,
    /// Structure of a linear model.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub orders: Option<Orders>,
    /// Lag structure of a NARX model.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub lags: Option<Lags>,
    /// Parameters with standard deviations and significance (NARX: polynomial terms and RBF
    /// output weights; the other networks' weights are only counted).
    pub parameters: Vec<Parameter>,
    /// Number of adjustable parameters.
    pub parameter_count: usize,
    /// One-step prediction error variance on the estimation set (scaled units).
    pub noise_variance: f64,
    /// Fits on the estimation set.
    pub estimation: SetReport,
    /// Fits on the test set.
    pub test: SetReport,
    /// The five correlation tests on the one-step residuals of the estimation set, by name.
    pub correlation: BTreeMap<String, CorrelationTest>,
    /// Whether the first three tests pass (the judgement for linear models).
    pub linear_tests_pass: bool,
    /// Whether all five pass.
    pub all_tests_pass: bool,
    /// How many of the five tests pass.
    pub tests_passed: usize,
    /// How the correlations were computed.
    pub correlation_estimator: String,
    /// RLS extras.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub rls: Option<RlsReport>,
    /// How a NARX model's training went.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub training: Option<Training>,
    /// Wall-clock training time, s (only in the comparison table: it is the one figure that
    /// differs between runs, so it stays out of the JSON).
    #[serde(skip)]
    pub training_seconds: f64,
    /// The model itself (what `airmotor predict` reads).
    pub model: Identified,
}

/// An order-selection table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderTable {
    /// Name of the spec.
    pub name: String,
    /// One row per candidate.
    pub rows: Vec<order::OrderRow>,
}

/// The whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The model convention.
    pub convention: String,
    /// Samples in the estimation set.
    pub estimation_samples: usize,
    /// Samples in the test set.
    pub test_samples: usize,
    /// Input scaling applied before estimation.
    pub input_scaling: Scaling,
    /// Output scaling applied before estimation.
    pub output_scaling: Scaling,
    /// Models, in the order requested.
    pub models: Vec<ModelReport>,
    /// Order-selection tables.
    pub order_selection: Vec<OrderTable>,
}

/// The fit of one prediction of `data` (raw units).
fn fit(model: &Identified, data: &Dataset, mode: Mode) -> Metrics {
    let p = model.predict(data, mode);
    metrics(&data.y, &p.yhat, &p.used)
}

/// Runs the study, quietly.
pub fn run(
    data: &Dataset,
    specs: &[ModelSpec],
    options: &StudyOptions,
) -> Result<Report, IdentifyError> {
    run_with(data, specs, options, &mut Quiet)
}

/// Runs the study, reporting training epochs to `progress`.
pub fn run_with(
    data: &Dataset,
    specs: &[ModelSpec],
    options: &StudyOptions,
    progress: &mut dyn Progress,
) -> Result<Report, IdentifyError> {
    if data.len() < 10 {
        return Err(IdentifyError(format!(
            "{} samples are too few to identify anything",
            data.len()
        )));
    }
    let (estimation, test) = data.split(options.split);
    let (input_scaling, output_scaling) = if options.normalize {
        (unit_range(&estimation.u), unit_range(&estimation.y))
    } else if options.remove_offset {
        (mean_removal(&estimation.u), mean_removal(&estimation.y))
    } else {
        (Scaling::IDENTITY, Scaling::IDENTITY)
    };
    // Without scaling the estimation set is used as it is (no copy of a long record).
    let scaled = if (input_scaling, output_scaling) == (Scaling::IDENTITY, Scaling::IDENTITY) {
        std::borrow::Cow::Borrowed(&estimation)
    } else {
        std::borrow::Cow::Owned(estimation.scaled(input_scaling, output_scaling))
    };
    let mut models = Vec::new();
    let mut order_selection = Vec::new();
    for spec in specs {
        let fail = |e: IdentifyError| {
            IdentifyError(format!("model `{}` ({}): {}", spec.name, spec.text, e.0))
        };
        let mut extras = None;
        let started = std::time::Instant::now();
        let mut model = match &spec.estimator {
            Estimator::Arx { orders } => arx::fit(&scaled, *orders).map_err(fail)?,
            Estimator::Armax { orders, method } => {
                let method = match method {
                    Method::Els => armax::ArmaxMethod::Els,
                    Method::Pem => armax::ArmaxMethod::Pem,
                };
                armax::fit(&scaled, *orders, method).map_err(fail)?
            }
            Estimator::Oe { orders } => oe::fit(&scaled, *orders).map_err(fail)?,
            Estimator::Rls {
                orders,
                lambda,
                delta,
            } => {
                let result = rls::run(
                    &scaled,
                    &rls::RlsOptions {
                        orders: *orders,
                        lambda: *lambda,
                        delta: *delta,
                    },
                )
                .map_err(fail)?;
                extras = Some(RlsReport {
                    trajectory: result.trajectory,
                    iae: result.iae,
                    max_condition: result.max_condition,
                    lost_definiteness: result.lost_definiteness,
                });
                result.model
            }
            Estimator::Narx {
                model,
                lags,
                seed,
                keys,
            } => {
                // Networks always work on [-1, 1] data: the study's scaling when it
                // normalises, else the model's own (stored in it).
                let (si, so) = if options.normalize {
                    (input_scaling, output_scaling)
                } else {
                    (unit_range(&estimation.u), unit_range(&estimation.y))
                };
                let keys = Keys {
                    spec: spec.text.clone(),
                    pairs: keys.clone(),
                };
                let own = estimation.scaled(si, so);
                let m = narx::fit::fit(*model, *lags, &keys, *seed, &own, si, so, progress)
                    .map_err(fail)?;
                let seconds = started.elapsed().as_secs_f64();
                models.push(report_of(
                    spec,
                    Identified::Narx(m),
                    &estimation,
                    &test,
                    options,
                    None,
                    seconds,
                ));
                continue;
            }
            Estimator::ArxOrders { na, nb, nk } => {
                let rows = order::select(&scaled, na, nb, nk).map_err(fail)?;
                order_selection.push(OrderTable {
                    name: spec.name.clone(),
                    rows,
                });
                continue;
            }
        };
        model.input_scaling = input_scaling;
        model.output_scaling = output_scaling;
        let seconds = started.elapsed().as_secs_f64();
        models.push(report_of(
            spec,
            Identified::Linear(model),
            &estimation,
            &test,
            options,
            extras,
            seconds,
        ));
    }
    Ok(Report {
        convention: DELAY_CONVENTION.to_owned(),
        estimation_samples: estimation.len(),
        test_samples: test.len(),
        input_scaling,
        output_scaling,
        models,
        order_selection,
    })
}

/// Validates one model on both sets and assembles its report.
fn report_of(
    spec: &ModelSpec,
    model: Identified,
    estimation: &Dataset,
    test: &Dataset,
    options: &StudyOptions,
    rls: Option<RlsReport>,
    training_seconds: f64,
) -> ModelReport {
    // The one-step residuals of the estimation set and their correlation tests on this thread,
    // the three other fits on another: independent computations, the same numbers either way.
    let ((osa, residuals, report), [estimation_mpo, test_osa, test_mpo]) =
        std::thread::scope(|s| {
            let others = s.spawn(|| {
                [
                    fit(&model, estimation, Mode::FreeRun),
                    fit(&model, test, Mode::OneStep),
                    fit(&model, test, Mode::FreeRun),
                ]
            });
            let osa = model.predict(estimation, Mode::OneStep);
            let residuals: Vec<f64> = estimation
                .y
                .iter()
                .zip(&osa.yhat)
                .map(|(y, p)| y - p)
                .collect();
            let report = correlation_tests(&estimation.u, &residuals, &osa.used, options.lags);
            let others = others
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            ((osa, residuals, report), others)
        });
    let estimation_fit = SetReport {
        osa: metrics(&estimation.y, &osa.yhat, &osa.used),
        mpo: estimation_mpo,
    };
    let test_fit = SetReport {
        osa: test_osa,
        mpo: test_mpo,
    };
    let (orders, lags, parameters, parameter_count, noise_variance, training) = match &model {
        Identified::Linear(m) => (
            Some(m.orders),
            None,
            m.parameters(),
            m.parameter_count(),
            m.noise_variance,
            None,
        ),
        Identified::Narx(m) => {
            // The one-step error variance in the model's scaled units, as for linear models.
            let scale = m.output_scaling.scale;
            let (sum, count) = residuals
                .iter()
                .zip(&osa.used)
                .filter(|(_, used)| **used)
                .fold((0.0, 0usize), |(s, c), (e, _)| {
                    (s + (e / scale).powi(2), c + 1)
                });
            (
                None,
                Some(m.lags),
                m.network.parameters(&m.lags),
                m.parameter_count(),
                sum / count.max(1) as f64,
                Some(m.training.clone()),
            )
        }
    };
    ModelReport {
        name: spec.name.clone(),
        kind: model.kind(),
        spec: spec.text.clone(),
        orders,
        lags,
        parameters,
        parameter_count,
        noise_variance,
        estimation: estimation_fit,
        test: test_fit,
        tests_passed: report.tests.iter().filter(|t| t.pass).count(),
        correlation: report
            .tests
            .iter()
            .map(|t| (t.name.clone(), t.clone()))
            .collect(),
        linear_tests_pass: report.linear_pass,
        all_tests_pass: report.nonlinear_pass,
        correlation_estimator: report.estimator.clone(),
        rls,
        training,
        training_seconds,
        model,
    }
}

/// All models side by side as a Markdown table: fits on both sets, free-run test MSE, tests
/// passed, parameters and training time.
pub fn comparison(models: &[ModelReport]) -> String {
    use std::fmt::Write;
    let mut s = String::from(
        "| model | kind | parameters | OSA est % | OSA test % | MPO est % | MPO test % | MPO test MSE | tests passed | linear / all | training s |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---|---:|\n",
    );
    for m in models {
        let yes = |b: bool| if b { "pass" } else { "fail" };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.6} | {}/5 | {} / {} | {:.3} |",
            m.name,
            m.kind.as_str(),
            m.parameter_count,
            m.estimation.osa.fit_percent,
            m.test.osa.fit_percent,
            m.estimation.mpo.fit_percent,
            m.test.mpo.fit_percent,
            m.test.mpo.mse,
            m.tests_passed,
            yes(m.linear_tests_pass),
            yes(m.all_tests_pass),
            m.training_seconds
        );
    }
    s
}

/// The report as a readable terminal table.
pub fn table(report: &Report) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "convention: {}", report.convention);
    let _ = writeln!(
        s,
        "samples: {} estimation, {} test",
        report.estimation_samples, report.test_samples
    );
    for t in &report.order_selection {
        let _ = writeln!(
            s,
            "\norder selection `{}` (V = loss, FPE, AIC, BIC):",
            t.name
        );
        let _ = writeln!(
            s,
            "  {:>3} {:>3} {:>3} {:>12} {:>12} {:>12} {:>12}",
            "na", "nb", "nk", "V", "FPE", "AIC", "BIC"
        );
        for r in &t.rows {
            let _ = writeln!(
                s,
                "  {:>3} {:>3} {:>3} {:>12.5e} {:>12.5e} {:>12.3} {:>12.3}",
                r.na, r.nb, r.nk, r.loss, r.fpe, r.aic, r.bic
            );
        }
    }
    let _ = writeln!(
        s,
        "\n{:<16} {:<6} {:>9} {:>9} {:>9} {:>9}  tests passed (linear/all)  parameters +- sigma (* significant)",
        "model", "kind", "OSA est", "OSA test", "MPO est", "MPO test"
    );
    for m in &report.models {
        let params: Vec<String> = m
            .parameters
            .iter()
            .map(|p| {
                format!(
                    "{}={:.4}+-{:.4}{}",
                    p.name,
                    p.value,
                    p.std,
                    if p.significant { "*" } else { "" }
                )
            })
            .collect();
        let yes = |b: bool| if b { "pass" } else { "FAIL" };
        let _ = writeln!(
            s,
            "{:<16} {:<6} {:>8.2}% {:>8.2}% {:>8.2}% {:>8.2}%  {}/5 ({}/{})         {}",
            m.name,
            m.kind.as_str(),
            m.estimation.osa.fit_percent,
            m.test.osa.fit_percent,
            m.estimation.mpo.fit_percent,
            m.test.mpo.fit_percent,
            m.tests_passed,
            yes(m.linear_tests_pass),
            yes(m.all_tests_pass),
            params.join(" ")
        );
    }
    s
}
