//! Running a scenario end to end: load and check it, step the units, write the results
//! (`results.csv`, `summary.json`) atomically, and return the summary as data.

use crate::criteria::{CriterionResult, Signal, check, signal_check};
use crate::import::{Log, Status};
use crate::master::{MasterError, Plan, RunOutcome};
use crate::record::{CsvSink, write_atomic};
use crate::scenario::IdentifySpec;
use crate::scenario::{HardwareChoice, Loader, Scenario, ScenarioError, ScenarioFile};
use crate::unit::UnitReport;
use airmotor_sysid::data::Dataset;
use airmotor_sysid::study::spec::ModelSpec;
use airmotor_sysid::study::{self, ModelReport, OrderTable, StudyOptions};
use airmotor_sysid::util::progress::TerminalProgress;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario file is wrong.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The run could not be planned or a unit failed.
    #[error(transparent)]
    Master(#[from] MasterError),
    /// An identification failed.
    #[error("[[identify]] `{name}`: {message}")]
    Identify {
        /// The section's name.
        name: String,
        /// What failed.
        message: String,
    },
    /// A criterion cannot be evaluated.
    #[error(transparent)]
    Criterion(#[from] crate::criteria::CriterionError),
    /// A result file could not be written.
    #[error("{path}: {source}", path = .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// One unit in the summary.
#[derive(Debug, Clone, serde::Serialize)]
pub struct UnitSummary {
    /// Unit name.
    pub name: String,
    /// The `.fmu` as written in the scenario (None for a device).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fmu: Option<String>,
    /// The device file of a hardware unit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hardware: Option<String>,
    /// `2.0` or `3.0`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fmi_version: Option<String>,
    /// The model's name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_name: Option<String>,
}

/// Counts of the units' log messages by status.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct LogCounts {
    /// Warnings.
    pub warnings: usize,
    /// Errors and fatal errors.
    pub errors: usize,
}

/// What `summary.json` holds: the run, as data.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Summary {
    /// The scenario file.
    pub scenario: String,
    /// Its description.
    pub description: Option<String>,
    /// The units.
    pub units: Vec<UnitSummary>,
    /// Start, stop, step.
    pub experiment: [f64; 3],
    /// `gauss-seidel` or `jacobi`.
    pub algorithm: crate::master::Algorithm,
    /// Units in the order they were stepped.
    pub order: Vec<String>,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// The results file, relative to the output folder.
    pub results: String,
    /// Its columns after `time`.
    pub columns: Vec<String>,
    /// Log message counts.
    pub log: LogCounts,
    /// Identified models by name.
    pub identify: BTreeMap<String, ModelReport>,
    /// Order-selection tables.
    pub order_selection: Vec<OrderTable>,
    /// Signal metrics published by criteria with an `id`, by id.
    pub metrics: BTreeMap<String, serde_json::Value>,
    /// Criteria and their outcome.
    pub criteria: Vec<CriterionResult>,
    /// Whether every criterion passed.
    pub passed: bool,
    /// False when a device stopped the run (a fault or a stop signal): the rows up to the stop
    /// are kept, but identification and criteria are not run on them.
    pub valid: bool,
    /// Why the run is not valid: the unit, the reason and the scenario time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub invalid: Option<Invalid>,
    /// The hardware units' timing, requests, faults and safe state.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub hardware: Vec<UnitReport>,
    /// Parameters and start values of units swapped for devices, not applied.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ignored: Vec<String>,
}

/// Why a run is not valid.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Invalid {
    /// The unit that stopped it.
    pub unit: String,
    /// Why.
    pub reason: String,
    /// Scenario time, s.
    pub time: Option<f64>,
}

/// A finished run: its summary and the recorded rows (time first).
pub struct Finished {
    /// The summary (also in `summary.json`).
    pub summary: Summary,
    /// Recorded rows.
    pub rows: Vec<Vec<f64>>,
}

/// Loads, runs and records a scenario into `out_dir`.
pub fn run_scenario(file: &Path, out_dir: &Path, log: Arc<Log>) -> Result<Finished, RunError> {
    run_scenario_with(file, out_dir, log, HardwareChoice::default(), None)
}

/// Reads a scenario, with the stop time overridden when given.
fn read(file: &Path, stop_time: Option<f64>) -> Result<(Loader<'_>, ScenarioFile), RunError> {
    let (loader, mut spec) = Loader::read(file)?;
    if let Some(t) = stop_time {
        spec.experiment.stop = t;
    }
    Ok((loader, spec))
}

/// Like [`run_scenario`], with units swapped for devices (`--hardware UNIT=DEVICE.toml`) and
/// the stop time overridden when given.
pub fn run_scenario_with(
    file: &Path,
    out_dir: &Path,
    log: Arc<Log>,
    hardware: HardwareChoice,
    stop_time: Option<f64>,
) -> Result<Finished, RunError> {
    let (loader, spec) = read(file, stop_time)?;
    let scenario = loader
        .with_hardware(hardware)
        .load(spec, log.clone(), false)?;
    run_loaded(scenario, out_dir, "results.csv")
}

/// Checks a scenario (its units, device files and register maps against the variables, the
/// connections and the plan) without running it, writing anything, or talking to a device;
/// returns what a run would do, in words.
pub fn dry_run(
    file: &Path,
    log: Arc<Log>,
    hardware: HardwareChoice,
    stop_time: Option<f64>,
) -> Result<String, RunError> {
    let (loader, spec) = read(file, stop_time)?;
    let mut scenario = loader.with_hardware(hardware).load(spec, log, false)?;
    let record: Vec<_> = scenario.record.iter().map(|(_, p)| *p).collect();
    let drives = std::mem::take(&mut scenario.drives);
    let plan = Plan::new(
        &scenario.units,
        &scenario.connections,
        drives,
        &record,
        *scenario.spec.record.decimation.get_ref(),
        scenario.grid,
        scenario.spec.experiment.algorithm,
    )?;
    let g = scenario.grid;
    let mut text = format!(
        "{}: {} units, {} connections, {} steps of {} s from {} to {}, stepped in the order {}\n",
        scenario.file.display(),
        scenario.units.len(),
        scenario.connections.len(),
        g.steps(),
        g.step,
        g.start,
        g.stop,
        plan.order()
            .iter()
            .map(|&u| scenario.units[u].name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (_, description) in &scenario.hardware {
        text.push_str(description);
    }
    for name in &scenario.ignored {
        text.push_str(&format!("not applied to the device: {name}\n"));
    }
    text.push_str(&format!(
        "records {} columns: {}\n",
        scenario.record.len(),
        scenario
            .record
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    if !scenario.hardware.is_empty() {
        text.push_str("dry run: nothing was connected to, written or recorded\n");
    }
    Ok(text)
}

/// Runs a loaded scenario, writing `results` and `summary.json` into `out_dir`.
pub fn run_loaded(
    mut scenario: Scenario,
    out_dir: &Path,
    results: &str,
) -> Result<Finished, RunError> {
    let record: Vec<_> = scenario.record.iter().map(|(_, p)| *p).collect();
    let columns: Vec<String> = scenario.record.iter().map(|(n, _)| n.clone()).collect();
    let drives = std::mem::take(&mut scenario.drives);
    let algorithm = scenario.spec.experiment.algorithm;
    let decimation = *scenario.spec.record.decimation.get_ref();
    let mut plan = Plan::new(
        &scenario.units,
        &scenario.connections,
        drives,
        &record,
        decimation,
        scenario.grid,
        algorithm,
    )?;
    let csv_path = out_dir.join(results);
    let io = |path: &Path| {
        let path = path.to_owned();
        move |source| RunError::Io { path, source }
    };
    let mut sink = CsvSink::create(&csv_path, &columns, true).map_err(io(&csv_path))?;
    #[cfg(feature = "hardware")]
    if !scenario.hardware.is_empty() {
        // Ctrl-C and SIGTERM then reach the devices' link threads, which go safe.
        crate::hardware::install_stop_handler();
    }
    let outcome = plan.run(&mut scenario.units, &scenario.start_values, &mut sink);
    // Rows recorded before a failure are still worth keeping: commit, then report.
    let rows = sink.commit().map_err(io(&csv_path))?.unwrap_or_default();
    let outcome = outcome?;
    let reports: Vec<UnitReport> = scenario
        .units
        .iter_mut()
        .filter_map(|u| u.report())
        .collect();
    let invalid = reports.iter().find(|r| !r.valid).map(|r| Invalid {
        unit: r.unit.clone(),
        reason: r.reason.clone().unwrap_or_default(),
        time: r.time,
    });
    let records = scenario.log.records();
    let log = LogCounts {
        warnings: records
            .iter()
            .filter(|r| r.status == Status::Warning)
            .count(),
        errors: records
            .iter()
            .filter(|r| r.status >= Status::Error && r.status != Status::Pending)
            .count(),
    };
    let summary = Summary {
        scenario: scenario.file.display().to_string(),
        description: scenario.spec.description.clone(),
        units: scenario
            .spec
            .units
            .iter()
            .zip(scenario.fmus.iter().zip(&scenario.devices))
            .map(|(u, (f, device))| UnitSummary {
                name: u.name.get_ref().clone(),
                fmu: f.as_ref().and(u.fmu.as_ref()).map(|p| p.get_ref().clone()),
                hardware: device.as_ref().map(|d| d.display().to_string()),
                fmi_version: f.as_ref().map(|f| match f.description.fmi_version {
                    model_description::FmiVersion::Fmi2 => "2.0".into(),
                    model_description::FmiVersion::Fmi3 => "3.0".into(),
                }),
                model_name: f.as_ref().map(|f| f.description.model_name.clone()),
            })
            .collect(),
        experiment: [scenario.grid.start, scenario.grid.stop, scenario.grid.step],
        algorithm,
        order: plan
            .order()
            .iter()
            .map(|&u| scenario.units[u].name().to_owned())
            .collect(),
        outcome,
        results: results.to_owned(),
        columns,
        log,
        identify: BTreeMap::new(),
        order_selection: Vec::new(),
        metrics: BTreeMap::new(),
        criteria: Vec::new(),
        passed: invalid.is_none(),
        valid: invalid.is_none(),
        invalid,
        hardware: reports,
        ignored: scenario.ignored.clone(),
    };
    let mut summary = summary;
    if !summary.valid {
        // A device stopped the run: the rows are kept, but they are not the experiment.
        let json_path = out_dir.join("summary.json");
        let json = serde_json::to_vec_pretty(&summary).unwrap_or_default();
        write_atomic(&json_path, &json).map_err(io(&json_path))?;
        return Ok(Finished { summary, rows });
    }
    for spec in &scenario.spec.identify {
        let (models, tables) = identify(spec, &summary.columns, &rows)?;
        for m in models {
            if summary.identify.contains_key(&m.name) {
                return Err(RunError::Identify {
                    name: spec.name.clone(),
                    message: format!("two models are named `{}`", m.name),
                });
            }
            summary.identify.insert(m.name.clone(), m);
        }
        summary.order_selection.extend(tables);
    }
    let mut value = serde_json::to_value(&summary).unwrap_or_default();
    for (i, c) in scenario.spec.criteria.iter().enumerate() {
        let name = c
            .name
            .clone()
            .or_else(|| c.check.clone())
            .unwrap_or_else(|| {
                format!(
                    "{} of {}",
                    c.metric.as_deref().unwrap_or("?"),
                    c.signal.as_deref().unwrap_or("?")
                )
            });
        let result = match (&c.check, &c.signal) {
            (Some(text), None) => check(&value, &name, text)?,
            (None, Some(signal)) => {
                let col = summary
                    .columns
                    .iter()
                    .position(|n| n == signal)
                    .ok_or_else(|| crate::criteria::CriterionError {
                        name: name.clone(),
                        message: format!(
                            "`{signal}` is not recorded; add it to [record] variables"
                        ),
                    })?;
                let time: Vec<f64> = rows.iter().map(|r| r[0]).collect();
                let values: Vec<f64> = rows.iter().map(|r| r[col + 1]).collect();
                signal_check(
                    c,
                    &name,
                    &Signal {
                        time: &time,
                        values: &values,
                    },
                )?
            }
            _ => {
                return Err(RunError::Criterion(crate::criteria::CriterionError {
                    name: format!("#{}", i + 1),
                    message: "give either `check = \"PATH OP VALUE\"` or `signal` with `metric`, `target`, `op` and `bound`".into(),
                }));
            }
        };
        if let Some(id) = &c.id {
            let bad = |message: String| {
                RunError::Criterion(crate::criteria::CriterionError {
                    name: name.clone(),
                    message,
                })
            };
            if c.signal.is_none() {
                return Err(bad(format!(
                    "id = \"{id}\": only a signal criterion publishes a metric"
                )));
            }
            if id.is_empty() || !id.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_') {
                return Err(bad(format!(
                    "id = \"{id}\": use letters, digits and `_` (it becomes the path metrics.{id})"
                )));
            }
            if summary.metrics.contains_key(id) {
                return Err(bad(format!("id = \"{id}\": two criteria publish this id")));
            }
            summary.metrics.insert(id.clone(), result.measured.clone());
            value["metrics"][id.as_str()] = result.measured.clone();
        }
        summary.passed &= result.pass;
        summary.criteria.push(result);
    }
    if !summary.identify.is_empty() {
        let path = out_dir.join("comparison.md");
        let models: Vec<ModelReport> = summary.identify.values().cloned().collect();
        let text = format!(
            "# Models of `{}`\n\nFits in % (100 (1 - |y - yhat| / |y - mean y|)) on the estimation and \
             test sets, one step ahead (OSA) and free run (MPO); the five correlation tests on the \
             estimation residuals; training time on this machine (the only figure that changes \
             from run to run).\n\n{}",
            scenario.file.display(),
            study::comparison(&models)
        );
        write_atomic(&path, text.as_bytes()).map_err(io(&path))?;
    }
    let json_path = out_dir.join("summary.json");
    let json = serde_json::to_vec_pretty(&summary).unwrap_or_default();
    write_atomic(&json_path, &json).map_err(io(&json_path))?;
    Ok(Finished { summary, rows })
}

/// Runs one `[[identify]]` section on the recorded rows.
fn identify(
    spec: &IdentifySpec,
    columns: &[String],
    rows: &[Vec<f64>],
) -> Result<(Vec<ModelReport>, Vec<OrderTable>), RunError> {
    let fail = |message: String| RunError::Identify {
        name: spec.name.clone(),
        message,
    };
    let column = |name: &str| {
        columns
            .iter()
            .position(|c| c == name)
            .map(|i| i + 1)
            .ok_or_else(|| fail(format!("`{name}` is not recorded")))
    };
    let (u, y) = (
        column(spec.input.get_ref())?,
        column(spec.output.get_ref())?,
    );
    let keep: Vec<&Vec<f64>> = rows
        .iter()
        .filter(|r| {
            spec.from.is_none_or(|f| r[0] >= f - 1e-9) && spec.to.is_none_or(|t| r[0] <= t + 1e-9)
        })
        .collect();
    let mut data = Dataset::new(
        keep.iter().map(|r| r[u]).collect(),
        keep.iter().map(|r| r[y]).collect(),
    )
    .map_err(|e| fail(e.0))?;
    if let Some([low, high]) = spec.select_output {
        data = data.select_output_range(low, high);
    }
    let specs = spec
        .models
        .iter()
        .map(|m| {
            let mut parsed = ModelSpec::parse(m.get_ref()).map_err(|e| fail(e.0))?;
            if !m.get_ref().contains("name=") {
                parsed.name = format!("{}_{}", spec.name, parsed.name);
            }
            Ok(parsed)
        })
        .collect::<Result<Vec<_>, RunError>>()?;
    let options = StudyOptions {
        split: spec.split,
        normalize: spec.normalize,
        remove_offset: spec.remove_offset,
        lags: spec.lags,
    };
    let report = study::run_with(&data, &specs, &options, &mut TerminalProgress::auto())
        .map_err(|e| fail(e.0))?;
    Ok((report.models, report.order_selection))
}
