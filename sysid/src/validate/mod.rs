//! Validation of identified models against data: fit metrics of their predictions
//! ([`crate::predict`]) and the correlation tests of Billings and Voon.
//!
//! - [`metrics`](mod@metrics): [`metrics()`](metrics::metrics), SSE, MSE, RMSE, NRMSE, fit %
//!   and IAE over a prediction's used samples;
//! - [`correlation`]: [`correlation_tests()`], the five residual tests with the textbook
//!   estimator (means removed over the whole record, one global normalisation, band
//!   `1.96/sqrt(N)`), said in the output.

pub mod correlation;
pub mod metrics;

pub use correlation::{
    CorrelationReport, CorrelationTest, DEFAULT_LAGS, TEST_NAMES, correlation_tests,
    correlation_tests_segmented, residual_correlation,
};
pub use metrics::{Metrics, metrics};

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
