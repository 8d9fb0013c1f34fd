//! System structure files, for other co-simulation tools and from them.
//!
//! - [`export`] writes a resolved scenario's system: every instance with its FMU, every
//!   parameter and start value, every connection, and the default experiment. It writes either
//!   an SSP 1.0 archive (`.ssp`: `SystemStructure.ssd` and the FMUs under `resources/`) or an OSP
//!   `OspSystemStructure.xml` with the FMUs copied beside it. The communication step goes into the
//!   Open Simulation Platform's annotation (`osp:FixedStepAlgorithm baseStepSize`), which SSP 1.0
//!   itself has no place for. A decimated instance gets `osp:StepSizeHint` (SSP) or `stepSize`
//!   (OSP).
//! - [`read`] reads an `.ssp` (or an unpacked `.ssd`) written by any tool, and [`translate`]
//!   turns it into a scenario that the master runs like any other. Parameters come inline or from
//!   `.ssv` files (with `prefix`); connections, step-size hints and the default experiment are
//!   read.
//!
//! The system files hold no master algorithm beyond a fixed step, no time events and no input
//! files. A scenario with `[[event]]`, `[[input]]` or a `convert` connection is refused with the
//! line that cannot be written. A Gauss-Seidel scenario is written with a warning: other masters
//! run a fixed step as Jacobi.
//!
//! What the reader refuses, each with the line: nested systems, connections to system
//! connectors, transformations on connections, parameter mappings, components that are not FMUs,
//! and non-finite values.

mod read;
mod write;

pub use read::{
    Component, Connection, SspError, SsvError, SsvSource, System, parse_parameter_set, parse_ssd,
    read,
};
pub use write::{ExportReport, Format, export};

use std::path::{Path, PathBuf};

/// Reads the system file `path` (`.ssp`, `.ssd` or a folder holding `SystemStructure.ssd`). It
/// unpacks an `.ssp` into `out/ssp/` and writes `out/scenario.toml`, the scenario that runs it.
/// `step` and `stop_time` override the file's. Returns the scenario's path.
///
/// # Errors
/// An unreadable or unsafe archive, an SSD the reader refuses, a missing step or stop time, or
/// a step-size hint that is not a whole multiple of the step.
pub fn translate(
    path: &Path,
    out: &Path,
    step: Option<f64>,
    stop_time: Option<f64>,
) -> Result<PathBuf, SspError> {
    let unpacked = out.join("ssp");
    let system = read(path, &unpacked)?;
    let text = system.to_scenario(out, step, stop_time)?;
    let scenario = out.join("scenario.toml");
    std::fs::create_dir_all(out)
        .and_then(|()| std::fs::write(&scenario, text))
        .map_err(|e| SspError::io(&scenario, &e))?;
    Ok(scenario)
}

/// Whether `path` names a system file rather than a scenario (by its extension, or a folder).
pub fn is_system_file(path: &Path) -> bool {
    path.is_dir()
        || path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp") || e.eq_ignore_ascii_case("ssd"))
}

/// `x` as the shortest text that parses back to the same f64 (exponent form outside
/// [1e-5, 1e16), so no value is written with hundreds of digits).
pub(crate) fn real_text(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x:?}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests;
