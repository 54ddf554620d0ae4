//! The data types of an FMU interface: what each variable is, its units and the FMU's defaults.

/// The scalar type of a variable (the subset of FMI types our models use).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// `fmi2Real` / `fmi3Float64`.
    Float64,
    /// `fmi2Integer` / `fmi3Int32`.
    Int32,
    /// `fmi2Boolean` / `fmi3Boolean`.
    Boolean,
}

/// How a variable is visible to the importer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Set by the user before (or, if tunable, during) the run.
    Parameter,
    /// Computed from parameters during initialisation.
    CalculatedParameter,
    /// Set by the environment at every communication point.
    Input,
    /// Computed by the model, read by the environment.
    Output,
    /// Internal value, readable for inspection.
    Local,
    /// The independent variable (time).
    Independent,
}

/// When a variable's value may change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialisation.
    Fixed,
    /// Changes only when set by the environment between steps.
    Tunable,
    /// Changes only at discrete instants.
    Discrete,
    /// May change continuously in time.
    Continuous,
}

/// How the start value of a variable is to be interpreted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// The start value is a guess for an iteration.
    Approx,
    /// The initial value is computed by the model.
    Calculated,
}

/// One scalar variable of an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `valve.x[3]`.
    pub name: String,
    /// Value reference: unique in the model, the variable's position in the table.
    pub value_reference: u32,
    /// One sentence saying what the variable is.
    pub description: String,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Explicit `initial` attribute, where the standard allows a choice.
    pub initial: Option<Initial>,
    /// Scalar type.
    pub ty: ScalarType,
    /// Start value (Int32 and Boolean stored exactly as f64: 0/1 for Boolean).
    pub start: Option<f64>,
    /// Unit name, one of the model's [`Unit`]s.
    pub unit: Option<String>,
    /// Preferred display unit, one of the unit's display units.
    pub display_unit: Option<String>,
    /// Smallest allowed value.
    pub min: Option<f64>,
    /// Largest allowed value.
    pub max: Option<f64>,
    /// For outputs: the value references of the inputs it depends on directly (empty: none).
    pub dependencies: Vec<u32>,
    /// For initial unknowns: the value references of the inputs and parameters its value at
    /// the end of initialisation depends on (empty: none).
    pub initial_dependencies: Vec<u32>,
}

impl Variable {
    fn new(name: &str, ty: ScalarType, causality: Causality, variability: Variability) -> Self {
        Variable {
            name: name.to_owned(),
            value_reference: 0,
            description: String::new(),
            causality,
            variability,
            initial: None,
            ty,
            start: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            dependencies: Vec::new(),
            initial_dependencies: Vec::new(),
        }
    }

    /// The independent variable `time`, in seconds.
    pub fn time() -> Self {
        Variable::new(
            "time",
            ScalarType::Float64,
            Causality::Independent,
            Variability::Continuous,
        )
        .unit("s")
        .describe("Simulation time")
    }

    /// A continuous Float64 input with its start value.
    pub fn input(name: &str, start: f64) -> Self {
        let mut v = Variable::new(
            name,
            ScalarType::Float64,
            Causality::Input,
            Variability::Continuous,
        );
        v.start = Some(start);
        v
    }

    /// A continuous Float64 output computed by the model.
    pub fn output(name: &str) -> Self {
        let mut v = Variable::new(
            name,
            ScalarType::Float64,
            Causality::Output,
            Variability::Continuous,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A discrete output of the given type computed by the model.
    pub fn discrete_output(name: &str, ty: ScalarType) -> Self {
        let mut v = Variable::new(name, ty, Causality::Output, Variability::Discrete);
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A fixed parameter of the given type with its start (default) value.
    pub fn parameter(name: &str, ty: ScalarType, start: f64) -> Self {
        let mut v = Variable::new(name, ty, Causality::Parameter, Variability::Fixed);
        v.initial = Some(Initial::Exact);
        v.start = Some(start);
        v
    }

    /// Sets the description.
    pub fn describe(mut self, text: &str) -> Self {
        self.description = text.to_owned();
        self
    }

    /// Sets the unit (and, when it is a different name, leaves the display unit unset).
    pub fn unit(mut self, unit: &str) -> Self {
        if !unit.is_empty() {
            self.unit = Some(unit.to_owned());
        }
        self
    }

    /// Sets the preferred display unit.
    pub fn display(mut self, display_unit: &str) -> Self {
        self.display_unit = Some(display_unit.to_owned());
        self
    }

    /// Sets the allowed range; infinite bounds are left out.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.min = min.is_finite().then_some(min);
        self.max = max.is_finite().then_some(max);
        self
    }

    /// Makes a parameter tunable (settable between steps).
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Renames the variable with a structured prefix, e.g. `plant.` + `inertia`.
    pub fn prefixed(mut self, prefix: &str) -> Self {
        self.name = format!("{prefix}{}", self.name);
        self
    }

    /// Whether the importer may set this variable.
    pub fn is_settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// Whether the value may be set after initialisation, between steps.
    pub fn settable_in_step_mode(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// Exponents of the SI base units and the conversion `SI = factor * value + offset`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    pub kg: i32,
    /// Exponent of metre.
    pub m: i32,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of ampere.
    pub a: i32,
    /// Exponent of radian.
    pub rad: i32,
    /// Factor to the SI unit.
    pub factor: f64,
}

/// A display unit: `display = factor * value + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    /// Name, e.g. `rad/s`.
    pub name: String,
    /// Conversion factor from the unit.
    pub factor: f64,
    /// Conversion offset from the unit.
    pub offset: f64,
}

/// A unit used by the model's variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// Name, e.g. `rev/min`.
    pub name: String,
    /// Its relation to the SI base units, if it has one.
    pub base: Option<BaseUnit>,
    /// Alternative units for display.
    pub display_units: Vec<DisplayUnit>,
}

impl Unit {
    /// A unit with a base-unit definition and no display units.
    pub fn new(name: &str, base: Option<BaseUnit>) -> Self {
        Unit {
            name: name.to_owned(),
            base,
            display_units: Vec::new(),
        }
    }

    /// Adds a display unit.
    pub fn display(mut self, name: &str, factor: f64, offset: f64) -> Self {
        self.display_units.push(DisplayUnit {
            name: name.to_owned(),
            factor,
            offset,
        });
        self
    }
}

/// The experiment an importer runs when it is told nothing else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Communication step, s.
    pub step_size: f64,
}

/// A log category the FMU declares and honours.
#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    /// Name passed to `SetDebugLogging`.
    pub name: String,
    /// What it logs.
    pub description: String,
}

/// The whole interface of one model: everything `modelDescription.xml` says about it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSpec {
    /// Model name and modelIdentifier (letters, digits and `_`).
    pub model_identifier: String,
    /// One line about the model.
    pub description: String,
    /// Model version.
    pub version: String,
    /// Variables; `variables[i].value_reference == i`.
    pub variables: Vec<Variable>,
    /// Units used by the variables.
    pub units: Vec<Unit>,
    /// Default experiment.
    pub default_experiment: DefaultExperiment,
    /// Log categories.
    pub log_categories: Vec<LogCategory>,
}

impl ModelSpec {
    /// Builds a spec, numbering the variables' value references by their position.
    pub fn new(
        model_identifier: &str,
        description: &str,
        mut variables: Vec<Variable>,
        units: Vec<Unit>,
        default_experiment: DefaultExperiment,
        log_categories: Vec<LogCategory>,
    ) -> Self {
        for (i, v) in variables.iter_mut().enumerate() {
            v.value_reference = u32::try_from(i).expect("fewer than 2^32 variables");
        }
        ModelSpec {
            model_identifier: model_identifier.to_owned(),
            description: description.to_owned(),
            version: env!("CARGO_PKG_VERSION").to_owned(),
            variables,
            units,
            default_experiment,
            log_categories,
        }
    }

    /// The variable with this value reference.
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    /// The value reference of the variable with this name.
    /// Declares what the initial unknown `output` depends on at the end of initialisation
    /// (inputs and parameters by name). Panics on an unknown name: specs are built once, from
    /// constant tables, and the models' tests build every spec.
    pub fn depends_at_start(mut self, output: &str, knowns: &[&str]) -> ModelSpec {
        let vrs: Vec<u32> = knowns
            .iter()
            .map(|k| {
                self.value_reference(k)
                    .unwrap_or_else(|| panic!("{}: no variable `{k}`", self.model_identifier))
            })
            .collect();
        let o = self
            .value_reference(output)
            .unwrap_or_else(|| panic!("{}: no variable `{output}`", self.model_identifier));
        self.variables[o as usize].initial_dependencies = vrs;
        self
    }

    /// The value reference of the variable named `name`.
    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
    }

    /// Start values of every variable (NaN where none), indexed by value reference.
    pub fn start_values(&self) -> Vec<f64> {
        self.variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
            .collect()
    }

    /// The GUID / instantiation token derived from the interface.
    pub fn token(&self) -> String {
        crate::interface_token(self)
    }
}
