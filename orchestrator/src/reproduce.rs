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

use crate::optimize::{OptimizeError, Setpoints, search};
use crate::plot::{PlotError, Series};
use crate::presets::{PRESETS, Preset, PresetError};
use crate::scenario::{
    Algorithm, ConnectionSection, FmuSection, InstanceSection, RecordSection, RunSection, Scenario,
    Value, spanned,
};
use crate::summary::{Summary, SummaryError};
use layout_control::PatternSearch;
use plant_model::Layout;
use plotters::prelude::*;
use serde_json::json;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why a reproduction stopped.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// An empty preset list.
    #[error("no preset to run (known: {})", PRESETS.join(", "))]
    NoPreset,
    /// An unknown preset, or one that cannot be resolved.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A simulated time outside the accepted range.
    #[error("--stop-time {0} s outside [100, 86400] s")]
    StopTime(f64),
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
pub const MEAN_WIND: f64 = 14.0;
/// Scenario 2 farm demand [W].
pub const DEMAND: f64 = 13.0e6;
/// Delay of turbine 3 in scenario 1 [s].
pub const DELAY_T3: f64 = 500.0;
/// Time of the contour snapshots [s].
pub const SNAPSHOT_TIME: f64 = 3500.0;
/// Time of the contour snapshots of a study of `stop` seconds: the paper's 3500 s, or the
/// end of a shorter study.
pub fn snapshot_time(stop: f64) -> f64 {
    SNAPSHOT_TIME.min(stop - 1.0)
}

/// Rated power [W] (scenario 1 power targets).
pub const RATED: f64 = 5.0e6;

/// Settings of a reproduction.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// Folder holding `plant.fmu` and `controller.fmu`.
    pub fmu_dir: PathBuf,
    /// Presets to run.
    pub presets: Vec<String>,
    /// Simulated time [s] (3600; shorter for tests).
    pub stop_time: f64,
    /// Von Karman seed of the free stream.
    pub seed: u32,
}

/// The numbers of one preset.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    /// (quantity, value) in the order of [`ROWS`].
    pub values: Vec<(String, f64)>,
    /// Worst Table 1 margin of any control input over the repositioning runs (>= 0: inside).
    pub worst_input_margin: f64,
    /// Which input and run gave it.
    pub worst_input: String,
}

impl Metrics {
    /// A value by quantity name.
    pub fn get(&self, q: &str) -> Option<f64> {
        self.values.iter().find(|(n, _)| n == q).map(|(_, v)| *v)
    }
}

/// The comparison table's rows: quantity, unit, the paper's value.
pub const ROWS: [(&str, &str, f64); 27] = [
    ("initial_power_1", "MW", 5.0),
    ("initial_power_2", "MW", 3.0),
    ("initial_power_3", "MW", 3.0),
    ("s1_target_y_1", "m", 72.0),
    ("s1_target_y_2", "m", -89.0),
    ("s1_target_y_3", "m", 70.0),
    ("s1_time_to_target_1", "s", 580.0),
    ("s1_time_to_target_2", "s", 830.0),
    ("s1_time_to_target_3", "s", 835.0),
    ("s1_rmse_1", "m", 1.82),
    ("s1_rmse_2", "m", 1.97),
    ("s1_rmse_3", "m", 0.85),
    ("s1_wind_gain_2", "%", 17.88),
    ("s1_wind_gain_3", "%", 34.16),
    ("s1_peak_farm_power", "MW", 15.0),
    ("s1_energy_gain", "%", 25.05),
    ("s2_target_y_1", "m", 45.0),
    ("s2_target_y_2", "m", -82.0),
    ("s2_target_y_3", "m", 45.0),
    ("s2_time_to_target_1", "s", 630.0),
    ("s2_time_to_target_2", "s", 840.0),
    ("s2_time_to_target_3", "s", 820.0),
    ("s2_rmse_1", "m", 0.85),
    ("s2_rmse_2", "m", 0.37),
    ("s2_rmse_3", "m", 0.64),
    ("s2_tracking_error", "%", f64::NAN),
    ("s2_static_max_power", "MW", f64::NAN),
];

/// Quantities reported in REPORT.md only (after the table's rows).
const REPORT_ONLY: [(&str, &str, f64); 1] = [("s1_settled_at", "s", 1335.0)];

/// One co-simulation of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Run {
    S1Static,
    S1Repositioned,
    S2Static,
    S2Repositioned,
}

impl Run {
    const ALL: [Run; 4] = [
        Run::S1Static,
        Run::S1Repositioned,
        Run::S2Static,
        Run::S2Repositioned,
    ];
    fn name(self) -> &'static str {
        match self {
            Run::S1Static => "s1_static",
            Run::S1Repositioned => "s1_repositioned",
            Run::S2Static => "s2_static",
            Run::S2Repositioned => "s2_repositioned",
        }
    }
}

/// Controller settings of one turbine in one run.
struct TurbineSetup {
    neutral: [f64; 2],
    target: [f64; 2],
    power: f64,
    delay: f64,
}

/// Runs the study. Returns the metrics per preset, in the order asked.
///
/// # Errors
/// Unknown presets (before anything runs), missing FMUs, a failed optimisation or run (the
/// runs finished before it keep their files).
pub fn reproduce(
    opts: &Options,
    log: fmi2_host::LogSink,
) -> Result<Vec<(String, Metrics)>, ReproduceError> {
    if opts.presets.is_empty() {
        return Err(ReproduceError::NoPreset);
    }
    for p in &opts.presets {
        if !PRESETS.contains(&p.as_str()) {
            return Err(PresetError::Unknown(p.clone()).into());
        }
    }
    if !(opts.stop_time.is_finite() && (100.0..=86_400.0).contains(&opts.stop_time)) {
        return Err(ReproduceError::StopTime(opts.stop_time));
    }
    let fmu = |n: &str| -> Result<PathBuf, ReproduceError> {
        let p = opts.fmu_dir.join(n);
        if p.is_file() {
            std::path::absolute(&p).map_err(io(&p))
        } else {
            Err(ReproduceError::MissingFmu(p))
        }
    };
    let plant_fmu = fmu("plant.fmu")?;
    let controller_fmu = fmu("controller.fmu")?;
    std::fs::create_dir_all(&opts.out).map_err(io(&opts.out))?;
    let out = std::path::absolute(&opts.out).map_err(io(&opts.out))?;
    let mut results = Vec::new();
    for name in &opts.presets {
        let dir = out.join(name);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        eprintln!("[{name}] resolving the preset");
        let preset = Preset::resolve(name, 920.0)?;
        if let Some(c) = &preset.calibration {
            let doc = json!({
                "what": "paper preset: wake calibrated so that the aligned static farm's steady powers are (5, 3, 3) MW",
                "method": "least squares over the initial wake diameter factor and the wake-added mixing (layout_control::calibrate)",
                "initial_diameter_factor": c.initial_diameter_factor,
                "added_mixing": c.added_mixing,
                "sigma_slope": preset.params.wake.sigma_slope,
                "sigma_intercept": preset.params.wake.sigma_intercept,
                "steady_power_MW": c.farm.power.iter().map(|p| p / 1e6).collect::<Vec<_>>(),
                "steady_wind_speed_m_s": c.farm.wind_speed,
                "stock_steady_power_MW": c.stock.power.iter().map(|p| p / 1e6).collect::<Vec<_>>(),
                "stock_steady_wind_speed_m_s": c.stock.wind_speed,
                "rms_error_W": c.rms_error,
                "evaluations": c.evaluations,
            });
            write_json(&dir.join("calibration.json"), &doc)?;
        }
        let layout = Layout::paper_1x3();
        let episode = preset.episode(layout.clone())?;
        let gps = PatternSearch::default();
        eprintln!("[{name}] scenario 1: pattern search (max sum of rotor-normal winds)");
        let optimize_error = |what| {
            move |source| ReproduceError::Optimize {
                preset: name.clone(),
                what,
                source,
            }
        };
        let s1 = search(&episode, "max_wind", None, &gps).map_err(optimize_error("scenario 1"))?;
        write_json(&dir.join("s1_setpoints.json"), &s1)?;
        eprintln!("[{name}] scenario 2: pattern search (13 MW with least yaw)");
        let s2 = search(&episode, "power_tracking", Some(DEMAND), &gps)
            .map_err(optimize_error("scenario 2"))?;
        write_json(&dir.join("s2_setpoints.json"), &s2)?;
        for run in Run::ALL {
            let run_dir = dir.join(run.name());
            std::fs::create_dir_all(&run_dir).map_err(io(&run_dir))?;
            let setups = setups(&layout, run, &s1, &s2);
            let path = run_dir.join("scenario.toml");
            let scenario = scenario(
                &preset,
                &plant_fmu,
                &controller_fmu,
                &setups,
                opts,
                &run_dir.join("field.csv"),
            );
            let text =
                scenario_text(&scenario, &preset, opts).map_err(|source| ReproduceError::Toml {
                    path: path.clone(),
                    source,
                })?;
            std::fs::write(&path, text).map_err(io(&path))?;
            eprintln!(
                "[{name}] {}: co-simulating {} s",
                run.name(),
                opts.stop_time
            );
            let r = crate::run_scenario(&path, &run_dir, None, log.clone()).map_err(|e| {
                ReproduceError::Run {
                    preset: name.clone(),
                    run: run.name(),
                    source: Box::new(e),
                }
            })?;
            eprintln!(
                "[{name}] {}: {} steps in {:.1} s",
                run.name(),
                r.ticks,
                r.wall_time
            );
        }
        let m = metrics(&dir, &s1, &s2, opts.stop_time)?;
        figures(&dir, &s1, &s2, snapshot_time(opts.stop_time))?;
        results.push((name.clone(), m));
    }
    write_comparison(&out.join("paper_comparison.csv"), &results)?;
    write_report(&out.join("REPORT.md"), &out, &results)?;
    Ok(results)
}

/// Writes pretty JSON with the keys of every object in alphabetical order.
fn write_json(path: &Path, v: &impl serde::Serialize) -> Result<(), ReproduceError> {
    let value = serde_json::to_value(v).expect("set-points and calibrations are serialisable");
    let text = serde_json::to_string_pretty(&value).expect("a JSON value is serialisable") + "\n";
    std::fs::write(path, text).map_err(io(path))
}

fn setups(layout: &Layout, run: Run, s1: &Setpoints, s2: &Setpoints) -> Vec<TurbineSetup> {
    layout
        .sites
        .iter()
        .enumerate()
        .map(|(i, site)| {
            let start = site.initial_position();
            let (target, power, delay) = match run {
                Run::S1Static => (start, RATED, 0.0),
                Run::S2Static => (start, s2.power_target[i], 0.0),
                Run::S1Repositioned => (
                    [s1.target_x[i], s1.target_y[i]],
                    RATED,
                    if i == 2 { DELAY_T3 } else { 0.0 },
                ),
                Run::S2Repositioned => ([s2.target_x[i], s2.target_y[i]], s2.power_target[i], 0.0),
            };
            TurbineSetup {
                neutral: site.neutral,
                target,
                power,
                delay,
            }
        })
        .collect()
}

/// The scenario of one run (written next to its results by [`scenario_text`], so every run
/// can be repeated with `orchestrator run`).
fn scenario(
    preset: &Preset,
    plant: &Path,
    controller: &Path,
    turbines: &[TurbineSetup],
    opts: &Options,
    snapshot: &Path,
) -> Scenario {
    let each: Vec<i64> = (1..=turbines.len() as i64).collect();
    let real = |v: f64| spanned(Value::Real(v));
    let mut instance: Vec<InstanceSection> = turbines
        .iter()
        .enumerate()
        .map(|(i, t)| InstanceSection {
            name: spanned(format!("turbine_{}", i + 1)),
            fmu: spanned("controller".to_string()),
            decimation: 1,
            parameters: BTreeMap::from([
                ("neutral_x".to_string(), real(t.neutral[0])),
                ("neutral_y".to_string(), real(t.neutral[1])),
                ("start_delay".to_string(), real(t.delay)),
                ("target_x".to_string(), real(t.target[0])),
                ("target_y".to_string(), real(t.target[1])),
                ("power_target".to_string(), real(t.power)),
            ]),
        })
        .collect();
    let mut plant_params: BTreeMap<String, toml::Spanned<Value>> = BTreeMap::from([
        ("actuation_mode".to_string(), spanned(Value::Int(1))),
        ("wind.source".to_string(), spanned(Value::Int(1))),
        ("wind.mean_u".to_string(), real(MEAN_WIND)),
        ("wind.mean_v".to_string(), real(0.0)),
        ("wind.turbulence_intensity".to_string(), real(0.036)),
        ("wind.length_scale".to_string(), real(170.0)),
        (
            "wind.seed".to_string(),
            spanned(Value::Int(i64::from(opts.seed))),
        ),
        (
            "wind.duration".to_string(),
            real(opts.stop_time.max(3600.0)),
        ),
        (
            "snapshot.time".to_string(),
            real(snapshot_time(opts.stop_time)),
        ),
        (
            "snapshot.file".to_string(),
            spanned(Value::Str(snapshot.display().to_string())),
        ),
        ("snapshot.spacing".to_string(), real(10.0)),
    ]);
    for (k, v) in preset.plant_parameters() {
        plant_params.insert(k.to_string(), real(v));
    }
    for (i, t) in turbines.iter().enumerate() {
        plant_params.insert(
            format!("turbine[{}].initial_x", i + 1),
            real(t.neutral[0] + 84.0),
        );
    }
    instance.push(InstanceSection {
        name: spanned("plant".to_string()),
        fmu: spanned("plant".to_string()),
        decimation: 1,
        parameters: plant_params,
    });
    let connect = |from: String, to: String| ConnectionSection {
        from: spanned(from),
        to: spanned(to),
        for_each: each.clone(),
    };
    let mut connection: Vec<ConnectionSection> = [
        "x",
        "y",
        "vx",
        "vy",
        "rotor_speed",
        "generator_speed",
        "wind_speed",
    ]
    .iter()
    .map(|v| {
        connect(
            format!("plant.turbine[{{i}}].{v}"),
            format!("turbine_{{i}}.{v}"),
        )
    })
    .collect();
    for v in ["pitch", "generator_torque", "yaw"] {
        connection.push(connect(
            format!("turbine_{{i}}.{v}"),
            format!("plant.turbine[{{i}}].{v}"),
        ));
    }
    let variables = [
        "plant.farm.power",
        "plant.wind.u",
        "plant.turbine[{i}].x",
        "plant.turbine[{i}].y",
        "plant.turbine[{i}].power",
        "plant.turbine[{i}].wind_speed",
        "plant.turbine[{i}].wind_normal",
        "plant.turbine[{i}].generator_speed",
        "turbine_{i}.pitch",
        "turbine_{i}.yaw",
        "turbine_{i}.generator_torque",
        "turbine_{i}.fallback_count",
        "turbine_{i}.target_y_used",
    ];
    let fmu = |name: &str, path: &Path| FmuSection {
        name: spanned(name.to_string()),
        path: spanned(path.display().to_string()),
    };
    Scenario {
        run: RunSection {
            start_time: 0.0,
            stop_time: opts.stop_time,
            step: 1.0,
            algorithm: Algorithm::GaussSeidel,
            threads: 1,
        },
        fmu: vec![fmu("plant", plant), fmu("controller", controller)],
        instance,
        connection,
        event: Vec::new(),
        record: Some(RecordSection {
            interval: Some(1.0),
            variables: variables.iter().map(|v| spanned(v.to_string())).collect(),
            for_each: each.clone(),
        }),
    }
}

/// The text of a run's `scenario.toml`: a comment saying where it comes from, then the
/// scenario.
fn scenario_text(
    scenario: &Scenario,
    preset: &Preset,
    opts: &Options,
) -> Result<String, toml::ser::Error> {
    Ok(format!(
        "# Written by `orchestrator reproduce` (preset '{}'): the paper's 1x3 farm, rotor mode,\n\
         # Von Karman wind (14 m/s, TI 0.036, L = 170 m, seed {}), one controller FMU per turbine.\n\n{}",
        preset.name,
        opts.seed,
        toml::to_string(scenario)?
    ))
}

/// Columns of a run's time series.
struct RunData {
    path: PathBuf,
    t: Vec<f64>,
    cols: Series,
}

impl RunData {
    fn load(dir: &Path) -> Result<Self, PlotError> {
        let path = dir.join("timeseries.csv");
        let cols = Series::read(&path)?;
        Ok(Self {
            path,
            t: cols.columns[0].clone(),
            cols,
        })
    }
    fn col(&self, name: &str) -> Result<&[f64], PlotError> {
        self.cols
            .column(name)
            .ok_or_else(|| PlotError::MissingColumn {
                path: self.path.clone(),
                column: name.to_string(),
            })
    }
    /// Mean of a column over `t >= from`.
    fn mean_from(&self, name: &str, from: f64) -> Result<f64, PlotError> {
        let c = self.col(name)?;
        let (s, n) = self
            .t
            .iter()
            .zip(c)
            .filter(|(t, _)| **t >= from)
            .fold((0.0, 0usize), |a, (_, v)| (a.0 + v, a.1 + 1));
        Ok(if n > 0 { s / n as f64 } else { f64::NAN })
    }
    /// Energy of a column (trapezoid) [J for W].
    fn integral(&self, name: &str) -> Result<f64, PlotError> {
        let c = self.col(name)?;
        Ok(self
            .t
            .windows(2)
            .zip(c.windows(2))
            .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
            .sum())
    }
}

/// Time to target of turbine `i` (first entry into the band, counted from the turbine's start
/// `delay`) and the RMSE after that entry ([`farm_metrics::arrival`]); NaN when it never
/// arrived.
fn arrival(d: &RunData, i: usize, target: f64, delay: f64) -> Result<(f64, f64), PlotError> {
    let y = d.col(&format!("plant.turbine[{i}].y"))?;
    Ok(
        farm_metrics::arrival(&d.t, y, target, farm_metrics::ARRIVAL_BAND, delay)
            .map_or((f64::NAN, f64::NAN), |a| (a.time, a.rmse)),
    )
}

/// Worst Table 1 margin of the control inputs in a run's summary (name, margin).
fn input_margin(dir: &Path) -> Result<(String, f64), SummaryError> {
    let summary = Summary::read(&dir.join("summary.json"))?;
    let mut worst = (String::new(), f64::INFINITY);
    for t in &summary.turbines {
        for (k, m) in &t.worst_margins {
            if k.starts_with("generator speed") {
                continue;
            }
            if m.margin < worst.1 || m.margin.is_nan() {
                worst = (format!("turbine {} {k}", t.turbine), m.margin);
            }
        }
    }
    Ok(worst)
}

/// When the last turbine arrived; NaN when one never did (the quantities measured after it are
/// then "not reached", not computed over a farm that is still moving).
fn last_arrival(arrivals: &[f64]) -> f64 {
    if arrivals.iter().all(|t| t.is_finite()) {
        arrivals.iter().fold(0.0, |m, t| m.max(*t))
    } else {
        f64::NAN
    }
}

/// Pushes the `{s}_target_y_i`, `{s}_time_to_target_i` and `{s}_rmse_i` rows of a
/// repositioning run and returns when the last turbine arrived (absolute time).
fn repositioning_rows(
    v: &mut Vec<(String, f64)>,
    s: &str,
    run: &RunData,
    sp: &Setpoints,
    delays: &[f64],
) -> Result<f64, PlotError> {
    let mut pairs = Vec::new();
    for (i, delay) in delays.iter().enumerate() {
        pairs.push(arrival(run, i + 1, sp.target_y[i], *delay)?);
    }
    for (i, y) in sp.target_y.iter().enumerate() {
        v.push((format!("{s}_target_y_{}", i + 1), *y));
    }
    for (i, (t, _)) in pairs.iter().enumerate() {
        v.push((format!("{s}_time_to_target_{}", i + 1), *t));
    }
    for (i, (_, r)) in pairs.iter().enumerate() {
        v.push((format!("{s}_rmse_{}", i + 1), *r));
    }
    let absolute: Vec<f64> = pairs.iter().zip(delays).map(|((t, _), d)| t + d).collect();
    Ok(last_arrival(&absolute))
}

fn metrics(
    dir: &Path,
    s1: &Setpoints,
    s2: &Setpoints,
    stop: f64,
) -> Result<Metrics, ReproduceError> {
    let load = |r: Run| RunData::load(&dir.join(r.name()));
    let (a, b, c, e) = (
        load(Run::S1Static)?,
        load(Run::S1Repositioned)?,
        load(Run::S2Static)?,
        load(Run::S2Repositioned)?,
    );
    let mut v: Vec<(String, f64)> = Vec::new();
    // The static farm's mean power after the start-up transient of the controllers.
    let warm = 300.0_f64.min(0.25 * stop);
    for i in 1..=3 {
        v.push((
            format!("initial_power_{i}"),
            a.mean_from(&format!("plant.turbine[{i}].power"), warm)? / 1e6,
        ));
    }
    let delays = [0.0, 0.0, DELAY_T3];
    let settled = repositioning_rows(&mut v, "s1", &b, s1, &delays)?;
    // Wind gains over the time after the last turbine arrived (paper: from 1335 s).
    for i in 2..=3 {
        let name = format!("plant.turbine[{i}].wind_normal");
        let gain = 100.0 * (b.mean_from(&name, settled)? / a.mean_from(&name, settled)? - 1.0);
        v.push((format!("s1_wind_gain_{i}"), gain));
    }
    // Peaks after the warm-up: before the controllers' first samples the plant runs on its
    // start-value controls (rated torque on every rotor).
    let max_after = |d: &RunData| -> Result<f64, PlotError> {
        Ok(d.t
            .iter()
            .zip(d.col("plant.farm.power")?)
            .filter(|(t, _)| **t >= warm)
            .fold(f64::NEG_INFINITY, |m, (_, p)| m.max(*p)))
    };
    let peak = max_after(&b)?;
    v.push(("s1_peak_farm_power".into(), peak / 1e6));
    v.push((
        "s1_energy_gain".into(),
        100.0 * (b.integral("plant.farm.power")? / a.integral("plant.farm.power")? - 1.0),
    ));
    let s2_settled = repositioning_rows(&mut v, "s2", &e, s2, &[0.0; 3])?;
    let tracking = {
        let p = e.col("plant.farm.power")?;
        let (s, n) =
            e.t.iter()
                .zip(p)
                .filter(|(t, _)| **t >= s2_settled)
                .fold((0.0, 0usize), |acc, (_, p)| {
                    (acc.0 + (p - DEMAND).abs(), acc.1 + 1)
                });
        if n > 0 && s2_settled.is_finite() {
            100.0 * s / n as f64 / DEMAND
        } else {
            f64::NAN
        }
    };
    v.push(("s2_tracking_error".into(), tracking));
    let static_max = max_after(&c)?;
    v.push(("s2_static_max_power".into(), static_max / 1e6));
    v.push(("s1_settled_at".into(), settled));
    let mut worst = (String::new(), f64::INFINITY);
    for r in Run::ALL {
        let (what, m) = input_margin(&dir.join(r.name()))?;
        if m < worst.1 || m.is_nan() {
            worst = (format!("{}: {what}", r.name()), m);
        }
    }
    Ok(Metrics {
        values: v,
        worst_input_margin: worst.1,
        worst_input: worst.0,
    })
}

fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        String::new()
    }
}

/// The header of `paper_comparison.csv`.
pub const COMPARISON_HEADER: [&str; 5] = ["quantity", "unit", "paper", "fowfsim", "paper_preset"];

fn write_comparison(path: &Path, results: &[(String, Metrics)]) -> Result<(), ReproduceError> {
    let get = |p: &str, q: &str| {
        results
            .iter()
            .find(|(n, _)| n == p)
            .and_then(|(_, m)| m.get(q))
            .map_or(String::new(), fmt)
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    let csv_io = |e: csv::Error| std::io::Error::other(e);
    w.write_record(COMPARISON_HEADER)
        .map_err(|e| io(path)(csv_io(e)))?;
    for (q, unit, paper) in &ROWS {
        w.write_record([
            q.to_string(),
            unit.to_string(),
            fmt(*paper),
            get("fowfsim", q),
            get("paper", q),
        ])
        .map_err(|e| io(path)(csv_io(e)))?;
    }
    let bytes = w.into_inner().map_err(|e| io(path)(e.into_error()))?;
    std::fs::write(path, bytes).map_err(io(path))
}

/// The figures of one preset.
const FIGURES: [(&str, &str); 8] = [
    ("fig08_s1_sway.png", "Fig. 8: scenario 1 sway positions"),
    ("fig09_s1_wind.png", "Fig. 9: scenario 1 rotor-normal wind"),
    ("fig10_s1_contours.png", "Fig. 10: scenario 1 wind"),
    ("fig11_s1_power.png", "Fig. 11: scenario 1 farm power"),
    ("fig12_s1_inputs.png", "Fig. 12: scenario 1 control inputs"),
    ("fig13_s2_sway.png", "Fig. 13: scenario 2 sway positions"),
    ("fig14_s2_contours.png", "Fig. 14: scenario 2 wind"),
    ("fig15_s2_power.png", "Fig. 15: scenario 2 farm power"),
];

/// One line of a chart.
struct Line {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
}

const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];
const LIGHT: [RGBColor; 3] = [
    RGBColor(150, 190, 230),
    RGBColor(240, 160, 160),
    RGBColor(160, 220, 160),
];

/// Draws line charts stacked vertically, one per panel (title, y label, lines).
fn line_panels(
    path: &Path,
    title: &str,
    panels: &[(&str, &str, Vec<Line>)],
) -> Result<(), PlotError> {
    let e = PlotError::draw(path);
    let h = 300 + 260 * panels.len() as u32;
    let root = BitMapBackend::new(path, (1200, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 30)).map_err(|x| e(&x))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, (sub, ylabel, lines)) in areas.iter().zip(panels) {
        let (mut t0, mut t1, mut lo, mut hi) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for l in lines {
            for (t, v) in &l.points {
                if v.is_finite() {
                    t0 = t0.min(*t);
                    t1 = t1.max(*t);
                    lo = lo.min(*v);
                    hi = hi.max(*v);
                }
            }
        }
        if !(lo.is_finite() && hi.is_finite() && t1 > t0) {
            continue;
        }
        let pad = ((hi - lo) * 0.08).max(0.05);
        let mut chart = ChartBuilder::on(area)
            .caption(*sub, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(*ylabel)
            .draw()
            .map_err(|x| e(&x))?;
        for l in lines {
            let style = l.color.stroke_width(l.width);
            chart
                .draw_series(LineSeries::new(l.points.iter().copied(), style))
                .map_err(|x| e(&x))?
                .label(l.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))
}

fn series(d: &RunData, name: &str, scale: f64) -> Result<Vec<(f64, f64)>, PlotError> {
    Ok(d.t
        .iter()
        .zip(d.col(name)?)
        .map(|(t, v)| (*t, v * scale))
        .collect())
}

fn constant(d: &RunData, v: f64) -> Vec<(f64, f64)> {
    vec![(d.t[0], v), (d.t[d.t.len() - 1], v)]
}

fn sway(path: &Path, title: &str, d: &RunData, targets: &[f64]) -> Result<(), PlotError> {
    let mut lines = Vec::new();
    for i in 0..3 {
        lines.push(Line {
            label: format!("target {}", i + 1),
            points: constant(d, targets[i]),
            color: LIGHT[i],
            width: 2,
        });
        lines.push(Line {
            label: format!("turbine {}", i + 1),
            points: series(d, &format!("plant.turbine[{}].y", i + 1), 1.0)?,
            color: COLORS[i],
            width: 2,
        });
    }
    line_panels(path, title, &[("lateral position y", "y [m]", lines)])
}

fn farm_power(
    path: &Path,
    title: &str,
    with: &RunData,
    without: &RunData,
    demand: Option<f64>,
) -> Result<(), PlotError> {
    let mut lines = vec![
        Line {
            label: "without repositioning".into(),
            points: series(without, "plant.farm.power", 1e-6)?,
            color: RGBColor(120, 120, 120),
            width: 2,
        },
        Line {
            label: "with repositioning".into(),
            points: series(with, "plant.farm.power", 1e-6)?,
            color: COLORS[0],
            width: 2,
        },
    ];
    if let Some(p) = demand {
        lines.push(Line {
            label: format!("demand {:.0} MW", p / 1e6),
            points: constant(with, p / 1e6),
            color: COLORS[1],
            width: 2,
        });
    }
    line_panels(path, title, &[("farm power", "P [MW]", lines)])
}

/// A velocity snapshot of the plant: grid points and speed |V|.
struct Field {
    xs: Vec<f64>,
    ys: Vec<f64>,
    speed: Vec<f64>,
    spacing: f64,
}

/// Reads the plant's snapshot: `#` comment lines, a header, then rows x, y, u, v.
fn read_field(path: &Path) -> Result<Field, ReproduceError> {
    let file = std::fs::File::open(path).map_err(|source| ReproduceError::Snapshot {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(file);
    let mut f = Field {
        xs: Vec::new(),
        ys: Vec::new(),
        speed: Vec::new(),
        spacing: 10.0,
    };
    let malformed = |line: u64, message: String| PlotError::Malformed {
        path: path.to_path_buf(),
        line,
        message,
    };
    for record in reader.records() {
        let record = record.map_err(|source| PlotError::Csv {
            path: path.to_path_buf(),
            source,
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let v: Vec<f64> = record
            .iter()
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| malformed(line, e.to_string()))?;
        if v.len() != 4 {
            return Err(malformed(line, "expected x,y,u,v".into()).into());
        }
        f.xs.push(v[0]);
        f.ys.push(v[1]);
        f.speed.push(v[2].hypot(v[3]));
    }
    if f.xs.len() > 1 {
        f.spacing = (f.xs[1] - f.xs[0]).abs().max(1e-3);
    }
    Ok(f)
}

fn color_map(v: f64, lo: f64, hi: f64) -> RGBColor {
    // Blue (slow) to yellow (free stream), a perceptually ordered ramp.
    let s = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
    let stops = [
        (0.0, (48.0, 18.0, 59.0)),
        (0.25, (70.0, 107.0, 227.0)),
        (0.5, (40.0, 187.0, 236.0)),
        (0.75, (164.0, 252.0, 60.0)),
        (1.0, (250.0, 186.0, 57.0)),
    ];
    let k = stops
        .windows(2)
        .position(|w| s <= w[1].0)
        .unwrap_or(stops.len() - 2);
    let (a, b) = (stops[k], stops[k + 1]);
    let f = (s - a.0) / (b.0 - a.0);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.1.0, b.1.0), mix(a.1.1, b.1.1), mix(a.1.2, b.1.2))
}

fn contours(
    path: &Path,
    title: &str,
    snap: f64,
    panels: &[(&str, &Path, &RunData)],
) -> Result<(), ReproduceError> {
    let e = PlotError::draw(path);
    let fields: Vec<Field> = panels
        .iter()
        .map(|(_, p, _)| read_field(p))
        .collect::<Result<_, _>>()?;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let slowest = fields
        .iter()
        .flat_map(|f| f.speed.iter())
        .fold(f64::INFINITY, |m, v| m.min(*v));
    let (lo, hi) = (slowest.clamp(0.0, MEAN_WIND - 1.0).floor(), MEAN_WIND + 1.0);
    for f in &fields {
        for (x, y) in f.xs.iter().zip(&f.ys) {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
    }
    let root = BitMapBackend::new(path, (1400, 420 * panels.len() as u32 + 60)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let title = format!("{title} at t = {snap:.0} s");
    let root = root.titled(&title, ("sans-serif", 30)).map_err(|x| e(&x))?;
    let (body, bar) = root.split_horizontally(1280);
    for (area, (f, (sub, _, run))) in body
        .split_evenly((panels.len(), 1))
        .iter()
        .zip(fields.iter().zip(panels))
    {
        let mut chart = ChartBuilder::on(area)
            .caption(*sub, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .draw()
            .map_err(|x| e(&x))?;
        let h = 0.5 * f.spacing;
        chart
            .draw_series(f.xs.iter().zip(&f.ys).zip(&f.speed).map(|((x, y), v)| {
                Rectangle::new(
                    [(x - h, y - h), (x + h, y + h)],
                    color_map(*v, lo, hi).filled(),
                )
            }))
            .map_err(|x| e(&x))?;
        // Rotors as lines across the wind (yaw from the controller's command at the snapshot).
        let k = run
            .t
            .iter()
            .position(|t| *t >= snap)
            .unwrap_or(run.t.len() - 1);
        for i in 1..=3 {
            let x = run.col(&format!("plant.turbine[{i}].x"))?[k];
            let y = run.col(&format!("plant.turbine[{i}].y"))?[k];
            let g = run.col(&format!("turbine_{i}.yaw"))?[k];
            let r = 63.0;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![
                        (x + r * g.sin(), y - r * g.cos()),
                        (x - r * g.sin(), y + r * g.cos()),
                    ],
                    BLACK.stroke_width(4),
                )))
                .map_err(|x| e(&x))?;
        }
    }
    // Colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(60)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(50)
        .caption("|V| [m/s]", ("sans-serif", 18))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|x| e(&x))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .draw()
        .map_err(|x| e(&x))?;
    let steps = 100;
    cb.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            color_map(0.5 * (a + b), lo, hi).filled(),
        )
    }))
    .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

fn figures(dir: &Path, s1: &Setpoints, s2: &Setpoints, snap: f64) -> Result<(), ReproduceError> {
    let load = |r: Run| RunData::load(&dir.join(r.name()));
    let (a, b, c, d) = (
        load(Run::S1Static)?,
        load(Run::S1Repositioned)?,
        load(Run::S2Static)?,
        load(Run::S2Repositioned)?,
    );
    let f = |k: usize| (dir.join(FIGURES[k].0), FIGURES[k].1);
    let (p, t) = f(0);
    sway(&p, t, &b, &s1.target_y)?;
    let (p, t) = f(1);
    let mut wind = Vec::new();
    for i in 0..3 {
        let name = format!("plant.turbine[{}].wind_normal", i + 1);
        wind.push(Line {
            label: format!("turbine {} without", i + 1),
            points: series(&a, &name, 1.0)?,
            color: LIGHT[i],
            width: 2,
        });
        wind.push(Line {
            label: format!("turbine {} with", i + 1),
            points: series(&b, &name, 1.0)?,
            color: COLORS[i],
            width: 2,
        });
    }
    line_panels(
        &p,
        t,
        &[(
            "rotor-normal wind V_perp, with and without repositioning",
            "V_perp [m/s]",
            wind,
        )],
    )?;
    let (p, t) = f(2);
    let sa = dir.join(Run::S1Static.name()).join("field.csv");
    let sb = dir.join(Run::S1Repositioned.name()).join("field.csv");
    contours(
        &p,
        t,
        snap,
        &[
            ("without repositioning", &sa, &a),
            ("with repositioning", &sb, &b),
        ],
    )?;
    let (p, t) = f(3);
    farm_power(&p, t, &b, &a, None)?;
    let (p, t) = f(4);
    let mut panels = Vec::new();
    for (var, label, unit, scale) in [
        (
            "pitch",
            "collective pitch",
            "beta [deg]",
            180.0 / std::f64::consts::PI,
        ),
        (
            "generator_torque",
            "generator torque (HSS)",
            "tau_g [kN m]",
            1e-3,
        ),
        (
            "yaw",
            "nacelle yaw",
            "gamma [deg]",
            180.0 / std::f64::consts::PI,
        ),
    ] {
        let mut lines = Vec::new();
        for (i, color) in COLORS.iter().enumerate() {
            lines.push(Line {
                label: format!("turbine {}", i + 1),
                points: series(&b, &format!("turbine_{}.{var}", i + 1), scale)?,
                color: *color,
                width: 2,
            });
        }
        panels.push((label, unit, lines));
    }
    line_panels(&p, t, &panels)?;
    let (p, t) = f(5);
    sway(&p, t, &d, &s2.target_y)?;
    let (p, t) = f(6);
    let sc = dir.join(Run::S2Static.name()).join("field.csv");
    let sd = dir.join(Run::S2Repositioned.name()).join("field.csv");
    contours(
        &p,
        t,
        snap,
        &[
            ("without repositioning", &sc, &c),
            ("with repositioning", &sd, &d),
        ],
    )?;
    let (p, t) = f(7);
    farm_power(&p, t, &d, &c, Some(DEMAND))?;
    Ok(())
}

fn write_report(
    path: &Path,
    out: &Path,
    results: &[(String, Metrics)],
) -> Result<(), ReproduceError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Reproduction of the paper's 1x3 case study\n\n\
         Written by `orchestrator reproduce --out {}`. Every number below comes from this run: the\n\
         wind farm controller's pattern search, then one-hour co-simulations of the plant FMU with\n\
         three controller FMUs (Von Karman wind, 14 m/s, TI 0.036, L = 170 m).\n",
        out.display()
    );
    let _ = writeln!(s, "## Comparison with the paper\n");
    let _ = writeln!(s, "| quantity | unit | paper | fowfsim | paper preset |");
    let _ = writeln!(s, "| --- | --- | ---: | ---: | ---: |");
    let get = |p: &str, q: &str| {
        results
            .iter()
            .find(|(n, _)| n == p)
            .and_then(|(_, m)| m.get(q))
            .map_or("-".to_string(), |v| {
                if v.is_finite() {
                    format!("{v:.2}")
                } else {
                    "not reached".into()
                }
            })
    };
    for (q, unit, paper) in ROWS.iter().chain(&REPORT_ONLY) {
        let _ = writeln!(
            s,
            "| {q} | {unit} | {} | {} | {} |",
            if paper.is_finite() {
                format!("{paper:.2}")
            } else {
                "-".into()
            },
            get("fowfsim", q),
            get("paper", q)
        );
    }
    let _ = writeln!(s);
    for (name, m) in results {
        let _ = writeln!(
            s,
            "Worst Table 1 margin of any control input (`{name}`, all four runs): {:.4} ({}).\n",
            m.worst_input_margin, m.worst_input
        );
    }
    let _ = writeln!(s, "## Figures\n");
    for (name, _) in results {
        let _ = writeln!(s, "### preset `{name}`\n");
        for (file, caption) in FIGURES {
            let _ = writeln!(s, "![{caption}]({name}/{file})\n");
        }
    }
    s.push_str(EXPLANATION);
    std::fs::write(path, s).map_err(io(path))
}

/// The explanation of the deviations (the numbers it discusses are in the table above).
const EXPLANATION: &str = "## Why the numbers differ from the paper

* **Initial powers (`fowfsim`).** Stock FOWFSim-Dyn wakes are far shallower than the paper's
  (5, 3, 3) MW: behind a rated turbine on the stall side (Ct about 0.65 at 1130 rpm) the second
  turbine sees about 12.2 m/s and still makes 5 MW. With so little to gain, the `fowfsim`
  repositioning gains only a few per cent of energy, and in scenario 2 the static farm already
  supplies about 13 MW, so the wind farm controller moves only what the 10 % capacity headroom
  needs (a turbine whose target is its start position shows time 0 and RMSE 0).
* **Initial powers (`paper`).** No Gaussian width law reaches (5, 3, 3): a waked turbine's wake
  starts from its reduced inflow and recovers toward the free stream, so behind turbine 2 the
  deficit is larger than behind turbine 1 and turbine 3 always sees less wind than turbine 2
  (a unit test sweeps the widths). The `paper` preset therefore calibrates two parameters, the
  initial wake diameter (the momentum deficit a rotor sheds) and a wake-added mixing that
  spreads the wakes of waked rotors faster (`paper/calibration.json`). Its steady powers are
  (5, 3, 3) MW; the turbulent closed-loop means differ by the turbulence and the controllers'
  transients.
* **Targets and energy gain.** The paper's optimiser episodes run the farm in axial-induction
  mode with a = 0.3 (Ct 0.84) for every turbine. With a wake calibrated on the controlled
  rotors (Ct 0.65 at rated), that proxy sheds far deeper wakes than the co-simulated farm, and
  turbine 3 then cannot leave turbine 1's far wake in the episodes. The `paper` preset's
  episodes therefore use the regulated induction: each turbine's induction follows its
  rotor-normal wind through the controllers' steady operating point (a = 0.204 at rated, about
  0.3 below). `fowfsim` keeps the paper's a = 0.3. The aligned farm is symmetric, so the sign
  pattern is decided by the first poll of the pattern search; the table gives the signs found
  (the mirror image of the paper's is as good).
* **Scenario 2 targets.** The least-yaw layout that meets the demand (with 10 % capacity
  headroom so that the turbines hold their targets through the turbulence) moves turbines 2
  and 3 and leaves turbine 1 near its start: at rated, turbine 1's own power does not depend on
  its yaw, and moving turbine 2 clears its wake for less yaw than moving turbine 1. The paper's
  (45, -82, 45) spreads the motion over all three; its objective is not given in enough detail
  to tell why.
* **Times to target** are counted from each turbine's start (turbine 3 of scenario 1 starts at
  500 s) to its first entry into the 2 m band; RMSE is over the samples after that entry. The MPC
  moves the platforms faster than the paper's (the 0.3 deg/s yaw rate limit binds while it
  ramps), so the times are shorter and the RMSEs smaller.
* **Wind gains** compare the mean rotor-normal wind after the last turbine arrived (the paper:
  from 1335 s) with the static farm over the same interval.
* **Scenario 2 tracking.** The demand is dispatched in proportion to what each turbine can give
  at its target (an equal 13/3 MW split asks a waked turbine for more than it has); the tracking
  error is the mean absolute error of the farm power against 13 MW after the last turbine
  arrived.
  The static farm runs with the same power targets. Peak powers exclude the first 300 s, when
  the plant still runs on its start-value controls.
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantities_after_arrival_need_every_turbine_arrived() {
        assert_eq!(last_arrival(&[338.0, 391.0, 890.0]), 890.0);
        assert!(last_arrival(&[338.0, f64::NAN, 390.0]).is_nan());
        assert_eq!(fmt(f64::NAN), "");
        assert_eq!(fmt(23.4321), "23.43");
    }

    #[test]
    fn a_written_scenario_reads_back_as_the_same_scenario() {
        let preset = Preset::resolve("fowfsim", 920.0).unwrap();
        let opts = Options {
            out: PathBuf::from("out"),
            fmu_dir: PathBuf::from("fmu"),
            presets: vec!["fowfsim".into()],
            stop_time: 3600.0,
            seed: 7,
        };
        let turbines: Vec<TurbineSetup> = (0..3)
            .map(|i| TurbineSetup {
                neutral: [882.0 * i as f64, 0.0],
                target: [
                    882.0 * i as f64 + 84.0,
                    0.1 + 72.123_456_789_012_34 * i as f64,
                ],
                power: 4.987_654_321e6,
                delay: if i == 2 { DELAY_T3 } else { 0.0 },
            })
            .collect();
        let sc = scenario(
            &preset,
            Path::new("/fmu/plant.fmu"),
            Path::new("/fmu/controller \"x\".fmu"),
            &turbines,
            &opts,
            Path::new("/out/field.csv"),
        );
        let text = scenario_text(&sc, &preset, &opts).unwrap();
        assert!(text.starts_with("# Written by `orchestrator reproduce` (preset 'fowfsim')"));
        let back = crate::scenario::ScenarioFile::parse(Path::new("s.toml"), text).unwrap();
        assert_eq!(back.scenario, sc);
        // Exact numbers: the same bits as the set-points.
        let t2 = &back.scenario.instance[1].parameters["target_y"];
        assert_eq!(t2.get_ref(), &Value::Real(0.1 + 72.123_456_789_012_34));
        assert_eq!(back.scenario.instance[3].name.get_ref(), "plant");
    }

    #[test]
    fn the_snapshot_is_at_3500_s_or_the_end_of_a_shorter_study() {
        assert_eq!(snapshot_time(3600.0), 3500.0);
        assert_eq!(snapshot_time(200.0), 199.0);
    }
}
