//! The run as data: what `summary.json` holds. The stages fill it in turn (the simulation its
//! units' order, outcome and log counts; identification its models; the criteria their
//! results), and a failed run says which stage failed and where its rows are.

use crate::criteria::CriterionResult;
use crate::master::RunOutcome;
use crate::scenario::Scenario;
use airmotor_sysid::study::{ModelReport, OrderTable};
use std::collections::BTreeMap;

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

/// Why a run is not valid (a device stopped it).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Invalid {
    /// The unit that stopped it.
    pub unit: String,
    /// Why.
    pub reason: String,
    /// Scenario time, s.
    pub time: Option<f64>,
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
    /// Whether every criterion passed (false for a failed or invalid run).
    pub passed: bool,
    /// False when a device stopped the run (a fault or a stop signal): the rows up to the stop
    /// are kept, but identification and criteria are not run on them.
    pub valid: bool,
    /// Why the run is not valid: the unit, the reason and the scenario time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub invalid: Option<Invalid>,
    /// The hardware units' timing, requests, faults and safe state.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub hardware: Vec<crate::unit::UnitReport>,
    /// Parameters and start values of units swapped for devices, not applied.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ignored: Vec<String>,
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
            valid: true,
            invalid: None,
            hardware: Vec::new(),
            ignored: scenario.ignored.clone(),
            failed: None,
        }
    }
}
