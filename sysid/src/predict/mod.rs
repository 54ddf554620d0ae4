//! Predictions of identified models on a [`Dataset`]: one step ahead (OSA) and free run
//! (model predicted output, MPO), segment by segment, in the model's scaled units, `yhat` raw.
//!
//! - [`linear`]: [`linear::predict`] for [`LinearModel`]s (ARX, ARMAX, OE, RLS);
//! - [`narx`]: [`narx::predict`] for [`NarxModel`]s, and [`narx::free_run`], the one free-run
//!   loop of a NARX structure (prediction and recurrent training both use it);
//! - [`Predictor`]: either, through one trait ([`Identified`] included).
//!
//! Both start every segment the same way: its first `max_lag` samples are not predicted
//! (`yhat` is the measured `y` there, [`Prediction::used`] false), and from then on free run
//! never reads the measured output again.

pub mod linear;
pub mod narx;

use crate::data::Dataset;
use crate::model::narx::NarxModel;
use crate::model::{Identified, LinearModel};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which prediction: one step ahead (`"osa"`) or free run (`"mpo"`, alias `"free-run"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mode {
    /// One-step-ahead prediction: regressors use measured past outputs (`"osa"`).
    #[serde(rename = "osa", alias = "one-step")]
    OneStep,
    /// Free-run simulation, model predicted output: regressors use the model's own outputs (`"mpo"`).
    #[serde(rename = "mpo", alias = "free-run")]
    FreeRun,
}

impl Mode {
    /// The short name: `"osa"` or `"mpo"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::OneStep => "osa",
            Mode::FreeRun => "mpo",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Mode {
    type Err = String;

    /// Accepts `osa`, `one-step`, `mpo` and `free-run`.
    fn from_str(s: &str) -> Result<Mode, String> {
        match s {
            "osa" | "one-step" => Ok(Mode::OneStep),
            "mpo" | "free-run" => Ok(Mode::FreeRun),
            other => Err(format!(
                "prediction mode `{other}`: use osa (one step ahead) or mpo / free-run"
            )),
        }
    }
}

/// A prediction, sample by sample, aligned with the data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// Predicted output in raw output units (the measured `y` where `used` is false).
    pub yhat: Vec<f64>,
    /// Samples that count in metrics: false for the first `max_lag` samples of each segment.
    pub used: Vec<bool>,
}

impl Prediction {
    /// Residuals `y(t) - yhat(t)` (zero where `used` is false); as long as the shorter input.
    pub fn residuals(&self, y: &[f64]) -> Vec<f64> {
        y.iter()
            .zip(&self.yhat)
            .zip(&self.used)
            .map(|((y, p), &used)| if used { y - p } else { 0.0 })
            .collect()
    }
}

/// The segments cut to the first `n` samples, without overlap and in order, empty ones left
/// out: what both predictors walk, whatever the segment list holds.
pub(crate) fn clipped_segments(
    segments: &[std::ops::Range<usize>],
    n: usize,
) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
    let mut done = 0usize;
    segments.iter().filter_map(move |seg| {
        let (s, t) = (seg.start.max(done), seg.end.min(n));
        (s < t).then(|| {
            done = t;
            s..t
        })
    })
}

/// Anything that predicts a data set in the two modes.
pub trait Predictor {
    /// One-step-ahead or free-run prediction of `data`.
    fn predict(&self, data: &Dataset, mode: Mode) -> Prediction;
}

impl Predictor for LinearModel {
    fn predict(&self, data: &Dataset, mode: Mode) -> Prediction {
        linear::predict(self, data, mode)
    }
}

impl Predictor for NarxModel {
    fn predict(&self, data: &Dataset, mode: Mode) -> Prediction {
        narx::predict(self, data, mode)
    }
}

impl Predictor for Identified {
    fn predict(&self, data: &Dataset, mode: Mode) -> Prediction {
        match self {
            Identified::Linear(m) => linear::predict(m, data, mode),
            Identified::Narx(m) => narx::predict(m, data, mode),
        }
    }
}
