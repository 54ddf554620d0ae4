//! Validation of identified models: one-step-ahead and free-run predictions, fit metrics,
//! and the correlation tests of Billings and Voon.
