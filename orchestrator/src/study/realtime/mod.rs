//! `orchestrator study --realtime`: the wind farm controller in the loop against the static
//! farm and the one-shot layout, as the wind changes half way through a run.
//!
//! For a farm (the paper's 1x3 by default) it makes the plant and farm controller FMUs of the
//! layout ([`crate::farm_fmu`]), and co-simulates every combination of
//!
//! * a change of the mean wind at `stop / 2`, over `change_duration` (10 min): a turn by
//!   `+turn_deg` and by `-turn_deg` (8 deg), and a fall of the speed to `fall_to` (14 to 11 m/s),
//!   with the seeded Von Karman turbulence on top;
//! * the two scenarios: 1, the most wind (the farm controller's objective 0, rated power
//!   targets), and 2, the farm `demand` (13 MW) with the least yaw;
//! * three farms, each the same farm controller FMU in the loop with one parameter changed:
//!   static (`reposition = false`: unyawed, only the power targets are dispatched), one-shot
//!   (`reoptimise = false`: the start-up layout held for the run), re-optimising (the default);
//! * each seed.
//!
//! Every run is in `DIR/runs/<seed>_<case>_<scenario>_<farm>/` with its `scenario.toml` (repeat it
//! with `orchestrator run`), `timeseries.csv`, `summary.json` and two velocity snapshots (before
//! the change and at the end). `realtime.csv` has one row per run: the energy before the change,
//! after it began and after it ended, the demand's shortfall, each turbine's time in a wake, the
//! optimisations, the limit violations; `REALTIME.md` the tables and the verdict; the figures
//! are the sway positions with the targets' steps, the farm power of the three farms, the
//! contours before and after, and the headline figure.

mod figures;
mod metrics;
mod report;
mod scenarios;
mod table;

pub use metrics::{RealtimeRow, TIE, verdict};
pub use scenarios::{Change, Farm, RealtimeScenario};

use super::StudyError;
use crate::presets::Preset;
use figures::figures;
use metrics::row;
use plant_model::Layout;
use rayon::prelude::*;
use report::write_markdown;
use scenarios::{run_name, run_scenario_text};
use std::path::PathBuf;
use table::write_csv;

/// Settings of the realtime study.
#[derive(Debug, Clone)]
pub struct RealtimeOptions {
    /// The farm file (`None`: the paper's 1x3).
    pub farm: Option<PathBuf>,
    /// Output folder.
    pub out: PathBuf,
    /// Folder holding packaged `plant.fmu`, `controller.fmu` and `farm_controller.fmu`.
    pub fmu_dir: PathBuf,
    /// Mean speed before the change [m/s].
    pub mean_wind: f64,
    /// Turbulence intensity.
    pub turbulence_intensity: f64,
    /// Von Karman length scale \[m].
    pub length_scale: f64,
    /// Seeds of the turbulence, one set of runs each.
    pub seeds: Vec<u32>,
    /// Simulated time of each run \[s]; the change starts half way.
    pub stop_time: f64,
    /// Duration of the change \[s].
    pub change_duration: f64,
    /// The changes.
    pub changes: Vec<Change>,
    /// The scenarios.
    pub scenarios: Vec<RealtimeScenario>,
    /// Runs at once (each on one thread; the results do not depend on it).
    pub parallel_runs: usize,
}

impl RealtimeOptions {
    /// The study on `farm`: 14 m/s, TI 0.036, L = 170 m, 2 h, a turn by +-8 deg and a
    /// fall to 11 m/s over 10 min half way, both scenarios (13 MW), seeds 1, 2, 3.
    pub fn standard(farm: Option<PathBuf>, out: PathBuf, fmu_dir: PathBuf) -> Self {
        let turn = 8f64.to_radians();
        Self {
            farm,
            out,
            fmu_dir,
            mean_wind: crate::reproduce::MEAN_WIND,
            turbulence_intensity: crate::reproduce::TURBULENCE_INTENSITY,
            length_scale: crate::reproduce::LENGTH_SCALE,
            seeds: vec![1, 2, 3],
            stop_time: 7200.0,
            change_duration: 600.0,
            changes: vec![Change::Turn(turn), Change::Turn(-turn), Change::Speed(11.0)],
            scenarios: vec![
                RealtimeScenario::MaxWind,
                RealtimeScenario::Demand(crate::reproduce::DEMAND),
            ],
            parallel_runs: 1,
        }
    }

    /// Start of the change \[s].
    pub fn change_start(&self) -> f64 {
        0.5 * self.stop_time
    }
}

/// What the study found.
#[derive(Debug, Clone)]
pub struct RealtimeResult {
    /// One row per run.
    pub rows: Vec<RealtimeRow>,
    /// Cases (seed, change, scenario) where the re-optimising farm made less energy after the
    /// change than another farm by more than [`TIE`], with the numbers.
    pub shortfalls: Vec<String>,
}

/// Runs the study.
///
/// # Errors
/// Bad options or FMUs (before anything runs), a failed run (the runs finished before it keep
/// their files).
pub fn study(
    opts: &RealtimeOptions,
    log: fmi2_host::LogSink,
) -> Result<RealtimeResult, StudyError> {
    validate(opts)?;
    let layout = match &opts.farm {
        Some(path) => super::read_farm(path)?,
        None => Layout::paper_1x3(),
    };
    let fmu = |n: &str| super::packaged_fmu(&opts.fmu_dir, n);
    let sources = [
        fmu("plant.fmu")?,
        fmu("controller.fmu")?,
        fmu("farm_controller.fmu")?,
    ];
    std::fs::create_dir_all(&opts.out).map_err(super::io(&opts.out))?;
    let out = std::path::absolute(&opts.out).map_err(super::io(&opts.out))?;
    let fmu_dir = out.join("fmu");
    let fmus = [
        fmu_dir.join("plant.fmu"),
        fmu_dir.join("controller.fmu"),
        fmu_dir.join("farm_controller.fmu"),
    ];
    use crate::farm_fmu::{LayoutFmu, fmu_for};
    fmu_for(LayoutFmu::Plant, &sources[0], &layout, &fmus[0])?;
    std::fs::copy(&sources[1], &fmus[1]).map_err(super::io(&fmus[1]))?;
    fmu_for(LayoutFmu::FarmController, &sources[2], &layout, &fmus[2])?;
    let preset = Preset::resolve("fowfsim", plant_model::reference::LINE_LENGTH)?;
    let mut jobs = Vec::new();
    for &seed in &opts.seeds {
        for &change in &opts.changes {
            for &sc in &opts.scenarios {
                for farm in Farm::ALL {
                    jobs.push((seed, change, sc, farm));
                }
            }
        }
    }
    let dirs: Vec<PathBuf> = jobs
        .iter()
        .map(|j| out.join("runs").join(run_name(j.0, j.1, j.2, j.3)))
        .collect();
    for ((seed, change, sc, farm), dir) in jobs.iter().zip(&dirs) {
        std::fs::create_dir_all(dir).map_err(super::io(dir))?;
        let text = run_scenario_text(
            opts, &preset, &layout, &fmus, *seed, *change, *sc, *farm, dir,
        )?;
        let path = dir.join("scenario.toml");
        std::fs::write(&path, text).map_err(super::io(&path))?;
    }
    eprintln!(
        "[realtime] {} runs of {} s ({} at once)",
        jobs.len(),
        opts.stop_time,
        opts.parallel_runs
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.parallel_runs)
        .build()
        .map_err(|e| StudyError::Option(format!("--parallel-runs: {e}")))?;
    let results: Vec<Result<(), StudyError>> = pool.install(|| {
        dirs.par_iter()
            .map(|dir| {
                crate::run_scenario(&dir.join("scenario.toml"), dir, Some(1), log.clone())
                    .map(|_| ())
                    .map_err(|e| StudyError::RealtimeRun {
                        dir: dir.clone(),
                        source: Box::new(e),
                    })
            })
            .collect()
    });
    for r in results {
        r?;
    }
    let mut rows = Vec::with_capacity(jobs.len());
    for ((seed, change, sc, farm), dir) in jobs.iter().zip(&dirs) {
        rows.push(row(opts, &layout, *seed, *change, *sc, *farm, dir)?);
    }
    write_csv(&out.join("realtime.csv"), &rows)?;
    let shortfalls = verdict(&rows);
    figures(opts, &layout, &out)?;
    write_markdown(&out.join("REALTIME.md"), opts, &layout, &rows, &shortfalls)?;
    Ok(RealtimeResult { rows, shortfalls })
}

fn validate(opts: &RealtimeOptions) -> Result<(), StudyError> {
    let range = super::check_range;
    range("--wind-mean", opts.mean_wind, 4.0, 25.0, "m/s")?;
    range("--ti", opts.turbulence_intensity, 0.0, 0.3, "")?;
    range("--length-scale", opts.length_scale, 1.0, 5000.0, "m")?;
    range("--stop-time", opts.stop_time, 1200.0, 86_400.0, "s")?;
    range(
        "--change-duration",
        opts.change_duration,
        0.0,
        0.25 * opts.stop_time,
        "s",
    )?;
    range("--parallel-runs", opts.parallel_runs as f64, 1.0, 64.0, "")?;
    if opts.seeds.is_empty() || opts.changes.is_empty() || opts.scenarios.is_empty() {
        return Err(StudyError::Option(
            "the realtime study needs at least one seed, one change and one scenario".into(),
        ));
    }
    let limit = plant_model::mean_wind::DIRECTION_MAX_DEG;
    for c in &opts.changes {
        match *c {
            Change::Turn(d) => range("--turn-deg", d.to_degrees().abs(), 0.0, limit, "deg")?,
            Change::Speed(v) => range("--speed-to", v, 4.0, 25.0, "m/s")?,
        }
    }
    for s in &opts.scenarios {
        if let RealtimeScenario::Demand(d) = s {
            range("--demand-mw", d / 1e6, 0.001, 1e5, "MW")?;
        }
    }
    Ok(())
}
