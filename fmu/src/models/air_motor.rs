//! `AirMotor`: the plant with its H-bridge valve and sensors as one FMU.

use super::Model;
use super::units::{log_categories, units_for};
use crate::params::ParamSet;
use crate::physics::plant::{Plant, PlantEvent, PlantInputs, PlantParams};
use model_description::{DefaultExperiment, ModelSpec, Variable};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// The air-motor plant FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AirMotor {
    plant: Plant,
}

/// Positions of the fixed variables, checked against the table in a test.
const VALVE_COMMAND: usize = 1;
const LOAD_TORQUE: usize = 2;
const SUPPLY_PRESSURE: usize = 3;
const SPEED: usize = 4;
const ADC_SPEED: usize = 5;
const F2V_VOLTAGE: usize = 6;
const CHAMBER_PRESSURE: usize = 7;
const VALVE_PRESSURE: usize = 8;
const MOTOR_TORQUE: usize = 9;
const FIRST_PARAMETER: usize = 10;

fn build_spec() -> ModelSpec {
    let mut vars = vec![
        Variable::time(),
        Variable::input("valve_command", 0.0)
            .describe("Signed DAC command to the H-bridge valve; the sign selects the direction")
            .unit("count")
            .range(-4095.0, 4095.0),
        Variable::input("load_torque", 0.0)
            .describe("External load torque on the shaft: positive against forward rotation, negative assisting it")
            .unit("N.m"),
        Variable::input("supply_pressure", 4.5)
            .describe("Supply pressure after the regulator (gauge)")
            .unit("bar")
            .range(0.0, 10.0),
        Variable::output("speed")
            .describe("Shaft speed measured by the encoder, signed")
            .unit("rev/min"),
        Variable::output("adc_speed")
            .describe("ADC reading of the F2V voltage (800 at rest)")
            .unit("count"),
        Variable::output("f2v_voltage")
            .describe("Output of the frequency-to-voltage converter")
            .unit("V"),
        Variable::output("chamber_pressure")
            .describe("Pressure in the driving chamber (gauge)")
            .unit("bar"),
        Variable::output("valve_pressure")
            .describe("Pressure the valve regulates to, after its lag (gauge)")
            .unit("bar"),
        Variable::output("motor_torque")
            .describe("Torque of the air on the shaft, signed")
            .unit("N.m"),
    ];
    vars.extend(PlantParams::variables(""));
    let units = units_for(&vars);
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.01,
    };
    ModelSpec::new(
        "AirMotor",
        "Radial-piston air motor driven through a pneumatic H-bridge valve, with encoder, F2V and ADC",
        vars,
        units,
        experiment,
        log_categories(),
    )
    // At rest the ADC reads its offset (inside its range, which validation checks); every
    // other output is zero.
    .depends_at_start("adc_speed", &["adc_offset"])
}

impl Model for AirMotor {
    fn spec() -> &'static ModelSpec {
        static SPEC: OnceLock<ModelSpec> = OnceLock::new();
        SPEC.get_or_init(build_spec)
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let params = PlantParams::from_values(&values[FIRST_PARAMETER..]);
        Ok(AirMotor {
            plant: Plant::new(&params)?,
        })
    }

    fn internal_step(&self) -> f64 {
        self.plant.internal_step()
    }

    fn step(
        &mut self,
        values: &[f64],
        h: f64,
        _grid_index: Option<u64>,
        events: &mut Vec<&'static str>,
    ) {
        let inputs = PlantInputs {
            valve_command: values[VALVE_COMMAND],
            load_torque: values[LOAD_TORQUE],
            supply_pressure: values[SUPPLY_PRESSURE],
        };
        events.extend(self.plant.step(&inputs, h).iter().map(event_message));
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let out = self.plant.outputs();
        values[SPEED] = out.speed;
        values[ADC_SPEED] = out.adc_speed;
        values[F2V_VOLTAGE] = out.f2v_voltage;
        values[CHAMBER_PRESSURE] = out.chamber_pressure;
        values[VALVE_PRESSURE] = out.valve_pressure;
        values[MOTOR_TORQUE] = out.motor_torque;
    }
}

/// The log line of a plant event.
pub(crate) fn event_message(event: PlantEvent) -> &'static str {
    match event {
        PlantEvent::BreakAway => "rotor broke away from standstill",
        PlantEvent::Stuck => "rotor stuck at standstill",
        PlantEvent::Reversal => "H-bridge switched direction",
        PlantEvent::DacClamped => "DAC clamped the command at dac_limit",
        PlantEvent::DacInRange => "DAC command back inside dac_limit",
        PlantEvent::ValveSaturated => "valve fully open: the pressure is limited by the supply",
        PlantEvent::ValveUnsaturated => "valve pressure back below the supply",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::vr;

    #[test]
    fn positions_match_the_variable_table() {
        let spec = AirMotor::spec();
        for (pos, name) in [
            (VALVE_COMMAND, "valve_command"),
            (LOAD_TORQUE, "load_torque"),
            (SUPPLY_PRESSURE, "supply_pressure"),
            (SPEED, "speed"),
            (ADC_SPEED, "adc_speed"),
            (F2V_VOLTAGE, "f2v_voltage"),
            (CHAMBER_PRESSURE, "chamber_pressure"),
            (VALVE_PRESSURE, "valve_pressure"),
            (MOTOR_TORQUE, "motor_torque"),
        ] {
            assert_eq!(vr(spec, name), pos);
        }
        assert_eq!(
            spec.variables[FIRST_PARAMETER].name,
            PlantParams::INFO[0].name
        );
        assert_eq!(
            spec.variables.len(),
            FIRST_PARAMETER + PlantParams::INFO.len()
        );
    }
}
