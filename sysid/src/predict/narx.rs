//! Predictions of an identified [`NarxModel`]: one step ahead (OSA, regressors from the
//! measured outputs and the innovations) and free run (MPO, regressors from the model's own
//! outputs, residual terms zero).
//!
//! The initialisation is the linear models' (see [`linear`](super::linear)): in every segment
//! the first `max_lag` samples are not predicted (`yhat = y`, `used` false, innovations 0, the
//! free-run state is the measured output); from then on free run never reads the measured
//! output again. Regressors and the network work in the model's scaled units; `yhat` is raw.
//! Free run clips each output to the model's feedback limits (the training output range
//! widened by half its span on each side) before feeding it back and reporting it: a network
//! that extrapolates without bound then saturates instead of running away to infinity.

use super::{Mode, Prediction, clipped_segments};
use crate::data::Dataset;
use crate::model::narx::{Lags, NarxModel};
use std::ops::Range;

/// Predicts `data` with `model` one step ahead or in free run.
pub fn predict(model: &NarxModel, data: &Dataset, mode: Mode) -> Prediction {
    let n = data.u.len().min(data.y.len());
    let (si, so) = (model.input_scaling, model.output_scaling);
    let u: Vec<f64> = data.u[..n].iter().map(|&v| si.apply(v)).collect();
    let y: Vec<f64> = data.y[..n].iter().map(|&v| so.apply(v)).collect();
    let lags = model.lags;
    let map = model.network.map();
    let mut yhat = data.y[..n].to_vec();
    let mut used = vec![false; n];
    match mode {
        Mode::OneStep => {
            let n0 = lags.max_lag();
            let mut e = vec![0.0; n];
            let mut x = vec![0.0; lags.width()];
            for seg in clipped_segments(&data.segments, n) {
                let (s, t) = (seg.start, seg.end);
                for k in (s + n0).min(t)..t {
                    lags.fill(&y, &u, &e, k, &mut x);
                    let p = map.eval(&x);
                    e[k] = y[k] - p;
                    yhat[k] = so.invert(p);
                    used[k] = true;
                }
            }
        }
        Mode::FreeRun => {
            let (lo, hi) = model.feedback_limits();
            let run = free_run(&lags, &u, &y, &data.segments, |k, _, x| {
                // NaN clips to the lower limit too: nothing non-finite is fed back.
                let p = map.eval(x);
                let p = if p >= lo { p.min(hi) } else { lo };
                yhat[k] = so.invert(p);
                used[k] = true;
                Some(p)
            });
            debug_assert!(run.stopped_at.is_none());
        }
    }
    Prediction { yhat, used }
}

/// What a [`free_run`] computed.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeRun {
    /// The fed-back output of every sample: the measured `y` on the first `max_lag` samples of
    /// each segment (and wherever nothing was simulated), the simulated output after.
    pub outputs: Vec<f64>,
    /// The sample at which `step` stopped the run, if it did.
    pub stopped_at: Option<usize>,
}

/// The one free-run loop of a NARX structure: in every segment (clipped to the data) the first
/// `max_lag` samples keep the measured output `y`, then for each later sample `t` the regressor
/// vector `x` is filled from the outputs computed so far (residual terms zero) and `step(t,
/// first, x)` returns the output at `t` (`first` is the segment's first simulated sample), or
/// `None` to stop the whole run there (a simulation that blew up). The output is fed back
/// exactly as returned. `u` and `y` are in the model's units and of equal length.
pub fn free_run(
    lags: &Lags,
    u: &[f64],
    y: &[f64],
    segments: &[Range<usize>],
    mut step: impl FnMut(usize, usize, &[f64]) -> Option<f64>,
) -> FreeRun {
    let n = u.len().min(y.len());
    let n0 = lags.max_lag();
    let mut outputs = y[..n].to_vec();
    let e = vec![0.0; if lags.ne > 0 { n } else { 0 }];
    let mut x = vec![0.0; lags.width()];
    for seg in clipped_segments(segments, n) {
        let first = (seg.start + n0).min(seg.end);
        for t in first..seg.end {
            lags.fill(&outputs, u, &e, t, &mut x);
            match step(t, first, &x) {
                Some(v) => outputs[t] = v,
                None => {
                    return FreeRun {
                        outputs,
                        stopped_at: Some(t),
                    };
                }
            }
        }
    }
    FreeRun {
        outputs,
        stopped_at: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Scaling;
    use crate::model::narx::poly::{Polynomial, Term};
    use crate::model::narx::{NARX_CONVENTION, Network, Training};
    use crate::model::{Identified, ModelKind};

    /// `y(t) = 0.5 y(t-1) + u(t-1)` as a polynomial NARX, raw units = scaled units.
    fn model(weights: [f64; 2]) -> NarxModel {
        NarxModel {
            kind: ModelKind::Poly,
            lags: Lags {
                ny: 1,
                nu: 1,
                nk: 1,
                ne: 0,
            },
            network: Network::Poly(Polynomial {
                terms: vec![Term { powers: vec![1, 0] }, Term { powers: vec![0, 1] }],
                weights: weights.to_vec(),
                err: vec![0.5, 0.5],
            }),
            input_scaling: Scaling::IDENTITY,
            output_scaling: Scaling::IDENTITY,
            training: Training::direct(0.0),
            output_range: [-10.0, 10.0],
            convention: NARX_CONVENTION.to_owned(),
        }
    }

    #[test]
    fn one_step_reads_measurements_and_free_run_its_own_outputs() {
        let u = [1.0, 0.0, 1.0, 1.0, 0.0, 0.0];
        let y = [3.0, 2.0, 7.0, 1.0, 5.0, 4.0];
        let data = Dataset::join(vec![
            Dataset::new(u[..3].to_vec(), y[..3].to_vec()).expect("a"),
            Dataset::new(u[3..].to_vec(), y[3..].to_vec()).expect("b"),
        ]);
        let m = model([0.5, 1.0]);
        let osa = predict(&m, &data, Mode::OneStep);
        // First sample of each segment unpredicted, then 0.5 y(t-1) + u(t-1).
        assert_eq!(osa.used, [false, true, true, false, true, true]);
        assert_eq!(osa.yhat, [3.0, 2.5, 1.0, 1.0, 1.5, 2.5]);
        let mpo = predict(&m, &data, Mode::FreeRun);
        assert_eq!(mpo.yhat, [3.0, 2.5, 1.25, 1.0, 1.5, 0.75]);
        // Scaling: the model works in scaled units and answers in raw ones.
        let mut scaled = m.clone();
        scaled.output_scaling = Scaling {
            offset: 10.0,
            scale: 2.0,
        };
        let raw = Dataset::new(vec![1.0, 0.0], vec![16.0, 0.0]).expect("raw");
        // scaled y(0) = 3, so yhat(1) = 0.5 * 3 + 1 = 2.5 scaled = 15 raw.
        assert_eq!(predict(&scaled, &raw, Mode::OneStep).yhat[1], 15.0);
    }

    #[test]
    fn free_run_saturates_instead_of_running_away() {
        let m = model([3.0, 0.0]);
        let data = Dataset::new(vec![0.0; 40], vec![1.0; 40]).expect("data");
        let mpo = predict(&m, &data, Mode::FreeRun);
        let (lo, hi) = m.feedback_limits();
        assert_eq!((lo, hi), (-20.0, 20.0));
        assert!(mpo.yhat.iter().all(|v| v.is_finite() && *v <= hi));
        assert_eq!(mpo.yhat[39], hi);
        // The saved form reads back as the same model, whichever kind it is.
        let text = serde_json::to_string(&Identified::Narx(m.clone())).expect("json");
        let back: Identified = serde_json::from_str(&text).expect("read");
        assert_eq!(back, Identified::Narx(m));
        assert!(serde_json::from_str::<Identified>("{\"kind\": \"svm\"}").is_err());
    }
}
