//! Generic blocks packaged as FMUs of their own, for examples and tests that need a plant or
//! a controller other than the rig's: a linear transfer function ([`linear`]); the PI law is
//! the controller's own ([`crate::control::pi`]).

pub mod linear;
