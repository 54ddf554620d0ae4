//! System identification from input/output data, whatever its source (a scenario's
//! recording or a measured CSV): ARX by least squares (QR/SVD), order selection, ARMAX and
//! OE by prediction-error minimisation, and RLS with forgetting in a numerically safe form.

pub mod armax;
pub mod arx;
pub mod data;
pub mod model;
pub mod narx;
pub mod oe;
pub mod order;
pub mod pem;
pub mod rls;
pub mod rng;
pub mod spec;
pub mod study;

/// Why a model could not be identified (said in words: which model, what went wrong).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct IdentifyError(pub String);
