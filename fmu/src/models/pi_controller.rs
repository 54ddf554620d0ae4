//! `PiController`: a discrete PI law with feed-forward, clamped output and a choice of
//! anti-windup ([`crate::control::pi`]) as one FMU. The defaults are the study's example:
//! `D(s) = 2 + 4/s`, output limited to +-0.05, conditional integration, 1 ms samples.

use super::Model;
use super::units::{log_categories, units_for};
use crate::control::pi::{AntiWindup, Pi, PiConfig};
use crate::params::{ParamSet, finite, positive};
use model_description::{DefaultExperiment, ModelSpec, Variable};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

crate::param_set! {
    /// Gains, limits, sample period and anti-windup of the PI.
    pub struct PiParams {
        /// Proportional gain kp.
        kp: f64 = 2.0, "", [-1.0e9, 1.0e9];
        /// Integral gain ki (per second).
        ki: f64 = 4.0, "1/s", [-1.0e9, 1.0e9];
        /// Sample period of the discrete law (u is held between samples).
        sample_period: f64 = 1.0e-3, "s", [1.0e-9, 1.0e3];
        /// Smallest output.
        output_min: f64 = -0.05, "", [f64::NEG_INFINITY, f64::INFINITY];
        /// Largest output.
        output_max: f64 = 0.05, "", [f64::NEG_INFINITY, f64::INFINITY];
        /// Anti-windup: 0 none, 1 conditional integration, 2 back-calculation.
        antiwindup: i32 = 1, "", [0.0, 2.0];
        /// Tracking time constant of the back-calculation (antiwindup = 2).
        tracking_time: f64 = 0.5, "s", [0.0, 1.0e6];
    }
}

/// The PI FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PiController {
    config: PiConfig,
    pi: Pi,
    output: f64,
    error: f64,
    /// Whether the output sits on a limit (for the clamping events).
    #[serde(default)]
    clamped: bool,
}

const SETPOINT: usize = 1;
const MEASUREMENT: usize = 2;
const FEED_FORWARD: usize = 3;
const OUTPUT: usize = 4;
const ERROR: usize = 5;
const INTEGRAL: usize = 6;
const FIRST_PARAMETER: usize = 7;

fn build_spec() -> ModelSpec {
    let mut vars = vec![
        Variable::time(),
        Variable::input("setpoint", 0.0).describe("Reference r"),
        Variable::input("measurement", 0.0).describe("Measured output y"),
        Variable::input("feed_forward", 0.0).describe("Added to the PI's output before the clamp"),
        Variable::output("u").describe("Clamped output, held between samples"),
        Variable::output("error").describe("Error r - y at the last sample"),
        Variable::output("integral").describe("Integral term of the PI"),
    ];
    vars.extend(PiParams::variables(""));
    let units = units_for(&vars);
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.001,
    };
    ModelSpec::new(
        "PiController",
        "Discrete PI controller with feed-forward, clamped output and a choice of anti-windup (none, conditional integration, back-calculation)",
        vars,
        units,
        experiment,
        log_categories(),
    )
    // At rest the command is 0 clamped to [output_min, output_max].
    .depends_at_start("u", &["output_min", "output_max"])
}

impl Model for PiController {
    fn spec() -> &'static ModelSpec {
        static SPEC: OnceLock<ModelSpec> = OnceLock::new();
        SPEC.get_or_init(build_spec)
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let p = PiParams::from_values(&values[FIRST_PARAMETER..]);
        finite("kp", p.kp)?;
        finite("ki", p.ki)?;
        positive("sample_period", p.sample_period, "s")?;
        finite("output_min", p.output_min)?;
        finite("output_max", p.output_max)?;
        if p.output_max < p.output_min {
            return Err(format!(
                "parameter `output_max`: {} must be >= output_min ({})",
                p.output_max, p.output_min
            ));
        }
        let anti_windup =
            AntiWindup::from_mode(p.antiwindup, p.tracking_time, "antiwindup", "tracking_time")?;
        Ok(PiController {
            config: PiConfig {
                kp: p.kp,
                ki: p.ki,
                ts: p.sample_period,
                min: p.output_min,
                max: p.output_max,
                anti_windup,
            },
            pi: Pi::new(),
            output: 0.0_f64.clamp(p.output_min, p.output_max),
            error: 0.0,
            clamped: false,
        })
    }

    fn internal_step(&self) -> f64 {
        self.config.ts
    }

    fn step(
        &mut self,
        values: &[f64],
        _h: f64,
        grid_index: Option<u64>,
        events: &mut Vec<&'static str>,
    ) {
        if grid_index.is_some() {
            self.error = values[SETPOINT] - values[MEASUREMENT];
            self.output = self
                .pi
                .update(&self.config, values[FEED_FORWARD], self.error);
            let clamped = self.output >= self.config.max || self.output <= self.config.min;
            if clamped != self.clamped {
                self.clamped = clamped;
                events.push(if clamped {
                    "output clamped at output_min/output_max"
                } else {
                    "output back inside output_min/output_max"
                });
            }
        }
    }

    fn write_outputs(&self, values: &mut [f64]) {
        values[OUTPUT] = self.output;
        values[ERROR] = self.error;
        values[INTEGRAL] = self.pi.integral();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::vr;

    #[test]
    fn positions_match_the_variable_table() {
        let spec = PiController::spec();
        for (pos, name) in [
            (SETPOINT, "setpoint"),
            (MEASUREMENT, "measurement"),
            (FEED_FORWARD, "feed_forward"),
            (OUTPUT, "u"),
            (ERROR, "error"),
            (INTEGRAL, "integral"),
        ] {
            assert_eq!(vr(spec, name), pos);
        }
        assert_eq!(spec.variables[FIRST_PARAMETER].name, PiParams::INFO[0].name);
        assert_eq!(spec.variables.len(), FIRST_PARAMETER + PiParams::INFO.len());
    }

    #[test]
    fn samples_only_on_its_grid_and_clamps() {
        let mut values = PiController::spec().start_values();
        let mut m = PiController::new(&values).expect("valid");
        values[SETPOINT] = 1.0;
        let mut events = Vec::new();
        m.step(&values, 1e-3, None, &mut events);
        m.write_outputs(&mut values);
        assert_eq!(values[OUTPUT], 0.0, "no sample off the grid");
        m.step(&values, 1e-3, Some(0), &mut events);
        m.write_outputs(&mut values);
        assert_eq!(values[OUTPUT], 0.05);
        assert_eq!(values[ERROR], 1.0);
        assert_eq!(events, ["output clamped at output_min/output_max"]);
        m.step(&values, 1e-3, Some(1), &mut events);
        assert_eq!(events.len(), 1, "clamping is reported once");
        values[SETPOINT] = 0.0;
        m.step(&values, 1e-3, Some(2), &mut events);
        m.write_outputs(&mut values);
        assert!(values[OUTPUT].abs() < 0.05, "{}", values[OUTPUT]);
        assert_eq!(events[1..], ["output back inside output_min/output_max"]);
    }

    #[test]
    fn bad_parameters_are_named() {
        let mut values = PiController::spec().start_values();
        values[FIRST_PARAMETER + 4] = -1.0; // output_max below output_min
        let e = PiController::new(&values).expect_err("limits");
        assert!(e.starts_with("parameter `output_max`"), "{e}");
    }
}
