//! `SpeedController`: the gain-scheduled speed controller as one FMU.

use super::Model;
use super::units::{log_categories, units_for};
use crate::control::controller::{Controller, ControllerParams};
use crate::params::ParamSet;
use model_description::{DefaultExperiment, ModelSpec, ScalarType, Variable};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// The speed controller FMU: samples its inputs every sample period and holds its command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedController {
    controller: Controller,
}

const SETPOINT: usize = 1;
const MEASURED_ADC: usize = 2;
const VALVE_COMMAND: usize = 3;
const REGION: usize = 4;
const FIRST_PARAMETER: usize = 5;

fn build_spec() -> ModelSpec {
    let mut vars = vec![
        Variable::time(),
        Variable::input("setpoint", 0.0)
            .describe("Speed set-point, signed (the sign selects the direction)")
            .unit("rev/min"),
        Variable::input("measured_adc", 800.0)
            .describe("Measured speed as ADC counts of the F2V voltage")
            .unit("count")
            .range(0.0, 4095.0),
        Variable::output("valve_command")
            .describe("DAC command to the H-bridge valve, held between samples")
            .unit("count"),
        Variable::discrete_output("region", ScalarType::Int32)
            .describe("Active local controller: 1 low, 2 medium, 3 high")
            .range(1.0, 3.0),
    ];
    vars.extend(ControllerParams::variables(""));
    let units = units_for(&vars);
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.01,
    };
    ModelSpec::new(
        "SpeedController",
        "Gain-scheduled speed controller for the air motor: PI with feed-forward at low speed, pole-assignment RST above",
        vars,
        units,
        experiment,
        log_categories(),
    )
}

impl Model for SpeedController {
    fn spec() -> &'static ModelSpec {
        static SPEC: OnceLock<ModelSpec> = OnceLock::new();
        SPEC.get_or_init(build_spec)
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let params = ControllerParams::from_values(&values[FIRST_PARAMETER..]);
        Ok(SpeedController {
            controller: Controller::new(&params)?,
        })
    }

    fn internal_step(&self) -> f64 {
        self.controller.sample_period()
    }

    fn step(
        &mut self,
        values: &[f64],
        _h: f64,
        grid_index: Option<u64>,
        events: &mut Vec<&'static str>,
    ) {
        if grid_index.is_some() {
            self.controller
                .update(values[SETPOINT], values[MEASURED_ADC]);
            events.extend(controller_events(&self.controller));
        }
    }

    fn write_outputs(&self, values: &mut [f64]) {
        values[VALVE_COMMAND] = self.controller.command();
        values[REGION] = f64::from(self.controller.region());
    }
}

/// The `logEvents` messages of the controller's last update.
pub(crate) fn controller_events(c: &Controller) -> impl Iterator<Item = &'static str> {
    let switched = c.switched().then_some("controller switched region");
    let clamp = c.clamp_changed().map(|on| {
        if on {
            "controller output clamped at command_min/command_max: integral frozen"
        } else {
            "controller output back inside command_min/command_max"
        }
    });
    switched.into_iter().chain(clamp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::vr;

    #[test]
    fn positions_match_the_variable_table() {
        let spec = SpeedController::spec();
        for (pos, name) in [
            (SETPOINT, "setpoint"),
            (MEASURED_ADC, "measured_adc"),
            (VALVE_COMMAND, "valve_command"),
            (REGION, "region"),
        ] {
            assert_eq!(vr(spec, name), pos);
        }
        assert_eq!(
            spec.variables[FIRST_PARAMETER].name,
            ControllerParams::INFO[0].name
        );
        assert_eq!(
            spec.variables.len(),
            FIRST_PARAMETER + ControllerParams::INFO.len()
        );
    }
}
