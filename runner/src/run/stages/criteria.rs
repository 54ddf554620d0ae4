//! The criteria stage: each `[[criteria]]` is a check on the summary so far (`PATH OP
//! VALUE`) or a metric of a kept signal over its window; a criterion that does not hold is a
//! result (`passed` false, exit status 1), one that cannot be evaluated an error. A signal
//! criterion with an `id` publishes its metric as `metrics.<id>` for the criteria after it
//! (and for other runs).

use crate::criteria::{CriterionError, Signal, check, signal_check};
use crate::run::{Artifacts, Context, RunError, Stage};

/// Evaluates the `[[criteria]]`.
pub struct Criteria;

impl Stage for Criteria {
    fn name(&self) -> &'static str {
        "criteria"
    }

    fn run(&self, cx: &mut Context<'_>, made: &mut Artifacts) -> Result<(), RunError> {
        let mut value = serde_json::to_value(&made.summary).unwrap_or_default();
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
            if let Some(id) = &c.id {
                let bad = |message: String| {
                    RunError::Criterion(CriterionError {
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
                if made.summary.metrics.contains_key(id) {
                    return Err(bad(format!("id = \"{id}\": two criteria publish this id")));
                }
                made.summary
                    .metrics
                    .insert(id.clone(), result.measured.clone());
                value["metrics"][id.as_str()] = result.measured.clone();
            }
            made.summary.passed &= result.pass;
            made.summary.criteria.push(result);
        }
        Ok(())
    }
}
