//! Scenario files (TOML): the experiment, the units and their start values, connections,
//! stimuli and recording, checked against the units' variables before anything runs. Every
//! error names the file, line and column, and the key at fault.

pub mod stimulus;

use crate::import::{Fmu, Interface, Log};
use crate::master::{Algorithm, Connection, Drive, PortRef, TimeGrid};
use crate::me::SolverOptions;
use crate::solver::SolverKind;
use crate::unit::{Direction, FmuUnit, PortType, Unit, UnitOptions, Value, structural_refuses};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;

/// A scenario error: where in which file, and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}", file = .file.display())]
pub struct ScenarioError {
    /// The scenario file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong, naming the key.
    pub message: String,
}

/// The `[experiment]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    /// Start time, s (default 0).
    #[serde(default)]
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// Communication step, s.
    pub step: f64,
    /// `gauss-seidel` (default) or `jacobi`.
    #[serde(default)]
    pub algorithm: Algorithm,
    /// Model-exchange units: `dopri5` (default), `bdf2` or `euler`.
    #[serde(default)]
    pub solver: SolverKind,
    /// Model-exchange units: relative tolerance (default: the FMU's, else 1e-5).
    #[serde(default)]
    pub relative_tolerance: Option<f64>,
    /// Model-exchange units: largest solver step, s (Euler's fixed step; default: `step`).
    #[serde(default)]
    pub max_step: Option<f64>,
}

/// A `[[unit]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSpec {
    /// Name used in connections and records.
    pub name: Spanned<String>,
    /// The `.fmu`, relative to the scenario file.
    #[serde(default)]
    pub fmu: Option<Spanned<String>>,
    /// `cs`, `me` or `auto` (default: co-simulation where the FMU has it).
    #[serde(default)]
    pub interface: Interface,
    /// A device file (the hardware adapter), relative to the scenario file, instead of `fmu`.
    #[serde(default)]
    pub hardware: Option<Spanned<String>>,
    /// Parameter values, by variable name.
    #[serde(default)]
    pub parameters: Values,
    /// A parameter file (`airmotor design` writes them), relative to the scenario file; its
    /// values come first, `parameters` and `start` override them.
    pub parameters_file: Option<Spanned<String>>,
    /// Where the file's names live in this unit (e.g. `controller.`); without it the file
    /// must be for this unit's model.
    pub parameters_prefix: Option<Spanned<String>>,
    /// Start values of any settable variable, by name.
    #[serde(default)]
    pub start: Values,
}

/// Values by variable name, each with where it was written.
pub type Values = std::collections::BTreeMap<Spanned<String>, Spanned<toml::Value>>;

/// A `[[connection]]` table: `from = "a.y"`, `to = "b.u"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSpec {
    /// The output, `unit.variable`.
    pub from: Spanned<String>,
    /// The input, `unit.variable`.
    pub to: Spanned<String>,
}

/// The `[record]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// `unit.variable` names (default: every output of every unit).
    #[serde(default)]
    pub variables: Vec<Spanned<String>>,
    /// Record every n-th communication point (and the last).
    #[serde(default = "one")]
    pub decimation: Spanned<u64>,
}

fn one() -> Spanned<u64> {
    Spanned::new(0..0, 1)
}

impl Default for RecordSpec {
    fn default() -> Self {
        RecordSpec {
            variables: Vec::new(),
            decimation: one(),
        }
    }
}

/// A whole scenario file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// One line about the scenario.
    #[serde(default)]
    pub description: Option<String>,
    /// The time grid.
    pub experiment: ExperimentSpec,
    /// The units.
    #[serde(rename = "unit", default)]
    pub units: Vec<UnitSpec>,
    /// Connections as tables.
    #[serde(rename = "connection", default)]
    pub connection_tables: Vec<ConnectionSpec>,
    /// Connections as `"a.y -> b.u"` strings.
    #[serde(default)]
    pub connections: Vec<Spanned<String>>,
    /// Stimuli: each table has `input = "unit.variable"` and the signal's `kind` and keys.
    #[serde(rename = "stimulus", default)]
    pub stimuli: Vec<Spanned<toml::Table>>,
    /// What to record.
    #[serde(default)]
    pub record: RecordSpec,
    /// Identifications on the recorded signals.
    #[serde(default)]
    pub identify: Vec<IdentifySpec>,
    /// Pass/fail criteria.
    #[serde(default)]
    pub criteria: Vec<crate::criteria::CriterionSpec>,
}

fn half() -> f64 {
    0.5
}

fn twenty() -> usize {
    20
}

/// An `[[identify]]` table: models estimated from two recorded signals.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentifySpec {
    /// Prefix of the model names (`<name>_<kind>` unless a spec says `name=`).
    pub name: String,
    /// Recorded input column, `unit.variable`.
    pub input: Spanned<String>,
    /// Recorded output column, `unit.variable`.
    pub output: Spanned<String>,
    /// Use rows with time >= from.
    pub from: Option<f64>,
    /// Use rows with time <= to.
    pub to: Option<f64>,
    /// Estimation fraction (default 0.5: first half estimates, second half tests).
    #[serde(default = "half")]
    pub split: f64,
    /// Scale to [-1, 1].
    #[serde(default)]
    pub normalize: bool,
    /// Remove the estimation set's means.
    #[serde(default)]
    pub remove_offset: bool,
    /// Keep only samples whose output lies in [low, high].
    pub select_output: Option<[f64; 2]>,
    /// Lags of the correlation tests (default 20).
    #[serde(default = "twenty")]
    pub lags: usize,
    /// Model specs, `KIND:key=value,...`.
    pub models: Vec<Spanned<String>>,
}

/// How a scenario is loaded.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// The FMUs' log categories to turn on.
    pub logging: crate::import::Logging,
    /// Run even a grid of more than [`crate::record::MAX_STEPS`] steps or an estimated CSV
    /// over [`crate::record::MAX_CSV_BYTES`].
    pub force: bool,
}

/// A scenario ready to run: units instantiated, wiring and signals resolved.
pub struct Scenario {
    /// The scenario file.
    pub file: PathBuf,
    /// What the file says.
    pub spec: ScenarioFile,
    /// Loaded FMUs, one per unit (kept alive with their instances); None for a device.
    pub fmus: Vec<Option<Fmu>>,
    /// Per unit, the device file when the unit is hardware.
    pub devices: Vec<Option<PathBuf>>,
    /// Per hardware unit: its index and what a dry run says of it.
    pub hardware: Vec<(usize, String)>,
    /// Parameters and start values of FMU units swapped for devices, not applied (`unit.variable`).
    pub ignored: Vec<String>,
    /// The units, in declaration order.
    pub units: Vec<Box<dyn Unit>>,
    /// Start values per unit.
    pub start_values: Vec<Vec<(usize, Value)>>,
    /// Connections.
    pub connections: Vec<Connection>,
    /// Drives from stimuli.
    pub drives: Vec<Drive>,
    /// Recorded ports and their column names.
    pub record: Vec<(String, PortRef)>,
    /// Time grid.
    pub grid: TimeGrid,
    /// The log all units write into.
    pub log: Arc<Log>,
}

pub use crate::suggest::closest;
use crate::suggest::line_column;

/// The first value a signal gives on the grid that `port` refuses, said in words with its
/// time: every communication point is evaluated (signals are pure and cheap), so a stimulus
/// that would leave an input's declared range is refused before the run, not when it gets there.
pub(crate) fn first_refused(
    port: &crate::unit::Port,
    grid: TimeGrid,
    signal: &dyn Fn(u64, f64) -> f64,
) -> Option<String> {
    if !(grid.step.is_finite()
        && grid.step > 0.0
        && grid.start.is_finite()
        && grid.stop.is_finite())
        || (port.min.is_none() && port.max.is_none() && port.ty == PortType::Float64)
    {
        // A bad grid is refused elsewhere.
        // For an unbounded Float64 only non-finite values are refused, and the stimuli give
        // none (their parameters are checked finite when compiled): nothing to scan.
        return None;
    }
    (0..=grid.steps()).find_map(|n| {
        let t = grid.point(n);
        port.refuses(signal(n, t))
            .map(|why| format!("at t = {t} s: {why}"))
    })
}

/// Devices that take the place of units (`--hardware UNIT=DEVICE.toml[@HOST:PORT]`) and how
/// they run.
#[derive(Debug, Clone, Default)]
pub struct HardwareChoice {
    /// Unit name and device file (relative to the working directory).
    pub swaps: Vec<(String, PathBuf)>,
    /// Per unit, `host:port` instead of the device file's (the same register map elsewhere).
    pub addresses: Vec<(String, String)>,
    /// SCHED_FIFO and locked memory for the link threads.
    pub realtime: bool,
}

/// Reads and checks a scenario, then imports and instantiates its units.
pub struct Loader<'a> {
    file: &'a Path,
    text: String,
    hardware: HardwareChoice,
}

impl<'a> Loader<'a> {
    fn error(&self, span: std::ops::Range<usize>, message: impl Into<String>) -> ScenarioError {
        let (line, column) = line_column(&self.text, span.start);
        ScenarioError {
            file: self.file.to_owned(),
            line,
            column,
            message: message.into(),
        }
    }

    /// Reads the file and parses it.
    pub fn read(file: &'a Path) -> Result<(Loader<'a>, ScenarioFile), ScenarioError> {
        let text = std::fs::read_to_string(file).map_err(|e| ScenarioError {
            file: file.to_owned(),
            line: 1,
            column: 1,
            message: format!("cannot read: {e}"),
        })?;
        let loader = Loader {
            file,
            text,
            hardware: HardwareChoice::default(),
        };
        let spec: ScenarioFile = toml::from_str(&loader.text).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            loader.error(span, e.message().to_owned())
        })?;
        Ok((loader, spec))
    }

    /// Swaps units for devices and sets how devices run.
    pub fn with_hardware(mut self, hardware: HardwareChoice) -> Self {
        self.hardware = hardware;
        self
    }

    /// The hardware unit `name` for `device` (`at`: where to point an error).
    #[cfg(feature = "hardware")]
    fn device_unit(
        &self,
        name: &str,
        device: &Path,
        at: std::ops::Range<usize>,
        grid: &TimeGrid,
    ) -> Result<(Box<dyn Unit>, String), ScenarioError> {
        let address = self
            .hardware
            .addresses
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, a)| a.as_str());
        let unit = crate::hardware::HardwareUnit::new(
            name,
            device,
            address,
            grid.step,
            self.hardware.realtime,
        )
        .map_err(|e| self.error(at.clone(), format!("unit `{name}`: {e}")))?;
        for p in &unit.ports()[..unit.ports().len() - crate::hardware::TIMING_PORTS.len()] {
            if crate::hardware::TIMING_PORTS
                .iter()
                .any(|(n, _, _)| *n == p.name)
            {
                return Err(self.error(
                    at,
                    format!("unit `{name}`: signal `{}` is a name the adapter uses for its timing columns; rename it", p.name),
                ));
            }
        }
        let text = crate::hardware::describe(name, unit.device(), grid.step);
        Ok((Box::new(unit), text))
    }

    #[cfg(not(feature = "hardware"))]
    fn device_unit(
        &self,
        name: &str,
        _device: &Path,
        at: std::ops::Range<usize>,
        _grid: &TimeGrid,
    ) -> Result<(Box<dyn Unit>, String), ScenarioError> {
        Err(self.error(
            at,
            format!("unit `{name}` is hardware, but this airmotor was built without the `hardware` feature"),
        ))
    }

    /// Resolves `unit.variable` against the units, with a suggestion when it is unknown.
    fn port(
        &self,
        units: &[Box<dyn Unit>],
        text: &Spanned<String>,
        key: &str,
    ) -> Result<PortRef, ScenarioError> {
        let span = text.span();
        let value = text.get_ref();
        let Some((unit_name, variable)) = value.split_once('.') else {
            return Err(self.error(span, format!("{key} = \"{value}\": write `unit.variable`")));
        };
        let Some(unit) = units.iter().position(|u| u.name() == unit_name) else {
            let hint = closest(unit_name, units.iter().map(|u| u.name()))
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            return Err(self.error(
                span,
                format!("{key} = \"{value}\": no unit named `{unit_name}`{hint}"),
            ));
        };
        let ports = units[unit].ports();
        match ports.iter().position(|p| p.name == variable) {
            Some(port) => Ok(PortRef { unit, port }),
            None => {
                let hint = closest(variable, ports.iter().map(|p| p.name.as_str()))
                    .map(|c| format!(" (did you mean `{c}`?)"))
                    .unwrap_or_default();
                Err(self.error(
                    span,
                    format!(
                        "{key} = \"{value}\": unit `{unit_name}` has no variable `{variable}`{hint}"
                    ),
                ))
            }
        }
    }

    /// A start value from TOML, checked against the variable's type and its declared range:
    /// one port, or an array variable given as a TOML array of its elements (row-major), each
    /// checked (`span` is where it is written, for the error's position).
    fn start_value(
        &self,
        unit: &dyn Unit,
        name: &str,
        value: &toml::Value,
        span: std::ops::Range<usize>,
    ) -> Result<Vec<(usize, Value)>, ScenarioError> {
        crate::params_file::start_value(unit, name, value).map_err(|m| self.error(span, m))
    }

    /// The start values of a unit's `parameters_file`.
    fn file_values(
        &self,
        base: &Path,
        unit: &dyn Unit,
        model_name: &str,
        spec: &UnitSpec,
    ) -> Result<Vec<(usize, Value)>, ScenarioError> {
        let Some(file) = &spec.parameters_file else {
            return Ok(Vec::new());
        };
        let (line, _) = line_column(&self.text, file.span().start);
        let context = |e: crate::params_file::ParameterFileError| ScenarioError {
            file: e.file,
            line: e.line,
            column: e.column,
            message: format!(
                "{} (parameters_file of unit `{}`, {}:{line})",
                e.message,
                unit.name(),
                self.file.display()
            ),
        };
        let parsed =
            crate::params_file::ParameterFile::read(&base.join(file.get_ref())).map_err(context)?;
        let prefix = spec
            .parameters_prefix
            .as_ref()
            .map(|p| p.get_ref().as_str());
        parsed
            .start_values(unit, model_name, prefix)
            .map_err(context)
    }

    /// Imports the units and resolves everything; errors come before anything runs.
    pub fn load(
        self,
        spec: ScenarioFile,
        log: Arc<Log>,
        options: &LoadOptions,
    ) -> Result<Scenario, ScenarioError> {
        let base = self.file.parent().map(Path::to_owned).unwrap_or_default();
        let e = &spec.experiment;
        let grid = TimeGrid {
            start: e.start,
            stop: e.stop,
            step: e.step,
        };
        if !(e.step > 0.0 && e.stop >= e.start) {
            let at = self.text.find("[experiment]").unwrap_or(0);
            return Err(self.error(
                at..at,
                format!(
                    "experiment: step = {} must be > 0 and stop = {} >= start = {}",
                    e.step, e.stop, e.start
                ),
            ));
        }
        if spec.units.is_empty() {
            return Err(self.error(0..0, "the scenario has no [[unit]]"));
        }
        for (name, _) in &self.hardware.swaps {
            if !spec.units.iter().any(|u| u.name.get_ref() == name) {
                let hint = closest(name, spec.units.iter().map(|u| u.name.get_ref().as_str()))
                    .map(|c| format!(" (did you mean `{c}`?)"))
                    .unwrap_or_default();
                return Err(self.error(
                    0..0,
                    format!("--hardware {name}=...: the scenario has no unit `{name}`{hint}"),
                ));
            }
        }
        let mut fmus = Vec::new();
        let mut devices = Vec::new();
        let mut hardware = Vec::new();
        let mut ignored = Vec::new();
        let mut units: Vec<Box<dyn Unit>> = Vec::new();
        for (i, u) in spec.units.iter().enumerate() {
            if spec.units[..i]
                .iter()
                .any(|o| o.name.get_ref() == u.name.get_ref())
            {
                return Err(self.error(
                    u.name.span(),
                    format!("name = \"{}\": two units have this name", u.name.get_ref()),
                ));
            }
            let swap = self
                .hardware
                .swaps
                .iter()
                .find(|(n, _)| n == u.name.get_ref())
                .map(|(_, d)| d.clone());
            let device = match (&swap, &u.hardware, &u.fmu) {
                (Some(d), _, _) => Some(d.clone()),
                (None, Some(h), None) => Some(base.join(h.get_ref())),
                (None, Some(h), Some(_)) => {
                    return Err(self.error(
                        h.span(),
                        format!(
                            "unit `{}`: give `fmu` or `hardware`, not both",
                            u.name.get_ref()
                        ),
                    ));
                }
                (None, None, None) => {
                    return Err(self.error(
                        u.name.span(),
                        format!(
                            "unit `{}`: give `fmu = \"PATH.fmu\"` or `hardware = \"DEVICE.toml\"`",
                            u.name.get_ref()
                        ),
                    ));
                }
                (None, None, Some(_)) => None,
            };
            if let Some(device) = device {
                let at = u.hardware.as_ref().map_or(u.name.span(), Spanned::span);
                let (unit, text) = self.device_unit(u.name.get_ref(), &device, at, &grid)?;
                if swap.is_some() {
                    for table in [&u.parameters, &u.start] {
                        ignored.extend(
                            table
                                .keys()
                                .map(|k| format!("{}.{}", u.name.get_ref(), k.get_ref())),
                        );
                    }
                }
                hardware.push((units.len(), text));
                units.push(unit);
                fmus.push(None);
                devices.push(Some(device));
                continue;
            }
            let fmu_path = u.fmu.as_ref().expect("an FMU unit");
            let path = base.join(fmu_path.get_ref());
            let fmu = Fmu::open_with(&path, u.interface).map_err(|err| {
                self.error(
                    fmu_path.span(),
                    format!("fmu = \"{}\": {err}", fmu_path.get_ref()),
                )
            })?;
            // Structural parameters size the arrays: they are set when the unit is created.
            let mut structural = Vec::new();
            for table in [&u.parameters, &u.start] {
                for (name, value) in table {
                    if fmu
                        .description
                        .variable(name.get_ref())
                        .is_some_and(|v| v.structural_parameter)
                    {
                        let n = value
                            .get_ref()
                            .as_integer()
                            .and_then(|n| u64::try_from(n).ok())
                            .ok_or_else(|| {
                                self.error(
                                    name.span(),
                                    format!(
                                        "`{}` is a structural parameter: give a whole number >= 0",
                                        name.get_ref()
                                    ),
                                )
                            })?;
                        if let Some(why) = structural_refuses(&fmu, name.get_ref(), n) {
                            return Err(self.error(
                                value.span(),
                                format!("{}.{}: {why}", u.name.get_ref(), name.get_ref()),
                            ));
                        }
                        structural.push((name.get_ref().clone(), n));
                    }
                }
            }
            let unit_options = UnitOptions {
                structural,
                solver: SolverOptions {
                    solver: e.solver,
                    relative_tolerance: e.relative_tolerance,
                    max_step: e.max_step,
                },
            };
            let unit = FmuUnit::with_options(
                &fmu,
                u.name.get_ref(),
                log.clone(),
                &options.logging,
                &unit_options,
            )
            .map_err(|err| {
                self.error(u.name.span(), format!("unit `{}`: {err}", u.name.get_ref()))
            })?;
            units.push(Box::new(unit));
            fmus.push(Some(fmu));
            devices.push(None);
        }
        let mut start_values = Vec::new();
        for (u, unit_spec) in spec.units.iter().enumerate() {
            let swapped = self
                .hardware
                .swaps
                .iter()
                .any(|(n, _)| n == unit_spec.name.get_ref());
            if let (Some(prefix), None) = (&unit_spec.parameters_prefix, &unit_spec.parameters_file)
            {
                return Err(self.error(
                    prefix.span(),
                    "parameters_prefix without parameters_file: give the file the prefix is for",
                ));
            }
            let mut values = match &fmus[u] {
                Some(fmu) if !swapped => self.file_values(
                    &base,
                    units[u].as_ref(),
                    &fmu.description.model_name,
                    unit_spec,
                )?,
                // A device takes no parameters: a swapped unit's are listed as not applied.
                _ => {
                    if let (Some(file), false) = (&unit_spec.parameters_file, swapped) {
                        return Err(self.error(
                            file.span(),
                            format!(
                                "unit `{}` is hardware: a device takes no parameters_file",
                                unit_spec.name.get_ref()
                            ),
                        ));
                    }
                    if let (Some(file), true) = (&unit_spec.parameters_file, swapped) {
                        ignored.push(format!(
                            "{} (parameters_file {})",
                            unit_spec.name.get_ref(),
                            file.get_ref()
                        ));
                    }
                    Vec::new()
                }
            };
            for table in [&unit_spec.parameters, &unit_spec.start] {
                if swapped {
                    break;
                }
                for (name, value) in table {
                    let structural = fmus[u].as_ref().is_some_and(|fmu| {
                        fmu.description
                            .variable(name.get_ref())
                            .is_some_and(|v| v.structural_parameter)
                    });
                    if structural {
                        continue; // set when the unit was created
                    }
                    values.extend(self.start_value(
                        units[u].as_ref(),
                        name.get_ref(),
                        value.get_ref(),
                        name.span(),
                    )?);
                }
            }
            start_values.push(values);
        }
        let mut connections = Vec::new();
        for c in &spec.connection_tables {
            connections.push(Connection {
                from: self.port(&units, &c.from, "from")?,
                to: self.port(&units, &c.to, "to")?,
            });
        }
        for c in &spec.connections {
            let Some((from, to)) = c.get_ref().split_once("->") else {
                return Err(self.error(
                    c.span(),
                    format!(
                        "connection \"{}\": write \"unit.output -> unit.input\"",
                        c.get_ref()
                    ),
                ));
            };
            let from = Spanned::new(c.span(), from.trim().to_owned());
            let to = Spanned::new(c.span(), to.trim().to_owned());
            connections.push(Connection {
                from: self.port(&units, &from, "connection")?,
                to: self.port(&units, &to, "connection")?,
            });
        }
        for c in &connections {
            let (from, to) = (
                &units[c.from.unit].ports()[c.from.port],
                &units[c.to.unit].ports()[c.to.port],
            );
            let text = format!(
                "{}.{} -> {}.{}",
                units[c.from.unit].name(),
                from.name,
                units[c.to.unit].name(),
                to.name
            );
            let at = self.text.find(&from.name).unwrap_or(0);
            if from.direction != Direction::Output {
                return Err(self.error(
                    at..at,
                    format!("connection {text}: `{}` is not an output", from.name),
                ));
            }
            if to.direction != Direction::Input {
                return Err(self.error(
                    at..at,
                    format!(
                        "connection {text}: `{}` is not an input (two inputs cannot be connected)",
                        to.name
                    ),
                ));
            }
            if from.ty != to.ty {
                return Err(self.error(
                    at..at,
                    format!(
                        "connection {text}: types differ ({:?} -> {:?})",
                        from.ty, to.ty
                    ),
                ));
            }
        }
        let mut drives = Vec::new();
        // Each stimulus' values are checked against its input's range once the run's size
        // is known to be acceptable (the check evaluates it at every point).
        let mut checks = Vec::new();
        for s in &spec.stimuli {
            let mut table = s.get_ref().clone();
            let Some(toml::Value::String(input)) = table.remove("input") else {
                return Err(self.error(s.span(), "[[stimulus]] needs `input = \"unit.variable\"`"));
            };
            let at = self.text[s.span()]
                .find(&input)
                .map(|i| s.span().start + i)
                .unwrap_or(s.span().start);
            let target = self.port(&units, &Spanned::new(at..at, input.clone()), "input")?;
            let port = &units[target.unit].ports()[target.port];
            if port.direction != Direction::Input {
                return Err(self.error(at..at, format!("input = \"{input}\": `{}` is not an input; a stimulus can only drive inputs", port.name)));
            }
            let stimulus = stimulus::StimulusSpec::deserialize(toml::Value::Table(table))
                .map_err(|err| self.error(s.span(), format!("[[stimulus]] for {input}: {err}")))?;
            let signal = stimulus::compile(&stimulus, &base, grid.step)
                .map_err(|err| self.error(s.span(), format!("[[stimulus]] for {input}: {err}")))?;
            checks.push((target, s.span(), input, signal.clone()));
            drives.push(Drive {
                target,
                signal: Box::new(move |n, t| signal.at(n, t)),
            });
        }
        let mut record = Vec::new();
        if spec.record.variables.is_empty() {
            for (u, unit) in units.iter().enumerate() {
                for (p, port) in unit.ports().iter().enumerate() {
                    if port.direction == Direction::Output && port.ty.is_numeric() {
                        record.push((
                            format!("{}.{}", unit.name(), port.name),
                            PortRef { unit: u, port: p },
                        ));
                    }
                }
            }
        } else {
            for v in &spec.record.variables {
                record.push((v.get_ref().clone(), self.port(&units, v, "variables")?));
            }
        }
        // The hardware adapter's timing columns are recorded whatever [record] lists.
        for (u, unit) in units.iter().enumerate() {
            for p in unit.always_recorded() {
                let port = PortRef { unit: u, port: p };
                if !record.iter().any(|(_, r)| *r == port) {
                    record.push((format!("{}.{}", unit.name(), unit.ports()[p].name), port));
                }
            }
        }
        for identify in &spec.identify {
            for column in [&identify.input, &identify.output] {
                if !record.iter().any(|(name, _)| name == column.get_ref()) {
                    self.port(&units, column, "identify")?;
                    return Err(self.error(
                        column.span(),
                        format!(
                            "[[identify]] `{}`: `{}` is not recorded; add it to [record] variables",
                            identify.name,
                            column.get_ref()
                        ),
                    ));
                }
            }
            for m in &identify.models {
                airmotor_sysid::study::spec::ModelSpec::parse(m.get_ref())
                    .map_err(|e| self.error(m.span(), e.0))?;
            }
        }
        let decimation = *spec.record.decimation.get_ref();
        if decimation == 0 {
            return Err(self.error(
                spec.record.decimation.span(),
                "decimation = 0: record every n-th point with n >= 1",
            ));
        }
        let steps = grid.steps();
        let rows = crate::record::rows_recorded(steps, decimation);
        if let Some(why) = crate::record::too_big(steps, rows, record.len() + 1)
            && !options.force
        {
            let at = self.text.find("[experiment]").unwrap_or(0);
            return Err(self.error(
                at..at,
                format!(
                    "the run is too big: {why}; pass --force to run it anyway, or raise \
                     [record] decimation, record fewer variables or shorten the experiment"
                ),
            ));
        }
        for (target, span, input, signal) in checks {
            let port = &units[target.unit].ports()[target.port];
            if let Some(why) = first_refused(port, grid, &|n, t| signal.at(n, t)) {
                return Err(self.error(span, format!("[[stimulus]] for {input}: {why}")));
            }
        }
        Ok(Scenario {
            file: self.file.to_owned(),
            spec,
            fmus,
            devices,
            hardware,
            ignored,
            units,
            start_values,
            connections,
            drives,
            record,
            grid,
            log,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_and_positions() {
        assert_eq!(
            closest("sped", ["speed", "adc_speed", "time"].into_iter()),
            Some("speed")
        );
        assert_eq!(closest("zzzzzz", ["speed"].into_iter()), None);
        assert_eq!(line_column("a\nbc\nd", 4), (2, 3));
    }
}
