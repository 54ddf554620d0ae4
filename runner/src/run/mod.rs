//! Running a scenario end to end, as a list of stages over one fresh output folder.
//!
//! ```text
//! load (scenario/)  ->  Staging::begin (<out>.tmp-<pid>)
//!   -> simulate    units stepped by the master; rows streamed to results.csv, the columns
//!                  the analysis names kept in memory (keep.rs); order, outcome, log counts
//!   -> identify    [[identify]] sections on the kept columns -> summary.identify
//!   -> criteria    [[criteria]] on the summary and the kept signals -> summary.criteria
//!   -> comparison  comparison.md when models were identified
//!   -> summary.json, then the folder swapped in as one (output.rs)
//! ```
//!
//! A stage is a [`Stage`]: it reads the loaded scenario and the folder being written
//! ([`Context`]) and what the earlier stages produced ([`Artifacts`]), and adds to the
//! latter; data flows one way, down the list. A new stage (control design after
//! identification, a report or an export after the criteria) is one file in `stages/` and
//! one line in [`stages::standard`]; a unit swapped for hardware is a change to the loaded
//! scenario, before the list runs.
//!
//! A stage that fails ends the run: its error, the rows recorded so far and a summary that
//! says what failed go to `<out>.failed/`, and `<out>` keeps its previous results. A failed
//! criterion is not a failure: the run is finished (and `passed` is false). A run a device
//! stopped (a fault, or its link thread answering a signal) is finished too, marked invalid:
//! the stages after the simulation do not run, and its rows are swapped in. Otherwise a
//! signal ([`crate::interrupt`]) stops the master between steps, or the list between stages;
//! the unfinished folder is then removed and nothing of the run is kept.

pub mod keep;
pub mod output;
pub mod stages;
pub mod summary;

pub use output::{OutputError, Staging};
pub use summary::{Failure, Invalid, LogCounts, Summary, UnitSummary};

use crate::import::{Log, Status};
use crate::master::MasterError;
use crate::master::Plan;
use crate::record::write_atomic;
use crate::scenario::{HardwareChoice, LoadOptions, Loader, Scenario, ScenarioError, ScenarioFile};
use keep::Kept;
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
    /// The output folder cannot be used or swapped.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A stage failed: the run's rows and summary are in `failed`, the target is unchanged.
    #[error(
        "{error}; the {rows} rows recorded before the failure and a summary saying what \
         failed are in {failed} ({kept})",
        failed = .failed.display()
    )]
    Failed {
        /// The stage.
        stage: &'static str,
        /// Its error (not a `source`: the message already holds it).
        error: Box<RunError>,
        /// `<out>.failed`.
        failed: PathBuf,
        /// Rows in its `results.csv`.
        rows: u64,
        /// What the output folder kept, as a clause.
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

/// What every stage may read: the loaded scenario and the folder being written.
pub struct Context<'a> {
    /// The scenario (units mutable: the simulation steps them).
    pub scenario: &'a mut Scenario,
    /// The fresh folder the run writes into (swapped in as `--out` when the run finishes).
    pub folder: &'a Path,
}

/// What the stages have produced so far.
#[derive(Debug)]
pub struct Artifacts {
    /// The summary, filled in stage by stage.
    pub summary: Summary,
    /// The recorded values the analysis stages read (set by the simulation).
    pub kept: Kept,
}

/// One stage of a run.
pub trait Stage {
    /// Its name (in `summary.json` and errors when it fails).
    fn name(&self) -> &'static str;
    /// Runs on the scenario and what the earlier stages produced, adding to the latter.
    fn run(&self, cx: &mut Context<'_>, made: &mut Artifacts) -> Result<(), RunError>;
}

/// A finished run: its summary and where its files are.
#[derive(Debug)]
pub struct Finished {
    /// The summary (also in `summary.json`).
    pub summary: Summary,
    /// The output folder.
    pub folder: PathBuf,
}

impl Finished {
    /// The recorded rows (time first), read back from the results file.
    pub fn rows(&self) -> Result<Vec<Vec<f64>>, airmotor_sysid::data::csv::CsvError> {
        let csv = airmotor_sysid::data::csv::Csv::open(&self.folder.join(&self.summary.results))?;
        let all: Vec<usize> = (0..csv.names().len()).collect();
        let columns = csv.read(&all)?;
        let n = columns.first().map_or(0, Vec::len);
        Ok((0..n)
            .map(|i| columns.iter().map(|c| c[i]).collect())
            .collect())
    }
}

/// How `airmotor run` loads and runs a scenario.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// FMU logging and the size limits.
    pub load: LoadOptions,
    /// Units swapped for devices (`--hardware`).
    pub hardware: HardwareChoice,
    /// The stop time instead of the scenario's (`--stop-time`).
    pub stop_time: Option<f64>,
}

/// Loads, runs and records a scenario into `out_dir` (FMU logging off, size limits on).
pub fn run_scenario(file: &Path, out_dir: &Path, log: Arc<Log>) -> Result<Finished, RunError> {
    run_scenario_with(file, out_dir, log, RunOptions::default())
}

/// Reads a scenario, with the stop time overridden when given.
fn read(file: &Path, stop_time: Option<f64>) -> Result<(Loader<'_>, ScenarioFile), RunError> {
    let (loader, mut spec) = Loader::read(file)?;
    if let Some(t) = stop_time {
        spec.experiment.stop = t;
    }
    Ok((loader, spec))
}

/// Loads a scenario with `options` (units swapped for devices, the stop time overridden)
/// and runs the standard stages into `out_dir`.
pub fn run_scenario_with(
    file: &Path,
    out_dir: &Path,
    log: Arc<Log>,
    options: RunOptions,
) -> Result<Finished, RunError> {
    let (loader, spec) = read(file, options.stop_time)?;
    let scenario = loader
        .with_hardware(options.hardware)
        .load(spec, log, &options.load)?;
    run_loaded(scenario, out_dir, &stages::standard())
}

/// Checks a scenario (its units, device files and register maps against the variables, the
/// connections and the plan) without running it, writing anything, or talking to a device;
/// returns what a run would do, in words.
pub fn dry_run(file: &Path, log: Arc<Log>, options: RunOptions) -> Result<String, RunError> {
    let (loader, spec) = read(file, options.stop_time)?;
    let mut scenario = loader
        .with_hardware(options.hardware)
        .load(spec, log, &options.load)?;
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

/// Runs `stages` on a loaded scenario into a fresh folder and swaps it in as `out_dir`.
pub fn run_loaded(
    mut scenario: Scenario,
    out_dir: &Path,
    stages: &[Box<dyn Stage>],
) -> Result<Finished, RunError> {
    let staging = Staging::begin(out_dir)?;
    crate::interrupt::set_kept(format!(
        "{}; the interrupted run was discarded",
        staging.kept()
    ));
    let mut made = Artifacts {
        summary: Summary::of(&scenario, "results.csv"),
        kept: Kept::default(),
    };
    let mut failure = None;
    {
        let mut cx = Context {
            scenario: &mut scenario,
            folder: staging.folder(),
        };
        for stage in stages {
            interrupted(&staging)?;
            match stage.run(&mut cx, &mut made) {
                // A device stopped the run (a fault or a stop signal): the rows so far are
                // the result, marked invalid; the stages after it do not run on them.
                Ok(()) if !made.summary.valid => break,
                Ok(()) => {}
                Err(RunError::Master(MasterError::Stopped { signal, .. })) => {
                    return Err(RunError::Interrupted {
                        signal,
                        kept: interrupted_kept(&staging),
                    });
                }
                Err(e) => {
                    failure = Some((stage.name(), e));
                    break;
                }
            }
        }
    }
    if made.summary.valid {
        interrupted(&staging)?;
    }
    let json_path = staging.folder().join(output::MARKER);
    let io = |path: &Path| {
        let path = path.to_owned();
        move |source| RunError::Io { path, source }
    };
    let Some((stage, error)) = failure else {
        let json = serde_json::to_vec_pretty(&made.summary).unwrap_or_default();
        write_atomic(&json_path, &json).map_err(io(&json_path))?;
        staging.commit()?;
        crate::interrupt::set_kept(format!(
            "the finished run's results are in {}",
            out_dir.display()
        ));
        return Ok(Finished {
            summary: made.summary,
            folder: out_dir.to_owned(),
        });
    };
    if let RunError::Master(MasterError::Plan(_) | MasterError::AlgebraicLoop(_)) = error {
        // The wiring was refused before anything ran: nothing to keep (the staging folder
        // goes when it drops).
        return Err(error);
    }
    let failed = staging.failed_folder();
    let kept = staging.kept();
    let rows = made.summary.outcome.rows;
    made.summary.passed = false;
    made.summary.failed = Some(Failure {
        stage: stage.into(),
        error: error.to_string(),
        partial_results: failed.join(&made.summary.results).display().to_string(),
        rows,
        out: out_dir.display().to_string(),
    });
    let json = serde_json::to_vec_pretty(&made.summary).unwrap_or_default();
    write_atomic(&json_path, &json).map_err(io(&json_path))?;
    let failed = staging.fail()?;
    Err(RunError::Failed {
        stage,
        error: Box::new(error),
        failed,
        rows,
        kept,
    })
}

/// What an interrupted run keeps, as a clause.
fn interrupted_kept(staging: &Staging) -> String {
    format!("{}; the interrupted run was discarded", staging.kept())
}

/// An error if a signal asked to stop.
fn interrupted(staging: &Staging) -> Result<(), RunError> {
    match crate::interrupt::requested() {
        Some(signal) => Err(RunError::Interrupted {
            signal,
            kept: interrupted_kept(staging),
        }),
        None => Ok(()),
    }
}

/// The units' log messages counted by status.
pub(crate) fn log_counts(log: &Log) -> LogCounts {
    let records = log.records();
    LogCounts {
        warnings: records
            .iter()
            .filter(|r| r.status == Status::Warning)
            .count(),
        errors: records
            .iter()
            .filter(|r| r.status >= Status::Error && r.status != Status::Pending)
            .count(),
    }
}
