//! Small helpers every stage may use: "did you mean" ([`names`]) and training progress
//! ([`progress`]). The seeded generator is the `airmotor-rng` crate, re-exported as
//! [`crate::rng`].

pub mod names;
pub mod progress;
