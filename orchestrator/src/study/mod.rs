//! `orchestrator study --farm FILE --out DIR`: the case study of the paper for a user's own farm.
//!
//! From a farm file (grid or list), a free stream (Von Karman statistics or a wind file) and an
//! objective (maximum power, or a farm demand), it
//!
//! 1. makes the plant FMU of the layout from the packaged one ([`crate::farm_fmu`]: no cargo,
//!    no source tree) and copies the controller FMU, into `DIR/fmu/`;
//! 2. runs the wind farm controller ([`crate::optimize`]: the steady method above three
//!    turbines, the paper's episodes up to three; multi-start; identical rows tied) in the mean
//!    free stream of the wind, and writes `setpoints.json`;
//! 3. co-simulates the static farm (every platform held at its start) and the repositioned
//!    farm through the FMUs, each in its folder with a `scenario.toml` that `orchestrator run`
//!    repeats, `timeseries.csv`, `summary.json` and the plant's velocity snapshot;
//! 4. writes `study.csv` (per turbine and for the farm: targets requested and used, time to
//!    target, RMSE, energy with and without repositioning, gain, time above rated, limit
//!    violations), `STUDY.md` and the figures: sway positions with targets, rotor-normal winds,
//!    farm power, control inputs, velocity contours, and a layout map of the steady wakes before
//!    and after.
//!
//! `reproduce` runs the paper's 1x3 through the same scenario, run and chart code
//! ([`crate::reproduce`]).

mod layout_map;
pub mod realtime;
mod report;

use crate::optimize::{OptimizeError, STEADY_BUDGET, Setpoints, default_method, search};
use crate::presets::{PRESETS, Preset, PresetError};
use crate::reproduce::scenario::{RunSpec, TurbineSetup, WindSpec, scenario, scenario_text};
use crate::summary::{Summary, SummaryError};
use layout_control::{Method, PatternSearch};
use plant_model::Layout;
use std::path::{Path, PathBuf};

pub use report::{StudyRow, write_study_csv};

/// What the wind farm controller optimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StudyObjective {
    /// Scenario 1 as power: the most power the controllers can deliver (capped at rated; rated
    /// power targets).
    MaxPower,
    /// Scenario 1 as the paper states it: the largest sum of rotor-normal winds.
    MaxWind,
    /// Scenario 2: a farm demand \[W] with the least yaw.
    Demand(f64),
}

/// Settings of a study.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// The farm file.
    pub farm: PathBuf,
    /// Output folder.
    pub out: PathBuf,
    /// Folder holding a packaged `plant.fmu` (any layout) and `controller.fmu`.
    pub fmu_dir: PathBuf,
    /// Plant preset (`fowfsim`, `paper`).
    pub preset: String,
    /// The free stream.
    pub wind: WindSpec,
    /// The objective.
    pub objective: StudyObjective,
    /// Simulated time of each run \[s].
    pub stop_time: f64,
    /// The optimiser's method (default: [`default_method`]).
    pub method: Option<Method>,
    /// The controllers' prediction model.
    pub model: turbine_control::PredictionModelKind,
    /// Worker threads of each co-simulation (the output is the same for any count).
    pub threads: usize,
}

/// Why a study stopped.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A bad option: the name, the value and the limit.
    #[error("{0}")]
    Option(String),
    /// The farm file.
    #[error("{}: {message}", path.display())]
    Farm {
        /// The farm file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A missing FMU.
    #[error("{}: no such FMU (package the FMUs: cargo xtask package all, or pass --fmu-dir)", .0.display())]
    MissingFmu(PathBuf),
    /// The plant FMU of the layout.
    #[error(transparent)]
    FarmFmu(#[from] crate::farm_fmu::FarmFmuError),
    /// The preset.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// The wind farm controller.
    #[error("wind farm controller: {0}")]
    Optimize(#[from] OptimizeError),
    /// A co-simulation (the runs finished before it keep their files).
    #[error("{run}: {source}")]
    Run {
        /// The run.
        run: &'static str,
        /// Why.
        #[source]
        source: Box<crate::Error>,
    },
    /// A co-simulation of the realtime study (the runs finished before it keep their files).
    #[error("{}: {source}", dir.display())]
    RealtimeRun {
        /// The run's folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: Box<crate::Error>,
    },
    /// A run's summary.
    #[error(transparent)]
    Summary(#[from] SummaryError),
    /// A figure or a time series.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// A figure from a snapshot.
    #[error(transparent)]
    Figure(#[from] crate::reproduce::ReproduceError),
    /// The steady farm of the layout map.
    #[error("layout map: {0}")]
    Model(#[from] plant_model::ModelError),
    /// Files.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The two runs of a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyRun {
    /// Every platform held at its start.
    Static,
    /// The wind farm controller's targets.
    Repositioned,
}

impl StudyRun {
    /// Both, in the order they run.
    pub const ALL: [StudyRun; 2] = [StudyRun::Static, StudyRun::Repositioned];

    /// The run's folder name.
    pub fn name(self) -> &'static str {
        match self {
            StudyRun::Static => "static",
            StudyRun::Repositioned => "repositioned",
        }
    }
}

/// The figures of a study: file name and caption.
pub const FIGURES: [(&str, &str); 6] = [
    ("sway.png", "sway positions and targets (repositioned farm)"),
    (
        "wind.png",
        "rotor-normal wind with and without repositioning",
    ),
    ("power.png", "farm power with and without repositioning"),
    ("inputs.png", "control inputs of the repositioned farm"),
    ("contours.png", "wind speed"),
    (
        "layout.png",
        "layout and steady wakes before and after (the optimiser's model)",
    ),
];

/// What a study found.
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// The wind farm controller's answer.
    pub setpoints: Setpoints,
    /// Rows of `study.csv`: one per turbine, then the farm.
    pub rows: Vec<StudyRow>,
    /// Farm energy without / with repositioning \[MWh].
    pub energy: [f64; 2],
    /// Energy gain of repositioning \[%].
    pub gain_pct: f64,
    /// Limit margins below zero, over both runs.
    pub limit_violations: usize,
    /// Wall time of the optimisation \[s].
    pub optimise_time: f64,
}

/// The mean free stream of a wind: (speed [m/s], direction from the x axis \[rad]).
///
/// # Errors
/// An unreadable or malformed wind file.
pub fn mean_wind(wind: &WindSpec) -> Result<(f64, f64), StudyError> {
    match wind {
        WindSpec::VonKarman {
            mean_u, direction, ..
        } => Ok((mean_u / direction.cos(), *direction)),
        WindSpec::File { path } => {
            let text = std::fs::read_to_string(path).map_err(io(path))?;
            let s = plant_model::wind::WindSeries::from_csv(&text)
                .map_err(|e| StudyError::Option(format!("--wind-file {}: {e}", path.display())))?;
            let n = s.u.len().max(1) as f64;
            let (u, v) = (s.u.iter().sum::<f64>() / n, s.v.iter().sum::<f64>() / n);
            // + 0.0: a wind along x reads 0 deg, not -0 deg.
            Ok((u.hypot(v), v.atan2(u) + 0.0))
        }
    }
}

/// Largest mean wind direction the study accepts \[deg]: the wakes are transported along x and
/// deflected with the mean cross-wind, a small-angle model.
pub const MAX_DIRECTION_DEG: f64 = 25.0;

/// Checks the options before anything runs.
fn validate(opts: &StudyOptions) -> Result<(), StudyError> {
    let bad = |m: String| Err(StudyError::Option(m));
    if !PRESETS.contains(&opts.preset.as_str()) {
        return Err(PresetError::Unknown(opts.preset.clone()).into());
    }
    if !(opts.stop_time.is_finite() && (100.0..=86_400.0).contains(&opts.stop_time)) {
        return bad(format!(
            "--stop-time {} s outside [100, 86400] s",
            opts.stop_time
        ));
    }
    if opts.threads == 0 || opts.threads > 256 {
        return bad(format!("--threads {} outside [1, 256]", opts.threads));
    }
    if let WindSpec::VonKarman {
        mean_u,
        direction,
        turbulence_intensity,
        length_scale,
        ..
    } = &opts.wind
    {
        let range = check_range;
        range("--wind-mean", *mean_u, 4.0, 25.0, "m/s")?;
        range(
            "--direction-deg",
            direction.to_degrees(),
            -MAX_DIRECTION_DEG,
            MAX_DIRECTION_DEG,
            "deg",
        )?;
        range("--ti", *turbulence_intensity, 0.0, 0.3, "")?;
        range("--length-scale", *length_scale, 1.0, 5000.0, "m")?;
    }
    if let StudyObjective::Demand(d) = opts.objective
        && !(d.is_finite() && d > 0.0)
    {
        return bad(format!("--demand-mw {} MW must be positive", d / 1e6));
    }
    Ok(())
}

/// Runs a study.
///
/// # Errors
/// Bad options, farm file or FMUs (before anything runs), a failed optimisation or run (the
/// runs finished before it keep their files).
pub fn study(opts: &StudyOptions, log: fmi2_host::LogSink) -> Result<StudyResult, StudyError> {
    validate(opts)?;
    let layout = read_farm(&opts.farm)?;
    let fmu = |n: &str| packaged_fmu(&opts.fmu_dir, n);
    let (template, controller_src) = (fmu("plant.fmu")?, fmu("controller.fmu")?);
    let (speed, direction) = mean_wind(&opts.wind)?;
    if direction.to_degrees().abs() > MAX_DIRECTION_DEG {
        return Err(StudyError::Option(format!(
            "the wind's mean direction {:.1} deg is outside +-{MAX_DIRECTION_DEG} deg",
            direction.to_degrees()
        )));
    }
    std::fs::create_dir_all(&opts.out).map_err(io(&opts.out))?;
    let out = std::path::absolute(&opts.out).map_err(io(&opts.out))?;
    let fmu_dir = out.join("fmu");
    let plant = fmu_dir.join("plant.fmu");
    let controller = fmu_dir.join("controller.fmu");
    eprintln!("[study] plant FMU of the {}-turbine layout", layout.len());
    crate::farm_fmu::plant_fmu_for(&template, &layout, &plant)?;
    std::fs::copy(&controller_src, &controller).map_err(io(&controller))?;
    let preset = Preset::resolve(&opts.preset, plant_model::reference::LINE_LENGTH)?;
    let mut episode = preset.episode(layout.clone())?;
    episode.wind = speed;
    episode.direction = direction;
    episode.method = opts.method.unwrap_or_else(|| default_method(layout.len()));
    let gps = PatternSearch {
        max_episodes: match episode.method {
            Method::Steady => STEADY_BUDGET,
            Method::Episodes => PatternSearch::default().max_episodes,
        },
        ..PatternSearch::default()
    };
    let (name, demand) = match opts.objective {
        StudyObjective::MaxPower => ("max_power", None),
        StudyObjective::MaxWind => ("max_wind", None),
        StudyObjective::Demand(d) => ("power_tracking", Some(d)),
    };
    eprintln!(
        "[study] wind farm controller: {name} by {} at {speed:.2} m/s, {:.1} deg",
        episode.method.name(),
        direction.to_degrees()
    );
    let started = std::time::Instant::now();
    let setpoints = search(&episode, name, demand, &gps)?;
    let optimise_time = started.elapsed().as_secs_f64();
    if setpoints.budget_hit {
        eprintln!(
            "[study] warning: the search hit its budget of {} evaluations per start before its mesh reached the tolerance",
            gps.max_episodes
        );
    }
    write_json(&out.join("setpoints.json"), &setpoints)?;
    let snapshot_time = crate::reproduce::snapshot_time(opts.stop_time);
    let spacing = snapshot_spacing(&layout);
    for run in StudyRun::ALL {
        let dir = out.join(run.name());
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let setups = setups(&layout, run, &setpoints, opts.objective);
        let field = dir.join("field.csv");
        let spec = RunSpec {
            stop_time: opts.stop_time,
            wind: &opts.wind,
            model: opts.model,
            snapshot: (&field, snapshot_time, spacing),
            threads: opts.threads,
        };
        let sc = scenario(&preset, &plant, &controller, &setups, &spec);
        let path = dir.join("scenario.toml");
        let header = format!(
            "Written by `orchestrator study` (preset '{}'): {} turbines of {}, {} farm, {}.",
            preset.name,
            layout.len(),
            opts.farm.display(),
            run.name(),
            wind_text(&opts.wind)
        );
        let text = scenario_text(&sc, &header).map_err(|e| StudyError::Io {
            path: path.clone(),
            source: std::io::Error::other(e.to_string()),
        })?;
        std::fs::write(&path, text).map_err(io(&path))?;
        eprintln!("[study] {}: co-simulating {} s", run.name(), opts.stop_time);
        let r =
            crate::run_scenario(&path, &dir, None, log.clone()).map_err(|e| StudyError::Run {
                run: run.name(),
                source: Box::new(e),
            })?;
        eprintln!(
            "[study] {}: {} steps in {:.1} s",
            run.name(),
            r.ticks,
            r.wall_time
        );
    }
    let summaries = [
        Summary::read(&out.join("static").join("summary.json"))?,
        Summary::read(&out.join("repositioned").join("summary.json"))?,
    ];
    let rows = report::rows(&layout, &setpoints, &summaries, &out, opts)?;
    write_study_csv(&out.join("study.csv"), &rows)?;
    let energy = [summaries[0].farm_energy_mwh, summaries[1].farm_energy_mwh];
    let gain_pct = 100.0 * (energy[1] / energy[0] - 1.0);
    let limit_violations = summaries
        .iter()
        .flat_map(|s| s.turbines.iter())
        .flat_map(|t| t.worst_margins.values())
        .filter(|m| m.margin < 0.0)
        .count();
    eprintln!("[study] figures");
    report::figures(&out, &layout, &setpoints, speed, snapshot_time)?;
    // The map is the optimiser's view, drawn after the runs: a steady state that cannot be
    // solved leaves it out (with a warning) rather than the report.
    if let Err(e) = layout_map::layout_map(&out.join(FIGURES[5].0), &layout, &episode, &setpoints) {
        eprintln!("[study] warning: no {}: {e}", FIGURES[5].0);
    }
    let result = StudyResult {
        setpoints,
        rows,
        energy,
        gain_pct,
        limit_violations,
        optimise_time,
    };
    report::write_markdown(
        &out.join("STUDY.md"),
        opts,
        &layout,
        &result,
        speed,
        direction,
    )?;
    Ok(result)
}

/// An option's value within `[lo, hi]`, or an error naming the option, the value and the range.
fn check_range(name: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), StudyError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(StudyError::Option(format!(
            "{name} {v} {unit} outside [{lo}, {hi}] {unit}"
        )))
    }
}

/// A farm file's layout, checked for the plant's least spacing.
fn read_farm(path: &Path) -> Result<Layout, StudyError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    Layout::from_toml(&text)
        .and_then(|l| l.validate(crate::farm_fmu::min_spacing()).map(|()| l))
        .map_err(|e| StudyError::Farm {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
}

/// `dir/name`, a packaged FMU that must exist.
fn packaged_fmu(dir: &Path, name: &str) -> Result<PathBuf, StudyError> {
    let p = dir.join(name);
    if p.is_file() {
        Ok(p)
    } else {
        Err(StudyError::MissingFmu(p))
    }
}

/// The spacing of the velocity snapshot: 10 m, coarser for large farms (at most about 150 000
/// points).
fn snapshot_spacing(layout: &Layout) -> f64 {
    let d = plant_model::TurbineType::nrel_5mw_oc4().rotor.diameter;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in &layout.sites {
        x0 = x0.min(s.neutral[0]);
        x1 = x1.max(s.neutral[0]);
        y0 = y0.min(s.neutral[1]);
        y1 = y1.max(s.neutral[1]);
    }
    let area = (x1 - x0 + 12.0 * d) * (y1 - y0 + 8.0 * d + 400.0);
    (area / 150_000.0).sqrt().max(10.0).ceil()
}

/// The wind in words, for headers.
pub fn wind_text(w: &WindSpec) -> String {
    match w {
        WindSpec::VonKarman {
            mean_u,
            direction,
            turbulence_intensity,
            length_scale,
            seed,
        } => format!(
            "Von Karman wind ({mean_u} m/s downwind, {:.1} deg, TI {turbulence_intensity}, L = {length_scale} m, seed {seed})",
            direction.to_degrees()
        ),
        WindSpec::File { path } => format!("the wind series {}", path.display()),
    }
}

/// The controller settings of every turbine in a run.
fn setups(
    layout: &Layout,
    run: StudyRun,
    sp: &Setpoints,
    objective: StudyObjective,
) -> Vec<TurbineSetup> {
    layout
        .sites
        .iter()
        .enumerate()
        .map(|(i, site)| {
            let start = site.initial_position();
            let target = match run {
                StudyRun::Static => start,
                StudyRun::Repositioned => [sp.target_x[i], sp.target_y[i]],
            };
            let power = match objective {
                StudyObjective::MaxPower | StudyObjective::MaxWind => crate::reproduce::rated(),
                StudyObjective::Demand(_) => sp.power_target[i],
            };
            TurbineSetup {
                neutral: site.neutral,
                start,
                target,
                power,
                delay: 0.0,
            }
        })
        .collect()
}

/// Writes pretty JSON.
fn write_json(path: &Path, v: &impl serde::Serialize) -> Result<(), StudyError> {
    let text = serde_json::to_string_pretty(v).expect("set-points are serialisable") + "\n";
    std::fs::write(path, text).map_err(io(path))
}
