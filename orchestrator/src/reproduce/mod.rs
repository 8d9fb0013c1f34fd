//! `orchestrator reproduce --out DIR`: the paper's 1x3 case study, end to end.
//!
//! For each preset ([`crate::presets`]): the wind farm controller finds the targets of both
//! scenarios (pattern search over a-mode episodes), then four one-hour co-simulations of the
//! plant FMU and three controller FMUs run through this master — scenario 1 (power
//! maximisation, 5 MW targets, turbine 3 held for 500 s) and scenario 2 (13 MW farm demand,
//! dispatched in proportion to the turbines' capacities), each with repositioning and without
//! (the static layout at its start position). The plant writes its velocity field at
//! t = 3500 s for the contour figures.
//!
//! Layout of DIR: `<preset>/` holds `calibration.json` (paper), `s1_setpoints.json`,
//! `s2_setpoints.json`, one folder per run (`scenario.toml`, `timeseries.csv`,
//! `summary.json`, `field.csv`) and the figures `fig08_...png` to `fig15_...png`;
//! DIR holds `paper_comparison.csv` and `REPORT.md`. Every run's files are complete when the
//! run ends, so an interrupted reproduction keeps the runs that finished.
//!
//! * [`study`]: the study (optimisations, then the runs);
//! * [`scenario`]: the scenario of each run;
//! * [`run_data`]: a run's time series read back;
//! * [`metrics`]: the comparison table's numbers and `paper_comparison.csv`;
//! * [`figures`]: the paper's Figs 8-15;
//! * [`report`]: `REPORT.md`, from the template `docs/report_template.md`.

pub mod figures;
pub mod metrics;
pub mod report;
pub mod run_data;
pub mod scenario;
pub mod study;

pub use metrics::{COMPARISON_HEADER, Metrics, ROWS};
pub use study::reproduce;

use crate::optimize::OptimizeError;
use crate::plot::PlotError;
use crate::presets::{PRESETS, PresetError};
use crate::summary::SummaryError;
use std::path::{Path, PathBuf};

/// Why a reproduction stopped.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// An empty preset list.
    #[error("no preset to run (known: {})", PRESETS.join(", "))]
    NoPreset,
    /// An empty list of prediction models.
    #[error("no prediction model to run (known: floating15, reduced)")]
    NoModel,
    /// An unknown preset, or one that cannot be resolved.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A simulated time outside the accepted range.
    #[error("--stop-time {0} s outside [100, 86400] s")]
    StopTime(f64),
    /// An FMU that cannot be opened.
    #[error("{}: {source}", path.display())]
    Fmu {
        /// The FMU.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<fmi2_host::HostError>,
    },
    /// A report template that does not fit its numbers.
    #[error(transparent)]
    Template(#[from] report::TemplateError),
    /// An FMU that is not there.
    #[error("{}: no such FMU (package the FMUs first: cargo xtask package all)", .0.display())]
    MissingFmu(PathBuf),
    /// A file or folder that cannot be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A run that cannot be written as TOML.
    #[error("{}: {source}", path.display())]
    Toml {
        /// The scenario file.
        path: PathBuf,
        /// Why.
        #[source]
        source: toml::ser::Error,
    },
    /// The wind farm controller failed.
    #[error("[{preset}] {what} optimisation: {source}")]
    Optimize {
        /// The preset.
        preset: String,
        /// Which scenario.
        what: &'static str,
        /// Why.
        #[source]
        source: OptimizeError,
    },
    /// A co-simulation failed (the runs finished before it keep their files).
    #[error("[{preset}] {run}: {source}")]
    Run {
        /// The preset.
        preset: String,
        /// The run.
        run: &'static str,
        /// Why.
        #[source]
        source: Box<crate::Error>,
    },
    /// A run's summary.
    #[error(transparent)]
    Summary(#[from] SummaryError),
    /// A time series or a figure.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The steady state of a preset's static farm (for the report).
    #[error("steady static farm: {0}")]
    Steady(#[source] layout_control::LayoutError),
    /// A velocity snapshot that is missing.
    #[error("{}: {source} (the plant writes its snapshot only in runs that reach its time)", path.display())]
    Snapshot {
        /// The snapshot file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// An I/O error on `path`.
fn io(path: &Path) -> impl Fn(std::io::Error) -> ReproduceError + '_ {
    move |source| ReproduceError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Free stream of the case study [m/s].
pub const MEAN_WIND: f64 = plant_model::reference::PAPER_MEAN_WIND;
/// Scenario 2 farm demand \[W].
pub const DEMAND: f64 = plant_model::reference::DEMAND;
/// Delay of turbine 3 in scenario 1 \[s].
pub const DELAY_T3: f64 = 500.0;
/// Time of the contour snapshots \[s].
pub const SNAPSHOT_TIME: f64 = 3500.0;
/// Time of the contour snapshots of a study of `stop` seconds: the paper's 3500 s, or the
/// end of a shorter study.
pub fn snapshot_time(stop: f64) -> f64 {
    SNAPSHOT_TIME.min(stop - 1.0)
}

/// Turbulence intensity of the free stream.
pub const TURBULENCE_INTENSITY: f64 = plant_model::reference::TURBULENCE_INTENSITY;
/// Von Karman length scale of the free stream \[m].
pub const LENGTH_SCALE: f64 = plant_model::reference::LENGTH_SCALE;

/// Rated power \[W] (scenario 1 power targets).
pub fn rated() -> f64 {
    plant_model::TurbineType::nrel_5mw_oc4()
        .operation
        .rated_power
}
/// Grid spacing of the velocity snapshots \[m].
pub const SNAPSHOT_SPACING: f64 = 10.0;
/// Start-up time excluded from the initial powers and the peaks: before the controllers' first
/// samples the plant runs on its start-value controls (rated torque on every rotor) \[s].
pub const WARM_UP: f64 = 300.0;

/// Settings of a reproduction.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// Folder holding `plant.fmu` and `controller.fmu`.
    pub fmu_dir: PathBuf,
    /// Presets to run.
    pub presets: Vec<String>,
    /// Simulated time \[s] (3600; shorter for tests).
    pub stop_time: f64,
    /// Von Karman seed of the free stream.
    pub seed: u32,
    /// The controllers' prediction models: the first is the study's (its runs are in
    /// `<preset>/`), each other one's runs are in `<preset>-<model>/`, reported side by side.
    pub models: Vec<turbine_control::PredictionModelKind>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_snapshot_is_at_3500_s_or_the_end_of_a_shorter_study() {
        assert_eq!(snapshot_time(3600.0), 3500.0);
        assert_eq!(snapshot_time(200.0), 199.0);
    }
}
