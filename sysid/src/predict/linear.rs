//! Predictions of an identified [`LinearModel`] on a [`Dataset`]: one step ahead (OSA) and
//! free run (model predicted output, MPO).
//!
//! The model `A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t)` (see [`crate::model`]) is
//! written with the noise-free input part `x(t) = B(q)/F(q) u(t-nk)`, i.e.
//!
//! ```text
//! x(t) = b1 u(t-nk) + ... + b_nb u(t-nk-nb+1) - f1 x(t-1) - ... - f_nf x(t-nf)
//! ```
//!
//! - **One step ahead** ([`Mode::OneStep`]) is the optimal predictor of the full model,
//!   `yhat = (1 - A/C) y + B/(F C) u(t-nk)`, computed as
//!   `yhat(t) = -sum a_i y(t-i) + x(t) + sum c_k e(t-k)` with the innovations
//!   `e(t) = y(t) - yhat(t)` on the measured data. For ARX (nc = nf = 0) this is
//!   `-sum a_i y(t-i) + sum b_j u(t-nk-j+1)`; for ARMAX the C filter runs recursively on the
//!   measured data; for OE (na = nc = 0) the noise model is 1 and the predictor equals the
//!   free-run simulation.
//! - **Free run** ([`Mode::FreeRun`]) simulates `A(q) ys(t) = x(t)`, no noise, with the model's
//!   own past outputs: `ys(t) = -sum a_i ys(t-i) + x(t)`.
//!
//! Initialisation, in both modes and at the start of **every segment** (regressors never reach
//! across a segment boundary): with `n0 = max_lag` (the longest lag of A, B with its delay,
//! C and F), the first `n0` samples of the segment are not predicted: `yhat` there is the
//! measured `y`, [`Prediction::used`] is false, the innovations are `e = 0`, the free-run state
//! is `ys = y` and the input-part state is `x(t) = y(t) + sum_{i <= min(t, na)} a_i y(t-i)`
//! (the value that makes `A y = x + C e` hold with `e = 0` as far as the segment reaches back;
//! for OE simply `x = y`). From sample `n0` on, free run never reads the measured output again.
//! A segment no longer than `n0` is all initialisation.
//!
//! The model works in scaled units: `u` and `y` are scaled with the model's
//! `input_scaling` / `output_scaling` before predicting and `yhat` is returned in raw output
//! units. All arithmetic is in f64, whatever the source of the data.

use super::{Mode, Prediction, clipped_segments};
use crate::data::{Dataset, Scaling};
use crate::model::LinearModel;
use std::borrow::Cow;

/// The model's polynomials and delay, as slices.
struct Polys<'a> {
    a: &'a [f64],
    b: &'a [f64],
    c: &'a [f64],
    f: &'a [f64],
    nk: usize,
}

/// The longest lag of the model, without overflow for any delay.
fn initial_samples(model: &LinearModel) -> usize {
    let input = match model.b.len() {
        0 => 0,
        nb => model.orders.nk.saturating_add(nb - 1),
    };
    model
        .a
        .len()
        .max(input)
        .max(model.c.len())
        .max(model.f.len())
}

/// Predicts `data` with `model` one step ahead or in free run (see the module documentation).
///
/// Never panics: samples beyond the shorter of `u` and `y` are dropped, segment ranges are
/// clipped to the data, samples outside every segment are returned unpredicted (`used` false).
pub fn predict(model: &LinearModel, data: &Dataset, mode: Mode) -> Prediction {
    let n = data.u.len().min(data.y.len());
    let mut yhat = data.y[..n].to_vec();
    let mut used = vec![false; n];
    let n0 = initial_samples(model);
    let p = Polys {
        a: &model.a,
        b: &model.b,
        c: &model.c,
        f: &model.f,
        nk: model.orders.nk,
    };
    let (si, so) = (model.input_scaling, model.output_scaling);
    let u = scaled(&data.u[..n], si);
    let y = scaled(&data.y[..n], so);
    // State kept only when read back: the input part x (with F) and the innovations e (C, OSA).
    let mut x = vec![0.0; if p.f.is_empty() { 0 } else { n }];
    let keep_e = !p.c.is_empty() && mode == Mode::OneStep;
    let mut e = vec![0.0; if keep_e { n } else { 0 }];
    for r in clipped_segments(&data.segments, n) {
        let (s, t) = (r.start, r.end);
        let state = |v: &[f64]| if v.is_empty() { 0..0 } else { r.clone() };
        let (rx, re) = (state(&x), state(&e));
        // The scaled prediction goes into yhat, then back to raw units.
        segment(
            &p,
            n0,
            mode,
            &u[r.clone()],
            &y[r.clone()],
            &mut yhat[r.clone()],
            &mut x[rx],
            &mut e[re],
        );
        let first = s + n0.min(t - s);
        yhat[s..first].copy_from_slice(&data.y[s..first]);
        for k in first..t {
            yhat[k] = so.invert(yhat[k]);
            used[k] = true;
        }
    }
    Prediction { yhat, used }
}

/// The signal in the model's units (borrowed when the scaling is the identity).
fn scaled(raw: &[f64], s: Scaling) -> Cow<'_, [f64]> {
    if s == Scaling::IDENTITY {
        Cow::Borrowed(raw)
    } else {
        Cow::Owned(raw.iter().map(|&v| s.apply(v)).collect())
    }
}

/// One segment, in scaled units: `out[t]` is the prediction from `t = n0` on (before: `y`).
/// `x` is empty when F is, `e` when C is or in free run: then they are not kept.
#[allow(clippy::too_many_arguments)]
fn segment(
    p: &Polys<'_>,
    n0: usize,
    mode: Mode,
    u: &[f64],
    y: &[f64],
    out: &mut [f64],
    x: &mut [f64],
    e: &mut [f64],
) {
    let len = y.len();
    let start = n0.min(len);
    for t in 0..start {
        if !x.is_empty() {
            let mut xt = y[t];
            for (i, &ai) in p.a.iter().enumerate().take(t) {
                xt += ai * y[t - 1 - i];
            }
            x[t] = xt;
        }
        if !e.is_empty() {
            e[t] = 0.0;
        }
        out[t] = y[t];
    }
    for t in start..len {
        // t >= n0 >= nk + nb - 1, na, nc, nf: every index below is in the segment.
        let mut xt = 0.0;
        for (j, &bj) in p.b.iter().enumerate() {
            xt += bj * u[t - p.nk - j];
        }
        if !x.is_empty() {
            for (i, &fi) in p.f.iter().enumerate() {
                xt -= fi * x[t - 1 - i];
            }
            x[t] = xt;
        }
        let mut yt = xt;
        match mode {
            Mode::OneStep => {
                for (i, &ai) in p.a.iter().enumerate() {
                    yt -= ai * y[t - 1 - i];
                }
                if !e.is_empty() {
                    for (k, &ck) in p.c.iter().enumerate() {
                        yt += ck * e[t - 1 - k];
                    }
                    e[t] = y[t] - yt;
                }
            }
            Mode::FreeRun => {
                for (i, &ai) in p.a.iter().enumerate() {
                    yt -= ai * out[t - 1 - i];
                }
            }
        }
        out[t] = yt;
    }
}

/// Simulates the model from zero initial conditions (every sample before the first is 0):
/// `A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t)` driven by the input `u` and the noise `e`, in
/// the model's units (its scaling is not applied); as long as the shorter of `u` and `e`. The
/// data a known model generates, e.g. for a Monte Carlo study or a test.
pub fn simulate(model: &LinearModel, u: &[f64], e: &[f64]) -> Vec<f64> {
    let n = u.len().min(e.len());
    let nk = model.orders.nk;
    let (mut x, mut y) = (vec![0.0; n], vec![0.0; n]);
    for t in 0..n {
        let mut xt = 0.0;
        for (j, bj) in model.b.iter().enumerate() {
            if let Some(k) = t.checked_sub(nk.saturating_add(j)) {
                xt += bj * u[k];
            }
        }
        for (i, fi) in model.f.iter().enumerate().take(t) {
            xt -= fi * x[t - 1 - i];
        }
        x[t] = xt;
        let mut yt = xt + e[t];
        for (k, ck) in model.c.iter().enumerate().take(t) {
            yt += ck * e[t - 1 - k];
        }
        for (i, ai) in model.a.iter().enumerate().take(t) {
            yt -= ai * y[t - 1 - i];
        }
        y[t] = yt;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelKind, Orders};
    use crate::testing::{Rng, armax, prbs};
    use std::ops::Range;

    fn orders(na: usize, nb: usize, nc: usize, nf: usize, nk: usize) -> Orders {
        Orders { na, nb, nc, nf, nk }
    }

    /// y(t) = 1.5 y(t-1) - 0.7 y(t-2) + 1.0 u(t-1) + 0.5 u(t-2) (+ noise).
    fn arx() -> LinearModel {
        LinearModel::new(
            ModelKind::Arx,
            orders(2, 2, 0, 0, 1),
            vec![-1.5, 0.7],
            vec![1.0, 0.5],
            vec![],
            vec![],
        )
    }

    #[test]
    fn exact_arx_on_noise_free_data_has_zero_error_in_both_modes() {
        let u = prbs(2000, 7);
        let y = simulate(&arx(), &u, &vec![0.0; u.len()]);
        let data = Dataset::new(u, y.clone()).expect("data");
        for mode in [Mode::OneStep, Mode::FreeRun] {
            let p = predict(&arx(), &data, mode);
            assert_eq!(p.used.iter().filter(|&&b| !b).count(), 2, "{mode}");
            assert!(!p.used[0] && !p.used[1] && p.used[2]);
            let worst = y
                .iter()
                .zip(&p.yhat)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-12, "{mode}: {worst}");
        }
    }

    #[test]
    fn scaling_is_applied_and_inverted() {
        // The model works on (u - 900) / 150 and (y - 300) / 50; the data is raw.
        let (si, so) = (
            Scaling {
                offset: 900.0,
                scale: 150.0,
            },
            Scaling {
                offset: 300.0,
                scale: 50.0,
            },
        );
        let us = prbs(500, 3);
        let ys = simulate(&arx(), &us, &vec![0.0; us.len()]);
        let u: Vec<f64> = us.iter().map(|&v| si.invert(v)).collect();
        let y: Vec<f64> = ys.iter().map(|&v| so.invert(v)).collect();
        let mut m = arx();
        m.input_scaling = si;
        m.output_scaling = so;
        let data = Dataset::new(u, y.clone()).expect("data");
        for mode in [Mode::OneStep, Mode::FreeRun] {
            let p = predict(&m, &data, mode);
            let worst = y
                .iter()
                .zip(&p.yhat)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "{mode}: {worst}");
        }
    }

    #[test]
    fn segments_restart_and_match_separate_predictions() {
        let mut rng = Rng::new(11);
        let parts: Vec<Dataset> = (0..3)
            .map(|k| {
                let u = prbs(300 + 50 * k, 5 + k as u32);
                let e: Vec<f64> = (0..u.len()).map(|_| 0.1 * rng.normal()).collect();
                let y = simulate(&arx(), &u, &e);
                Dataset::new(u, y).expect("data")
            })
            .collect();
        let joined = Dataset::join(parts.clone());
        for mode in [Mode::OneStep, Mode::FreeRun] {
            let whole = predict(&arx(), &joined, mode);
            let mut yhat = Vec::new();
            let mut used = Vec::new();
            for part in &parts {
                let p = predict(&arx(), part, mode);
                yhat.extend(p.yhat);
                used.extend(p.used);
            }
            assert_eq!(whole.used, used);
            assert_eq!(whole.yhat, yhat);
            assert_eq!(whole.used.iter().filter(|&&b| !b).count(), 6);
        }
    }

    #[test]
    fn free_run_reads_measured_output_only_at_segment_starts() {
        let m = arx();
        let u = prbs(1000, 9);
        let mut rng = Rng::new(5);
        let e: Vec<f64> = (0..u.len()).map(|_| 0.2 * rng.normal()).collect();
        let y = simulate(&m, &u, &e);
        let data = Dataset::join(vec![
            Dataset::new(u[..600].to_vec(), y[..600].to_vec()).expect("data"),
            Dataset::new(u[600..].to_vec(), y[600..].to_vec()).expect("data"),
        ]);
        let clean = predict(&m, &data, Mode::FreeRun);
        let mut corrupted = data.clone();
        for seg in &data.segments {
            for t in seg.start + 2..seg.end {
                corrupted.y[t] = 1e6 * rng.normal();
            }
        }
        let dirty = predict(&m, &corrupted, Mode::FreeRun);
        assert_eq!(clean.used, dirty.used);
        for t in 0..data.len() {
            if clean.used[t] {
                assert_eq!(clean.yhat[t], dirty.yhat[t], "sample {t}");
            }
        }
        // ... while one step ahead does read it.
        let osa = predict(&m, &corrupted, Mode::OneStep);
        assert_ne!(osa.yhat[10], predict(&m, &data, Mode::OneStep).yhat[10]);
    }

    #[test]
    fn osa_of_armax_on_its_own_data_recovers_the_innovations() {
        let m = armax();
        let n = 20_000;
        let u = prbs(n, 4);
        let mut rng = Rng::new(21);
        let e: Vec<f64> = (0..n).map(|_| 0.3 * rng.normal()).collect();
        let y = simulate(&m, &u, &e);
        let data = Dataset::new(u.clone(), y.clone()).expect("data");
        let p = predict(&m, &data, Mode::OneStep);
        let r = p.residuals(&y);
        // The predictor starts from e = 0: the start-up error dies out with the zeros of C.
        for t in 200..n {
            assert!(
                (r[t] - e[t]).abs() < 1e-9,
                "sample {t}: {} vs {}",
                r[t],
                e[t]
            );
        }
    }

    #[test]
    fn oe_one_step_equals_free_run() {
        // y = (0.4 q^-2) / (1 - 0.8 q^-1) u + e: nk = 2, nf = 1.
        let m = LinearModel::new(
            ModelKind::Oe,
            orders(0, 1, 0, 1, 2),
            vec![],
            vec![0.4],
            vec![],
            vec![-0.8],
        );
        let u = prbs(800, 6);
        let mut rng = Rng::new(8);
        let y: Vec<f64> = (0..u.len()).map(|_| rng.normal()).collect();
        let data = Dataset::new(u, y).expect("data");
        let osa = predict(&m, &data, Mode::OneStep);
        let mpo = predict(&m, &data, Mode::FreeRun);
        assert_eq!(osa, mpo);
        assert_eq!(osa.used.iter().filter(|&&b| !b).count(), 2);
        // x(t) = 0.8 x(t-1) + 0.4 u(t-2), started from x = y.
        let mut x = data.y[1];
        for t in 2..data.len() {
            x = 0.8 * x + 0.4 * data.u[t - 2];
            assert!((osa.yhat[t] - x).abs() < 1e-12);
        }
    }

    #[test]
    fn odd_inputs_never_panic() {
        let m = arx();
        for data in [
            Dataset::default(),
            Dataset {
                u: vec![1.0; 5],
                y: vec![1.0; 3],
                segments: vec![0..9, 1..2, Range { start: 4, end: 1 }],
            },
            Dataset {
                u: vec![1.0; 4],
                y: vec![2.0; 4],
                segments: vec![],
            },
            Dataset {
                u: vec![1.0, f64::NAN, 3.0, 4.0],
                y: vec![1e308; 4],
                segments: std::iter::once(0..4).collect(),
            },
        ] {
            for mode in [Mode::OneStep, Mode::FreeRun] {
                let p = predict(&m, &data, mode);
                assert_eq!(p.yhat.len(), data.u.len().min(data.y.len()));
            }
        }
        let mut huge = arx();
        huge.orders.nk = usize::MAX;
        let p = predict(
            &huge,
            &Dataset::new(vec![1.0; 10], vec![1.0; 10]).expect("data"),
            Mode::FreeRun,
        );
        assert!(p.used.iter().all(|&b| !b));
        assert_eq!("free-run".parse::<Mode>(), Ok(Mode::FreeRun));
        assert_eq!(
            serde_json::to_string(&Mode::OneStep).expect("json"),
            "\"osa\""
        );
        assert_eq!(
            serde_json::from_str::<Mode>("\"free-run\"").expect("json"),
            Mode::FreeRun
        );
    }
}
