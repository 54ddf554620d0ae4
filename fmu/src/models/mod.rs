//! The five FMUs of the library, each a variable table plus the small contract [`Model`] that
//! the FMI glue in [`crate::fmi`] drives; the same glue serves every model and both versions.

mod air_motor;
mod air_motor_servo;
mod linear_system;
mod pi_controller;
mod speed_controller;
pub(crate) mod units;

pub use air_motor::AirMotor;
pub use air_motor_servo::AirMotorServo;
pub use linear_system::{LinearParams, LinearSystem};
pub use pi_controller::{PiController, PiParams};
pub use speed_controller::SpeedController;

use model_description::ModelSpec;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// What the FMI glue needs of a model: its interface, and how to build and advance it.
///
/// Values are exchanged as one `f64` per variable, indexed by value reference (Int32 and
/// Boolean stored exactly); the glue has already checked types, ranges and finiteness.
pub trait Model: Clone + Serialize + DeserializeOwned + 'static {
    /// The model's interface; `spec().variables[vr].value_reference == vr`.
    fn spec() -> &'static ModelSpec;
    /// The model at rest, built from the parameter values; an error names the bad parameter.
    fn new(values: &[f64]) -> Result<Self, String>;
    /// The fixed internal step that `step` is called with (the last one of a doStep may be shorter).
    fn internal_step(&self) -> f64;
    /// Advances by `h`, reading inputs from `values`; `grid_index` is `Some(k)` when the step
    /// starts on internal grid point k. Pushes a message for `logEvents` per event of the step.
    fn step(
        &mut self,
        values: &[f64],
        h: f64,
        grid_index: Option<u64>,
        events: &mut Vec<&'static str>,
    );
    /// Writes the outputs into `values`.
    fn write_outputs(&self, values: &mut [f64]);
}

/// Looks a variable up by name, for the tests that check the models' fixed positions.
#[cfg(test)]
pub(crate) fn vr(spec: &ModelSpec, name: &str) -> usize {
    spec.value_reference(name)
        .unwrap_or_else(|| panic!("model declares no variable `{name}`")) as usize
}

/// Every model of the library, by model identifier.
pub const MODEL_IDENTIFIERS: [&str; 5] = [
    "AirMotor",
    "SpeedController",
    "AirMotorServo",
    "LinearSystem",
    "PiController",
];

/// The spec of a model by identifier.
pub fn spec_of(model_identifier: &str) -> Option<&'static ModelSpec> {
    match model_identifier {
        "AirMotor" => Some(AirMotor::spec()),
        "SpeedController" => Some(SpeedController::spec()),
        "AirMotorServo" => Some(AirMotorServo::spec()),
        "LinearSystem" => Some(LinearSystem::spec()),
        "PiController" => Some(PiController::spec()),
        _ => None,
    }
}
