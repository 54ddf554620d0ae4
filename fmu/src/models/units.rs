//! Units, log categories and defaults shared by the models' variable tables.

use model_description::{BaseUnit, LogCategory, Unit, Variable};
use std::f64::consts::PI;

fn base(kg: i32, m: i32, s: i32, a: i32, rad: i32, factor: f64) -> Option<BaseUnit> {
    Some(BaseUnit {
        kg,
        m,
        s,
        a,
        rad,
        factor,
    })
}

/// The definition of a unit by name; a name not listed here gets a unit without base units.
fn unit(name: &str) -> Unit {
    let rpm = 2.0 * PI / 60.0;
    match name {
        "s" => Unit::new(name, base(0, 0, 1, 0, 0, 1.0)).display("ms", 1000.0, 0.0),
        "rev/min" => Unit::new(name, base(0, 0, -1, 0, 1, rpm))
            .display("rad/s", rpm, 0.0)
            .display("rev/s", 1.0 / 60.0, 0.0),
        "count" => Unit::new(name, None).display("%FS", 100.0 / 4095.0, 0.0),
        "N.m" => Unit::new(name, base(1, 2, -2, 0, 0, 1.0)).display("N.cm", 100.0, 0.0),
        "bar" => Unit::new(name, base(1, -1, -2, 0, 0, 1.0e5))
            .display("kPa", 100.0, 0.0)
            .display("psi", 14.503_773_773_020_923, 0.0),
        "V" => Unit::new(name, base(1, 2, -3, -1, 0, 1.0)).display("mV", 1000.0, 0.0),
        "kg.m2" => Unit::new(name, base(1, 2, 0, 0, 0, 1.0)).display("g.cm2", 1.0e7, 0.0),
        "m3" => Unit::new(name, base(0, 3, 0, 0, 0, 1.0)).display("cm3", 1.0e6, 0.0),
        "m3/rad" => Unit::new(name, base(0, 3, 0, 0, -1, 1.0)).display("cm3/rev", 2.0e6 * PI, 0.0),
        "rad/s" => Unit::new(name, base(0, 0, -1, 0, 1, 1.0)).display("rev/min", 1.0 / rpm, 0.0),
        "N.m.s/rad" => Unit::new(name, base(1, 2, -1, 0, -1, 1.0)),
        "N.m.s2/rad2" => Unit::new(name, base(1, 2, 0, 0, -2, 1.0)),
        "m3/(s.Pa)" => {
            Unit::new(name, base(-1, 4, 1, 0, 0, 1.0)).display("dm3/(s.bar)", 1.0e8, 0.0)
        }
        "V/(rev/min)" => Unit::new(name, base(1, 2, -2, -1, -1, 1.0 / rpm)),
        "1/s" => Unit::new(name, base(0, 0, -1, 0, 0, 1.0)),
        "rev/min/s" => Unit::new(name, base(0, 0, -2, 0, 1, rpm)).display("rad/s2", rpm, 0.0),
        _ => Unit::new(name, None),
    }
}

/// The unit definitions for every unit (and display unit) the variables use, in first-use order.
pub fn units_for(variables: &[Variable]) -> Vec<Unit> {
    let mut names: Vec<&str> = Vec::new();
    for v in variables {
        if let Some(u) = v.unit.as_deref()
            && !names.contains(&u)
        {
            names.push(u);
        }
    }
    names.into_iter().map(unit).collect()
}

/// Name of the category for every call into the FMU.
pub const LOG_CALLS: &str = "logCalls";
/// Name of the category for model events (stick/slip, reversal, region switch).
pub const LOG_EVENTS: &str = "logEvents";
/// Name of the category for warnings.
pub const LOG_WARNING: &str = "logStatusWarning";
/// Name of the category for errors.
pub const LOG_ERROR: &str = "logStatusError";
/// Name of the category for fatal errors.
pub const LOG_FATAL: &str = "logStatusFatal";

/// The log categories every model declares.
pub fn log_categories() -> Vec<LogCategory> {
    [
        (
            LOG_EVENTS,
            "Model events: break-away, stick, direction reversal, region switch",
        ),
        (LOG_WARNING, "Calls that returned a warning"),
        (LOG_ERROR, "Calls that failed, with the reason"),
        (
            LOG_FATAL,
            "Internal failures after which the instance is unusable",
        ),
        (LOG_CALLS, "Every call into the FMU with its arguments"),
    ]
    .into_iter()
    .map(|(name, description)| LogCategory {
        name: name.into(),
        description: description.into(),
    })
    .collect()
}
