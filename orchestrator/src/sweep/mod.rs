//! `orchestrator sweep`: a base scenario run over a matrix of winds, turbulence intensities,
//! wind directions, seeds and master algorithms, one row per case and turbine.
//!
//! Each axis is a list; a missing axis keeps the base scenario's value. Any wind axis switches
//! the plant to its built-in Von Karman generator (`wind.source = 1`) with mean downwind speed
//! `U` (the `--wind` value, else the base's `wind.mean_u`, else the paper's 14 m/s), mean
//! cross-wind `U tan(direction)`, the given TI and seed, and the wake's reference speed `U`
//! (FOWFSim-Dyn's `k_t = k_D U_ref` with `U_ref` the mean wind).
//!
//! Layout of `DIR`:
//! * `plan.json`: the base file, the axes and the cases (written first, by [`plan`]);
//! * `cases/NNN/scenario.toml`: case `NNN`'s scenario, rerunnable with `orchestrator run`;
//! * `cases/NNN/timeseries.csv`, `summary.json`: its run ([`run_case`]); a case that failed
//!   has `error.txt` instead of (or beside a partial) `summary.json`;
//! * `sweep.csv`, the Markdown summary [`SUMMARY`] and the figure [`FIGURE`]: every case
//!   collected ([`collect`]):
//!   the rows, the worst case of each limit, and the worst generator-speed margin over wind x
//!   direction.
//!
//! `plan` + `run_case` for each case (any order, any machine sharing `DIR`) + `collect` give
//! the same `sweep.csv` as [`sweep`], which does the three in one process.

mod report;

use crate::scenario::{Algorithm, Scenario, ScenarioError, ScenarioFile, Value, spanned};
use crate::summary::{Summary, TurbineSummary};
use report::{report, speed_margin_figure};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The matrix: each axis is `None` (the base scenario's value) or its values.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Axes {
    /// Mean downwind wind speeds \[m/s].
    pub wind: Option<Vec<f64>>,
    /// Turbulence intensities \[-].
    pub ti: Option<Vec<f64>>,
    /// Mean wind directions from the x axis \[deg] (mean cross-wind `U tan(direction)`).
    pub direction_deg: Option<Vec<f64>>,
    /// Seeds of the Von Karman phases.
    pub seed: Option<Vec<u32>>,
    /// Master algorithms.
    pub algorithm: Option<Vec<Algorithm>>,
}

/// One case of the matrix (`None`: the base scenario's value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// 0-based case number.
    pub index: usize,
    /// Mean downwind speed \[m/s].
    pub wind_mean: Option<f64>,
    /// Turbulence intensity.
    pub ti: Option<f64>,
    /// Direction \[deg].
    pub direction_deg: Option<f64>,
    /// Seed.
    pub seed: Option<u32>,
    /// Algorithm.
    pub algorithm: Algorithm,
}

impl Case {
    /// Whether the case sets the plant's wind.
    fn sets_wind(&self) -> bool {
        self.wind_mean.is_some()
            || self.ti.is_some()
            || self.direction_deg.is_some()
            || self.seed.is_some()
    }

    /// The case's folder name.
    pub fn folder(&self) -> String {
        format!("{:03}", self.index)
    }
}

/// `plan.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    /// The base scenario (absolute).
    pub base: PathBuf,
    /// Stop time of every case \[s] (`None`: the base's).
    pub stop_time: Option<f64>,
    /// The axes.
    pub axes: Axes,
    /// The cases, in order.
    pub cases: Vec<Case>,
}

/// One row of `sweep.csv`: a turbine of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Case number.
    pub case: usize,
    /// Mean downwind speed \[m/s] (empty: the base's).
    pub wind_mean: Option<f64>,
    /// Turbulence intensity (empty: the base's).
    pub ti: Option<f64>,
    /// Direction \[deg] (empty: the base's).
    pub direction_deg: Option<f64>,
    /// Seed (empty: the base's).
    pub seed: Option<u32>,
    /// Master algorithm.
    pub algorithm: String,
    /// 1-based turbine (empty for a case that failed before any turbine ran).
    pub turbine: Option<usize>,
    /// The sway target the controller was given \[m].
    pub target_requested_m: Option<f64>,
    /// The target it used after clipping to the reachable range \[m].
    pub target_used_m: Option<f64>,
    /// 1 when the turbine entered the arrival band of the used target, else 0.
    pub reached: u8,
    /// Time from the start of the used target to arrival \[s].
    pub time_to_target_s: Option<f64>,
    /// RMSE after arrival \[m].
    pub rmse_m: Option<f64>,
    /// Smallest generator speed \[rpm].
    pub speed_min_rpm: Option<f64>,
    /// Largest generator speed \[rpm].
    pub speed_max_rpm: Option<f64>,
    /// Largest electrical power \[MW].
    #[serde(rename = "power_max_MW")]
    pub power_max_mw: Option<f64>,
    /// Worst margin of any control input to its Table 1 limit, relative to that limit (pitch
    /// range, yaw limit, torque limit, each rate limit; negative: a limit broken).
    pub worst_input_margin: Option<f64>,
    /// Worst generator-speed margin \[rpm] (negative: outside the range).
    pub speed_margin_rpm: Option<f64>,
    /// QPs not solved.
    pub fallbacks: Option<f64>,
    /// Energy \[MWh].
    #[serde(rename = "energy_MWh")]
    pub energy_mwh: Option<f64>,
    /// Pitch travel per hour \[deg/h].
    pub pitch_travel_deg_per_h: Option<f64>,
    /// Whether the run reached its stop time (1) or not (0).
    pub completed: u8,
    /// Why the case failed (empty when it did not).
    pub error: String,
}

/// Why a sweep cannot be planned, run or collected.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A bad axis value or option; the message names it and the limit.
    #[error("{0}")]
    Input(String),
    /// The base scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A file or folder.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// `plan.json` or `sweep.csv`.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// Cases of a plan that never ran or left no complete output (`--collect`): the table is
    /// written with them as "not run" rows, and these are the case numbers to resubmit.
    #[error(
        "{} of {total} cases of {} did not run to the end (no summary.json, or no timeseries.csv beside it; sweep.csv and sweep.md hold them as \"not run\" rows): resubmit them with `orchestrator sweep --run-case {} K` for K in {}",
        cases.len(),
        dir.display(),
        dir.display(),
        cases.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
    )]
    Incomplete {
        /// The sweep's folder.
        dir: PathBuf,
        /// The case numbers.
        cases: Vec<usize>,
        /// Cases in the plan.
        total: usize,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Limits of the axes (the plant's own ranges; a cross-wind over 30 deg leaves the 1-D wakes'
/// small-angle validity, and more than 10,000 cases is almost surely a typing mistake).
const DIRECTION_MAX_DEG: f64 = plant_model::mean_wind::DIRECTION_MAX_DEG;
const CASES_MAX: usize = 10_000;

/// The cases of `axes`, in order: wind, TI, direction, seed, algorithm (the last varies
/// fastest).
///
/// # Errors
/// An axis value outside the plant's range, an empty axis, or too many cases.
pub fn cases(axes: &Axes, base_algorithm: Algorithm) -> Result<Vec<Case>, SweepError> {
    let check = |name: &str, v: &[f64], b: plant_model::Bounds| -> Result<(), SweepError> {
        for x in v {
            if !x.is_finite() || *x < b.min || *x > b.max {
                return Err(SweepError::Input(format!(
                    "--{name} {x} outside [{}, {}] {}",
                    b.min, b.max, b.unit
                )));
            }
        }
        Ok(())
    };
    let vk = plant_model::wind::VonKarmanParams::MEAN_U;
    if let Some(w) = &axes.wind {
        check("wind", w, vk)?;
    }
    if let Some(t) = &axes.ti {
        check(
            "ti",
            t,
            plant_model::wind::VonKarmanParams::TURBULENCE_INTENSITY,
        )?;
    }
    if let Some(d) = &axes.direction_deg {
        check(
            "direction",
            d,
            plant_model::Bounds::new("direction", -DIRECTION_MAX_DEG, DIRECTION_MAX_DEG, "deg"),
        )?;
    }
    let some_or_none = |v: &Option<Vec<f64>>, name: &str| -> Result<Vec<Option<f64>>, SweepError> {
        match v {
            None => Ok(vec![None]),
            Some(v) if v.is_empty() => Err(SweepError::Input(format!("--{name}: no value"))),
            Some(v) => Ok(v.iter().copied().map(Some).collect()),
        }
    };
    let winds = some_or_none(&axes.wind, "wind")?;
    let tis = some_or_none(&axes.ti, "ti")?;
    let dirs = some_or_none(&axes.direction_deg, "direction")?;
    let seeds: Vec<Option<u32>> = match &axes.seed {
        None => vec![None],
        Some(s) if s.is_empty() => return Err(SweepError::Input("--seed: no value".into())),
        Some(s) => s.iter().copied().map(Some).collect(),
    };
    let algorithms = match &axes.algorithm {
        None => vec![base_algorithm],
        Some(a) if a.is_empty() => return Err(SweepError::Input("--algorithm: no value".into())),
        Some(a) => a.clone(),
    };
    let n = winds.len() * tis.len() * dirs.len() * seeds.len() * algorithms.len();
    if n > CASES_MAX {
        return Err(SweepError::Input(format!(
            "{n} cases: more than {CASES_MAX}"
        )));
    }
    let mut out = Vec::with_capacity(n);
    for &wind_mean in &winds {
        for &ti in &tis {
            for &direction_deg in &dirs {
                for &seed in &seeds {
                    for &algorithm in &algorithms {
                        out.push(Case {
                            index: out.len(),
                            wind_mean,
                            ti,
                            direction_deg,
                            seed,
                            algorithm,
                        });
                    }
                }
            }
        }
    }
    Ok(out)
}

/// The instance of the plant in `s`: the one with a `wind.source` parameter, else the one named
/// `plant`.
fn plant_instance(s: &Scenario) -> Option<usize> {
    s.instance
        .iter()
        .position(|i| i.parameters.contains_key("wind.source"))
        .or_else(|| s.instance.iter().position(|i| i.name.get_ref() == "plant"))
}

/// The scenario of `case`: the base with the case's wind, algorithm and stop time, and every
/// FMU path absolute (so the file runs from its case folder).
///
/// # Errors
/// A base without a recognisable plant instance when the case sets the wind.
pub fn case_scenario(
    base: &ScenarioFile,
    case: &Case,
    stop_time: Option<f64>,
) -> Result<Scenario, SweepError> {
    let mut s = base.scenario.clone();
    for f in &mut s.fmu {
        let abs = base.fmu_path(f);
        f.path = spanned(abs.display().to_string());
    }
    s.run.algorithm = case.algorithm;
    if case.algorithm == Algorithm::Jacobi {
        // Under Jacobi a command reaches the plant one sample after the measurement it was
        // computed from: the controllers compensate it (docs/controller.md §11.1).
        for i in controller_instances(&s, plant_instance(&s)) {
            set_unless_given(&mut s, i, "command_delay", Value::Int(1));
        }
    }
    if let Some(t) = stop_time {
        s.run.stop_time = t;
    }
    if case.sets_wind() {
        let p = plant_instance(&s).ok_or_else(|| {
            base.error("no plant instance (one with a \"wind.source\" parameter, or named \"plant\"): the wind axes need one")
        })?;
        let params = &mut s.instance[p].parameters;
        let base_u = params
            .get("wind.mean_u")
            .map(|v| v.get_ref().as_f64())
            .unwrap_or(plant_model::reference::PAPER_MEAN_WIND);
        let u = case.wind_mean.unwrap_or(base_u);
        let mut set = |name: &str, v: Value| {
            params.insert(name.to_string(), spanned(v));
        };
        set("wind.source", Value::Int(1));
        set("wind.mean_u", Value::Real(u));
        set("wake.reference_speed", Value::Real(u));
        if let Some(d) = case.direction_deg {
            set("wind.mean_v", Value::Real(u * d.to_radians().tan()));
        }
        if let Some(ti) = case.ti {
            set("wind.turbulence_intensity", Value::Real(ti));
        }
        if let Some(seed) = case.seed {
            set("wind.seed", Value::Int(i64::from(seed)));
        }
        start_at_operating_point(&mut s, p, u)?;
    }
    Ok(s)
}

/// Starts a case in the operating point of its mean wind `wind` (the base's start is that of its
/// own wind: the paper's is the 14 m/s trim with the rotor at the 1173.7 rpm limit itself, from
/// which a stronger wind overspeeds the rotor before a controller one sample late under Jacobi
/// can act): every rotor at the controllers' speed reference, every controller's initial pitch
/// and torque the stall-side trim for 97 % of rated power (or of what the wind gives) at that
/// speed.
/// Controllers are the instances that set `neutral_x`; values the base sets are kept.
fn start_at_operating_point(s: &mut Scenario, plant: usize, wind: f64) -> Result<(), SweepError> {
    use plant_model::trim::{PitchBranch, available_power, rotor_trim};
    let farm = plant_model::farm::FarmParams::default();
    let table = plant_model::aero::CpCtTable::fowfsim();
    let turbine = plant_model::TurbineType::nrel_5mw_oc4();
    let generator_speed = turbine.operation.generator_speed_ref();
    let rotor_speed = generator_speed / farm.rotor.gearbox_ratio;
    // The share of rated (or of what the wind gives) the regulator asks for: a waked rotor, in
    // less wind, speeds up on this stall-side pitch until its controller acts, and the 3 % keep
    // its power under rated meanwhile.
    let share = turbine.operation.available_power_share;
    let power = share
        * available_power(&farm.rotor, &table, wind, rotor_speed)
            .min(turbine.operation.rated_power);
    // No trim (a wind below cut-in): the case starts from the base's start and fails or not
    // in its own run, as a row of the table.
    let Ok(trim) = rotor_trim(&farm, &table, wind, rotor_speed, power, PitchBranch::Stall) else {
        return Ok(());
    };
    set_unless_given(
        s,
        plant,
        "rotor.initial_rotor_speed",
        Value::Real(rotor_speed),
    );
    for i in controller_instances(s, Some(plant)) {
        set_unless_given(s, i, "initial_pitch", Value::Real(trim.pitch));
        set_unless_given(
            s,
            i,
            "initial_generator_torque",
            Value::Real(trim.generator_torque),
        );
    }
    Ok(())
}

/// Sets parameter `name` of instance `i` to `v` unless the base scenario gives it.
fn set_unless_given(s: &mut Scenario, i: usize, name: &str, v: Value) {
    s.instance[i]
        .parameters
        .entry(name.to_string())
        .or_insert_with(|| spanned(v));
}

/// The turbine controllers of a scenario: the instances other than the plant that set
/// `neutral_x` (every controller of a farm must).
fn controller_instances(s: &Scenario, plant: Option<usize>) -> Vec<usize> {
    (0..s.instance.len())
        .filter(|&i| Some(i) != plant && s.instance[i].parameters.contains_key("neutral_x"))
        .collect()
}

/// Writes `DIR/plan.json` and every case's `scenario.toml`.
///
/// # Errors
/// A bad base scenario or axis, or I/O.
pub fn plan(
    base: &Path,
    axes: &Axes,
    stop_time: Option<f64>,
    dir: &Path,
) -> Result<SweepPlan, SweepError> {
    // Absolute, so that the cases' FMU paths are too.
    let base = std::fs::canonicalize(base).map_err(io(base))?;
    let file = crate::farm::load_scenario(&base)?;
    if let Some(t) = stop_time
        && !(t.is_finite() && t > file.scenario.run.start_time)
    {
        return Err(SweepError::Input(format!(
            "--stop-time {t} s must be after the start time {} s",
            file.scenario.run.start_time
        )));
    }
    let cases = cases(axes, file.scenario.run.algorithm)?;
    let plan = SweepPlan {
        base,
        stop_time,
        axes: axes.clone(),
        cases,
    };
    std::fs::create_dir_all(dir.join("cases")).map_err(io(dir))?;
    for case in &plan.cases {
        let s = case_scenario(&file, case, stop_time)?;
        let text = toml::to_string(&s).map_err(|e| SweepError::Format {
            path: plan.base.clone(),
            message: e.to_string(),
        })?;
        let folder = dir.join("cases").join(case.folder());
        std::fs::create_dir_all(&folder).map_err(io(&folder))?;
        let path = folder.join("scenario.toml");
        std::fs::write(
            &path,
            format!(
                "# Case {} of `orchestrator sweep` over {}: {}\n\n{text}",
                case.index,
                plan.base.display(),
                describe(case)
            ),
        )
        .map_err(io(&path))?;
    }
    let path = dir.join("plan.json");
    let json = serde_json::to_string_pretty(&plan).expect("a plan serialises");
    std::fs::write(&path, json + "\n").map_err(io(&path))?;
    Ok(plan)
}

fn describe(case: &Case) -> String {
    let f = |v: Option<f64>| v.map_or("base".to_string(), |x| x.to_string());
    format!(
        "wind {} m/s, TI {}, direction {} deg, seed {}, {}",
        f(case.wind_mean),
        f(case.ti),
        f(case.direction_deg),
        case.seed.map_or("base".to_string(), |s| s.to_string()),
        algorithm_name(case.algorithm)
    )
}

fn algorithm_name(a: Algorithm) -> &'static str {
    match a {
        Algorithm::Jacobi => "jacobi",
        Algorithm::GaussSeidel => "gauss_seidel",
    }
}

/// Reads `DIR/plan.json`.
///
/// # Errors
/// A missing or malformed plan.
pub fn read_plan(dir: &Path) -> Result<SweepPlan, SweepError> {
    let path = dir.join("plan.json");
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    serde_json::from_str(&text).map_err(|e| SweepError::Format {
        path,
        message: e.to_string(),
    })
}

/// Runs case `k` of the plan in `DIR` into `DIR/cases/NNN`. A failed run is not an error here:
/// it leaves `error.txt` (and whatever the run wrote), which [`collect`] turns into a row.
///
/// # Errors
/// No such case, or the case folder cannot be written.
pub fn run_case(dir: &Path, k: usize, log: fmi2_host::LogSink) -> Result<(), SweepError> {
    let plan = read_plan(dir)?;
    let case = plan.cases.get(k).ok_or_else(|| {
        SweepError::Input(format!(
            "case {k} outside [0, {}] of {}",
            plan.cases.len().saturating_sub(1),
            dir.join("plan.json").display()
        ))
    })?;
    run_planned(dir, case, log)
}

/// Runs one case of a plan already read.
fn run_planned(dir: &Path, case: &Case, log: fmi2_host::LogSink) -> Result<(), SweepError> {
    let folder = dir.join("cases").join(case.folder());
    let err = folder.join("error.txt");
    let _ = std::fs::remove_file(&err);
    if let Err(e) = crate::run_scenario(&folder.join("scenario.toml"), &folder, Some(1), log) {
        std::fs::write(&err, format!("{e}\n")).map_err(io(&err))?;
    }
    Ok(())
}

/// Whether a case ran to the end: it left `error.txt` (a run that failed is a result), or a
/// `summary.json` with the `timeseries.csv` beside it.
fn ran(dir: &Path, case: &Case) -> bool {
    let folder = dir.join("cases").join(case.folder());
    folder.join("error.txt").is_file()
        || (folder.join("summary.json").is_file() && folder.join("timeseries.csv").is_file())
}

/// The rows of one case from its folder.
fn case_rows(dir: &Path, case: &Case) -> Vec<Row> {
    let folder = dir.join("cases").join(case.folder());
    let error = std::fs::read_to_string(folder.join("error.txt"))
        .map(|e| e.trim().to_string())
        .unwrap_or_default();
    let row = |t: Option<&TurbineSummary>, completed: bool, error: String| {
        let (input, speed) = t.map_or((None, None), margins);
        Row {
            case: case.index,
            wind_mean: case.wind_mean,
            ti: case.ti,
            direction_deg: case.direction_deg,
            seed: case.seed,
            algorithm: algorithm_name(case.algorithm).to_string(),
            turbine: t.map(|t| t.turbine),
            target_requested_m: t.and_then(|t| t.target_requested),
            target_used_m: t.and_then(|t| t.target_y),
            reached: u8::from(t.is_some_and(|t| t.time_to_target.is_some())),
            time_to_target_s: t.and_then(|t| t.time_to_target),
            rmse_m: t.and_then(|t| t.rmse_after_arrival),
            speed_min_rpm: t.and_then(|t| t.speed_min_rpm),
            speed_max_rpm: t.and_then(|t| t.speed_max_rpm),
            power_max_mw: t.map(|t| t.power_max_mw).filter(|p| p.is_finite()),
            worst_input_margin: input,
            speed_margin_rpm: speed,
            fallbacks: t.and_then(|t| t.fallbacks),
            energy_mwh: t.map(|t| t.energy_mwh),
            pitch_travel_deg_per_h: t.and_then(|t| t.pitch_travel_deg_per_h),
            completed: u8::from(completed),
            error: error.clone(),
        }
    };
    if error.is_empty() && !folder.join("timeseries.csv").is_file() {
        return vec![row(None, false, "not run: no timeseries.csv".into())];
    }
    match Summary::read(&folder.join("summary.json")) {
        Ok(s) if !s.turbines.is_empty() => s
            .turbines
            .iter()
            .map(|t| row(Some(t), s.completed, error.clone()))
            .collect(),
        Ok(_) => vec![row(None, false, "no turbines in the summary".into())],
        Err(e) if error.is_empty() => vec![row(None, false, format!("not run: {e}"))],
        Err(_) => vec![row(None, false, error)],
    }
}

/// The worst relative input margin and the worst speed margin \[rpm] of a turbine summary.
/// The margins' names carry their limits (`pitch >= -30 deg`, `yaw rate <= 0.3 deg/s`, ...).
fn margins(t: &TurbineSummary) -> (Option<f64>, Option<f64>) {
    let mut input: Option<f64> = None;
    let mut speed = None;
    for (name, m) in &t.worst_margins {
        if !m.margin.is_finite() {
            continue;
        }
        if name.starts_with("generator speed") {
            speed = Some(m.margin);
            continue;
        }
        let scale = limit_scale(name).unwrap_or(1.0);
        let rel = m.margin / scale;
        input = Some(input.map_or(rel, |w| w.min(rel)));
    }
    (input, speed)
}

/// The size of the limit in a margin's name: its largest number (30 for `pitch >= -30 deg`,
/// 47.403 for `torque within 0..47.403 kN m`), so that margins of different units compare.
fn limit_scale(name: &str) -> Option<f64> {
    name.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .flat_map(|w| w.split(".."))
        .filter_map(|w| w.parse::<f64>().ok())
        .map(f64::abs)
        .filter(|x| *x > 0.0)
        .reduce(f64::max)
}

/// Merges every case into `sweep.csv` and the summary [`SUMMARY`] in `dir`. A case that did
/// not run to the end is a "not run" row, and once the files are written the cases to resubmit
/// are the error [`SweepError::Incomplete`].
///
/// # Errors
/// A missing plan, I/O, or cases that did not run.
pub fn collect(dir: &Path) -> Result<Vec<Row>, SweepError> {
    let plan = read_plan(dir)?;
    let rows: Vec<Row> = plan.cases.iter().flat_map(|c| case_rows(dir, c)).collect();
    let path = dir.join("sweep.csv");
    let mut w = csv::Writer::from_path(&path).map_err(|e| SweepError::Format {
        path: path.clone(),
        message: e.to_string(),
    })?;
    for r in &rows {
        w.serialize(r).map_err(|e| SweepError::Format {
            path: path.clone(),
            message: e.to_string(),
        })?;
    }
    w.flush().map_err(io(&path))?;
    let md = dir.join(SUMMARY);
    std::fs::write(&md, report(&plan, &rows)).map_err(io(&md))?;
    let png = dir.join(FIGURE);
    speed_margin_figure(&png, &plan, &rows).map_err(|e| SweepError::Format {
        path: png.clone(),
        message: e.to_string(),
    })?;
    let cases: Vec<usize> = plan
        .cases
        .iter()
        .filter(|c| !ran(dir, c))
        .map(|c| c.index)
        .collect();
    if !cases.is_empty() {
        return Err(SweepError::Incomplete {
            dir: dir.to_path_buf(),
            cases,
            total: plan.cases.len(),
        });
    }
    Ok(rows)
}

/// The Markdown summary `collect` writes into the sweep's folder: the worst case of each limit.
pub const SUMMARY: &str = "sweep.md";

/// The figure `collect` writes.
pub const FIGURE: &str = "sweep_speed_margin.png";

/// Plans, runs every case on `jobs` threads (each case's folder is complete when it ends) and
/// collects.
///
/// # Errors
/// As [`plan`] and [`collect`]; a failed case is a row with its error, not an error.
pub fn sweep(
    base: &Path,
    axes: &Axes,
    stop_time: Option<f64>,
    jobs: usize,
    dir: &Path,
    log: fmi2_host::LogSink,
) -> Result<Vec<Row>, SweepError> {
    if jobs == 0 || jobs > 256 {
        return Err(SweepError::Input(format!("--jobs {jobs} outside [1, 256]")));
    }
    let plan = plan(base, axes, stop_time, dir)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| SweepError::Input(format!("--jobs {jobs}: {e}")))?;
    let results: Vec<Result<(), SweepError>> = pool.install(|| {
        use rayon::prelude::*;
        plan.cases
            .par_iter()
            .map(|case| run_planned(dir, case, log.clone()))
            .collect()
    });
    for r in results {
        r?;
    }
    collect(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_matrix_is_every_combination_in_order() {
        let axes = Axes {
            wind: Some(vec![10.0, 14.0]),
            direction_deg: Some(vec![0.0, 5.0, -10.0]),
            algorithm: Some(vec![Algorithm::GaussSeidel, Algorithm::Jacobi]),
            ..Axes::default()
        };
        let c = cases(&axes, Algorithm::Jacobi).unwrap();
        assert_eq!(c.len(), 12);
        assert_eq!(
            (c[0].wind_mean, c[0].direction_deg),
            (Some(10.0), Some(0.0))
        );
        assert_eq!(c[1].algorithm, Algorithm::Jacobi);
        assert_eq!(c[11].index, 11);
        assert_eq!(
            (c[11].wind_mean, c[11].direction_deg),
            (Some(14.0), Some(-10.0))
        );
        assert!(c.iter().all(|c| c.ti.is_none() && c.seed.is_none()));
        // No axis: one case, the base's algorithm.
        let one = cases(&Axes::default(), Algorithm::GaussSeidel).unwrap();
        assert_eq!(one.len(), 1);
        assert_eq!(one[0].algorithm, Algorithm::GaussSeidel);
    }

    #[test]
    fn bad_axes_are_refused_naming_the_value_and_the_limit() {
        let e = |axes: Axes| cases(&axes, Algorithm::Jacobi).unwrap_err().to_string();
        let m = e(Axes {
            wind: Some(vec![14.0, 70.0]),
            ..Axes::default()
        });
        assert!(m.contains("--wind 70") && m.contains("60"), "{m}");
        let m = e(Axes {
            direction_deg: Some(vec![45.0]),
            ..Axes::default()
        });
        assert!(m.contains("--direction 45") && m.contains("30"), "{m}");
        let m = e(Axes {
            ti: Some(vec![f64::NAN]),
            ..Axes::default()
        });
        assert!(m.contains("--ti NaN"), "{m}");
        let m = e(Axes {
            seed: Some(vec![]),
            ..Axes::default()
        });
        assert!(m.contains("--seed: no value"), "{m}");
    }

    #[test]
    fn a_margin_name_gives_its_limit() {
        assert_eq!(limit_scale("pitch >= -30 deg"), Some(30.0));
        assert_eq!(limit_scale("torque within 0..47.403 kN m"), Some(47.403));
        assert_eq!(limit_scale("yaw rate <= 0.3 deg/s"), Some(0.3));
        assert_eq!(limit_scale("pitch <= 0 deg"), None);
    }
}
