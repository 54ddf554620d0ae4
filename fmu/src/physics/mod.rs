//! The simulated air-motor rig (brief section 5): DAC, H-bridge valve, chamber, rotor with
//! stick-slip friction, F2V and ADC, each a small block, composed into [`plant::Plant`].

pub mod calibrate;
pub mod chamber;
pub mod dac;
pub mod hbridge;
pub mod lag;
pub mod noise;
pub mod plant;
pub mod rotor;
pub mod sensors;
pub mod valve;

/// One bar in pascal.
pub const BAR: f64 = 1.0e5;

/// Rev/min per rad/s.
pub const RPM_PER_RAD_S: f64 = 60.0 / std::f64::consts::TAU;
