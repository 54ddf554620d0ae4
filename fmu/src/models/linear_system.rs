//! `LinearSystem`: a continuous-time SISO transfer function (strictly proper, order up to 8)
//! as one FMU, discretised exactly for its held input ([`crate::blocks::linear`]). The default
//! is the integrator `G(s) = 1/s` of the study's anti-windup example.

use super::Model;
use super::units::{log_categories, units_for};
use crate::blocks::linear::Linear;
use crate::params::ParamSet;
use model_description::{DefaultExperiment, ModelSpec, Variable};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

crate::param_set! {
    /// The transfer function's order, coefficients and internal step.
    pub struct LinearParams {
        /// Order n of the denominator (1 to 8); the numerator's degree is below it.
        order: i32 = 1, "", [1.0, 8.0];
        /// Internal step of the exact (zero-order-hold) discretisation.
        internal_step: f64 = 1.0e-3, "s", [1.0e-9, 1.0e3];
    }
    arrays {
        /// Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i =
        num: [f64; 8] @ [0 1 2 3 4 5 6 7] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "", [f64::NEG_INFINITY, f64::INFINITY];
        /// Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i =
        den: [f64; 9] @ [0 1 2 3 4 5 6 7 8] = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "", [f64::NEG_INFINITY, f64::INFINITY];
    }
}

/// The linear-system FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearSystem {
    system: Linear,
}

const U: usize = 1;
const Y: usize = 2;
const FIRST_PARAMETER: usize = 3;

fn build_spec() -> ModelSpec {
    let mut vars = vec![
        Variable::time(),
        Variable::input("u", 0.0).describe("Input, held over each step"),
        Variable::output("y").describe("Output y = C x of the transfer function's state"),
    ];
    vars.extend(LinearParams::variables(""));
    let units = units_for(&vars);
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.01,
    };
    ModelSpec::new(
        "LinearSystem",
        "Continuous-time SISO transfer function N(s)/D(s), strictly proper, order up to 8, discretised exactly for its held input",
        vars,
        units,
        experiment,
        log_categories(),
    )
}

impl Model for LinearSystem {
    fn spec() -> &'static ModelSpec {
        static SPEC: OnceLock<ModelSpec> = OnceLock::new();
        SPEC.get_or_init(build_spec)
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let p = LinearParams::from_values(&values[FIRST_PARAMETER..]);
        Ok(LinearSystem {
            system: Linear::new(p.order, &p.num, &p.den, p.internal_step)?,
        })
    }

    fn internal_step(&self) -> f64 {
        self.system.internal_step()
    }

    fn step(
        &mut self,
        values: &[f64],
        h: f64,
        _grid_index: Option<u64>,
        _events: &mut Vec<&'static str>,
    ) {
        self.system.step(values[U], h);
    }

    fn write_outputs(&self, values: &mut [f64]) {
        values[Y] = self.system.output();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::vr;

    #[test]
    fn positions_match_the_variable_table() {
        let spec = LinearSystem::spec();
        assert_eq!(vr(spec, "u"), U);
        assert_eq!(vr(spec, "y"), Y);
        assert_eq!(
            spec.variables[FIRST_PARAMETER].name,
            LinearParams::INFO[0].name
        );
        assert_eq!(
            spec.variables.len(),
            FIRST_PARAMETER + LinearParams::INFO.len()
        );
        assert_eq!(vr(spec, "den8") + 1, spec.variables.len());
    }

    #[test]
    fn defaults_are_an_integrator() {
        let mut values = LinearSystem::spec().start_values();
        let mut m = LinearSystem::new(&values).expect("valid");
        values[U] = 0.5;
        let mut events = Vec::new();
        for _ in 0..2000 {
            m.step(&values, 1e-3, None, &mut events);
        }
        assert!(events.is_empty());
        m.write_outputs(&mut values);
        assert!((values[Y] - 1.0).abs() < 1e-12);
    }
}
