//! Fit metrics of a prediction: SSE, MSE, RMSE, normalised RMSE, the fit percentage and the
//! integral of absolute error, over the samples a prediction counts (its `used` mask).
//!
//! With `e = y - yhat` over the `n` used samples and `mean(y)`, `std(y)` over the same samples
//! (population standard deviation, divisor `n`):
//!
//! ```text
//! sse = sum e^2        mse = sse / n        rmse = sqrt(mse)        nrmse = rmse / std(y)
//! fit_percent = 100 (1 - ||e|| / ||y - mean(y)||)        iae = sum |e|
//! ```
//!
//! so `fit_percent = 100 (1 - nrmse)`. Non-finite results are possible (a constant output gives
//! `nrmse = inf`, no used sample gives NaN); they serialise as JSON `null` and read back as NaN.

use serde::{Deserialize, Serialize};

/// Fit of a prediction against the measured output, over the used samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Number of samples counted.
    pub n: usize,
    /// Sum of squared errors.
    #[serde(with = "super::nan_null")]
    pub sse: f64,
    /// Mean squared error.
    #[serde(with = "super::nan_null")]
    pub mse: f64,
    /// Root mean squared error (output units).
    #[serde(with = "super::nan_null")]
    pub rmse: f64,
    /// RMSE divided by the standard deviation of the measured output.
    #[serde(with = "super::nan_null")]
    pub nrmse: f64,
    /// `100 (1 - ||y - yhat|| / ||y - mean(y)||)`: 100 is perfect, 0 is as good as the mean.
    #[serde(with = "super::nan_null")]
    pub fit_percent: f64,
    /// Integral (sum) of the absolute error.
    #[serde(with = "super::nan_null")]
    pub iae: f64,
}

/// Metrics of `yhat` against `y` over the samples where `used` is true (up to the shortest
/// of the three slices). Never panics; with no used sample `n = 0`, `sse = iae = 0` and the
/// rest NaN.
pub fn metrics(y: &[f64], yhat: &[f64], used: &[bool]) -> Metrics {
    let samples = || {
        y.iter()
            .zip(yhat)
            .zip(used)
            .filter(|(_, used)| **used)
            .map(|((y, p), _)| (*y, *p))
    };
    let (mut n, mut sum_y, mut sse, mut iae) = (0usize, 0.0, 0.0, 0.0);
    for (y, p) in samples() {
        let e = y - p;
        n += 1;
        sum_y += y;
        sse += e * e;
        iae += e.abs();
    }
    let count = n as f64;
    let mean = sum_y / count;
    let sst: f64 = samples().map(|(y, _)| (y - mean) * (y - mean)).sum();
    let mse = sse / count;
    let rmse = mse.sqrt();
    let std = (sst / count).sqrt();
    Metrics {
        n,
        sse,
        mse,
        rmse,
        nrmse: rmse / std,
        fit_percent: 100.0 * (1.0 - (sse / sst).sqrt()),
        iae,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_vectors() {
        // y = 1, 2, 3, 4 (mean 2.5, ||y - mean||^2 = 5); e = 0.5, -0.5, 1, 0 on the first four.
        let y = [1.0, 2.0, 3.0, 4.0, 100.0];
        let yhat = [0.5, 2.5, 2.0, 4.0, -7.0];
        let used = [true, true, true, true, false];
        let m = metrics(&y, &yhat, &used);
        assert_eq!(m.n, 4);
        assert_eq!(m.sse, 1.5);
        assert_eq!(m.mse, 0.375);
        assert!((m.rmse - 0.375f64.sqrt()).abs() < 1e-15);
        assert!((m.nrmse - (0.375f64 / 1.25).sqrt()).abs() < 1e-15);
        assert!((m.fit_percent - 100.0 * (1.0 - (1.5f64 / 5.0).sqrt())).abs() < 1e-12);
        assert!((m.fit_percent - 100.0 * (1.0 - m.nrmse)).abs() < 1e-12);
        assert_eq!(m.iae, 2.0);
        let perfect = metrics(&y, &y, &[true; 5]);
        assert_eq!(
            (perfect.sse, perfect.fit_percent, perfect.iae),
            (0.0, 100.0, 0.0)
        );
        // Predicting the mean scores 0 %.
        let mean = metrics(&y[..4], &[2.5; 4], &[true; 4]);
        assert_eq!(mean.fit_percent, 0.0);
        assert_eq!(mean.nrmse, 1.0);
    }

    #[test]
    fn degenerate_inputs_do_not_panic_and_round_trip_through_json() {
        let none = metrics(&[1.0, 2.0], &[1.0], &[false, true, true]);
        assert_eq!(none.n, 0);
        assert!(none.mse.is_nan() && none.fit_percent.is_nan());
        let constant = metrics(&[3.0; 3], &[2.0; 3], &[true; 3]);
        assert_eq!(constant.nrmse, f64::INFINITY);
        let text = serde_json::to_string(&none).expect("json");
        assert!(text.contains("\"mse\":null"), "{text}");
        let back: Metrics = serde_json::from_str(&text).expect("json");
        assert!(back.mse.is_nan() && back.n == 0 && back.sse == 0.0);
    }
}
