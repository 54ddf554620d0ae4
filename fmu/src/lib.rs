//! The air-motor FMUs: one library holding the plant (`AirMotor`), the gain-scheduled speed
//! controller (`SpeedController`), the closed loop (`AirMotorServo`) and two generic blocks
//! (`LinearSystem`, a transfer function; `PiController`, a PI with anti-windup), exported
//! through the FMI 2.0 and FMI 3.0 co-simulation APIs.
//!
//! - [`physics`], [`control`] and [`blocks`]: the pure-Rust models, no FMI in sight;
//! - [`models`]: each FMU's variable table and the small contract ([`models::Model`]) that the
//!   FMI glue drives;
//! - [`fmi`]: the FMI 2 and FMI 3 entry points, written once for every model.

pub mod blocks;
pub mod control;
pub mod fmi;
pub mod models;
pub mod params;
pub mod physics;
