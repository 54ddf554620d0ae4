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

#[cfg(test)]
mod dependencies {
    //! The declared dependencies against the models' behaviour: perturb each parameter and
    //! input, see which outputs move.
    use super::*;
    use model_description::Causality;
    use std::collections::BTreeSet;

    /// The values of every variable after building the model at rest from `values`.
    fn at_rest<M: Model>(values: &[f64]) -> Option<Vec<f64>> {
        let model = M::new(values).ok()?;
        let mut out = values.to_vec();
        model.write_outputs(&mut out);
        Some(out)
    }

    /// Values of variable `i` to try: scaled up and down, far and near, and away from zero.
    fn perturbed(x: f64) -> [f64; 7] {
        let x0 = if x == 0.0 { 0.3 } else { x };
        [
            x0 * 1.1,
            x0 * 0.9,
            x0 * 2.0,
            x0 * 0.5,
            x0 * 0.1,
            x0 * 10.0,
            -x0,
        ]
    }

    fn check<M: Model>() {
        let spec = M::spec();
        let start: Vec<f64> = spec
            .variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
            .collect();
        let base = at_rest::<M>(&start).expect("the model builds from its start values");
        for out in spec
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
        {
            let o = out.value_reference as usize;
            let declared: BTreeSet<u32> = out.initial_dependencies.iter().copied().collect();
            let mut moved = BTreeSet::new();
            for known in spec
                .variables
                .iter()
                .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
            {
                let k = known.value_reference as usize;
                for x in perturbed(start[k]) {
                    let mut values = start.clone();
                    values[k] = x;
                    if at_rest::<M>(&values).is_some_and(|v| v[o] != base[o]) {
                        moved.insert(known.value_reference);
                    }
                }
            }
            let name = |vrs: &BTreeSet<u32>| -> Vec<&str> {
                vrs.iter()
                    .map(|&v| spec.variables[v as usize].name.as_str())
                    .collect()
            };
            assert_eq!(
                name(&declared),
                name(&moved),
                "{}.{}: declared initial dependencies vs those that move it",
                spec.model_identifier,
                out.name
            );
            // No output reads an input within the instant: inputs changed without a step leave
            // every output as it was (so the Outputs' dependencies are empty).
            assert!(out.dependencies.is_empty());
        }
        let mut model = M::new(&start).expect("builds");
        let mut values = start.clone();
        let mut events = Vec::new();
        for k in 0..50 {
            model.step(&values, model.internal_step(), Some(k), &mut events);
        }
        model.write_outputs(&mut values);
        let before = values.clone();
        for input in spec
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            values[input.value_reference as usize] += 123.0;
        }
        model.write_outputs(&mut values);
        for out in spec
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
        {
            let o = out.value_reference as usize;
            assert_eq!(values[o], before[o], "{}: direct feedthrough", out.name);
        }
    }

    #[test]
    fn declared_dependencies_match_what_moves_the_outputs() {
        check::<AirMotor>();
        check::<SpeedController>();
        check::<AirMotorServo>();
        check::<LinearSystem>();
        check::<PiController>();
    }
}
