//! The gain-scheduled speed controller (brief section 6) and the closed loop of plant and
//! controller.

pub mod controller;
pub mod feedforward;
pub mod low;
pub mod pi;
pub mod rst;
pub mod scheduler;
pub mod servo;
