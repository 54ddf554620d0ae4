//! The airmotor runner: imports any FMI 2.0 / 3.0 co-simulation FMU and runs scenario files.
//!
//! Data flows one way through its stages: [`scenario`] (the file, checked) -> [`unit`]s
//! (imported FMUs, devices through the hardware adapter) stepped by the [`master`] ->
//! [`record`]ed results -> the run's stages and summary ([`run`]). [`import`] is the FMU
//! importer under the units; [`cleanup`] and [`interrupt`] (temporary paths, signals) sit
//! below everything; identification and validation are the `airmotor-sysid` crate.

pub mod cleanup;
pub mod criteria;
pub mod design;
#[cfg(feature = "hardware")]
pub mod hardware;
pub mod import;
pub mod input;
pub mod interrupt;
pub mod master;
pub mod me;
pub mod params_file;
pub mod record;
pub mod run;
pub mod scenario;
pub mod simulate;
pub mod solver;
pub mod suggest;
pub mod unit;
