//! Layered standards and interface variants the runner cannot honour, refused at open with
//! what is missing (exit 2 before anything is loaded): a DAE layer (`fmi-ls-dae`) on the
//! interface in use, and FMI 3 co-simulation that requires Event Mode for its clocks.

use model_description::{ModelDescription, VariableType};
use std::path::Path;

use super::Interface;

/// `Err(what is missing)` when the FMU needs something the runner does not do.
pub(super) fn refuse_unsupported(
    root: &Path,
    description: &ModelDescription,
    interface: Interface,
) -> Result<(), String> {
    let extra = root.join("extra");
    if let Ok(entries) = std::fs::read_dir(&extra) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            // The DAE layer (fmi-ls-dae): the FMU's equations are implicit and need a DAE solver.
            if name.starts_with("org.fmi-standard.fmi-ls-dae") && interface == Interface::Me {
                return Err(format!(
                    "extra/{name}: the FMU is a DAE (layered standard fmi-ls-dae), which needs a DAE solver for its algebraic equations; the runner integrates ODEs only (use its CoSimulation interface, if it has one)"
                ));
            }
        }
    }
    let input_clock = description
        .variables
        .iter()
        .find(|v| v.ty == VariableType::Clock && v.is_input());
    if let Some(clock) = input_clock.filter(|_| interface == Interface::Cs) {
        return Err(format!(
            "clock `{}` is an input: driving clocks needs Event Mode in co-simulation, which the runner does not use",
            clock.name
        ));
    }
    Ok(())
}
