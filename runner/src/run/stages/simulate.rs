//! The simulation stage: plans the master over the scenario's units, steps them to the stop
//! time, streams every recorded row to `results.csv` and keeps in memory only what the
//! analysis stages read; the units' log messages are counted for the summary (criteria may
//! check them). Rows recorded before a failure are written all the same.

use crate::master::{MasterError, Plan, RunOutcome};
use crate::record::CsvSink;
use crate::run::keep::{Needs, Tap};
use crate::run::{Artifacts, Context, RunError, Stage};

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
        plan.stop_when(&crate::interrupt::SIGNAL);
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
