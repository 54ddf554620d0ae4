//! The `Unit` contract the master steps: anything with typed ports that advances in time.
//! [`FmuUnit`] implements it for an imported FMU; the hardware adapter
//! (`crate::hardware::HardwareUnit`) takes a unit's place without touching the master.

use crate::import::{Fmu, ImportError, Instance, Log, Logging, StepOutcome};
use model_description::{Causality, FmiVersion, VariableType};
use std::sync::Arc;

/// The type of a port's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum PortType {
    /// Float64 / Real.
    Float64,
    /// Int32 / Integer (and enumerations).
    Int32,
    /// Boolean.
    Boolean,
    /// String.
    String,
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
    /// whole Int32, not 0/1 for a Boolean, or not finite for a Float64 (the checks an FMU's
    /// set call makes, made before the run instead).
    pub fn refuses(&self, value: f64) -> Option<String> {
        let unit = self
            .unit
            .as_deref()
            .map(|u| format!(" {u}"))
            .unwrap_or_default();
        match self.ty {
            PortType::Int32
                if value.fract() != 0.0
                    || !(f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&value) =>
            {
                return Some(format!(
                    "{value} is not an Int32 value (a whole number from {} to {})",
                    i32::MIN,
                    i32::MAX
                ));
            }
            PortType::Boolean if value != 0.0 && value != 1.0 => {
                return Some(format!("{value} is not a Boolean value (true or false)"));
            }
            PortType::Float64 if !value.is_finite() => {
                return Some(format!("{value} is not a finite number"));
            }
            _ => {}
        }
        if let Some(min) = self.min
            && value < min
        {
            return Some(format!(
                "{value}{unit} is below the min {min}{unit} declared for `{}`",
                self.name
            ));
        }
        if let Some(max) = self.max
            && value > max
        {
            return Some(format!(
                "{value}{unit} is above the max {max}{unit} declared for `{}`",
                self.name
            ));
        }
        None
    }
}

/// A value to set before initialisation.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Number (Float64, Int32 or Boolean 0/1).
    Number(f64),
    /// Text.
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
    /// Writes numeric ports (ports' indices, values as f64: Int32 exact, Boolean 0/1).
    fn set_numbers(&mut self, ports: &[usize], values: &[f64]) -> Result<(), UnitError>;
    /// Reads numeric ports into `out`.
    fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError>;
    /// Reads String ports.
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

/// Ports grouped by type with their value references, for one bulk call per type.
#[derive(Debug, Default)]
struct Groups {
    f64_idx: Vec<usize>,
    f64_vr: Vec<u32>,
    i32_idx: Vec<usize>,
    i32_vr: Vec<u32>,
    bool_idx: Vec<usize>,
    bool_vr: Vec<u32>,
}

/// An imported FMU as a unit.
pub struct FmuUnit {
    name: String,
    ports: Vec<Port>,
    /// For each port that is an output: indices of the ports it depends on (None: all inputs).
    dependencies: Vec<Option<Vec<usize>>>,
    instance: Instance,
    scratch_f64: Vec<f64>,
    scratch_i32: Vec<i32>,
    scratch_bool: Vec<bool>,
    cache: Vec<(Vec<usize>, Groups)>,
}

fn port_type(ty: VariableType) -> Option<PortType> {
    match ty {
        VariableType::Float64 | VariableType::Float32 => Some(PortType::Float64),
        VariableType::Int32 | VariableType::Enumeration => Some(PortType::Int32),
        VariableType::Boolean => Some(PortType::Boolean),
        VariableType::String => Some(PortType::String),
        _ => None,
    }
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
        let categories = logging.categories(fmu).map_err(UnitError::Other)?;
        let d = &fmu.description;
        let fmi3 = d.fmi_version == FmiVersion::Fmi3;
        let mut ports = Vec::new();
        let mut index_of = vec![None; d.variables.len()];
        for (i, v) in d.variables.iter().enumerate() {
            // FMI 3 Float32 and wider integers are left out: the master exchanges Float64, Int32, Boolean, String.
            let Some(ty) = port_type(v.ty) else { continue };
            if fmi3 && v.ty == VariableType::Float32 {
                continue;
            }
            let direction = match v.causality {
                Causality::Input => Direction::Input,
                Causality::Output => Direction::Output,
                Causality::Parameter => Direction::Parameter,
                _ => Direction::Other,
            };
            index_of[i] = Some(ports.len());
            ports.push(Port {
                name: v.name.clone(),
                vr: v.value_reference,
                ty,
                direction,
                discrete: v.variability != model_description::Variability::Continuous,
                start: v.start.clone(),
                unit: v.unit.clone(),
                min: v.min,
                max: v.max,
            });
        }
        let mut dependencies = vec![None; ports.len()];
        for o in &d.outputs {
            if let Some(p) = index_of.get(o.variable).copied().flatten() {
                dependencies[p] = o.dependencies.as_ref().map(|deps| {
                    deps.iter()
                        .filter_map(|&v| index_of.get(v).copied().flatten())
                        .collect()
                });
            }
        }
        let mut instance = fmu.instantiate(name, log, categories.is_some())?;
        if let Some(list) = categories.as_ref().filter(|l| !l.is_empty()) {
            // Off first, then the list on: FMUs differ on whether naming categories turns
            // the others off (the standard says only the named ones log).
            instance.set_debug_logging(false, &[])?;
            instance.set_debug_logging(true, list)?;
        }
        Ok(FmuUnit {
            name: name.to_owned(),
            ports,
            dependencies,
            instance,
            scratch_f64: Vec::new(),
            scratch_i32: Vec::new(),
            scratch_bool: Vec::new(),
            cache: Vec::new(),
        })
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
        let mut g = Groups::default();
        for (i, &p) in ports.iter().enumerate() {
            let vr = self.ports[p].vr;
            match self.ports[p].ty {
                PortType::Float64 => (g.f64_idx.push(i), g.f64_vr.push(vr)),
                PortType::Int32 => (g.i32_idx.push(i), g.i32_vr.push(vr)),
                PortType::Boolean => (g.bool_idx.push(i), g.bool_vr.push(vr)),
                // The master passes only numeric ports here.
                PortType::String => ((), ()),
            };
        }
        self.cache.push((ports.to_vec(), g));
        self.cache.len() - 1
    }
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
        for (port, value) in values {
            let p = &self.ports[*port];
            let vr = [p.vr];
            match (p.ty, value) {
                (PortType::String, Value::Text(s)) => self.instance.set_string(&vr, &[s])?,
                (PortType::Float64, Value::Number(x)) => self.instance.set_f64(&vr, &[*x])?,
                (PortType::Int32, Value::Number(x)) => self.instance.set_i32(&vr, &[*x as i32])?,
                (PortType::Boolean, Value::Number(x)) => {
                    self.instance.set_bool(&vr, &[*x != 0.0])?
                }
                (ty, v) => {
                    return Err(UnitError::Other(format!(
                        "{}.{}: a {ty:?} variable cannot take {v:?}",
                        self.name, p.name
                    )));
                }
            }
        }
        self.instance.setup_experiment(start, stop, None)?;
        self.instance.enter_initialization_mode()?;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        Ok(self.instance.exit_initialization_mode()?)
    }

    fn set_numbers(&mut self, ports: &[usize], values: &[f64]) -> Result<(), UnitError> {
        let i = self.groups(ports);
        let g = &self.cache[i].1;
        if g.f64_vr.len() == ports.len() {
            // All Float64: the values go straight through.
            self.instance.set_f64(&g.f64_vr, values)?;
            return Ok(());
        }
        if !g.f64_vr.is_empty() {
            self.scratch_f64.clear();
            self.scratch_f64
                .extend(g.f64_idx.iter().map(|&i| values[i]));
            self.instance.set_f64(&g.f64_vr, &self.scratch_f64)?;
        }
        if !g.i32_vr.is_empty() {
            self.scratch_i32.clear();
            self.scratch_i32
                .extend(g.i32_idx.iter().map(|&i| values[i] as i32));
            self.instance.set_i32(&g.i32_vr, &self.scratch_i32)?;
        }
        if !g.bool_vr.is_empty() {
            self.scratch_bool.clear();
            self.scratch_bool
                .extend(g.bool_idx.iter().map(|&i| values[i] != 0.0));
            self.instance.set_bool(&g.bool_vr, &self.scratch_bool)?;
        }
        Ok(())
    }

    fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError> {
        let i = self.groups(ports);
        let g = &self.cache[i].1;
        if g.f64_vr.len() == ports.len() {
            self.instance.get_f64(&g.f64_vr, out)?;
            return Ok(());
        }
        if !g.f64_vr.is_empty() {
            self.scratch_f64.resize(g.f64_vr.len(), 0.0);
            self.instance.get_f64(&g.f64_vr, &mut self.scratch_f64)?;
            for (k, &i) in g.f64_idx.iter().enumerate() {
                out[i] = self.scratch_f64[k];
            }
        }
        if !g.i32_vr.is_empty() {
            self.scratch_i32.resize(g.i32_vr.len(), 0);
            self.instance.get_i32(&g.i32_vr, &mut self.scratch_i32)?;
            for (k, &i) in g.i32_idx.iter().enumerate() {
                out[i] = f64::from(self.scratch_i32[k]);
            }
        }
        if !g.bool_vr.is_empty() {
            self.scratch_bool.resize(g.bool_vr.len(), false);
            self.instance.get_bool(&g.bool_vr, &mut self.scratch_bool)?;
            for (k, &i) in g.bool_idx.iter().enumerate() {
                out[i] = if self.scratch_bool[k] { 1.0 } else { 0.0 };
            }
        }
        Ok(())
    }

    fn get_texts(&mut self, ports: &[usize]) -> Result<Vec<String>, UnitError> {
        let vrs: Vec<u32> = ports.iter().map(|&p| self.ports[p].vr).collect();
        Ok(self.instance.get_string(&vrs)?)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, UnitError> {
        Ok(self.instance.do_step(t, h)?)
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        Ok(self.instance.terminate()?)
    }
}
