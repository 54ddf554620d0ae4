//! Running a scenario end to end: load and check it, step the units, write the results
//! (`results.csv`, `summary.json`) atomically, and return the summary as data.

use crate::import::{Log, Status};
use crate::master::{MasterError, Plan, RunOutcome};
use crate::record::{CsvSink, write_atomic};
use crate::scenario::{Loader, Scenario, ScenarioError};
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
    /// The `.fmu` as written in the scenario.
    pub fmu: String,
    /// `2.0` or `3.0`.
    pub fmi_version: String,
    /// The model's name.
    pub model_name: String,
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
    let (loader, spec) = Loader::read(file)?;
    let scenario = loader.load(spec, log.clone(), false)?;
    run_loaded(scenario, out_dir, "results.csv")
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
    let outcome = plan.run(&mut scenario.units, &scenario.start_values, &mut sink);
    // Rows recorded before a failure are still worth keeping: commit, then report.
    let rows = sink.commit().map_err(io(&csv_path))?.unwrap_or_default();
    let outcome = outcome?;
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
            .zip(&scenario.fmus)
            .map(|(u, f)| UnitSummary {
                name: u.name.get_ref().clone(),
                fmu: u.fmu.get_ref().clone(),
                fmi_version: match f.description.fmi_version {
                    model_description::FmiVersion::Fmi2 => "2.0".into(),
                    model_description::FmiVersion::Fmi3 => "3.0".into(),
                },
                model_name: f.description.model_name.clone(),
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
    };
    let json_path = out_dir.join("summary.json");
    let json = serde_json::to_vec_pretty(&summary).unwrap_or_default();
    write_atomic(&json_path, &json).map_err(io(&json_path))?;
    Ok(Finished { summary, rows })
}
