//! Estimation of models from a [`Dataset`](crate::data::Dataset): ARX by least squares (QR/SVD), order selection, ARMAX and
//! OE by prediction-error minimisation, RLS with forgetting in a numerically safe form, and
//! nonlinear NARX / NARMAX models (RBF with four centre strategies, recurrent RBF, GRNN, MLP,
//! ANFIS, polynomial by forward-regression OLS) in [`narx`].

pub mod armax;
pub mod arx;
pub mod narx;
pub mod oe;
pub mod order;
pub mod pem;
pub mod rls;

/// Why a model could not be identified (said in words: which model, what went wrong).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct IdentifyError(pub String);
