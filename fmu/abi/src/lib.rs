//! The FMI 2.0 and FMI 3.0 C ABI as Rust types: what an FMU exports and an importer calls.
//! The FMUs check each export against these function types at compile time, and the runner
//! resolves symbols with the same types, so both sides agree with the standard.

pub mod fmi2;
pub mod fmi3;
