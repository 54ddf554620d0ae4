//! Reading anyone's FMI 2.0 / FMI 3.0 `modelDescription.xml` into one typed [`ModelDescription`].
//!
//! The text goes through three stages:
//! 1. an event pre-pass ([`quick_xml::Reader`]) that checks the XML is well-formed and records
//!    where every element is and in which order (`xml.rs`);
//! 2. serde deserialisation into types written from the FMI 2.0.4 / 3.0.1 schemas, with every
//!    attribute of the standards accepted and unknown attributes and elements ignored
//!    (`fmi2.rs`, `fmi3.rs`, shared parts in `common.rs`);
//! 3. the semantic rules of the standards (`check.rs`).
//!
//! Every problem is a [`ReadError`] carrying the line and column of the offending element and a
//! message saying what is wrong and what would be right.

mod check;
mod common;
mod fmi2;
mod fmi3;
mod xml;

use crate::spec::{Causality, Initial, Variability};
use crate::write::FmiVersion;
use std::fmt;

/// A problem found while reading a `modelDescription.xml`: where it is and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}{message}", location(.line, .column))]
pub struct ReadError {
    /// 1-based line of the offending element, if known.
    pub line: Option<usize>,
    /// 1-based column (in characters) of the offending element, if known.
    pub column: Option<usize>,
    /// What is wrong and what would be right.
    pub message: String,
}

/// The `line L, column C: ` prefix of an error message (empty when the place is unknown).
fn location(line: &Option<usize>, column: &Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("line {l}, column {c}: "),
        (Some(l), None) => format!("line {l}: "),
        (None, _) => String::new(),
    }
}

impl ReadError {
    /// An error at a known place in the document.
    fn at(pos: Pos, message: impl Into<String>) -> Self {
        ReadError {
            line: Some(pos.line),
            column: Some(pos.column),
            message: message.into(),
        }
    }

    /// An error whose place in the document is unknown.
    fn nowhere(message: impl Into<String>) -> Self {
        ReadError {
            line: None,
            column: None,
            message: message.into(),
        }
    }
}

/// A 1-based line and column in the document.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Pos {
    line: usize,
    column: usize,
}

/// The errors collected while converting and checking a document.
#[derive(Debug, Default)]
struct Diagnostics {
    errors: Vec<ReadError>,
}

impl Diagnostics {
    /// Records an error at a place.
    fn at(&mut self, pos: Pos, message: impl Into<String>) {
        self.errors.push(ReadError::at(pos, message));
    }

    /// The errors in document order.
    fn into_sorted(mut self) -> Vec<ReadError> {
        self.errors
            .sort_by_key(|e| (e.line.unwrap_or(usize::MAX), e.column.unwrap_or(usize::MAX)));
        self.errors
    }
}

/// The value type of a variable (FMI 2 `Real` is `Float64`, `Integer` is `Int32`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    /// `fmi3Float32`.
    Float32,
    /// `fmi3Float64` / `fmi2Real`.
    Float64,
    /// `fmi3Int8`.
    Int8,
    /// `fmi3UInt8`.
    UInt8,
    /// `fmi3Int16`.
    Int16,
    /// `fmi3UInt16`.
    UInt16,
    /// `fmi3Int32` / `fmi2Integer`.
    Int32,
    /// `fmi3UInt32`.
    UInt32,
    /// `fmi3Int64`.
    Int64,
    /// `fmi3UInt64`.
    UInt64,
    /// `fmi3Boolean` / `fmi2Boolean`.
    Boolean,
    /// `fmi3String` / `fmi2String`.
    String,
    /// `fmi3Binary`.
    Binary,
    /// `fmi3Clock`.
    Clock,
    /// An enumeration (`fmi3Int64` / `fmi2Integer` values named by a type definition).
    Enumeration,
}

impl VariableType {
    /// Whether the type is a floating-point type (the only ones that can be continuous).
    pub fn is_float(self) -> bool {
        matches!(self, VariableType::Float32 | VariableType::Float64)
    }

    /// The element name of the type in the given FMI version (`Real`, `Float64`, ...).
    pub fn element_name(self, version: FmiVersion) -> &'static str {
        use VariableType as T;
        match (version, self) {
            (FmiVersion::Fmi2, T::Float32 | T::Float64) => "Real",
            (FmiVersion::Fmi2, T::Int32) => "Integer",
            (_, T::Float32) => "Float32",
            (_, T::Float64) => "Float64",
            (_, T::Int8) => "Int8",
            (_, T::UInt8) => "UInt8",
            (_, T::Int16) => "Int16",
            (_, T::UInt16) => "UInt16",
            (_, T::Int32) => "Int32",
            (_, T::UInt32) => "UInt32",
            (_, T::Int64) => "Int64",
            (_, T::UInt64) => "UInt64",
            (_, T::Boolean) => "Boolean",
            (_, T::String) => "String",
            (_, T::Binary) => "Binary",
            (_, T::Clock) => "Clock",
            (_, T::Enumeration) => "Enumeration",
        }
    }
}

impl fmt::Display for VariableType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.element_name(FmiVersion::Fmi3))
    }
}

/// The Co-Simulation capabilities an FMU declares in its `<CoSimulation>` element.
#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulationCaps {
    /// Name of the binary and prefix of its functions.
    pub model_identifier: String,
    /// Whether the FMU needs the tool that exported it.
    pub needs_execution_tool: bool,
    /// Whether the communication step may change from step to step.
    pub can_handle_variable_communication_step_size: bool,
    /// Whether only one instance per process is possible.
    pub can_be_instantiated_only_once_per_process: bool,
    /// Whether the FMU state can be saved and restored.
    pub can_get_and_set_fmu_state: bool,
    /// Whether a saved FMU state can be serialised to bytes.
    pub can_serialize_fmu_state: bool,
    /// Whether directional derivatives can be computed.
    pub provides_directional_derivatives: bool,
    /// Whether adjoint derivatives can be computed (FMI 3 only).
    pub provides_adjoint_derivatives: bool,
    /// FMI 2: whether inputs may be interpolated from input derivatives (FMI 3: false).
    pub can_interpolate_inputs: bool,
    /// Highest order of output derivatives the FMU can return.
    pub max_output_derivative_order: u32,
    /// FMI 3: whether Event Mode is supported in Co-Simulation.
    pub has_event_mode: bool,
    /// FMI 3: whether the intermediate update callback is used.
    pub provides_intermediate_update: bool,
    /// FMI 3: whether `fmi3DoStep` may return before the end of the step.
    pub might_return_early_from_do_step: bool,
    /// FMI 3: whether an early return may be requested from the intermediate update callback.
    pub can_return_early_after_intermediate_update: bool,
    /// FMI 3: smoothness the FMU recommends for inputs given at intermediate updates.
    pub recommended_intermediate_input_smoothness: i32,
    /// FMI 3: the fixed internal step size of the FMU, if it has one.
    pub fixed_internal_step_size: Option<f64>,
}

/// The `<DefaultExperiment>` an importer runs when it is told nothing else.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Experiment {
    /// Start time, s.
    pub start_time: Option<f64>,
    /// Stop time, s.
    pub stop_time: Option<f64>,
    /// Relative tolerance of the solver.
    pub tolerance: Option<f64>,
    /// Communication step size, s.
    pub step_size: Option<f64>,
}

/// The SI base-unit exponents of a unit and its conversion `SI = factor * value + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnitDefinition {
    /// Exponent of kilogram.
    pub kg: i32,
    /// Exponent of metre.
    pub m: i32,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of ampere.
    pub a: i32,
    /// Exponent of kelvin.
    pub k: i32,
    /// Exponent of mole.
    pub mol: i32,
    /// Exponent of candela.
    pub cd: i32,
    /// Exponent of radian.
    pub rad: i32,
    /// Factor to the SI unit.
    pub factor: f64,
    /// Offset to the SI unit.
    pub offset: f64,
}

impl Default for BaseUnitDefinition {
    fn default() -> Self {
        BaseUnitDefinition {
            kg: 0,
            m: 0,
            s: 0,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor: 1.0,
            offset: 0.0,
        }
    }
}

/// A display unit of a unit: `display = factor * value + offset` (or its inverse).
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnitDefinition {
    /// Name, e.g. `kPa`.
    pub name: String,
    /// Conversion factor from the unit.
    pub factor: f64,
    /// Conversion offset from the unit.
    pub offset: f64,
    /// FMI 3: whether the display value is the inverse, `display = 1 / (factor * value + offset)`.
    pub inverse: bool,
}

/// A `<Unit>` of `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDefinition {
    /// Name, e.g. `bar`.
    pub name: String,
    /// Its relation to the SI base units, if given.
    pub base_unit: Option<BaseUnitDefinition>,
    /// Alternative units for display.
    pub display_units: Vec<DisplayUnitDefinition>,
    /// 1-based line of the `<Unit>` element.
    pub line: usize,
    /// 1-based column of the `<Unit>` element.
    pub column: usize,
}

/// An item of an enumeration type.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationItem {
    /// Item name.
    pub name: String,
    /// Item value.
    pub value: i64,
    /// What the item means.
    pub description: Option<String>,
}

/// A type definition of `<TypeDefinitions>` (FMI 2 `SimpleType`, FMI 3 `Float64Type`, ...).
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDefinition {
    /// Name that variables give as `declaredType`.
    pub name: String,
    /// The value type it refines.
    pub ty: VariableType,
    /// What it is.
    pub description: Option<String>,
    /// Physical quantity, e.g. `Pressure`.
    pub quantity: Option<String>,
    /// Unit of variables of this type.
    pub unit: Option<String>,
    /// Preferred display unit.
    pub display_unit: Option<String>,
    /// Smallest allowed value.
    pub min: Option<f64>,
    /// Largest allowed value.
    pub max: Option<f64>,
    /// Nominal value (for scaling).
    pub nominal: Option<f64>,
    /// Items of an enumeration type.
    pub items: Vec<EnumerationItem>,
    /// 1-based line of the element.
    pub line: usize,
    /// 1-based column of the element.
    pub column: usize,
}

/// One `<Dimension>` of an FMI 3 array variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dimension {
    /// Fixed size of the dimension.
    pub start: Option<u64>,
    /// Value reference of the structural parameter or constant giving the size.
    pub value_reference: Option<u32>,
}

/// One variable of `<ModelVariables>`, with the attributes of its type merged in.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// Name, e.g. `valve.x`.
    pub name: String,
    /// Value reference (FMI 2: unique per base type; FMI 3: unique).
    pub value_reference: u32,
    /// What the variable is.
    pub description: Option<String>,
    /// Causality (FMI 3 `structuralParameter` is `Parameter` with [`Self::structural_parameter`]).
    pub causality: Causality,
    /// FMI 3: whether the causality is `structuralParameter`.
    pub structural_parameter: bool,
    /// Variability; where the attribute is absent, `continuous` for floats and `discrete` for
    /// other types (FMI 3's rule, also used for FMI 2, whose literal default `continuous` would
    /// make every non-Real variable without the attribute invalid).
    pub variability: Variability,
    /// The `initial` attribute as written (see [`Self::effective_initial`]).
    pub initial: Option<Initial>,
    /// Value type.
    pub ty: VariableType,
    /// Start value as written (FMI 3 arrays and several `<Start>` values: space-separated).
    pub start: Option<String>,
    /// Unit (the declared type's if the variable has none).
    pub unit: Option<String>,
    /// Display unit (the declared type's if the variable has none).
    pub display_unit: Option<String>,
    /// Smallest allowed value (the declared type's if the variable has none).
    pub min: Option<f64>,
    /// Largest allowed value (the declared type's if the variable has none).
    pub max: Option<f64>,
    /// Nominal value (the declared type's if the variable has none).
    pub nominal: Option<f64>,
    /// Physical quantity (the declared type's if the variable has none).
    pub quantity: Option<String>,
    /// Name of the type definition the variable refines.
    pub declared_type: Option<String>,
    /// For a state derivative: index into `variables` of the state it is the derivative of.
    pub derivative: Option<usize>,
    /// FMI 3: the dimensions of an array variable (empty for a scalar).
    pub dimensions: Vec<Dimension>,
    /// FMI 3: alias names of the variable.
    pub aliases: Vec<String>,
    /// 1-based line of the variable's element.
    pub line: usize,
    /// 1-based column of the variable's element.
    pub column: usize,
}

impl ScalarVariable {
    /// A variable with only its identity and kind set.
    fn new(name: String, value_reference: u32, ty: VariableType, pos: Pos) -> Self {
        ScalarVariable {
            name,
            value_reference,
            description: None,
            causality: Causality::Local,
            structural_parameter: false,
            variability: Variability::Continuous,
            initial: None,
            ty,
            start: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            nominal: None,
            quantity: None,
            declared_type: None,
            derivative: None,
            dimensions: Vec::new(),
            aliases: Vec::new(),
            line: pos.line,
            column: pos.column,
        }
    }

    /// The start value as a number: floats and integers as written, Boolean as 1/0.
    ///
    /// `None` when there is no start value, it is not a single value, or the type has no
    /// numeric value (String, Binary, Clock).
    pub fn start_f64(&self) -> Option<f64> {
        let text = self.start.as_deref()?.trim();
        match self.ty {
            VariableType::Boolean => common::parse_bool(text).map(|b| if b { 1.0 } else { 0.0 }),
            VariableType::String | VariableType::Binary | VariableType::Clock => None,
            ty if ty.is_float() => common::parse_f64(text),
            _ => text.parse::<i128>().ok().map(|i| i as f64),
        }
    }

    /// The `initial` attribute, or the default the standard gives for the causality and
    /// variability; inputs are `Exact` (their start value holds until they are set), the
    /// independent variable and invalid combinations `None`.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| check::default_initial(check::Caus::of(self), self.variability))
    }

    /// Whether this is an input.
    pub fn is_input(&self) -> bool {
        self.causality == Causality::Input
    }

    /// Whether this is an output.
    pub fn is_output(&self) -> bool {
        self.causality == Causality::Output
    }

    /// Whether this is a parameter (including FMI 3 structural parameters).
    pub fn is_parameter(&self) -> bool {
        self.causality == Causality::Parameter
    }
}

/// How an unknown depends on a known variable (`dependenciesKind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DependencyKind {
    /// FMI 3: no dependency (only for element-wise dependencies).
    Independent,
    /// A constant factor.
    Constant,
    /// A factor fixed after initialisation.
    Fixed,
    /// A factor that changes only when tunable parameters change.
    Tunable,
    /// A factor that changes only at events.
    Discrete,
    /// No particular structure.
    Dependent,
}

/// An unknown of `<ModelStructure>` and the variables it depends on.
#[derive(Debug, Clone, PartialEq)]
pub struct Dependency {
    /// Index into `variables` of the unknown.
    pub variable: usize,
    /// Indices into `variables` of what it depends on; `None`: it may depend on everything.
    pub dependencies: Option<Vec<usize>>,
    /// The kind of each dependency, if given.
    pub dependencies_kind: Option<Vec<DependencyKind>>,
    /// 1-based line of the element.
    pub line: usize,
    /// 1-based column of the element.
    pub column: usize,
}

/// Everything an importer needs from a `modelDescription.xml`, for FMI 2.0 and FMI 3.0 alike.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// The FMI version of the document.
    pub fmi_version: FmiVersion,
    /// `modelName`.
    pub model_name: String,
    /// `guid` (FMI 2) or `instantiationToken` (FMI 3).
    pub token: String,
    /// `description`.
    pub description: Option<String>,
    /// `version` of the model.
    pub version: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `copyright`.
    pub copyright: Option<String>,
    /// `license`.
    pub license: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`.
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention`: `flat` (the default) or `structured`.
    pub variable_naming_convention: String,
    /// FMI 2 `numberOfEventIndicators`.
    pub number_of_event_indicators: Option<u32>,
    /// The Co-Simulation interface, if the FMU has one.
    pub co_simulation: Option<CoSimulationCaps>,
    /// The modelIdentifier of the Model Exchange interface, if the FMU has one.
    pub model_exchange: Option<String>,
    /// FMI 3: the modelIdentifier of the Scheduled Execution interface, if the FMU has one.
    pub scheduled_execution: Option<String>,
    /// The default experiment, if given.
    pub default_experiment: Option<Experiment>,
    /// Log categories: name and description.
    pub log_categories: Vec<(String, Option<String>)>,
    /// Unit definitions.
    pub units: Vec<UnitDefinition>,
    /// Type definitions.
    pub type_definitions: Vec<TypeDefinition>,
    /// The variables in document order.
    pub variables: Vec<ScalarVariable>,
    /// The outputs and their dependencies.
    pub outputs: Vec<Dependency>,
    /// The state derivatives (FMI 2 `Derivatives`, FMI 3 `ContinuousStateDerivative`).
    pub derivatives: Vec<Dependency>,
    /// FMI 3: the clocked states.
    pub clocked_states: Vec<Dependency>,
    /// The unknowns of Initialization Mode.
    pub initial_unknowns: Vec<Dependency>,
    /// FMI 3: the event indicators.
    pub event_indicators: Vec<Dependency>,
}

impl ModelDescription {
    /// The variable with exactly this name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The index into `variables` of the variable with exactly this name.
    pub fn variable_index(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// The first variable with this value reference (FMI 2 aliases share one).
    pub fn variable_by_value_reference(&self, vr: u32) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The variable name closest to `name` by edit distance, for "did you mean" hints.
    ///
    /// Case differences count least; `None` when nothing is reasonably close. A name that
    /// exists is its own closest name.
    pub fn closest_name(&self, name: &str) -> Option<&str> {
        let wanted: Vec<char> = name.to_lowercase().chars().collect();
        let exact: Vec<char> = name.chars().collect();
        let limit = 2.max(wanted.len() / 3);
        let mut best: Option<(usize, usize, &str)> = None;
        for v in &self.variables {
            let lower: Vec<char> = v.name.to_lowercase().chars().collect();
            let d = edit_distance(&wanted, &lower);
            if d > limit || (d != 0 && d >= wanted.len()) {
                continue;
            }
            let tie = edit_distance(&exact, &v.name.chars().collect::<Vec<_>>());
            if best.is_none_or(|(bd, bt, _)| (d, tie) < (bd, bt)) {
                best = Some((d, tie, v.name.as_str()));
            }
        }
        best.map(|(_, _, n)| n)
    }

    /// The variables with causality input.
    pub fn inputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables.iter().filter(|v| v.is_input())
    }

    /// The variables with causality output.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables.iter().filter(|v| v.is_output())
    }

    /// The variables with causality parameter (including FMI 3 structural parameters).
    pub fn parameters(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.variables.iter().filter(|v| v.is_parameter())
    }

    /// The unit definition with this name.
    pub fn unit(&self, name: &str) -> Option<&UnitDefinition> {
        self.units.iter().find(|u| u.name == name)
    }

    /// The type definition with this name.
    pub fn type_definition(&self, name: &str) -> Option<&TypeDefinition> {
        self.type_definitions.iter().find(|t| t.name == name)
    }
}

/// Levenshtein distance between two character sequences.
fn edit_distance(a: &[char], b: &[char]) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitute = prev[j] + usize::from(ca != cb);
            cur[j + 1] = substitute.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// Reads an FMI 2.0 or FMI 3.0 `modelDescription.xml`; the first problem (in document order)
/// is the error.
pub fn read_model_description(xml: &str) -> Result<ModelDescription, ReadError> {
    parse(xml).map_err(|mut errors| {
        if errors.is_empty() {
            ReadError::nowhere("the document could not be read")
        } else {
            errors.swap_remove(0)
        }
    })
}

/// Every problem of a `modelDescription.xml`, in document order (empty if it is valid).
///
/// A document that is not well-formed, or whose structure is broken, yields one error: the
/// checks that need the content are not run.
pub fn check_model_description(xml: &str) -> Vec<ReadError> {
    parse(xml).err().unwrap_or_default()
}

/// The three stages: pre-pass, deserialisation and conversion, semantic checks.
fn parse(xml: &str) -> Result<ModelDescription, Vec<ReadError>> {
    let xml = xml.strip_prefix('\u{feff}').unwrap_or(xml);
    let doc = xml::scan(xml).map_err(|e| vec![e])?;
    let version = xml::check_structure(&doc).map_err(|e| vec![e])?;
    let mut diag = Diagnostics::default();
    let (mut md, facts) = match version {
        FmiVersion::Fmi2 => fmi2::read(xml, &doc, &mut diag),
        FmiVersion::Fmi3 => fmi3::read(xml, &doc, &mut diag),
    }
    .map_err(|e| vec![e])?;
    check::run(&mut md, &facts, &mut diag);
    let errors = diag.into_sorted();
    if errors.is_empty() {
        Ok(md)
    } else {
        Err(errors)
    }
}

#[cfg(test)]
mod tests;
