//! Predictions of an identified [`NarxModel`]: one step ahead (OSA, regressors from the
//! measured outputs and the innovations) and free run (MPO, regressors from the model's own
//! outputs, residual terms zero).
//!
//! The initialisation is the linear models' (see [`predict`](super::predict)): in every segment
//! the first `max_lag` samples are not predicted (`yhat = y`, `used` false, innovations 0, the
//! free-run state is the measured output); from then on free run never reads the measured
//! output again. Regressors and the network work in the model's scaled units; `yhat` is raw.
//! Free run clips each output to the model's feedback limits (the training output range
//! widened by half its span on each side) before feeding it back and reporting it: a network
//! that extrapolates without bound then saturates instead of running away to infinity.

use super::predict::{Mode, Prediction};
use crate::identify::data::Dataset;
use crate::identify::narx::model::NarxModel;

/// Predicts `data` with `model` one step ahead or in free run.
pub fn predict(model: &NarxModel, data: &Dataset, mode: Mode) -> Prediction {
    let n = data.u.len().min(data.y.len());
    let (si, so) = (model.input_scaling, model.output_scaling);
    let u: Vec<f64> = data.u[..n].iter().map(|&v| si.apply(v)).collect();
    let y: Vec<f64> = data.y[..n].iter().map(|&v| so.apply(v)).collect();
    let lags = model.lags;
    let map = model.network.map();
    let n0 = lags.max_lag();
    let (lo, hi) = model.feedback_limits();
    // Scaled state: what the regressors read (measured y in OSA, own outputs in free run).
    let mut state = y.clone();
    let mut e = vec![0.0; n];
    let mut yhat = data.y[..n].to_vec();
    let mut used = vec![false; n];
    let mut x = vec![0.0; lags.width()];
    let mut done = 0usize;
    for seg in &data.segments {
        let (s, t) = (seg.start.max(done), seg.end.min(n));
        if s >= t {
            continue;
        }
        done = t;
        for k in (s + n0).min(t)..t {
            match mode {
                Mode::OneStep => lags.fill(&y, &u, &e, k, &mut x),
                Mode::FreeRun => lags.fill(&state, &u, &e, k, &mut x),
            }
            let mut p = map.eval(&x);
            if mode == Mode::OneStep {
                e[k] = y[k] - p;
            } else {
                // NaN clips to the lower limit too: nothing non-finite is fed back.
                p = if p >= lo { p.min(hi) } else { lo };
                state[k] = p;
            }
            yhat[k] = so.invert(p);
            used[k] = true;
        }
    }
    Prediction { yhat, used }
}
