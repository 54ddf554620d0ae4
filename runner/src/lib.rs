//! The airmotor runner: imports FMI co-simulation FMUs and runs scenario files.
//!
//! Its stages (import, scenario, master, identify, validate, report, hardware) arrive as
//! modules in their own issues; this crate holds the place in the workspace until then.
