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

use super::StudyError;
use crate::plot::PlotError;
use crate::presets::Preset;
use crate::reproduce::figures::{Line, color, contours, light, line_panels, series};
use crate::reproduce::run_data::RunData;
use crate::reproduce::scenario::{RunSpec, TurbineSetup, WindSpec, scenario, scenario_text};
use crate::scenario::{ConnectionSection, FmuSection, InstanceSection, Value, spanned};
use crate::summary::Summary;
use plant_model::Layout;
use plotters::style::RGBColor;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A change of the mean wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// The direction turns by this much \[rad] (positive toward +y).
    Turn(f64),
    /// The speed falls (or rises) to this \[m/s].
    Speed(f64),
}

impl Change {
    /// Its name in folders and tables.
    pub fn name(self) -> String {
        match self {
            Change::Turn(d) => format!("turn{:+.0}deg", d.to_degrees()),
            Change::Speed(v) => format!("speed_to_{v:.0}ms"),
        }
    }

    /// In words.
    pub fn text(self, mean: f64) -> String {
        match self {
            Change::Turn(d) => format!("turn by {:+.0} deg at {mean} m/s", d.to_degrees()),
            Change::Speed(v) => format!("speed {mean} -> {v} m/s"),
        }
    }
}

/// The scenarios of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RealtimeScenario {
    /// Scenario 1: the most wind (objective 0), rated power targets.
    MaxWind,
    /// Scenario 2: the farm demand \[W] with the least yaw (objective 2).
    Demand(f64),
}

impl RealtimeScenario {
    /// Its name in folders and tables.
    pub fn name(self) -> &'static str {
        match self {
            RealtimeScenario::MaxWind => "s1",
            RealtimeScenario::Demand(_) => "s2",
        }
    }

    fn objective(self) -> i64 {
        match self {
            RealtimeScenario::MaxWind => 0,
            RealtimeScenario::Demand(_) => 2,
        }
    }

    /// The demand \[W], in scenario 2.
    pub fn demand(self) -> Option<f64> {
        match self {
            RealtimeScenario::MaxWind => None,
            RealtimeScenario::Demand(d) => Some(d),
        }
    }
}

/// The three farms compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Farm {
    /// Unyawed throughout; the power targets follow the estimated wind.
    Static,
    /// The start-up layout (the paper's one-shot wind farm controller) held for the run.
    OneShot,
    /// Re-optimised as the wind changes.
    Reoptimising,
}

impl Farm {
    /// In the order they run and are tabled.
    pub const ALL: [Farm; 3] = [Farm::Static, Farm::OneShot, Farm::Reoptimising];

    /// Its name in folders and tables.
    pub fn name(self) -> &'static str {
        match self {
            Farm::Static => "static",
            Farm::OneShot => "one-shot",
            Farm::Reoptimising => "re-optimising",
        }
    }

    fn parameters(self) -> [(&'static str, bool); 2] {
        match self {
            Farm::Static => [("reposition", false), ("reoptimise", true)],
            Farm::OneShot => [("reposition", true), ("reoptimise", false)],
            Farm::Reoptimising => [("reposition", true), ("reoptimise", true)],
        }
    }

    fn color(self) -> RGBColor {
        match self {
            Farm::Static => RGBColor(120, 120, 120),
            Farm::OneShot => RGBColor(255, 127, 14),
            Farm::Reoptimising => RGBColor(31, 119, 180),
        }
    }
}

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

/// A run's numbers (a row of `realtime.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct RealtimeRow {
    /// Seed of the turbulence.
    pub seed: u32,
    /// The change.
    pub change: String,
    /// The scenario (`s1`, `s2`).
    pub scenario: &'static str,
    /// The farm.
    pub farm: Farm,
    /// Farm energy before the change \[MWh].
    pub energy_before: f64,
    /// From the start of the change to the end \[MWh].
    pub energy_after: f64,
    /// From the end of the change to the end \[MWh].
    pub energy_settled: f64,
    /// Scenario 2: the demand not met before the change, `int max(0, D - P) dt` \[MWh].
    pub shortfall_before: f64,
    /// Scenario 2: the same from the start of the change.
    pub shortfall_after: f64,
    /// Scenario 2: RMS of `P - D` from the start of the change \[MW].
    pub tracking_rms_after: f64,
    /// Per turbine, the share of the time before the change spent in a wake (its 1-min mean
    /// incident speed more than 5 % below the mean free stream).
    pub waked_before: Vec<f64>,
    /// The same after the change began.
    pub waked_after: Vec<f64>,
    /// Optimisations of the farm controller.
    pub optimisations: i64,
    /// Limit margins below zero (every turbine, every limit of the run's summary).
    pub limit_violations: usize,
    /// Final targets y \[m].
    pub final_target_y: Vec<f64>,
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

/// Relative energy difference below which two farms tie (5e-4): farms that hold the same
/// unyawed layout differ by this much from the times their power targets were re-dispatched.
pub const TIE: f64 = 5e-4;

/// The farm controller's name in the scenarios.
const FARM: &str = "farm";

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

fn run_name(seed: u32, change: Change, sc: RealtimeScenario, farm: Farm) -> String {
    format!("seed{seed}_{}_{}_{}", change.name(), sc.name(), farm.name())
}

/// The scenario of one run: the study's plant and turbine controllers of
/// [`crate::reproduce::scenario`], with the farm controller in the loop before them.
#[allow(clippy::too_many_arguments)]
fn run_scenario_text(
    opts: &RealtimeOptions,
    preset: &Preset,
    layout: &Layout,
    fmus: &[PathBuf; 3],
    seed: u32,
    change: Change,
    sc: RealtimeScenario,
    farm: Farm,
    dir: &Path,
) -> Result<String, StudyError> {
    let n = layout.len();
    let wind = WindSpec::VonKarman {
        mean_u: opts.mean_wind,
        direction: 0.0,
        turbulence_intensity: opts.turbulence_intensity,
        length_scale: opts.length_scale,
        seed,
    };
    let before = opts.change_start() - 100.0;
    let spec = RunSpec {
        stop_time: opts.stop_time,
        wind: &wind,
        model: turbine_control::PredictionModelKind::Floating15,
        snapshot: (
            &dir.join("field_{t}.csv"),
            before,
            super::snapshot_spacing(layout),
        ),
        threads: 1,
    };
    let setups: Vec<TurbineSetup> = layout
        .sites
        .iter()
        .map(|s| TurbineSetup {
            neutral: s.neutral,
            start: s.initial_position(),
            target: s.initial_position(),
            power: crate::reproduce::RATED,
            delay: 0.0,
        })
        .collect();
    let mut s = scenario(preset, &fmus[0], &fmus[1], &setups, &spec);
    let real = |v: f64| spanned(Value::Real(v));
    // The targets come from the farm controller.
    for inst in &mut s.instance {
        for v in ["target_x", "target_y", "power_target"] {
            inst.parameters.remove(v);
        }
    }
    let plant = s
        .instance
        .iter_mut()
        .find(|i| i.name.get_ref() == "plant")
        .expect("the study scenario has a plant");
    let (speed, direction) = match change {
        Change::Turn(d) => (opts.mean_wind, d),
        Change::Speed(v) => (v, 0.0),
    };
    for (k, v) in [
        ("wind.mean_source", spanned(Value::Int(1))),
        ("wind.change.start", real(opts.change_start())),
        ("wind.change.duration", real(opts.change_duration)),
        ("wind.change.speed", real(speed)),
        ("wind.change.direction", real(direction)),
        ("snapshot.every", real(opts.stop_time - 1.0 - before)),
    ] {
        plant.parameters.insert(k.to_string(), v);
    }
    let mut parameters =
        BTreeMap::from([("objective".to_string(), spanned(Value::Int(sc.objective())))]);
    if let RealtimeScenario::Demand(d) = sc {
        parameters.insert("demand".into(), real(d));
    }
    for (k, v) in farm.parameters() {
        parameters.insert(k.into(), spanned(Value::Bool(v)));
    }
    parameters.insert(
        "mooring.line_length".into(),
        real(preset.params.mooring.line_length),
    );
    // First in the Gauss-Seidel order: the controllers and the plant see its targets at t.
    s.instance.insert(
        0,
        InstanceSection {
            name: spanned(FARM.into()),
            fmu: spanned("farm_controller".into()),
            decimation: 1,
            parameters,
        },
    );
    s.fmu.push(FmuSection {
        name: spanned("farm_controller".into()),
        path: spanned(fmus[2].display().to_string()),
    });
    let each: Vec<i64> = (1..=n as i64).collect();
    let connect = |from: String, to: String| ConnectionSection {
        from: spanned(from),
        to: spanned(to),
        for_each: each.clone(),
        convert: None,
    };
    for v in ["x", "y", "wind_speed", "wind_direction"] {
        s.connection.push(connect(
            format!("plant.turbine[{{i}}].{v}"),
            format!("{FARM}.turbine[{{i}}].{v}"),
        ));
    }
    for v in ["target_x", "target_y", "power_target"] {
        s.connection.push(connect(
            format!("{FARM}.turbine[{{i}}].{v}"),
            format!("turbine_{{i}}.{v}"),
        ));
    }
    if let Some(rec) = s.record.as_mut() {
        for v in [
            "plant.wind.mean_speed",
            "plant.wind.mean_direction",
            "farm.reoptimisations",
            "farm.layout_choice",
            "farm.predicted_gain",
            "farm.estimate.speed",
            "farm.estimate.direction",
            "farm.turbine[{i}].target_x",
            "farm.turbine[{i}].target_y",
            "farm.turbine[{i}].power_target",
            "farm.turbine[{i}].model_correction",
        ] {
            rec.variables.push(spanned(v.to_string()));
        }
    }
    let header = format!(
        "Written by `orchestrator study --realtime`: {n} turbines, {} farm, scenario {}, {} \
         from t = {} s over {} s,\nVon Karman wind ({} m/s, TI {}, L = {} m, seed {seed}).",
        farm.name(),
        sc.name(),
        change.text(opts.mean_wind),
        opts.change_start(),
        opts.change_duration,
        opts.mean_wind,
        opts.turbulence_intensity,
        opts.length_scale,
    );
    scenario_text(&s, &header).map_err(|e| StudyError::Io {
        path: dir.join("scenario.toml"),
        source: std::io::Error::other(e.to_string()),
    })
}

/// Energy of `p` [W] over `a < t <= b` \[MWh] (rectangles: each row holds for the step before
/// it).
fn energy(t: &[f64], p: &[f64], a: f64, b: f64) -> f64 {
    let mut e = 0.0;
    for k in 1..t.len() {
        if t[k] > a && t[k] <= b {
            e += p[k] * (t[k] - t[k - 1]);
        }
    }
    e / 3.6e9
}

/// Share of `a < t <= b` turbine `i` spent in a wake: its 1-min mean incident speed more than
/// 5 % below the mean free stream.
fn waked(d: &RunData, i: usize, a: f64, b: f64) -> Result<f64, PlotError> {
    let v = d.col(&format!("plant.turbine[{i}].wind_speed"))?;
    let free = d.col("plant.wind.mean_speed")?;
    let mut sum = 0.0;
    let mut window = std::collections::VecDeque::new();
    let (mut inside, mut count) = (0usize, 0usize);
    for k in 0..d.t.len() {
        window.push_back(v[k]);
        sum += v[k];
        if window.len() > 60 {
            sum -= window.pop_front().unwrap_or(0.0);
        }
        if d.t[k] > a && d.t[k] <= b {
            count += 1;
            if sum / (window.len() as f64) < 0.95 * free[k] {
                inside += 1;
            }
        }
    }
    Ok(if count > 0 {
        inside as f64 / count as f64
    } else {
        0.0
    })
}

fn row(
    opts: &RealtimeOptions,
    layout: &Layout,
    seed: u32,
    change: Change,
    sc: RealtimeScenario,
    farm: Farm,
    dir: &Path,
) -> Result<RealtimeRow, StudyError> {
    let d = RunData::load(dir)?;
    let p = d.col("plant.farm.power")?;
    let (t0, t1, end) = (
        opts.change_start(),
        opts.change_start() + opts.change_duration,
        opts.stop_time,
    );
    let (shortfall_before, shortfall_after, tracking_rms_after) = match sc {
        RealtimeScenario::Demand(demand) => {
            let short: Vec<f64> = p.iter().map(|x| (demand - x).max(0.0)).collect();
            let err: Vec<f64> =
                d.t.iter()
                    .zip(p)
                    .filter(|(t, _)| **t > t0)
                    .map(|(_, x)| (x - demand) / 1e6)
                    .collect();
            let rms = (err.iter().map(|e| e * e).sum::<f64>() / err.len().max(1) as f64).sqrt();
            (
                energy(&d.t, &short, 0.0, t0),
                energy(&d.t, &short, t0, end),
                rms,
            )
        }
        RealtimeScenario::MaxWind => (f64::NAN, f64::NAN, f64::NAN),
    };
    let n = layout.len();
    let summary = Summary::read(&dir.join("summary.json"))?;
    let limit_violations = summary
        .turbines
        .iter()
        .flat_map(|t| t.worst_margins.values())
        .filter(|m| m.margin < 0.0)
        .count();
    Ok(RealtimeRow {
        seed,
        change: change.name(),
        scenario: sc.name(),
        farm,
        energy_before: energy(&d.t, p, 0.0, t0),
        energy_after: energy(&d.t, p, t0, end),
        energy_settled: energy(&d.t, p, t1, end),
        shortfall_before,
        shortfall_after,
        tracking_rms_after,
        waked_before: (1..=n)
            .map(|i| waked(&d, i, 0.0, t0))
            .collect::<Result<_, _>>()?,
        waked_after: (1..=n)
            .map(|i| waked(&d, i, t0, end))
            .collect::<Result<_, _>>()?,
        optimisations: d
            .col("farm.reoptimisations")?
            .last()
            .copied()
            .unwrap_or(0.0) as i64,
        limit_violations,
        final_target_y: (1..=n)
            .map(|i| {
                d.col(&format!("farm.turbine[{i}].target_y"))
                    .map(|c| c.last().copied().unwrap_or(f64::NAN))
            })
            .collect::<Result<_, _>>()?,
    })
}

/// The cases where the re-optimising farm made less energy after the change began than the
/// static or the one-shot farm, by more than [`TIE`].
pub fn verdict(rows: &[RealtimeRow]) -> Vec<String> {
    let mut out = Vec::new();
    for r in rows.iter().filter(|r| r.farm == Farm::Reoptimising) {
        for other in rows.iter().filter(|o| {
            o.farm != Farm::Reoptimising
                && o.seed == r.seed
                && o.change == r.change
                && o.scenario == r.scenario
        }) {
            if r.energy_after < other.energy_after * (1.0 - TIE) {
                out.push(format!(
                    "seed {}, {}, {}: re-optimising {:.4} MWh < {} {:.4} MWh after the change",
                    r.seed,
                    r.change,
                    r.scenario,
                    r.energy_after,
                    other.farm.name(),
                    other.energy_after
                ));
            }
        }
    }
    out
}

fn num(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        String::new()
    }
}

fn write_csv(path: &Path, rows: &[RealtimeRow]) -> Result<(), StudyError> {
    let n = rows.first().map_or(0, |r| r.waked_after.len());
    let mut w = csv::Writer::from_path(path).map_err(|e| StudyError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    })?;
    let mut header: Vec<String> = [
        "seed",
        "change",
        "scenario",
        "farm",
        "energy_before_MWh",
        "energy_after_MWh",
        "energy_settled_MWh",
        "shortfall_before_MWh",
        "shortfall_after_MWh",
        "tracking_rms_after_MW",
        "optimisations",
        "limit_violations",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 1..=n {
        header.push(format!("waked_before_{i}"));
        header.push(format!("waked_after_{i}"));
        header.push(format!("final_target_y_{i}_m"));
    }
    let werr = |e: csv::Error| StudyError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    };
    w.write_record(&header).map_err(werr)?;
    for r in rows {
        let mut rec = vec![
            r.seed.to_string(),
            r.change.clone(),
            r.scenario.to_string(),
            r.farm.name().to_string(),
            num(r.energy_before, 4),
            num(r.energy_after, 4),
            num(r.energy_settled, 4),
            num(r.shortfall_before, 4),
            num(r.shortfall_after, 4),
            num(r.tracking_rms_after, 4),
            r.optimisations.to_string(),
            r.limit_violations.to_string(),
        ];
        for i in 0..n {
            rec.push(num(r.waked_before[i], 3));
            rec.push(num(r.waked_after[i], 3));
            rec.push(num(r.final_target_y[i], 1));
        }
        w.write_record(&rec).map_err(werr)?;
    }
    w.flush().map_err(|source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A column's 60-s moving mean, scaled.
fn smoothed(
    d: &RunData,
    name: &str,
    scale: f64,
    span: usize,
) -> Result<Vec<(f64, f64)>, PlotError> {
    let c = d.col(name)?;
    let mut out = Vec::with_capacity(c.len());
    let mut sum = 0.0;
    for k in 0..c.len() {
        sum += c[k];
        if k >= span {
            sum -= c[k - span];
        }
        let n = (k + 1).min(span) as f64;
        out.push((d.t[k], scale * sum / n));
    }
    Ok(out)
}

/// The re-optimising farm's sway positions and targets, with the one-shot layout's targets
/// (grey) when given; named in the legend up to six turbines.
fn sway_lines(
    reoptimising: &RunData,
    one_shot: Option<&RunData>,
    n: usize,
) -> Result<Vec<Line>, PlotError> {
    let named = |s: String| if n <= 6 { s } else { String::new() };
    let suffix = |f: Farm| {
        if one_shot.is_some() {
            format!(" ({})", f.name())
        } else {
            String::new()
        }
    };
    let mut lines = Vec::new();
    for i in 1..=n {
        if let Some(d) = one_shot {
            lines.push(Line {
                label: named(format!("target {i}{}", suffix(Farm::OneShot))),
                points: series(d, &format!("farm.turbine[{i}].target_y"), 1.0)?,
                color: RGBColor(200, 200, 200),
                width: 2,
            });
        }
        lines.push(Line {
            label: named(format!("target {i}{}", suffix(Farm::Reoptimising))),
            points: series(reoptimising, &format!("farm.turbine[{i}].target_y"), 1.0)?,
            color: light(i - 1),
            width: 2,
        });
        lines.push(Line {
            label: named(format!("turbine {i}{}", suffix(Farm::Reoptimising))),
            points: series(reoptimising, &format!("plant.turbine[{i}].y"), 1.0)?,
            color: color(i - 1),
            width: 2,
        });
    }
    Ok(lines)
}

/// The farm power of the three farms (`data` in [`Farm::ALL`]'s order), `span`-s moving means:
/// the re-optimising farm first and widest, so that the others show where they coincide.
fn power_lines(
    data: &[RunData],
    span: usize,
    demand: Option<f64>,
    stop: f64,
) -> Result<Vec<Line>, PlotError> {
    let mut lines = Vec::new();
    for k in [2, 1, 0] {
        let f = Farm::ALL[k];
        lines.push(Line {
            label: f.name().into(),
            points: smoothed(&data[k], "plant.farm.power", 1e-6, span)?,
            color: f.color(),
            width: if f == Farm::Reoptimising { 5 } else { 2 },
        });
    }
    if let Some(p) = demand {
        lines.push(Line {
            label: format!("demand {:.0} MW", p / 1e6),
            points: vec![(0.0, p / 1e6), (stop, p / 1e6)],
            color: RGBColor(44, 160, 44),
            width: 2,
        });
    }
    Ok(lines)
}

/// The figures of the first seed: per change and scenario, the sway positions with the
/// targets and the farm power of the three farms; per change, the contours; the headline.
fn figures(opts: &RealtimeOptions, layout: &Layout, out: &Path) -> Result<(), StudyError> {
    let seed = opts.seeds[0];
    let n = layout.len();
    let runs = out.join("runs");
    let load = |c: Change, s: RealtimeScenario, f: Farm| {
        RunData::load(&runs.join(run_name(seed, c, s, f)))
    };
    for &change in &opts.changes {
        for &sc in &opts.scenarios {
            let data: Vec<RunData> = Farm::ALL
                .iter()
                .map(|f| load(change, sc, *f))
                .collect::<Result<_, _>>()?;
            let title = format!(
                "{}, scenario {}: {} from t = {:.0} s (seed {seed})",
                layout_text(n),
                &sc.name()[1..],
                change.text(opts.mean_wind),
                opts.change_start()
            );
            let sway = sway_lines(&data[2], Some(&data[1]), n)?;
            let path = out.join(format!("sway_{}_{}.png", change.name(), sc.name()));
            line_panels(
                &path,
                &title,
                &[("lateral position y and targets", "y [m]", sway)],
            )?;
            let power = power_lines(&data, 300, sc.demand(), opts.stop_time)?;
            let path = out.join(format!("power_{}_{}.png", change.name(), sc.name()));
            line_panels(
                &path,
                &title,
                &[("farm power, 5-min moving mean", "P [MW]", power)],
            )?;
        }
        let sc = opts.scenarios[0];
        let field = |f: Farm, t: f64| {
            runs.join(run_name(seed, change, sc, f))
                .join(format!("field_{}.csv", t.round()))
        };
        let before = opts.change_start() - 100.0;
        let end = opts.stop_time - 1.0;
        let (re, one) = (
            load(change, sc, Farm::Reoptimising)?,
            load(change, sc, Farm::OneShot)?,
        );
        let (f0, f1, f2) = (
            field(Farm::Reoptimising, before),
            field(Farm::Reoptimising, end),
            field(Farm::OneShot, end),
        );
        contours(
            &out.join(format!("contours_before_{}.png", change.name())),
            &format!(
                "{}: before the {}",
                layout_text(n),
                change.text(opts.mean_wind)
            ),
            before,
            opts.mean_wind,
            &[("re-optimising = one-shot farm", &f0, &re)],
        )?;
        let free = match change {
            Change::Turn(_) => opts.mean_wind,
            Change::Speed(v) => v,
        };
        contours(
            &out.join(format!("contours_after_{}.png", change.name())),
            &format!(
                "{}: after the {}",
                layout_text(n),
                change.text(opts.mean_wind)
            ),
            end,
            free,
            &[
                ("re-optimising farm", &f1, &re),
                ("one-shot layout", &f2, &one),
            ],
        )?;
    }
    // The headline: the first change of scenario 1, farm power of the three and the sway; and
    // the last change of the last scenario (by default the speed's fall under a demand).
    let (change, sc) = (opts.changes[0], opts.scenarios[0]);
    let data: Vec<RunData> = Farm::ALL
        .iter()
        .map(|f| load(change, sc, *f))
        .collect::<Result<_, _>>()?;
    let sway = sway_lines(&data[2], None, n)?;
    let (last_change, last_sc) = (
        opts.changes[opts.changes.len() - 1],
        opts.scenarios[opts.scenarios.len() - 1],
    );
    let last: Vec<RunData> = Farm::ALL
        .iter()
        .map(|f| load(last_change, last_sc, *f))
        .collect::<Result<_, _>>()?;
    let first_title = format!(
        "scenario {}, {}: farm power, 10-min moving mean",
        &sc.name()[1..],
        change.text(opts.mean_wind)
    );
    let last_title = format!(
        "scenario {}, {}: farm power, 5-min moving mean",
        &last_sc.name()[1..],
        last_change.text(opts.mean_wind)
    );
    let panels = [
        (
            first_title.as_str(),
            "P [MW]",
            power_lines(&data, 600, None, opts.stop_time)?,
        ),
        (
            "the re-optimising farm: platform sway y and its targets",
            "y [m]",
            sway,
        ),
        (
            last_title.as_str(),
            "P [MW]",
            power_lines(&last, 300, last_sc.demand(), opts.stop_time)?,
        ),
    ];
    line_panels(
        &out.join("headline.png"),
        &format!(
            "{}: the wind farm controller in the loop, the wind changing at t = {:.0} s (seed {seed})",
            layout_text(n),
            opts.change_start()
        ),
        &panels,
    )?;
    Ok(())
}

fn layout_text(n: usize) -> String {
    format!("{n}-turbine farm")
}

/// Mean of a column over the rows selected.
fn mean(rows: &[&RealtimeRow], f: impl Fn(&RealtimeRow) -> f64) -> f64 {
    rows.iter().map(|r| f(r)).sum::<f64>() / rows.len().max(1) as f64
}

fn write_markdown(
    path: &Path,
    opts: &RealtimeOptions,
    layout: &Layout,
    rows: &[RealtimeRow],
    shortfalls: &[String],
) -> Result<(), StudyError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The wind farm controller in the loop: realtime study\n"
    );
    let _ = writeln!(
        s,
        "{} turbines; Von Karman wind {} m/s (TI {}, L = {} m), seeds {:?}; runs of {} s; the mean \
         wind changes from t = {} s over {} s. Written by `orchestrator study --realtime --out \
         DIR`; `DIR/runs/` holds every run with its scenario.\n",
        layout.len(),
        opts.mean_wind,
        opts.turbulence_intensity,
        opts.length_scale,
        opts.seeds,
        opts.stop_time,
        opts.change_start(),
        opts.change_duration
    );
    let _ = writeln!(
        s,
        "Farms: **static** (`reposition = false`: unyawed, power targets dispatched), **one-shot** \
         (`reoptimise = false`: the start-up layout for the whole run, the paper's wind farm \
         controller), **re-optimising** (the default). Energy in MWh before the change \
         (0 - {0:.0} s), after it began ({0:.0} - {1:.0} s) and after it ended ({2:.0} - {1:.0} s); \
         scenario 2 also the demand's shortfall after the change began. Means over the seeds; \
         the rows of every seed are in `realtime.csv`.\n",
        opts.change_start(),
        opts.stop_time,
        opts.change_start() + opts.change_duration
    );
    for sc in &opts.scenarios {
        let _ = writeln!(
            s,
            "## Scenario {}{}\n",
            &sc.name()[1..],
            match sc {
                RealtimeScenario::MaxWind => ": the most wind".to_string(),
                RealtimeScenario::Demand(d) => format!(": a demand of {:.1} MW", d / 1e6),
            }
        );
        let _ = writeln!(
            s,
            "| change | farm | before | after | after the change ended | vs the best other, after | shortfall after | optimisations | time in a wake after (per turbine) | limit violations |"
        );
        let _ = writeln!(
            s,
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for change in &opts.changes {
            let sel = |f: Farm| -> Vec<&RealtimeRow> {
                rows.iter()
                    .filter(|r| r.farm == f && r.change == change.name() && r.scenario == sc.name())
                    .collect()
            };
            let best_other = mean(&sel(Farm::Static), |r| r.energy_after)
                .max(mean(&sel(Farm::OneShot), |r| r.energy_after));
            for farm in Farm::ALL {
                let r = sel(farm);
                let after = mean(&r, |r| r.energy_after);
                let n = layout.len();
                let waked: Vec<String> = (0..n)
                    .map(|i| format!("{:.0} %", 100.0 * mean(&r, |r| r.waked_after[i])))
                    .collect();
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.4} | {}{:.4}{} | {:.4} | {} | {} | {:.1} | {} | {} |",
                    change.text(opts.mean_wind),
                    farm.name(),
                    mean(&r, |r| r.energy_before),
                    if farm == Farm::Reoptimising { "**" } else { "" },
                    after,
                    if farm == Farm::Reoptimising { "**" } else { "" },
                    mean(&r, |r| r.energy_settled),
                    if farm == Farm::Reoptimising {
                        format!("{:+.2} %", 100.0 * (after / best_other - 1.0))
                    } else {
                        String::new()
                    },
                    match sc {
                        RealtimeScenario::Demand(_) =>
                            format!("{:.3}", mean(&r, |r| r.shortfall_after)),
                        RealtimeScenario::MaxWind => String::new(),
                    },
                    mean(&r, |r| r.optimisations as f64),
                    waked.join(", "),
                    r.iter().map(|r| r.limit_violations).sum::<usize>(),
                );
            }
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Verdict\n");
    if shortfalls.is_empty() {
        let _ = writeln!(
            s,
            "In every run (each seed, change and scenario) the re-optimising farm made at least as \
             much energy after the change began as the static farm and the one-shot layout \
             (ties within {:.2} %: farms holding the same unyawed layout differ by that much).\n",
            100.0 * TIE
        );
    } else {
        let _ = writeln!(
            s,
            "The re-optimising farm made less energy than another farm in:\n"
        );
        for l in shortfalls {
            let _ = writeln!(s, "- {l}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Figures (seed {})\n", opts.seeds[0]);
    let _ = writeln!(s, "![headline](headline.png)\n");
    for change in &opts.changes {
        for sc in &opts.scenarios {
            let _ = writeln!(
                s,
                "- {}, scenario {}: [sway and targets](sway_{}_{}.png), [farm power](power_{}_{}.png)",
                change.text(opts.mean_wind),
                &sc.name()[1..],
                change.name(),
                sc.name(),
                change.name(),
                sc.name()
            );
        }
        let _ = writeln!(
            s,
            "- {}: contours [before](contours_before_{}.png) and [after](contours_after_{}.png)",
            change.text(opts.mean_wind),
            change.name(),
            change.name()
        );
    }
    std::fs::write(path, s).map_err(super::io(path))
}
