//! Validation of identified models: one-step-ahead and free-run predictions, fit metrics,
//! and the correlation tests of Billings and Voon.
//!
//! - [`predict`](mod@predict): [`predict()`](predict::predict) in [`Mode::OneStep`] (OSA) or
//!   [`Mode::FreeRun`] (MPO), segment by segment, in the model's scaled units, `yhat` raw;
//! - [`narx`]: [`narx::predict`], the same two modes for NARX / NARMAX models;
//! - [`metrics`](mod@metrics): [`metrics()`](metrics::metrics), SSE, MSE, RMSE, NRMSE, fit %
//!   and IAE over a prediction's used samples;
//! - [`correlation`]: [`correlation_tests()`], the five residual tests with the textbook
//!   estimator (means removed over the whole record, one global normalisation, band
//!   `1.96/sqrt(N)`), said in the output.

pub mod correlation;
pub mod metrics;
pub mod narx;
pub mod predict;

pub use correlation::{
    CorrelationReport, CorrelationTest, DEFAULT_LAGS, TEST_NAMES, correlation_tests,
    correlation_tests_segmented, residual_correlation,
};
pub use metrics::{Metrics, metrics};
pub use predict::{Mode, Prediction, Predictor, predict};

/// Serde for f64 that writes non-finite values as `null` and reads `null` back as NaN (JSON has
/// no NaN or infinity; serde_json writes them as `null` but cannot read that into an f64).
pub(crate) mod nan_null {
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes a finite value as a number, anything else as `null`.
    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    /// Reads a number, or `null` as NaN.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    /// The same for a `Vec<f64>`.
    pub mod vec {
        use serde::{Deserialize, Deserializer, Serializer};

        /// Writes finite values as numbers, the others as `null`.
        pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
            s.collect_seq(v.iter().map(|x| x.is_finite().then_some(*x)))
        }

        /// Reads numbers, `null` as NaN.
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
            let v = Vec::<Option<f64>>::deserialize(d)?;
            Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
        }
    }
}

/// Deterministic test signals (no random-number crate): Gaussian noise and a PRBS.
#[cfg(test)]
pub(crate) mod test_signals {
    /// SplitMix64 with Box-Muller normals.
    pub struct Rng(u64, Option<f64>);

    impl Rng {
        /// A generator from a seed.
        pub fn new(seed: u64) -> Rng {
            Rng(seed ^ 0x9E37_79B9_7F4A_7C15, None)
        }

        /// Uniform in (0, 1).
        pub fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }

        /// Standard normal.
        pub fn normal(&mut self) -> f64 {
            if let Some(z) = self.1.take() {
                return z;
            }
            let (r, phi) = (
                (-2.0 * self.uniform().ln()).sqrt(),
                std::f64::consts::TAU * self.uniform(),
            );
            self.1 = Some(r * phi.sin());
            r * phi.cos()
        }
    }

    /// A +-1 PRBS from a 16-bit Fibonacci LFSR (taps 16, 14, 13, 11), seeded (nonzero).
    pub fn prbs(n: usize, seed: u32) -> Vec<f64> {
        let mut state: u16 = (seed as u16) | 1;
        (0..n)
            .map(|_| {
                let bit = (state ^ (state >> 2) ^ (state >> 3) ^ (state >> 5)) & 1;
                state = (state >> 1) | (bit << 15);
                if state & 1 == 1 { 1.0 } else { -1.0 }
            })
            .collect()
    }
}
