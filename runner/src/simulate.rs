//! `airmotor simulate` and `airmotor info`: one FMU with fmusim / FMPy semantics: defaults
//! from the DefaultExperiment, inputs from CSV (continuous ones interpolated linearly,
//! discrete ones held), start values from a parameter file and `NAME=VALUE`, every output
//! recorded by default. Options are checked before anything runs; the result file is written
//! under a temporary name and renamed when complete, and a failed run's rows go to
//! `<name>.failed.<ext>` beside it, so a good result file is never replaced by a partial one.

use crate::import::{Fmu, ImportError, Log, Logging};
use crate::master::{Algorithm, Drive, MasterError, Plan, PortRef, TimeGrid};
use crate::record::CsvSink;
use crate::scenario::{first_refused, stimulus};
use crate::suggest::closest;
use crate::unit::{Direction, FmuUnit, PortType, Unit, UnitError, Value};
use airmotor_sysid::data::csv::Csv;
use model_description::FmiVersion;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What `simulate` may be told.
#[derive(Debug, Clone, Default)]
pub struct SimulateOptions {
    /// Start time.
    pub start_time: Option<f64>,
    /// Stop time.
    pub stop_time: Option<f64>,
    /// Communication step.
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
}

/// The port named `name`, or an error with the closest name.
fn find_port(unit: &dyn Unit, name: &str, what: &str) -> Result<usize, SimulateError> {
    unit.ports()
        .iter()
        .position(|p| p.name == name)
        .ok_or_else(|| {
            let hint = closest(name, unit.ports().iter().map(|p| p.name.as_str()))
                .map(|c| format!(" (did you mean `{c}`?)"))
                .unwrap_or_default();
            SimulateError::Option(format!("{what}: the FMU has no variable `{name}`{hint}"))
        })
}

/// The input columns of a CSV file's header (after `time`), read by the one CSV reader.
fn csv_columns(path: &Path) -> Result<Vec<String>, SimulateError> {
    let csv = Csv::open(path).map_err(|e| SimulateError::Option(e.to_string()))?;
    let names = csv.names();
    if names.first().map(String::as_str) != Some("time") {
        return Err(SimulateError::Option(format!(
            "{}: line {}: the first column must be `time`",
            path.display(),
            csv.header_line()
        )));
    }
    Ok(names[1..].to_vec())
}

/// Runs one FMU and writes its results.
pub fn simulate(
    path: &Path,
    options: &SimulateOptions,
    log: Arc<Log>,
) -> Result<Simulated, SimulateError> {
    let fmu = Fmu::open(path)?;
    let de = fmu.description.default_experiment.unwrap_or_default();
    let start = options.start_time.or(de.start_time).unwrap_or(0.0);
    let stop = options.stop_time.or(de.stop_time).unwrap_or(start + 1.0);
    let step = options
        .step_size
        .or(de.step_size)
        .unwrap_or((stop - start) / 500.0);
    let grid = TimeGrid { start, stop, step };
    let unit = FmuUnit::new(&fmu, fmu.model_identifier(), log, &options.logging)?;
    let mut units: Vec<Box<dyn Unit>> = vec![Box::new(unit)];
    let unit = units[0].as_ref();

    let mut values = match &options.parameters_file {
        Some(file) => crate::params_file::ParameterFile::read(file)?.start_values(
            unit,
            &fmu.description.model_name,
            options.parameters_prefix.as_deref(),
        )?,
        None if options.parameters_prefix.is_some() => {
            return Err(SimulateError::Option(
                "--parameters-prefix without --parameters-file: give the file it is for".into(),
            ));
        }
        None => Vec::new(),
    };
    for text in &options.start_values {
        let (name, value) = text.split_once('=').ok_or_else(|| {
            SimulateError::Option(format!("--start-value {text}: write NAME=VALUE"))
        })?;
        let p = find_port(unit, name.trim(), "--start-value")?;
        let port = &unit.ports()[p];
        let value = value.trim();
        let parsed = match port.ty {
            PortType::String => Value::Text(value.to_owned()),
            PortType::Boolean => match value {
                "true" | "1" => Value::Number(1.0),
                "false" | "0" => Value::Number(0.0),
                _ => {
                    return Err(SimulateError::Option(format!(
                        "--start-value {text}: `{name}` is Boolean: write true or false"
                    )));
                }
            },
            PortType::Float64 | PortType::Int32 => {
                Value::Number(value.parse::<f64>().map_err(|_| {
                    SimulateError::Option(format!(
                        "--start-value {text}: `{value}` is not a number"
                    ))
                })?)
            }
        };
        if let Value::Number(x) = parsed
            && let Some(why) = port.refuses(x)
        {
            return Err(SimulateError::Option(format!(
                "--start-value {text}: {why}"
            )));
        }
        values.push((p, parsed));
    }

    let mut drives = Vec::new();
    // Input columns checked against their variables' ranges once the size is known to be fine.
    let mut checks = Vec::new();
    if let Some(file) = &options.input_file {
        let base = file.parent().map(Path::to_owned).unwrap_or_default();
        let name_in_base = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        for column in csv_columns(file)? {
            let p = find_port(unit, &column, &format!("{}: column", file.display()))?;
            let port = &unit.ports()[p];
            if port.direction != Direction::Input {
                return Err(SimulateError::Option(format!(
                    "{}: column `{column}` is not an input of the FMU",
                    file.display()
                )));
            }
            let mut table = toml::Table::new();
            table.insert("kind".into(), "table".into());
            table.insert("file".into(), name_in_base.clone().into());
            table.insert("column".into(), column.clone().into());
            table.insert(
                "interpolation".into(),
                (if port.discrete { "hold" } else { "linear" }).into(),
            );
            let spec: stimulus::StimulusSpec =
                serde::Deserialize::deserialize(toml::Value::Table(table))
                    .map_err(|e| SimulateError::Option(format!("{}: {e}", file.display())))?;
            let signal = stimulus::compile(&spec, &base, step)
                .map_err(|e| SimulateError::Option(format!("{}: {e}", file.display())))?;
            checks.push((p, column, signal.clone()));
            drives.push(Drive {
                target: PortRef { unit: 0, port: p },
                signal: Box::new(move |n, t| signal.at(n, t)),
            });
        }
    }

    let record: Vec<usize> = if options.output_variables.is_empty() {
        (0..unit.ports().len())
            .filter(|&p| {
                unit.ports()[p].direction == Direction::Output
                    && unit.ports()[p].ty != PortType::String
            })
            .collect()
    } else {
        options
            .output_variables
            .iter()
            .map(|n| find_port(unit, n, "--output-variable"))
            .collect::<Result<_, _>>()?
    };
    let names: Vec<String> = record
        .iter()
        .map(|&p| unit.ports()[p].name.clone())
        .collect();
    let refs: Vec<PortRef> = record
        .iter()
        .map(|&port| PortRef { unit: 0, port })
        .collect();
    let mut plan = Plan::new(&units, &[], drives, &refs, 1, grid, Algorithm::GaussSeidel)?;
    let steps = grid.steps();
    if let Some(why) = crate::record::too_big(steps, steps + 1, names.len() + 1)
        && !options.force
    {
        return Err(SimulateError::Option(format!(
            "the run is too big: {why}; pass --force to run it anyway, or record fewer \
             variables (--output-variable), a longer --step-size or a shorter run"
        )));
    }
    for (p, column, signal) in checks {
        if let Some(why) = first_refused(&units[0].ports()[p], grid, &|n, t| signal.at(n, t)) {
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
    let mut sink = CsvSink::create(&file, &names).map_err(io)?;
    let outcome = plan.run(&mut units, &[values], &mut sink);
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
    })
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
    let _ = writeln!(s, "{}  (FMI {version} co-simulation)", d.model_name);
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
                format!("{:?}", v.ty),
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
