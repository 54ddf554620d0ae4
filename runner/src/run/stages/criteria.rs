//! The criteria stage: each `[[criteria]]` is a check on the summary so far (`PATH OP
//! VALUE`) or a metric of a kept signal over its window; a criterion that does not hold is a
//! result (`passed` false, exit status 1), one that cannot be evaluated an error.

use crate::criteria::{CriterionError, Signal, check, signal_check};
use crate::run::{Artifacts, Context, RunError, Stage};

/// Evaluates the `[[criteria]]`.
pub struct Criteria;

impl Stage for Criteria {
    fn name(&self) -> &'static str {
        "criteria"
    }

    fn run(&self, cx: &mut Context<'_>, made: &mut Artifacts) -> Result<(), RunError> {
        let value = serde_json::to_value(&made.summary).unwrap_or_default();
        for (i, c) in cx.scenario.spec.criteria.iter().enumerate() {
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
                    let values = made.kept.column(signal).ok_or_else(|| CriterionError {
                        name: name.clone(),
                        message: format!(
                            "`{signal}` is not recorded; add it to [record] variables"
                        ),
                    })?;
                    signal_check(
                        c,
                        &name,
                        &Signal {
                            time: made.kept.time(),
                            values,
                        },
                    )?
                }
                _ => {
                    return Err(RunError::Criterion(CriterionError {
                        name: format!("#{}", i + 1),
                        message: "give either `check = \"PATH OP VALUE\"` or `signal` with `metric`, `target`, `op` and `bound`".into(),
                    }));
                }
            };
            made.summary.passed &= result.pass;
            made.summary.criteria.push(result);
        }
        Ok(())
    }
}
