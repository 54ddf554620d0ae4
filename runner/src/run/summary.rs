//! The run as data: what `summary.json` holds. The stages fill it in turn (the simulation its
//! units' order, outcome and log counts; identification its models; the criteria their
//! results), and a failed run says which stage failed and where its rows are.

use crate::criteria::CriterionResult;
use crate::identify::study::{ModelReport, OrderTable};
use crate::master::RunOutcome;
use crate::scenario::Scenario;
use std::collections::BTreeMap;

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

/// What failed in a run that did not finish.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Failure {
    /// The stage that failed (`simulate`, `identify`, `criteria`, ...).
    pub stage: String,
    /// Its error.
    pub error: String,
    /// The rows recorded before the failure: this folder's `results.csv`.
    pub partial_results: String,
    /// How many rows that file holds.
    pub rows: u64,
    /// The output folder the run was meant for, which kept its previous contents.
    pub out: String,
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
    /// Whether every criterion passed (false for a failed run).
    pub passed: bool,
    /// Set when the run failed: what failed and where its rows are.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failed: Option<Failure>,
}

impl Summary {
    /// The summary of `scenario` before anything ran: its units, grid and columns.
    pub fn of(scenario: &Scenario, results: &str) -> Summary {
        Summary {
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
            algorithm: scenario.spec.experiment.algorithm,
            order: Vec::new(),
            outcome: RunOutcome {
                steps: 0,
                rows: 0,
                end_time: scenario.grid.start,
                terminated_by: None,
            },
            results: results.to_owned(),
            columns: scenario.record.iter().map(|(n, _)| n.clone()).collect(),
            log: LogCounts::default(),
            identify: BTreeMap::new(),
            order_selection: Vec::new(),
            metrics: BTreeMap::new(),
            criteria: Vec::new(),
            passed: true,
            failed: None,
        }
    }
}
