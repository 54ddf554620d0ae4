//! `AirMotorServo`: plant and speed controller connected inside one FMU.

use super::Model;
use super::air_motor::event_message;
use super::speed_controller::controller_events;
use super::units::{log_categories, units_for};
use crate::control::controller::ControllerParams;
use crate::control::servo::{Servo, ServoParams};
use crate::params::ParamSet;
use crate::physics::plant::PlantParams;
use model_description::{DefaultExperiment, ModelSpec, ScalarType, Variable};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// The closed-loop FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AirMotorServo {
    servo: Servo,
}

const SETPOINT: usize = 1;
const LOAD_TORQUE: usize = 2;
const SPEED: usize = 3;
const VALVE_COMMAND: usize = 4;
const REGION: usize = 5;
const ADC_SPEED: usize = 6;
const CHAMBER_PRESSURE: usize = 7;
const FIRST_PARAMETER: usize = 8;
const FIRST_PLANT: usize = FIRST_PARAMETER + ServoParams::INFO.len();
const FIRST_CONTROLLER: usize = FIRST_PLANT + PlantParams::INFO.len();

/// Prefix of the plant's parameters.
const PLANT: &str = "plant.";
/// Prefix of the controller's parameters.
const CONTROLLER: &str = "controller.";

fn build_spec() -> ModelSpec {
    let mut vars = vec![
        Variable::time(),
        Variable::input("setpoint", 450.0)
            .describe("Speed set-point, signed (the sign selects the direction)")
            .unit("rev/min"),
        Variable::input("load_torque", 0.0)
            .describe("External load torque on the shaft: positive against forward rotation, negative assisting it")
            .unit("N.m"),
        Variable::output("speed")
            .describe("Shaft speed measured by the encoder, signed")
            .unit("rev/min"),
        Variable::output("valve_command")
            .describe("DAC command the controller writes to the valve")
            .unit("count"),
        Variable::discrete_output("region", ScalarType::Int32)
            .describe("Active local controller: 1 low, 2 medium, 3 high")
            .range(1.0, 3.0),
        Variable::output("adc_speed")
            .describe("ADC reading the controller sees (800 at rest)")
            .unit("count"),
        Variable::output("chamber_pressure")
            .describe("Pressure in the driving chamber (gauge)")
            .unit("bar"),
    ];
    vars.extend(ServoParams::variables(""));
    vars.extend(PlantParams::variables(PLANT));
    vars.extend(ControllerParams::variables(CONTROLLER));
    let units = units_for(&vars);
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 5.0,
        step_size: 0.01,
    };
    ModelSpec::new(
        "AirMotorServo",
        "Air motor with its gain-scheduled speed controller in closed loop",
        vars,
        units,
        experiment,
        log_categories(),
    )
    // At rest the ADC reads its offset (inside its range, which validation checks); every
    // other output is constant.
    .depends_at_start("adc_speed", &["plant.adc_offset"])
}

impl Model for AirMotorServo {
    fn spec() -> &'static ModelSpec {
        static SPEC: OnceLock<ModelSpec> = OnceLock::new();
        SPEC.get_or_init(build_spec)
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let servo = ServoParams::from_values(&values[FIRST_PARAMETER..]);
        let plant = PlantParams::from_values(&values[FIRST_PLANT..]);
        let controller = ControllerParams::from_values(&values[FIRST_CONTROLLER..]);
        Ok(AirMotorServo {
            servo: Servo::with_params(&plant, &controller, &servo)?,
        })
    }

    fn internal_step(&self) -> f64 {
        self.servo.internal_step()
    }

    fn step(
        &mut self,
        values: &[f64],
        h: f64,
        grid_index: Option<u64>,
        events: &mut Vec<&'static str>,
    ) {
        let (sampled, plant) =
            self.servo
                .step(values[SETPOINT], values[LOAD_TORQUE], h, grid_index);
        if sampled {
            events.extend(controller_events(&self.servo.controller));
        }
        events.extend(plant.iter().map(event_message));
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let out = self.servo.outputs();
        values[SPEED] = out.speed;
        values[VALVE_COMMAND] = self.servo.controller.command();
        values[REGION] = f64::from(self.servo.controller.region());
        values[ADC_SPEED] = out.adc_speed;
        values[CHAMBER_PRESSURE] = out.chamber_pressure;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::vr;

    #[test]
    fn positions_match_the_variable_table() {
        let spec = AirMotorServo::spec();
        for (pos, name) in [
            (SETPOINT, "setpoint"),
            (LOAD_TORQUE, "load_torque"),
            (SPEED, "speed"),
            (VALVE_COMMAND, "valve_command"),
            (REGION, "region"),
            (ADC_SPEED, "adc_speed"),
            (CHAMBER_PRESSURE, "chamber_pressure"),
        ] {
            assert_eq!(vr(spec, name), pos);
        }
        assert_eq!(
            spec.variables[FIRST_PARAMETER].name,
            ServoParams::INFO[0].name
        );
        let first_plant = &spec.variables[FIRST_PLANT].name;
        assert_eq!(
            *first_plant,
            format!("{PLANT}{}", PlantParams::INFO[0].name)
        );
        let first_controller = &spec.variables[FIRST_CONTROLLER].name;
        assert_eq!(
            *first_controller,
            format!("{CONTROLLER}{}", ControllerParams::INFO[0].name)
        );
        assert_eq!(
            spec.variables.len(),
            FIRST_CONTROLLER + ControllerParams::INFO.len()
        );
    }
}
