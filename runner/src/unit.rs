//! The `Unit` contract the master steps: anything with typed ports that advances in time.
//! [`FmuUnit`] implements it for an imported FMU, co-simulation or model exchange (then the
//! runner's solver integrates it between communication points); the hardware adapter
//! (`crate::hardware::HardwareUnit`) takes a unit's place without touching the master.
//!
//! Ports are scalars: an FMI 3 array variable `x` with dimensions 2 x 3 becomes the element
//! ports `x[1,1]`, `x[1,2]`, ... `x[2,3]` (1-based, row-major, as FMI 3 stores arrays), so
//! arrays connect element-wise; [`array_elements`] finds the elements of an array by its name.
//! Numeric values cross the master as `f64`: exact for every FMI type except 64-bit integers
//! beyond 2^53 in magnitude.

use crate::import::{Fmu, ImportError, Instance, Interface, Log, Logging, StepOutcome};
use crate::me::{MeDriver, SolverOptions};
use model_description::{Causality, FmiVersion, ScalarVariable, VariableType};
use std::sync::Arc;

/// The type of a port's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum PortType {
    /// Float32.
    Float32,
    /// Float64 / Real.
    Float64,
    /// Int8.
    Int8,
    /// UInt8.
    UInt8,
    /// Int16.
    Int16,
    /// UInt16.
    UInt16,
    /// Int32 / Integer (and FMI 2 enumerations).
    Int32,
    /// UInt32.
    UInt32,
    /// Int64 (and FMI 3 enumerations).
    Int64,
    /// UInt64.
    UInt64,
    /// Boolean.
    Boolean,
    /// String.
    String,
    /// Binary (bytes; written as hex in files).
    Binary,
}

impl PortType {
    /// Whether values are numbers (everything but String and Binary).
    pub fn is_numeric(self) -> bool {
        !matches!(self, PortType::String | PortType::Binary)
    }

    /// The inclusive range of an integer type, `None` for the others.
    pub fn integer_range(self) -> Option<(f64, f64)> {
        Some(match self {
            PortType::Int8 => (i8::MIN as f64, i8::MAX as f64),
            PortType::UInt8 => (0.0, u8::MAX as f64),
            PortType::Int16 => (i16::MIN as f64, i16::MAX as f64),
            PortType::UInt16 => (0.0, u16::MAX as f64),
            PortType::Int32 => (i32::MIN as f64, i32::MAX as f64),
            PortType::UInt32 => (0.0, u32::MAX as f64),
            PortType::Int64 => (i64::MIN as f64, i64::MAX as f64),
            PortType::UInt64 => (0.0, u64::MAX as f64),
            _ => return None,
        })
    }

    /// Parses a value of this type from text: numbers as written (integers whole and in
    /// range), Booleans `true`/`false`/`1`/`0`, Strings as they are, Binary as hex.
    pub fn parse(self, text: &str) -> Result<Value, String> {
        let text = text.trim();
        match self {
            PortType::String => Ok(Value::Text(text.to_owned())),
            PortType::Binary => {
                hex_decode(text)?;
                Ok(Value::Text(text.to_owned()))
            }
            PortType::Boolean => match text {
                "true" | "True" => Ok(Value::Number(1.0)),
                "false" | "False" => Ok(Value::Number(0.0)),
                // As numbers (FMPy's CSV files write 0.0 / 1.0): 0 or 1 only.
                _ => match text.parse::<f64>() {
                    Ok(x) if x == 0.0 || x == 1.0 => Ok(Value::Number(x)),
                    _ => Err(format!(
                        "`{text}` is not a Boolean: write true or false (or 1 or 0)"
                    )),
                },
            },
            _ => {
                let x: f64 = text
                    .parse()
                    .map_err(|_| format!("`{text}` is not a number"))?;
                self.check_number(x).map(Value::Number)
            }
        }
    }

    /// `x` if it is a value of this numeric type (whole and in range for integers).
    pub fn check_number(self, x: f64) -> Result<f64, String> {
        if let Some((lo, hi)) = self
            .integer_range()
            .filter(|(lo, hi)| x.fract() != 0.0 || !(*lo..=*hi).contains(&x))
        {
            let article = if matches!(
                self,
                PortType::Int8 | PortType::Int16 | PortType::Int32 | PortType::Int64
            ) {
                "an"
            } else {
                "a"
            };
            return Err(format!(
                "{x} is not {article} {self:?} value (a whole number from {lo} to {hi})"
            ));
        }
        if self == PortType::Float32 && x.is_finite() && x.abs() > f32::MAX as f64 {
            return Err(format!("{x} is beyond the range of Float32"));
        }
        Ok(x)
    }
}

/// Decodes hex text (two digits per byte, an optional `0x` prefix) into bytes.
pub fn hex_decode(text: &str) -> Result<Vec<u8>, String> {
    let digits = text.strip_prefix("0x").unwrap_or(text);
    if !digits.len().is_multiple_of(2) {
        return Err(format!(
            "`{text}` is not hex bytes: an odd number of digits"
        ));
    }
    (0..digits.len())
        .step_by(2)
        .map(|i| {
            u8::from_str_radix(&digits[i..i + 2], 16)
                .map_err(|_| format!("`{text}` is not hex bytes (two digits 0-9 a-f per byte)"))
        })
        .collect()
}

/// Encodes bytes as lowercase hex.
pub fn hex_encode(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Whether a port is read, written, or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Direction {
    /// Set by the master every step.
    Input,
    /// Read by the master every step.
    Output,
    /// Set once before initialisation.
    Parameter,
    /// Readable, neither input nor output (locals, calculated parameters, time).
    Other,
}

/// One variable of a unit as the master sees it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Port {
    /// Variable name.
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Value type.
    pub ty: PortType,
    /// Direction.
    pub direction: Direction,
    /// Whether the variable changes only at discrete instants (inputs are then held, not interpolated).
    pub discrete: bool,
    /// Start value as text, if any.
    pub start: Option<String>,
    /// Unit of the value, if any.
    pub unit: Option<String>,
    /// Smallest value the unit accepts (the modelDescription's `min`), if declared.
    pub min: Option<f64>,
    /// Largest value the unit accepts (the modelDescription's `max`), if declared.
    pub max: Option<f64>,
}

impl Port {
    /// Why the port cannot take `value`, if it cannot: outside the declared `min`/`max`, not a
    /// whole number in range for an integer type, not 0/1 for a Boolean, not finite for a
    /// float, or beyond Float32's range (the checks an FMU's set call makes, made before the
    /// run instead). An array's element ports carry the array's `min`/`max`.
    pub fn refuses(&self, value: f64) -> Option<String> {
        // Called at every grid point of a stimulus: nothing is allocated unless it refuses.
        let unit = || {
            self.unit
                .as_deref()
                .map(|u| format!(" {u}"))
                .unwrap_or_default()
        };
        match self.ty {
            PortType::Boolean if value != 0.0 && value != 1.0 => {
                return Some(format!("{value} is not a Boolean value (true or false)"));
            }
            PortType::Float32 | PortType::Float64 if !value.is_finite() => {
                return Some(format!("{value} is not a finite number"));
            }
            PortType::String | PortType::Binary => {
                return Some(format!(
                    "{value} is a number; `{}` is a {:?}",
                    self.name, self.ty
                ));
            }
            ty => {
                if let Err(why) = ty.check_number(value) {
                    return Some(why);
                }
            }
        }
        if let Some(min) = self.min
            && value < min
        {
            let unit = unit();
            return Some(format!(
                "{value}{unit} is below the min {min}{unit} declared for `{}`",
                self.name
            ));
        }
        if let Some(max) = self.max
            && value > max
        {
            let unit = unit();
            return Some(format!(
                "{value}{unit} is above the max {max}{unit} declared for `{}`",
                self.name
            ));
        }
        None
    }
}

/// Why the FMI 3 structural parameter `name` of `fmu` cannot take `n`, if it cannot: beyond
/// its type or its declared `min`/`max` (checked before the unit is created: it sizes arrays).
pub fn structural_refuses(fmu: &Fmu, name: &str, n: u64) -> Option<String> {
    let v = fmu.description.variable(name)?;
    let port = Port {
        name: v.name.clone(),
        vr: v.value_reference,
        ty: port_type(v.ty, true)?,
        direction: Direction::Parameter,
        discrete: true,
        start: v.start.clone(),
        unit: v.unit.clone(),
        min: v.min,
        max: v.max,
    };
    port.refuses(n as f64)
}

/// The element ports of the array variable `name` (`name[1]`, `name[1,2]`, ...) in order.
pub fn array_elements(ports: &[Port], name: &str) -> Vec<usize> {
    let prefix = format!("{name}[");
    (0..ports.len())
        .filter(|&i| ports[i].name.starts_with(&prefix) && ports[i].name.ends_with(']'))
        .collect()
}

/// A value to set before initialisation.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Number (any numeric type; Boolean 0/1).
    Number(f64),
    /// Text (String; Binary as hex).
    Text(String),
}

/// Why a unit failed.
#[derive(Debug, thiserror::Error)]
pub enum UnitError {
    /// An FMI call failed.
    #[error(transparent)]
    Fmu(#[from] ImportError),
    /// Anything else, said in words.
    #[error("{0}")]
    Other(String),
}

/// What the master needs of a unit.
pub trait Unit {
    /// The unit's name in the scenario.
    fn name(&self) -> &str;
    /// Every variable the master may connect, set, or record.
    fn ports(&self) -> &[Port];
    /// The input ports an output port depends on directly (within the same instant).
    fn feedthrough(&self, output: usize) -> Vec<usize>;
    /// Sets parameters and start values, then enters initialisation mode at `start`.
    fn enter_initialization(
        &mut self,
        start: f64,
        stop: Option<f64>,
        values: &[(usize, Value)],
    ) -> Result<(), UnitError>;
    /// Leaves initialisation into stepping.
    fn exit_initialization(&mut self) -> Result<(), UnitError>;
    /// Writes numeric ports (ports' indices, values as f64: integers exact, Boolean 0/1).
    fn set_numbers(&mut self, ports: &[usize], values: &[f64]) -> Result<(), UnitError>;
    /// Reads numeric ports into `out`.
    fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError>;
    /// Reads String ports (Binary ports as hex).
    fn get_texts(&mut self, ports: &[usize]) -> Result<Vec<String>, UnitError>;
    /// Advances from `t` by `h`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, UnitError>;
    /// Ends the run.
    fn terminate(&mut self) -> Result<(), UnitError>;
    /// Ports recorded even when `[record]` lists others (the hardware adapter's per-cycle
    /// timing columns).
    fn always_recorded(&self) -> Vec<usize> {
        Vec::new()
    }
    /// What the unit adds to the summary after the run (the hardware adapter's timing, faults
    /// and safe state); None for a plain FMU.
    fn report(&mut self) -> Option<UnitReport> {
        None
    }
}

/// A unit's own account of a run, for summary.json.
#[derive(Debug, Clone, serde::Serialize)]
pub struct UnitReport {
    /// The unit.
    pub unit: String,
    /// False when the unit stopped the run on a fault or a stop signal: its rows are then not
    /// an experiment's result.
    pub valid: bool,
    /// Why it is not valid.
    pub reason: Option<String>,
    /// Scenario time of the stop, s.
    pub time: Option<f64>,
    /// Everything else the unit records (timing, requests, safe state).
    pub details: serde_json::Value,
}

/// Where a port's value lives: its variable's value reference and element.
#[derive(Debug, Clone, Copy)]
struct Element {
    /// Index of the variable in the model description.
    variable: usize,
    /// Element index within the variable (0 for a scalar).
    index: usize,
    /// Elements of the variable.
    count: usize,
}

/// Ports of one type from a caller's list, for one bulk call per type.
#[derive(Debug)]
struct Group {
    ty: PortType,
    /// Positions in the caller's list.
    positions: Vec<usize>,
    /// The distinct value references, in first-seen order.
    vrs: Vec<u32>,
    /// Per value reference: where its elements start among the values.
    starts: Vec<usize>,
    /// Per position: index into the values of all elements of `vrs`.
    offsets: Vec<usize>,
    /// Elements of all of `vrs`.
    n_values: usize,
    /// Whether the positions cover every element (a set then needs no read-back).
    complete: bool,
}

/// A port list split into groups, with the all-scalar-Float64 case passed straight through.
#[derive(Debug)]
struct Groups {
    groups: Vec<Group>,
    /// One Float64 group of scalars in list order: values go straight through.
    direct: bool,
}

/// Options for an imported unit.
#[derive(Debug, Clone, Default)]
pub struct UnitOptions {
    /// FMI 3 structural parameters to set in Configuration Mode (they fix array sizes).
    pub structural: Vec<(String, u64)>,
    /// The solver, for model exchange.
    pub solver: SolverOptions,
}

/// An imported FMU as a unit.
pub struct FmuUnit {
    name: String,
    ports: Vec<Port>,
    elements: Vec<Element>,
    /// For each port that is an output: indices of the ports it depends on (None: all inputs).
    dependencies: Vec<Option<Vec<usize>>>,
    instance: Instance,
    /// Value reference per variable of the model description.
    variable_vrs: Vec<u32>,
    scratch: Vec<f64>,
    scratch_i32: Vec<i32>,
    scratch_bool: Vec<bool>,
    cache: Vec<(Vec<usize>, Groups)>,
    me: Option<MeDriver>,
    start_time: f64,
}

fn port_type(ty: VariableType, fmi3: bool) -> Option<PortType> {
    Some(match ty {
        VariableType::Float32 => PortType::Float32,
        VariableType::Float64 => PortType::Float64,
        VariableType::Int8 => PortType::Int8,
        VariableType::UInt8 => PortType::UInt8,
        VariableType::Int16 => PortType::Int16,
        VariableType::UInt16 => PortType::UInt16,
        VariableType::Int32 => PortType::Int32,
        VariableType::UInt32 => PortType::UInt32,
        VariableType::Int64 => PortType::Int64,
        VariableType::UInt64 => PortType::UInt64,
        VariableType::Enumeration if fmi3 => PortType::Int64,
        VariableType::Enumeration => PortType::Int32,
        VariableType::Boolean => PortType::Boolean,
        VariableType::String => PortType::String,
        VariableType::Binary => PortType::Binary,
        VariableType::Clock => return None,
    })
}

/// The sizes of a variable's dimensions: fixed, or a structural parameter's value (given in
/// `structural`, else its start value).
fn dimensions(
    fmu: &Fmu,
    v: &ScalarVariable,
    structural: &[(String, u64)],
) -> Result<Vec<usize>, UnitError> {
    let d = &fmu.description;
    v.dimensions
        .iter()
        .map(|dim| {
            if let Some(n) = dim.start {
                return Ok(n as usize);
            }
            let vr = dim.value_reference.unwrap_or(u32::MAX);
            let p = d.variable_by_value_reference(vr).ok_or_else(|| {
                UnitError::Other(format!(
                    "{}: a dimension refers to value reference {vr}",
                    v.name
                ))
            })?;
            if let Some((_, n)) = structural.iter().find(|(name, _)| *name == p.name) {
                return Ok(*n as usize);
            }
            p.start_f64()
                .filter(|x| *x >= 0.0 && x.fract() == 0.0)
                .map(|x| x as usize)
                .ok_or_else(|| {
                    UnitError::Other(format!(
                        "{}: its size `{}` has no start value",
                        v.name, p.name
                    ))
                })
        })
        .collect()
}

/// `name[i,j]` for element `k` (row-major) of an array with these dimensions.
fn element_name(name: &str, dims: &[usize], mut k: usize) -> String {
    let mut index = vec![0; dims.len()];
    for (i, &n) in dims.iter().enumerate().rev() {
        index[i] = k % n.max(1) + 1;
        k /= n.max(1);
    }
    let list: Vec<String> = index.iter().map(|i| i.to_string()).collect();
    format!("{name}[{}]", list.join(","))
}

impl FmuUnit {
    /// Instantiates `fmu` as the unit `name`, with the FMU's logging on for the categories
    /// `logging` asks for (`loggingOn`, then `SetDebugLogging` with the categories).
    pub fn new(
        fmu: &Fmu,
        name: &str,
        log: Arc<Log>,
        logging: &Logging,
    ) -> Result<FmuUnit, UnitError> {
        FmuUnit::with_options(fmu, name, log, logging, &UnitOptions::default())
    }

    /// Instantiates `fmu` as the unit `name` with structural parameters and solver options,
    /// the FMU's logging as for [`FmuUnit::new`].
    pub fn with_options(
        fmu: &Fmu,
        name: &str,
        log: Arc<Log>,
        logging: &Logging,
        options: &UnitOptions,
    ) -> Result<FmuUnit, UnitError> {
        let categories = logging.categories(fmu).map_err(UnitError::Other)?;
        let d = &fmu.description;
        let fmi3 = d.fmi_version == FmiVersion::Fmi3;
        let mut ports = Vec::new();
        let mut elements = Vec::new();
        let mut ports_of: Vec<Vec<usize>> = vec![Vec::new(); d.variables.len()];
        for (i, v) in d.variables.iter().enumerate() {
            let Some(ty) = port_type(v.ty, fmi3) else {
                continue;
            };
            let direction = match v.causality {
                Causality::Input => Direction::Input,
                Causality::Output => Direction::Output,
                Causality::Parameter => Direction::Parameter,
                _ => Direction::Other,
            };
            let dims = dimensions(fmu, v, &options.structural)?;
            let count: usize = dims.iter().product();
            if !ty.is_numeric() && count != 1 {
                // Arrays of strings and binaries are not exchanged.
                continue;
            }
            let starts: Vec<&str> = match (&v.start, dims.is_empty()) {
                (Some(s), false) => s.split_ascii_whitespace().collect(),
                _ => Vec::new(),
            };
            for k in 0..count {
                ports_of[i].push(ports.len());
                elements.push(Element {
                    variable: i,
                    index: k,
                    count,
                });
                ports.push(Port {
                    name: if dims.is_empty() {
                        v.name.clone()
                    } else {
                        element_name(&v.name, &dims, k)
                    },
                    vr: v.value_reference,
                    ty,
                    direction,
                    discrete: v.variability != model_description::Variability::Continuous,
                    start: if dims.is_empty() {
                        v.start.clone()
                    } else {
                        starts.get(k).map(|s| (*s).to_owned())
                    },
                    unit: v.unit.clone(),
                    min: v.min,
                    max: v.max,
                });
            }
        }
        let mut dependencies = vec![None; ports.len()];
        for o in &d.outputs {
            let deps = o.dependencies.as_ref().map(|deps| {
                deps.iter()
                    .flat_map(|&v| ports_of.get(v).cloned().unwrap_or_default())
                    .collect::<Vec<usize>>()
            });
            for &p in ports_of.get(o.variable).map(Vec::as_slice).unwrap_or(&[]) {
                dependencies[p] = deps.clone();
            }
        }
        let mut instance = fmu.instantiate(name, log, categories.is_some())?;
        if let Some(list) = categories.as_ref().filter(|l| !l.is_empty()) {
            // Off first, then the list on: FMUs differ on whether naming categories turns
            // the others off (the standard says only the named ones log).
            instance.set_debug_logging(false, &[])?;
            instance.set_debug_logging(true, list)?;
        }
        if !options.structural.is_empty() {
            apply_structural(fmu, &mut instance, &options.structural)?;
        }
        let me = (fmu.interface == Interface::Me)
            .then(|| MeDriver::new(fmu, &options.solver))
            .transpose()
            .map_err(UnitError::Other)?;
        Ok(FmuUnit {
            name: name.to_owned(),
            ports,
            elements,
            dependencies,
            instance,
            variable_vrs: d.variables.iter().map(|v| v.value_reference).collect(),
            scratch: Vec::new(),
            scratch_i32: Vec::new(),
            scratch_bool: Vec::new(),
            cache: Vec::new(),
            me,
            start_time: 0.0,
        })
    }

    /// The instance (for tests and the model-exchange driver).
    pub fn instance(&mut self) -> &mut Instance {
        &mut self.instance
    }

    /// What the model-exchange solver did, for a model-exchange unit.
    pub fn me_stats(&self) -> Option<crate::me::MeStats> {
        self.me.as_ref().map(MeDriver::stats)
    }

    /// The index of a port list's groups in the cache (the master asks for the same lists
    /// every step, so this is a short search after the first call).
    fn groups(&mut self, ports: &[usize]) -> usize {
        // An element loop, not `==`: the lists are a few ports long, and a call to memcmp per
        // list per step costs more than the comparison itself.
        let same = |k: &[usize]| k.len() == ports.len() && k.iter().zip(ports).all(|(a, b)| a == b);
        if let Some(i) = self.cache.iter().position(|(k, _)| same(k)) {
            return i;
        }
        let mut groups: Vec<Group> = Vec::new();
        for (position, &p) in ports.iter().enumerate() {
            let ty = self.ports[p].ty;
            if !ty.is_numeric() {
                continue; // the master passes only numeric ports here
            }
            let e = self.elements[p];
            let g = match groups.iter().position(|g| g.ty == ty) {
                Some(g) => &mut groups[g],
                None => {
                    groups.push(Group {
                        ty,
                        positions: Vec::new(),
                        vrs: Vec::new(),
                        starts: Vec::new(),
                        offsets: Vec::new(),
                        n_values: 0,
                        complete: true,
                    });
                    groups.last_mut().expect("just pushed")
                }
            };
            let vr = self.variable_vrs[e.variable];
            // Where this variable's elements start among the group's values.
            let start = match g.vrs.iter().position(|&v| v == vr) {
                Some(k) => g.starts[k],
                None => {
                    g.vrs.push(vr);
                    g.starts.push(g.n_values);
                    g.n_values += e.count;
                    g.n_values - e.count
                }
            };
            g.positions.push(position);
            g.offsets.push(start + e.index);
        }
        for g in &mut groups {
            let mut covered = g.offsets.clone();
            covered.sort_unstable();
            covered.dedup();
            g.complete = covered.len() == g.n_values;
        }
        let direct = groups.len() == 1
            && groups[0].ty == PortType::Float64
            && groups[0].n_values == ports.len()
            && groups[0].offsets.iter().enumerate().all(|(i, &o)| o == i)
            && groups[0].positions.iter().enumerate().all(|(i, &p)| p == i);
        self.cache.push((ports.to_vec(), Groups { groups, direct }));
        self.cache.len() - 1
    }

    /// Reads every element of a group's variables into `out` (as f64).
    fn read_group(&mut self, g: usize, c: usize, out: &mut Vec<f64>) -> Result<(), UnitError> {
        let group = &self.cache[c].1.groups[g];
        let (vrs, n) = (&group.vrs, group.n_values);
        out.clear();
        out.resize(n, 0.0);
        macro_rules! via {
            ($t:ty) => {{
                let mut tmp = vec![<$t>::default(); n];
                self.instance.get3::<$t>(vrs, &mut tmp)?;
                for (o, v) in out.iter_mut().zip(tmp) {
                    *o = v as f64;
                }
            }};
        }
        match group.ty {
            PortType::Float64 => self.instance.get_f64(vrs, out)?,
            PortType::Int32 => {
                self.scratch_i32.resize(n, 0);
                self.instance.get_i32(vrs, &mut self.scratch_i32)?;
                for (o, &v) in out.iter_mut().zip(&self.scratch_i32) {
                    *o = f64::from(v);
                }
            }
            PortType::Boolean => {
                self.scratch_bool.resize(n, false);
                self.instance.get_bool(vrs, &mut self.scratch_bool)?;
                for (o, &v) in out.iter_mut().zip(&self.scratch_bool) {
                    *o = if v { 1.0 } else { 0.0 };
                }
            }
            PortType::Float32 => via!(f32),
            PortType::Int8 => via!(i8),
            PortType::UInt8 => via!(u8),
            PortType::Int16 => via!(i16),
            PortType::UInt16 => via!(u16),
            PortType::UInt32 => via!(u32),
            PortType::Int64 => via!(i64),
            PortType::UInt64 => via!(u64),
            PortType::String | PortType::Binary => {}
        }
        Ok(())
    }

    /// Writes every element of a group's variables from `values` (as f64).
    fn write_group(&mut self, ty: PortType, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        macro_rules! via {
            ($t:ty) => {{
                let tmp: Vec<$t> = values.iter().map(|&x| x as $t).collect();
                self.instance.set3::<$t>(vrs, &tmp)?;
            }};
        }
        match ty {
            PortType::Float64 => self.instance.set_f64(vrs, values)?,
            PortType::Int32 => {
                self.scratch_i32.clear();
                self.scratch_i32.extend(values.iter().map(|&x| x as i32));
                self.instance.set_i32(vrs, &self.scratch_i32)?;
            }
            PortType::Boolean => {
                self.scratch_bool.clear();
                self.scratch_bool.extend(values.iter().map(|&x| x != 0.0));
                self.instance.set_bool(vrs, &self.scratch_bool)?;
            }
            PortType::Float32 => via!(f32),
            PortType::Int8 => via!(i8),
            PortType::UInt8 => via!(u8),
            PortType::Int16 => via!(i16),
            PortType::UInt16 => via!(u16),
            PortType::UInt32 => via!(u32),
            PortType::Int64 => via!(i64),
            PortType::UInt64 => via!(u64),
            PortType::String | PortType::Binary => {}
        }
        Ok(())
    }

    /// Writes String and Binary ports (Binary values as hex).
    pub fn set_texts(&mut self, ports: &[usize], values: &[&str]) -> Result<(), UnitError> {
        for (&p, &text) in ports.iter().zip(values) {
            let port = &self.ports[p];
            let vr = [port.vr];
            match port.ty {
                PortType::String => self.instance.set_string(&vr, &[text])?,
                PortType::Binary => {
                    let bytes = hex_decode(text)
                        .map_err(|e| UnitError::Other(format!("{}: {e}", port.name)))?;
                    self.instance.set_binary(&vr, &[&bytes])?
                }
                ty => {
                    return Err(UnitError::Other(format!(
                        "{}: a {ty:?} port takes numbers, not text",
                        port.name
                    )));
                }
            }
        }
        Ok(())
    }

    /// Sets start values: text ports one by one, numeric ports grouped by variable (an array
    /// is set whole, its other elements at their start values).
    fn set_start_values(&mut self, values: &[(usize, Value)]) -> Result<(), UnitError> {
        let mut numeric: Vec<(usize, f64)> = Vec::new();
        for (port, value) in values {
            let p = &self.ports[*port];
            match (p.ty.is_numeric(), value) {
                (false, Value::Text(s)) => self.set_texts(&[*port], &[s])?,
                (true, Value::Number(x)) => numeric.push((*port, *x)),
                (_, v) => {
                    return Err(UnitError::Other(format!(
                        "{}.{}: a {:?} variable cannot take {v:?}",
                        self.name, p.name, p.ty
                    )));
                }
            }
        }
        // One set per variable: scalars as given, arrays with their other elements at start.
        let mut done = vec![false; numeric.len()];
        for i in 0..numeric.len() {
            if done[i] {
                continue;
            }
            let e = self.elements[numeric[i].0];
            let ty = self.ports[numeric[i].0].ty;
            let first = numeric[i].0 - e.index;
            let mut all: Vec<f64> = (0..e.count)
                .map(|k| {
                    self.ports[first + k]
                        .start
                        .as_deref()
                        .and_then(|s| match ty.parse(s) {
                            Ok(Value::Number(x)) => Some(x),
                            _ => None,
                        })
                        .unwrap_or(0.0)
                })
                .collect();
            for j in i..numeric.len() {
                let ej = self.elements[numeric[j].0];
                if ej.variable == e.variable {
                    all[ej.index] = numeric[j].1;
                    done[j] = true;
                }
            }
            let vr = [self.variable_vrs[e.variable]];
            self.write_group(ty, &vr, &all)?;
        }
        Ok(())
    }
}

/// Sets FMI 3 structural parameters in Configuration Mode.
fn apply_structural(
    fmu: &Fmu,
    instance: &mut Instance,
    structural: &[(String, u64)],
) -> Result<(), UnitError> {
    instance.configuration_mode(true)?;
    for (name, value) in structural {
        let v = fmu.description.variable(name).ok_or_else(|| {
            UnitError::Other(format!("the FMU has no structural parameter `{name}`"))
        })?;
        let vr = [v.value_reference];
        match v.ty {
            VariableType::UInt64 => instance.set3::<u64>(&vr, &[*value])?,
            VariableType::Int64 => instance.set3::<i64>(&vr, &[*value as i64])?,
            VariableType::UInt32 => instance.set3::<u32>(&vr, &[*value as u32])?,
            VariableType::Int32 => instance.set3::<i32>(&vr, &[*value as i32])?,
            ty => {
                return Err(UnitError::Other(format!(
                    "`{name}` is a {ty}: structural parameters that size arrays are integers"
                )));
            }
        }
    }
    instance.configuration_mode(false)?;
    Ok(())
}

impl Unit for FmuUnit {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> &[Port] {
        &self.ports
    }

    fn feedthrough(&self, output: usize) -> Vec<usize> {
        let inputs = || {
            (0..self.ports.len())
                .filter(|&i| self.ports[i].direction == Direction::Input)
                .collect()
        };
        match self.dependencies.get(output) {
            Some(Some(deps)) => deps
                .iter()
                .copied()
                .filter(|&i| self.ports[i].direction == Direction::Input)
                .collect(),
            _ => inputs(),
        }
    }

    fn enter_initialization(
        &mut self,
        start: f64,
        stop: Option<f64>,
        values: &[(usize, Value)],
    ) -> Result<(), UnitError> {
        self.set_start_values(values)?;
        self.start_time = start;
        let tolerance = self.me.as_ref().map(|m| m.tolerance());
        self.instance.setup_experiment(start, stop, tolerance)?;
        self.instance.enter_initialization_mode()?;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.instance.exit_initialization_mode()?;
        if let Some(me) = &mut self.me {
            me.start(&mut self.instance, self.start_time)?;
        }
        Ok(())
    }

    fn set_numbers(&mut self, ports: &[usize], values: &[f64]) -> Result<(), UnitError> {
        let c = self.groups(ports);
        let g = &self.cache[c].1;
        if g.direct {
            self.instance.set_f64(&g.groups[0].vrs, values)?;
            return Ok(());
        }
        let mut buffer = std::mem::take(&mut self.scratch);
        for g in 0..self.cache[c].1.groups.len() {
            let complete = self.cache[c].1.groups[g].complete;
            if complete {
                let group = &self.cache[c].1.groups[g];
                buffer.clear();
                buffer.resize(group.n_values, 0.0);
            } else {
                self.read_group(g, c, &mut buffer)?;
            }
            let group = &self.cache[c].1.groups[g];
            for (&position, &offset) in group.positions.iter().zip(&group.offsets) {
                buffer[offset] = values[position];
            }
            let (ty, vrs) = (group.ty, group.vrs.clone());
            self.write_group(ty, &vrs, &buffer)?;
        }
        self.scratch = buffer;
        Ok(())
    }

    fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError> {
        let c = self.groups(ports);
        let g = &self.cache[c].1;
        if g.direct {
            self.instance.get_f64(&g.groups[0].vrs, out)?;
            return Ok(());
        }
        let mut buffer = std::mem::take(&mut self.scratch);
        for g in 0..self.cache[c].1.groups.len() {
            self.read_group(g, c, &mut buffer)?;
            let group = &self.cache[c].1.groups[g];
            for (&position, &offset) in group.positions.iter().zip(&group.offsets) {
                out[position] = buffer[offset];
            }
        }
        self.scratch = buffer;
        Ok(())
    }

    fn get_texts(&mut self, ports: &[usize]) -> Result<Vec<String>, UnitError> {
        let mut texts = Vec::with_capacity(ports.len());
        for &p in ports {
            let vr = [self.ports[p].vr];
            match self.ports[p].ty {
                PortType::Binary => {
                    let bytes = self.instance.get_binary(&vr)?;
                    texts.push(hex_encode(&bytes[0]));
                }
                _ => texts.extend(self.instance.get_string(&vr)?),
            }
        }
        Ok(texts)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, UnitError> {
        match &mut self.me {
            Some(me) => me.advance(&mut self.instance, t, t + h),
            None => Ok(self.instance.do_step(t, h)?),
        }
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        Ok(self.instance.terminate()?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_names_are_one_based_and_row_major() {
        assert_eq!(element_name("x", &[3], 0), "x[1]");
        assert_eq!(element_name("x", &[2, 3], 4), "x[2,2]");
        assert_eq!(element_name("x", &[2, 3], 5), "x[2,3]");
    }

    #[test]
    fn values_parse_by_type() {
        assert_eq!(PortType::UInt8.parse("255"), Ok(Value::Number(255.0)));
        assert!(PortType::UInt8.parse("256").is_err());
        assert!(PortType::Int32.parse("1.5").is_err());
        assert_eq!(PortType::Boolean.parse("true"), Ok(Value::Number(1.0)));
        assert_eq!(PortType::Boolean.parse("0.0"), Ok(Value::Number(0.0)));
        assert!(PortType::Boolean.parse("0.5").is_err());
        assert_eq!(hex_decode("0a1B"), Ok(vec![0x0a, 0x1b]));
        assert!(hex_decode("abc").is_err());
        assert_eq!(hex_encode(&[0, 255]), "00ff");
    }
}
