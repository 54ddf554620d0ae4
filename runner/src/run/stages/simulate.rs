//! The simulation stage: plans the master over the scenario's units, steps them to the stop
//! time, streams every recorded row to `results.csv` and keeps in memory only what the
//! analysis stages read; the units' log messages are counted for the summary (criteria may
//! check them), and the units' own reports (a device's timing and safe state) added, with
//! the run marked invalid when a device stopped it. Rows recorded before a failure are
//! written all the same.

use crate::master::{MasterError, Plan, RunOutcome};
use crate::record::CsvSink;
use crate::run::keep::{Needs, Tap};
use crate::run::{Artifacts, Context, Invalid, RunError, Stage};

/// Steps the units and records.
pub struct Simulate;

impl Stage for Simulate {
    fn name(&self) -> &'static str {
        "simulate"
    }

    fn run(&self, cx: &mut Context<'_>, made: &mut Artifacts) -> Result<(), RunError> {
        let scenario = &mut *cx.scenario;
        let record: Vec<_> = scenario.record.iter().map(|(_, p)| *p).collect();
        let columns = made.summary.columns.clone();
        let drives = std::mem::take(&mut scenario.drives);
        let mut plan = Plan::new(
            &scenario.units,
            &scenario.connections,
            drives,
            &record,
            *scenario.spec.record.decimation.get_ref(),
            scenario.grid,
            scenario.spec.experiment.algorithm,
        )?;
        if scenario.hardware.is_empty() {
            plan.stop_when(&crate::interrupt::SIGNAL);
        } else {
            // A device's link thread ends the run on Ctrl-C / SIGTERM (after writing the safe
            // values), and the rows up to there are kept as an invalid run: the master must
            // not cut it short, nor the signal watcher remove it.
            #[cfg(feature = "hardware")]
            crate::hardware::install_stop_handler();
            crate::interrupt::wait_for_main();
        }
        made.summary.order = plan
            .order()
            .iter()
            .map(|&u| scenario.units[u].name().to_owned())
            .collect();
        let csv_path = cx.folder.join(&made.summary.results);
        let io = |source| RunError::Io {
            path: csv_path.clone(),
            source,
        };
        let mut sink = CsvSink::create(&csv_path, &columns).map_err(io)?;
        let needs = Needs::of(&scenario.spec, &columns);
        let mut tap = Tap::new(&mut sink, &needs, &columns);
        let outcome = plan.run(&mut scenario.units, &scenario.start_values, &mut tap);
        made.kept = tap.kept;
        made.summary.log = crate::run::log_counts(&scenario.log);
        let (rows, last_time) = (sink.rows(), sink.last_time());
        let outcome = match outcome {
            // Interrupted: the folder is discarded, the partial file with it.
            Err(e @ MasterError::Stopped { .. }) => return Err(e.into()),
            other => other,
        };
        // Rows recorded before a failure are still worth keeping: commit, then report.
        sink.commit().map_err(io)?;
        match outcome {
            Ok(outcome) => {
                made.summary.outcome = outcome;
                let reports: Vec<crate::unit::UnitReport> = scenario
                    .units
                    .iter_mut()
                    .filter_map(|u| u.report())
                    .collect();
                let invalid = reports.iter().find(|r| !r.valid).map(|r| Invalid {
                    unit: r.unit.clone(),
                    reason: r.reason.clone().unwrap_or_default(),
                    time: r.time,
                });
                made.summary.valid = invalid.is_none();
                made.summary.passed &= invalid.is_none();
                made.summary.invalid = invalid;
                made.summary.hardware = reports;
                Ok(())
            }
            Err(e) => {
                let grid = scenario.grid;
                let end_time = last_time.unwrap_or(grid.start);
                made.summary.outcome = RunOutcome {
                    // Steps up to the last recorded row.
                    steps: ((end_time - grid.start) / grid.step).round().max(0.0) as u64,
                    rows,
                    end_time,
                    terminated_by: None,
                };
                Err(e.into())
            }
        }
    }
}
