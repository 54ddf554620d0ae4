//! The typed description of an FMU's interface (variables, units, capabilities) and the
//! `modelDescription.xml` of FMI 2.0 and FMI 3.0 written from it.
//!
//! Our FMUs declare their variables once, as a [`ModelSpec`]; the XML shipped in each `.fmu`
//! (and kept under `modelDescription/<Model>/`) and the value references the model code uses
//! both come from that one table, so they cannot drift apart.

mod guid;
mod read;
mod spec;
mod write;

pub use guid::interface_token;
pub use read::{
    BaseUnitDefinition, CoSimulationCaps, Dependency, DependencyKind, Dimension,
    DisplayUnitDefinition, EnumerationItem, Experiment, ModelDescription, ReadError,
    ScalarVariable, TypeDefinition, UnitDefinition, VariableType, check_model_description,
    read_model_description,
};
pub use spec::{
    BaseUnit, Causality, DefaultExperiment, DisplayUnit, Initial, LogCategory, ModelSpec,
    ScalarType, Unit, Variability, Variable,
};
pub use write::{FmiVersion, write_model_description};
