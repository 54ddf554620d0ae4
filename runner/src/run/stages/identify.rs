//! The identification stage: each `[[identify]]` section estimates and validates its models
//! on the kept input and output columns inside its time window (`docs/identification.md`).

use crate::run::keep::Kept;
use crate::run::{Artifacts, Context, RunError, Stage};
use crate::scenario::IdentifySpec;
use airmotor_sysid::data::Dataset;
use airmotor_sysid::study::spec::ModelSpec;
use airmotor_sysid::study::{self, ModelReport, OrderTable, StudyOptions};
use airmotor_sysid::util::progress::TerminalProgress;

/// Runs the `[[identify]]` sections.
pub struct Identify;

impl Stage for Identify {
    fn name(&self) -> &'static str {
        "identify"
    }

    fn run(&self, cx: &mut Context<'_>, made: &mut Artifacts) -> Result<(), RunError> {
        for spec in &cx.scenario.spec.identify {
            let (models, tables) = identify(spec, &made.kept)?;
            for m in models {
                if made.summary.identify.contains_key(&m.name) {
                    return Err(RunError::Identify {
                        name: spec.name.clone(),
                        message: format!("two models are named `{}`", m.name),
                    });
                }
                made.summary.identify.insert(m.name.clone(), m);
            }
            made.summary.order_selection.extend(tables);
        }
        Ok(())
    }
}

/// Runs one `[[identify]]` section on the kept rows.
fn identify(
    spec: &IdentifySpec,
    kept: &Kept,
) -> Result<(Vec<ModelReport>, Vec<OrderTable>), RunError> {
    let fail = |message: String| RunError::Identify {
        name: spec.name.clone(),
        message,
    };
    let column = |name: &str| {
        kept.column(name)
            .ok_or_else(|| fail(format!("`{name}` is not recorded")))
    };
    let (u, y) = (
        column(spec.input.get_ref())?,
        column(spec.output.get_ref())?,
    );
    let keep: Vec<usize> = (0..kept.len())
        .filter(|&i| {
            let t = kept.time()[i];
            spec.from.is_none_or(|f| t >= f - 1e-9) && spec.to.is_none_or(|e| t <= e + 1e-9)
        })
        .collect();
    let mut data = Dataset::new(
        keep.iter().map(|&i| u[i]).collect(),
        keep.iter().map(|&i| y[i]).collect(),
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
