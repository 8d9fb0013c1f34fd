//! The orchestrator of the floating-wind-farm toolkit: the CLI and the studies on top of the
//! co-simulation engine [`cosim`], which co-simulates the plant FMU with one controller FMU per
//! turbine (or any FMI 2.0 CS FMUs) through the C ABI. The engine's modules are re-exported
//! ([`scenario`], [`master`], [`record`], [`ssp`], [`inspect`]); this crate adds:
//!
//! * [`summary`]: the farm summary (`summary.json`);
//! * [`farm`]: `[farm]` scenario sections (any farm file, generated instances and connections);
//! * [`farm_fmu`]: the plant FMU of any layout, from a packaged plant FMU;
//! * [`limits`]: the Table 1 limits each controller instance runs with;
//! * [`plot`]: PNG figures of a run;
//! * [`optimize`]: the wind farm controller's set-points ([`layout_control`]);
//! * [`presets`]: the `fowfsim` and `paper` plant parameter sets;
//! * [`study`]: the case study for any farm (`orchestrator study`);
//! * [`reproduce`]: the paper's case study end to end.
#![forbid(unsafe_code)]

pub use cosim::{inspect, master, record, scenario, ssp, threads_warning};
pub use layout_control;

pub mod farm;
pub mod farm_fmu;
pub mod limits;
pub mod optimize;
pub mod plot;
pub mod presets;
pub mod reproduce;
pub mod study;
pub mod summary;
pub mod sweep;

use std::path::Path;

/// Outcome of [`run_scenario`].
#[derive(Debug)]
pub struct RunReport {
    /// Ticks completed.
    pub ticks: u64,
    /// CSV rows written.
    pub rows: u64,
    /// Wall time \[s].
    pub wall_time: f64,
    /// Wall time of the stepping loop alone, after loading and initialisation \[s].
    pub loop_time: f64,
    /// Simulated time \[s].
    pub simulated: f64,
    /// The instance that ended the run before its stop time, and its message (a Discard with
    /// `fmi2Terminated`).
    pub terminated_by: Option<(String, String)>,
}

/// Errors of a whole run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Before the run.
    #[error(transparent)]
    Plan(#[from] master::PlanError),
    /// During the run (the files written so far are complete).
    #[error(transparent)]
    Run(#[from] master::RunError),
    /// Output files.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A scenario mistake (file and line).
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    /// A system file (SSP, OSP) that cannot be read or written.
    #[error(transparent)]
    Ssp(#[from] ssp::SspError),
}

/// Loads, resolves and runs a scenario, writing `timeseries.csv` and `summary.json` into `out`.
/// `threads` overrides the scenario's `run.threads` when given.
///
/// # Errors
/// Any [`Error`]; after a failure mid-run the CSV holds every completed row.
pub fn run_scenario(
    scenario: &Path,
    out: &Path,
    threads: Option<usize>,
    log: fmi2_host::LogSink,
) -> Result<RunReport, Error> {
    let mut file = farm::load_scenario(scenario)?;
    if let Some(n) = threads {
        if n == 0 || n > 256 {
            return Err(file.error(format!("--threads {n} outside [1, 256]")).into());
        }
        file.scenario.run.threads = n;
    }
    let mut plan = master::Plan::resolve(file)?;
    farm::check_neutral_positions(&plan)?;
    for w in threads_warning(&plan).iter().chain(&plan.warnings) {
        eprintln!("orchestrator: warning: {w}");
    }
    std::fs::create_dir_all(out).map_err(|e| Error::Io {
        path: out.display().to_string(),
        source: e,
    })?;
    let csv_path = out.join("timeseries.csv");
    let mut summary = summary::FarmSummary::new(&out.join("summary.json"), &mut plan);
    let mut csv = record::CsvRecorder::create(&csv_path, &plan).map_err(|e| Error::Io {
        path: csv_path.display().to_string(),
        source: e,
    })?;
    let mut progress = record::Progress::new(plan.ticks);
    let started = std::time::Instant::now();
    let finished = {
        let mut observers: Vec<&mut dyn master::Observer> = vec![&mut csv, &mut progress];
        if let Some(s) = summary.as_mut() {
            observers.push(s);
        }
        master::run(&plan, log, &mut observers)?
    };
    Ok(RunReport {
        ticks: finished.ticks,
        rows: csv.rows(),
        wall_time: started.elapsed().as_secs_f64(),
        loop_time: finished.loop_time,
        simulated: finished.end_time - plan.t0,
        terminated_by: finished.terminated_by,
    })
}
