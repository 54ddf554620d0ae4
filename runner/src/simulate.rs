//! `airmotor simulate` and `airmotor info`: one FMU with fmusim / FMPy semantics: defaults
//! from the DefaultExperiment, inputs from CSV ([`crate::input`]: continuous ones
//! interpolated linearly, discrete ones and text held, arrays as space-separated elements),
//! start values from a parameter file and `NAME=VALUE` (arrays as `x=1 2 3`; FMI 3 structural
//! parameters applied in Configuration Mode), every output recorded by default (an array as
//! one column of space-separated elements, as FMPy writes it). Co-simulation where the FMU has
//! it, else model exchange with the runner's solver (`--interface`, `--solver`). Options are
//! checked before anything runs; the result file is written under a temporary name and renamed
//! when complete, and a failed run's rows go to `<name>.failed.<ext>` beside it, so a good
//! result file is never replaced by a partial one.

use crate::import::{Fmu, ImportError, Interface, Log, Logging, StepOutcome};
use crate::input::{InputTable, Series, row_at};
use crate::master::{Algorithm, Drive, MasterError, Plan, PortRef, TimeGrid};
use crate::me::{MeStats, SolverOptions};
use crate::record::CsvSink;
use crate::scenario::first_refused;
use crate::suggest::closest;
use crate::unit::{
    Direction, FmuUnit, Port, Unit, UnitError, UnitOptions, Value, array_elements,
    structural_refuses,
};
use model_description::FmiVersion;
use std::cell::Cell;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

/// What `simulate` may be told.
#[derive(Debug, Clone, Default)]
pub struct SimulateOptions {
    /// Start time.
    pub start_time: Option<f64>,
    /// Stop time.
    pub stop_time: Option<f64>,
    /// Communication step (model exchange: the output interval).
    pub step_size: Option<f64>,
    /// Input CSV.
    pub input_file: Option<PathBuf>,
    /// Result CSV.
    pub output_file: Option<PathBuf>,
    /// `NAME=VALUE` start values (applied after the parameter file's).
    pub start_values: Vec<String>,
    /// A parameter file (`airmotor design` writes them).
    pub parameters_file: Option<PathBuf>,
    /// Where the file's names live in the FMU (e.g. `controller.`).
    pub parameters_prefix: Option<String>,
    /// Variables to record.
    pub output_variables: Vec<String>,
    /// Co-simulation or model exchange (default: co-simulation where the FMU has it).
    pub interface: Interface,
    /// The solver for model exchange.
    pub solver: SolverOptions,
    /// The FMU's log categories to turn on.
    pub logging: Logging,
    /// Run even past the size limits of [`crate::record::too_big`].
    pub force: bool,
}

/// Why a simulation failed.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The FMU could not be imported.
    #[error(transparent)]
    Import(#[from] ImportError),
    /// The FMU could not be instantiated.
    #[error(transparent)]
    Unit(#[from] UnitError),
    /// The run failed.
    #[error(transparent)]
    Master(#[from] MasterError),
    /// An option is wrong (said in words).
    #[error("{0}")]
    Option(String),
    /// The parameter file is wrong.
    #[error(transparent)]
    ParameterFile(#[from] crate::params_file::ParameterFileError),
    /// The result file could not be written.
    #[error("{path}: {source}", path = .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The run failed after it started: its rows are in `partial`, the result file is as it was.
    #[error("{error}; the {rows} rows recorded before the failure are in {partial} ({kept})", partial = .partial.display())]
    Failed {
        /// What failed (not a `source`: the message already holds it).
        error: Box<SimulateError>,
        /// Rows in `partial`.
        rows: u64,
        /// `<name>.failed.<ext>`.
        partial: PathBuf,
        /// What the result file kept, as a clause.
        kept: String,
    },
    /// A signal stopped the run; nothing of it was kept.
    #[error("interrupted by {}: {kept}", crate::interrupt::name(*.signal))]
    Interrupted {
        /// The signal.
        signal: i32,
        /// What was kept, as a clause.
        kept: String,
    },
}

/// Where a failed run's rows go: `<stem>.failed.<ext>` beside `file`.
pub fn failed_path(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match file.extension() {
        Some(ext) => format!("{stem}.failed.{}", ext.to_string_lossy()),
        None => format!("{stem}.failed"),
    };
    file.with_file_name(name)
}

/// How a simulation ended.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// Communication steps.
    pub steps: u64,
    /// Rows written.
    pub rows: u64,
    /// The result file.
    pub file: PathBuf,
    /// Set when the FMU asked to terminate early.
    pub terminated_by: Option<String>,
    /// The interface used.
    pub interface: Interface,
    /// Model exchange: what the solver did.
    pub me: Option<MeStats>,
}

/// The ports named `name`: one port, or the elements of an array; an error with the closest
/// name otherwise.
fn find_ports(ports: &[Port], name: &str, what: &str) -> Result<Vec<usize>, SimulateError> {
    if let Some(p) = ports.iter().position(|p| p.name == name) {
        return Ok(vec![p]);
    }
    let elements = array_elements(ports, name);
    if !elements.is_empty() {
        return Ok(elements);
    }
    let hint = closest(name, ports.iter().map(|p| p.name.as_str()))
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default();
    Err(SimulateError::Option(format!(
        "{what}: the FMU has no variable `{name}`{hint}"
    )))
}

/// The values of a cell or start value for `n` ports: one value, or `n` separated by spaces
/// (or commas, with optional brackets).
fn split_values(text: &str, n: usize) -> Result<Vec<&str>, String> {
    if n == 1 {
        return Ok(vec![text.trim()]);
    }
    let inner = text.trim().trim_start_matches('[').trim_end_matches(']');
    let items: Vec<&str> = inner
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect();
    if items.len() != n {
        return Err(format!(
            "`{text}` has {} values; the array has {n} elements",
            items.len()
        ));
    }
    Ok(items)
}

/// The unit of `simulate`: the FMU, its text inputs from the input file, and where its
/// model-exchange statistics go at the end.
struct SimUnit {
    inner: FmuUnit,
    /// (port, times, cells): String and Binary inputs, held.
    texts: Vec<(usize, Rc<Vec<f64>>, Vec<String>)>,
    stats: Rc<Cell<Option<MeStats>>>,
}

impl SimUnit {
    fn apply_texts(&mut self, t: f64) -> Result<(), UnitError> {
        for (port, times, cells) in &self.texts {
            let row = row_at(times, t).unwrap_or(0);
            self.inner.set_texts(&[*port], &[cells[row].as_str()])?;
        }
        Ok(())
    }
}

impl Unit for SimUnit {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn ports(&self) -> &[Port] {
        self.inner.ports()
    }
    fn feedthrough(&self, output: usize) -> Vec<usize> {
        self.inner.feedthrough(output)
    }
    fn enter_initialization(
        &mut self,
        start: f64,
        stop: Option<f64>,
        values: &[(usize, Value)],
    ) -> Result<(), UnitError> {
        let mut all = values.to_vec();
        for (port, times, cells) in &self.texts {
            let row = row_at(times, start).unwrap_or(0);
            all.push((*port, Value::Text(cells[row].clone())));
        }
        self.inner.enter_initialization(start, stop, &all)
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.inner.exit_initialization()
    }
    fn set_numbers(&mut self, ports: &[usize], values: &[f64]) -> Result<(), UnitError> {
        self.inner.set_numbers(ports, values)
    }
    fn get_numbers(&mut self, ports: &[usize], out: &mut [f64]) -> Result<(), UnitError> {
        self.inner.get_numbers(ports, out)
    }
    fn get_texts(&mut self, ports: &[usize]) -> Result<Vec<String>, UnitError> {
        self.inner.get_texts(ports)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, UnitError> {
        if !self.texts.is_empty() {
            self.apply_texts(t)?;
        }
        let outcome = self.inner.do_step(t, h);
        self.stats.set(self.inner.me_stats());
        outcome
    }
    fn terminate(&mut self) -> Result<(), UnitError> {
        self.stats.set(self.inner.me_stats());
        self.inner.terminate()
    }
}

/// Runs one FMU and writes its results.
pub fn simulate(
    path: &Path,
    options: &SimulateOptions,
    log: Arc<Log>,
) -> Result<Simulated, SimulateError> {
    let fmu = Fmu::open_with(path, options.interface)?;
    let de = fmu.description.default_experiment.unwrap_or_default();
    let start = options.start_time.or(de.start_time).unwrap_or(0.0);
    let stop = options.stop_time.or(de.stop_time).unwrap_or(start + 1.0);
    let step = options
        .step_size
        .or(de.step_size)
        .unwrap_or((stop - start) / 500.0);
    let grid = TimeGrid { start, stop, step };

    // Structural parameters come first: they size the arrays, hence the ports.
    let mut unit_options = UnitOptions {
        structural: Vec::new(),
        solver: options.solver,
    };
    let mut assignments = Vec::new();
    for text in &options.start_values {
        let (name, value) = text.split_once('=').ok_or_else(|| {
            SimulateError::Option(format!("--start-value {text}: write NAME=VALUE"))
        })?;
        let (name, value) = (name.trim(), value.trim());
        match fmu.description.variable(name) {
            Some(v) if v.structural_parameter => {
                let n: u64 = value.parse().map_err(|_| {
                    SimulateError::Option(format!(
                        "--start-value {text}: `{name}` is a structural parameter: write a whole number"
                    ))
                })?;
                if let Some(why) = structural_refuses(&fmu, name, n) {
                    return Err(SimulateError::Option(format!(
                        "--start-value {text}: {why}"
                    )));
                }
                unit_options.structural.push((name.to_owned(), n));
            }
            _ => assignments.push((text, name, value)),
        }
    }
    if options.parameters_prefix.is_some() && options.parameters_file.is_none() {
        return Err(SimulateError::Option(
            "--parameters-prefix without --parameters-file: give the file it is for".into(),
        ));
    }
    let inner = FmuUnit::with_options(
        &fmu,
        fmu.model_identifier(),
        log,
        &options.logging,
        &unit_options,
    )?;
    let ports = inner.ports().to_vec();

    // The parameter file's values first, then NAME=VALUE.
    let mut values = match &options.parameters_file {
        Some(file) => crate::params_file::ParameterFile::read(file)?.start_values(
            &inner,
            &fmu.description.model_name,
            options.parameters_prefix.as_deref(),
        )?,
        None => Vec::new(),
    };
    for (text, name, value) in assignments {
        let targets = find_ports(&ports, name, "--start-value")?;
        let items = split_values(value, targets.len())
            .map_err(|e| SimulateError::Option(format!("--start-value {text}: {e}")))?;
        for (&p, item) in targets.iter().zip(items) {
            let parsed = ports[p]
                .ty
                .parse(item)
                .map_err(|e| SimulateError::Option(format!("--start-value {text}: {e}")))?;
            if let Value::Number(x) = parsed
                && let Some(why) = ports[p].refuses(x)
            {
                return Err(SimulateError::Option(format!(
                    "--start-value {text}: {why}"
                )));
            }
            values.push((p, parsed));
        }
    }

    let mut drives = Vec::new();
    let mut texts = Vec::new();
    // Input columns checked against their variables' ranges once the size is known to be fine.
    let mut checks = Vec::new();
    if let Some(file) = &options.input_file {
        let table = InputTable::read(file).map_err(SimulateError::Option)?;
        let times = Rc::new(table.times.clone());
        for column in &table.columns {
            let what = format!("{}: column", file.display());
            let targets = find_ports(&ports, &column.name, &what)?;
            for &p in &targets {
                if ports[p].direction != Direction::Input {
                    return Err(SimulateError::Option(format!(
                        "{}: column `{}` is not an input of the FMU",
                        file.display(),
                        column.name
                    )));
                }
            }
            if !ports[targets[0]].ty.is_numeric() {
                texts.push((targets[0], times.clone(), column.cells.clone()));
                for (row, cell) in column.cells.iter().enumerate() {
                    ports[targets[0]].ty.parse(cell).map_err(|e| {
                        SimulateError::Option(format!(
                            "{}: line {}: column `{}`: {e}",
                            file.display(),
                            row + 2,
                            column.name
                        ))
                    })?;
                }
                continue;
            }
            let mut series: Vec<Series> = targets
                .iter()
                .map(|&p| Series {
                    points: Vec::with_capacity(table.times.len()),
                    hold: ports[p].discrete,
                })
                .collect();
            for (row, cell) in column.cells.iter().enumerate() {
                let at = |e: String| {
                    SimulateError::Option(format!(
                        "{}: line {}: column `{}`: {e}",
                        file.display(),
                        row + 2,
                        column.name
                    ))
                };
                let items = split_values(cell, targets.len()).map_err(at)?;
                for ((s, &p), item) in series.iter_mut().zip(&targets).zip(items) {
                    let Value::Number(x) = ports[p].ty.parse(item).map_err(at)? else {
                        unreachable!("numeric ports parse to numbers")
                    };
                    s.points.push((table.times[row], x));
                }
            }
            for (s, &p) in series.into_iter().zip(&targets) {
                let s = Rc::new(s);
                checks.push((p, column.name.clone(), s.clone()));
                drives.push(Drive {
                    target: PortRef { unit: 0, port: p },
                    signal: Box::new(move |_, t| s.at(t)),
                });
            }
        }
    }

    let record: Vec<usize> = if options.output_variables.is_empty() {
        (0..ports.len())
            .filter(|&p| ports[p].direction == Direction::Output && ports[p].ty.is_numeric())
            .collect()
    } else {
        let mut list = Vec::new();
        for n in &options.output_variables {
            let found = find_ports(&ports, n, "--output-variable")?;
            if let Some(&p) = found.iter().find(|&&p| !ports[p].ty.is_numeric()) {
                return Err(SimulateError::Option(format!(
                    "--output-variable {n}: `{}` is a {:?} variable: only numbers are recorded (as FMPy does)",
                    ports[p].name, ports[p].ty
                )));
            }
            list.extend(found);
        }
        list
    };
    let (names, widths) = columns(&ports, &record);
    let refs: Vec<PortRef> = record
        .iter()
        .map(|&port| PortRef { unit: 0, port })
        .collect();
    let stats = Rc::new(Cell::new(None));
    let interface = fmu.interface;
    let mut units: Vec<Box<dyn Unit>> = vec![Box::new(SimUnit {
        inner,
        texts,
        stats: stats.clone(),
    })];
    let mut plan = Plan::new(&units, &[], drives, &refs, 1, grid, Algorithm::GaussSeidel)?;
    let steps = grid.steps();
    if let Some(why) = crate::record::too_big(steps, steps + 1, record.len() + 1)
        && !options.force
    {
        return Err(SimulateError::Option(format!(
            "the run is too big: {why}; pass --force to run it anyway, or record fewer \
             variables (--output-variable), a longer --step-size or a shorter run"
        )));
    }
    for (p, column, series) in checks {
        if let Some(why) = first_refused(&ports[p], grid, &|_, t| series.at(t)) {
            let input = options.input_file.as_deref().unwrap_or(Path::new(""));
            return Err(SimulateError::Option(format!(
                "{}: column `{column}`: {why}",
                input.display()
            )));
        }
    }
    plan.stop_when(&crate::interrupt::SIGNAL);
    let file = options
        .output_file
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}_out.csv", fmu.model_identifier())));
    let kept = if file.exists() {
        format!("{} keeps its previous results", file.display())
    } else {
        format!("{} was not written", file.display())
    };
    crate::interrupt::set_kept(format!("{kept}; the interrupted run was discarded"));
    let io = |source| SimulateError::Io {
        path: file.clone(),
        source,
    };
    let mut sink = CsvSink::create_grouped(&file, &names, &widths).map_err(io)?;
    let outcome = plan.run(&mut units, &[values], &mut sink);
    // Freeing the instance logs what an FMI 2 FMU left allocated, before the summary line.
    drop(units);
    let outcome = match outcome {
        Ok(outcome) => {
            sink.commit().map_err(io)?;
            crate::cleanup::remove(&failed_path(&file));
            crate::interrupt::set_kept(format!("the results are in {}", file.display()));
            outcome
        }
        Err(MasterError::Stopped { signal, .. }) => {
            return Err(SimulateError::Interrupted {
                signal,
                kept: format!("{kept}; the interrupted run was discarded"),
            });
        }
        Err(e) => {
            let partial = failed_path(&file);
            let rows = sink.rows();
            sink.commit_as(&partial)
                .map_err(|source| SimulateError::Io {
                    path: partial.clone(),
                    source,
                })?;
            return Err(SimulateError::Failed {
                error: Box::new(e.into()),
                rows,
                partial,
                kept,
            });
        }
    };
    Ok(Simulated {
        steps: outcome.steps,
        rows: outcome.rows,
        file,
        terminated_by: outcome.terminated_by,
        interface,
        me: stats.get(),
    })
}

/// The CSV columns of the recorded ports: an array's consecutive elements form one column
/// named by the array (values separated by spaces), everything else one column each.
fn columns(ports: &[Port], record: &[usize]) -> (Vec<String>, Vec<usize>) {
    let base = |p: usize| -> Option<&str> {
        let name = &ports[p].name;
        name.ends_with(']')
            .then(|| name.rfind('[').map(|i| &name[..i]))
            .flatten()
            .filter(|b| !array_elements(ports, b).is_empty())
    };
    let (mut names, mut widths): (Vec<String>, Vec<usize>) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < record.len() {
        match base(record[i]) {
            Some(b) => {
                let elements = array_elements(ports, b);
                let n = elements.len();
                if record.len() - i >= n && record[i..i + n] == elements[..] {
                    names.push(b.to_owned());
                    widths.push(n);
                    i += n;
                    continue;
                }
                names.push(ports[record[i]].name.clone());
                widths.push(1);
            }
            None => {
                names.push(ports[record[i]].name.clone());
                widths.push(1);
            }
        }
        i += 1;
    }
    (names, widths)
}

/// The `airmotor info` text: version, capabilities, default experiment, variables.
pub fn describe(fmu: &Fmu) -> String {
    let d = &fmu.description;
    let mut s = String::new();
    let version = if d.fmi_version == FmiVersion::Fmi3 {
        "3.0"
    } else {
        "2.0"
    };
    let interfaces: Vec<&str> = [
        (d.co_simulation.is_some(), "co-simulation"),
        (d.model_exchange.is_some(), "model exchange"),
        (d.scheduled_execution.is_some(), "scheduled execution"),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .map(|(_, n)| *n)
    .collect();
    let _ = writeln!(
        s,
        "{}  (FMI {version} {})",
        d.model_name,
        interfaces.join(", ")
    );
    if let Some(text) = &d.description {
        let _ = writeln!(s, "  {text}");
    }
    let _ = writeln!(s, "  token            {}", d.token);
    if let Some(tool) = &d.generation_tool {
        let _ = writeln!(s, "  generated by     {tool}");
    }
    if let Some(cs) = &d.co_simulation {
        let _ = writeln!(s, "  model identifier {}", cs.model_identifier);
        let flags = [
            (
                "variable step",
                cs.can_handle_variable_communication_step_size,
            ),
            ("get/set state", cs.can_get_and_set_fmu_state),
            ("serialize state", cs.can_serialize_fmu_state),
            (
                "one instance per process",
                cs.can_be_instantiated_only_once_per_process,
            ),
            ("event mode", cs.has_event_mode),
        ];
        let list: Vec<String> = flags
            .iter()
            .map(|(n, on)| format!("{n}: {}", if *on { "yes" } else { "no" }))
            .collect();
        let _ = writeln!(s, "  capabilities     {}", list.join(", "));
    }
    if let Some(e) = &d.default_experiment {
        let f = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            s,
            "  default experiment  start {}  stop {}  step {}  tolerance {}",
            f(e.start_time),
            f(e.stop_time),
            f(e.step_size),
            f(e.tolerance)
        );
    }
    let rows: Vec<[String; 7]> = d
        .variables
        .iter()
        .map(|v| {
            [
                v.name.clone(),
                format!("{:?}", v.causality).to_lowercase(),
                format!("{:?}", v.variability).to_lowercase(),
                if v.dimensions.is_empty() {
                    format!("{:?}", v.ty)
                } else {
                    let dims: Vec<String> = v
                        .dimensions
                        .iter()
                        .map(|dim| match (dim.start, dim.value_reference) {
                            (Some(n), _) => n.to_string(),
                            (None, Some(vr)) => d
                                .variable_by_value_reference(vr)
                                .map_or(format!("vr {vr}"), |p| p.name.clone()),
                            (None, None) => "?".into(),
                        })
                        .collect();
                    format!("{:?}[{}]", v.ty, dims.join(","))
                },
                v.start.clone().unwrap_or_default(),
                v.unit.clone().unwrap_or_default(),
                v.description.clone().unwrap_or_default(),
            ]
        })
        .collect();
    let header = [
        "name",
        "causality",
        "variability",
        "type",
        "start",
        "unit",
        "description",
    ]
    .map(String::from);
    let widths: Vec<usize> = (0..6)
        .map(|c| {
            rows.iter()
                .chain(std::iter::once(&header))
                .map(|r| r[c].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let _ = writeln!(s, "\n  {} variables", d.variables.len());
    for r in std::iter::once(&header).chain(&rows) {
        let mut line = String::from("  ");
        for c in 0..6 {
            let _ = write!(line, "{:<w$}  ", r[c], w = widths[c]);
        }
        line.push_str(&r[6]);
        let _ = writeln!(s, "{}", line.trim_end());
    }
    s
}
