//! The identified models as they are saved: [`LinearModel`] (a linear discrete-time SISO
//! polynomial model, its parameters with their uncertainty, and the data scaling it was
//! estimated with), the nonlinear [`narx::NarxModel`], and [`Identified`], either of them.
//!
//! Convention (written into every model's JSON): with the backward shift `q^-1`,
//!
//! ```text
//! A(q) y(t) = B(q)/F(q) u(t - nk) + C(q) e(t)
//! A = 1 + a1 q^-1 + ... + a_na q^-na        B = b1 + b2 q^-1 + ... + b_nb q^-(nb-1)
//! C = 1 + c1 q^-1 + ... + c_nc q^-nc        F = 1 + f1 q^-1 + ... + f_nf q^-nf
//! ```
//!
//! so `nk = 1` means B starts at `q^-1`: `y(t)` depends on `u(t-1)`, `u(t-2)`, ...
//! ARX has nc = nf = 0, ARMAX nf = 0, OE na = nc = 0; RLS estimates an ARX structure.

pub mod narx;

use crate::data::Scaling;
use serde::{Deserialize, Serialize};

/// The delay convention, stated in every model's output.
pub const DELAY_CONVENTION: &str = "A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t); B = b1 + b2 q^-1 + ...; nk = 1: b1 multiplies u(t-1)";

/// Which estimator produced a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// Least squares on an ARX structure.
    Arx,
    /// ARMAX by extended least squares or prediction-error minimisation.
    Armax,
    /// Output-error by prediction-error minimisation.
    Oe,
    /// Recursive least squares with forgetting (final estimate).
    Rls,
    /// RBF network on NARX regressors (series-parallel training).
    Rbf,
    /// Recurrent RBF, trained in parallel (output-error) mode.
    Rrbf,
    /// General regression neural network.
    Grnn,
    /// Multilayer perceptron.
    Mlp,
    /// First-order Sugeno ANFIS.
    Anfis,
    /// Polynomial NARX by forward-regression OLS.
    Poly,
}

impl ModelKind {
    /// Whether the kind is one of the linear polynomial models.
    pub fn is_linear(self) -> bool {
        matches!(
            self,
            ModelKind::Arx | ModelKind::Armax | ModelKind::Oe | ModelKind::Rls
        )
    }

    /// The lowercase name (as in specs and JSON).
    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Arx => "arx",
            ModelKind::Armax => "armax",
            ModelKind::Oe => "oe",
            ModelKind::Rls => "rls",
            ModelKind::Rbf => "rbf",
            ModelKind::Rrbf => "rrbf",
            ModelKind::Grnn => "grnn",
            ModelKind::Mlp => "mlp",
            ModelKind::Anfis => "anfis",
            ModelKind::Poly => "poly",
        }
    }
}

/// One estimated parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// `a1`, `b2`, `c1`, `f1`, ...
    pub name: String,
    /// Estimate.
    pub value: f64,
    /// Standard deviation from the parameter covariance (NaN if unknown).
    pub std: f64,
    /// `|value| > std`: the study's significance rule.
    pub significant: bool,
}

/// Structure of a linear model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Orders {
    /// Order of A.
    pub na: usize,
    /// Number of B coefficients.
    pub nb: usize,
    /// Order of C.
    pub nc: usize,
    /// Order of F.
    pub nf: usize,
    /// Input delay in samples (>= 0; 1 is the usual sampled-system delay).
    pub nk: usize,
}

/// An identified linear model, ready to predict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearModel {
    /// Estimator.
    pub kind: ModelKind,
    /// Structure.
    pub orders: Orders,
    /// a1..a_na.
    pub a: Vec<f64>,
    /// b1..b_nb.
    pub b: Vec<f64>,
    /// c1..c_nc.
    pub c: Vec<f64>,
    /// f1..f_nf.
    pub f: Vec<f64>,
    /// Covariance of the parameters in the order a, b, c, f (row-major, n x n), if known.
    pub covariance: Option<Vec<Vec<f64>>>,
    /// Variance of the one-step prediction error on the estimation data.
    pub noise_variance: f64,
    /// Scaling of the input the model works on.
    pub input_scaling: Scaling,
    /// Scaling of the output the model works on.
    pub output_scaling: Scaling,
    /// The delay convention, in words.
    pub convention: String,
}

impl LinearModel {
    /// A model with the given polynomials, no covariance and no scaling.
    pub fn new(
        kind: ModelKind,
        orders: Orders,
        a: Vec<f64>,
        b: Vec<f64>,
        c: Vec<f64>,
        f: Vec<f64>,
    ) -> Self {
        LinearModel {
            kind,
            orders,
            a,
            b,
            c,
            f,
            covariance: None,
            noise_variance: f64::NAN,
            input_scaling: Scaling::IDENTITY,
            output_scaling: Scaling::IDENTITY,
            convention: DELAY_CONVENTION.to_owned(),
        }
    }

    /// All parameters in the order a, b, c, f, with standard deviations and significance.
    pub fn parameters(&self) -> Vec<Parameter> {
        let mut out = Vec::new();
        let groups = [
            ("a", &self.a),
            ("b", &self.b),
            ("c", &self.c),
            ("f", &self.f),
        ];
        for (prefix, values) in groups {
            for (i, &value) in values.iter().enumerate() {
                let k = out.len();
                let std = self
                    .covariance
                    .as_ref()
                    .and_then(|c| c.get(k).and_then(|row| row.get(k)))
                    .map(|v| v.max(0.0).sqrt())
                    .unwrap_or(f64::NAN);
                out.push(Parameter {
                    name: format!("{prefix}{}", i + 1),
                    value,
                    std,
                    significant: value.abs() > std,
                });
            }
        }
        out
    }

    /// Number of estimated parameters.
    pub fn parameter_count(&self) -> usize {
        self.a.len() + self.b.len() + self.c.len() + self.f.len()
    }

    /// The longest lag the model reaches back (the samples a prediction needs before it starts).
    pub fn max_lag(&self) -> usize {
        let input = if self.b.is_empty() {
            0
        } else {
            self.orders.nk + self.b.len() - 1
        };
        self.a.len().max(input).max(self.c.len()).max(self.f.len())
    }
}

/// Any identified model: linear polynomial or nonlinear NARX (JSON: the model itself; its
/// `kind` tells which).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Identified {
    /// ARX, ARMAX, OE, RLS.
    Linear(LinearModel),
    /// RBF, recurrent RBF, GRNN, MLP, ANFIS, polynomial.
    Narx(narx::NarxModel),
}

impl<'de> Deserialize<'de> for Identified {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        let kind: ModelKind = value
            .get("kind")
            .cloned()
            .ok_or_else(|| D::Error::custom("the model has no `kind`"))
            .and_then(|k| serde_json::from_value(k).map_err(D::Error::custom))?;
        if kind.is_linear() {
            serde_json::from_value(value)
                .map(Identified::Linear)
                .map_err(D::Error::custom)
        } else {
            serde_json::from_value(value)
                .map(Identified::Narx)
                .map_err(D::Error::custom)
        }
    }
}

impl Identified {
    /// The estimator.
    pub fn kind(&self) -> ModelKind {
        match self {
            Identified::Linear(m) => m.kind,
            Identified::Narx(m) => m.kind,
        }
    }
}
