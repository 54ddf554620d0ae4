//! The comparison stage: when models were identified, `comparison.md` tabulates them side by
//! side (fits, correlation tests, training time).

use crate::record::write_atomic;
use crate::run::{Artifacts, Context, RunError, Stage};
use airmotor_sysid::study::{self, ModelReport};

/// Writes `comparison.md`.
pub struct Comparison;

impl Stage for Comparison {
    fn name(&self) -> &'static str {
        "comparison"
    }

    fn run(&self, cx: &mut Context<'_>, made: &mut Artifacts) -> Result<(), RunError> {
        if made.summary.identify.is_empty() {
            return Ok(());
        }
        let path = cx.folder.join("comparison.md");
        let models: Vec<ModelReport> = made.summary.identify.values().cloned().collect();
        let text = format!(
            "# Models of `{}`\n\nFits in % (100 (1 - |y - yhat| / |y - mean y|)) on the estimation and \
             test sets, one step ahead (OSA) and free run (MPO); the five correlation tests on the \
             estimation residuals; training time on this machine (the only figure that changes \
             from run to run).\n\n{}",
            cx.scenario.file.display(),
            study::comparison(&models)
        );
        write_atomic(&path, text.as_bytes()).map_err(|source| RunError::Io { path, source })
    }
}
