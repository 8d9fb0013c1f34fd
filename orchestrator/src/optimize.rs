//! `orchestrator optimize FILE`: the wind farm controller's set-points (target positions and
//! power targets) by pattern search over plant-model episodes ([`layout_control`]).
//!
//! ```toml
//! preset = "fowfsim"            # "fowfsim" (stock FOWFSim-Dyn) or "paper" (calibrated wake)
//! method = "episodes"           # or "steady"; default: episodes up to 3 turbines, steady above
//! objective = "max_wind"        # scenario 1 (the paper's sum of rotor-normal winds), or
//!                               # "max_power" (the power the controllers can deliver, capped at
//!                               # rated), or "power_tracking" (scenario 2) with `demand`
//! demand = 13.0e6               # W, farm power demand (power_tracking)
//! line_length = 920.0           # m, mooring line length
//!
//! [layout]                      # a farm file's content: [grid] or [[turbine]] entries
//! [layout.grid]
//! rows = 1
//! columns = 3
//! spacing_x = 882.0
//! spacing_y = 882.0
//! initial_offset_x = 84.0
//!
//! [episode]                     # optional, defaults: docs/farm-controller.md §2.3, §4
//! wind = 14.0                   # m/s
//! axial_induction = 0.3
//! duration = 2000.0             # s
//! average = 200.0               # s
//! step = 2.0                    # s
//! direction_deg = 0.0           # free-stream direction from the x axis
//! induction = "constant"        # a = axial_induction, or "regulated"; default: the preset's
//!
//! [search]                      # optional
//! initial_mesh_deg = 4.0
//! tolerance_deg = 0.05
//! max_episodes = 200           # per start (steady: 20000 evaluations)
//! bound_deg = 30.0
//! threads = 0                   # 0: all cores (the result is the same)
//! starts_deg = [[0.0, 0.0, 0.0]] # start points; the best result over all starts wins
//! ```

use crate::presets::{Preset, PresetError};
use layout_control::objective::PowerModel;
use layout_control::{Episode, LayoutError, Method, Objective, PatternSearch};
use plant_model::Layout;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Why the set-points cannot be found.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// Reading an optimisation file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// TOML errors and unknown keys of an optimisation file.
    #[error("{}:{line}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line (0 when unknown).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// An error of an optimisation file's content (its layout, preset, objective, search).
    #[error("{}: {source}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<OptimizeError>,
    },
    /// A layout that cannot be built.
    #[error("{0}")]
    Layout(#[source] plant_model::ModelError),
    /// A preset that cannot be resolved.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// An unknown `episode.induction`.
    #[error("episode.induction '{0}' (known: constant, regulated)")]
    Induction(String),
    /// An unknown objective, or a demand missing or given where it has no meaning.
    #[error("{0}")]
    Objective(String),
    /// The pattern search failed (bad episodes, start points, impossible demands).
    #[error(transparent)]
    Search(#[from] LayoutError),
    /// The best layout found cannot supply the demand.
    #[error(
        "power demand {:.3} MW cannot be met: the best layout found ({episodes} episodes) supplies {:.3} MW",
        demand / 1e6,
        supplied / 1e6
    )]
    DemandNotMet {
        /// Demand \[W].
        demand: f64,
        /// What the best layout supplies \[W].
        supplied: f64,
        /// Episodes run.
        episodes: usize,
    },
}

impl OptimizeError {
    /// This error, in the optimisation file `path`.
    fn in_file(self, path: &Path) -> Self {
        Self::File {
            path: path.to_path_buf(),
            source: Box::new(self),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EpisodeSection {
    #[serde(default = "d_wind")]
    wind: f64,
    #[serde(default = "d_a")]
    axial_induction: f64,
    #[serde(default = "d_duration")]
    duration: f64,
    #[serde(default = "d_average")]
    average: f64,
    #[serde(default = "d_step")]
    step: f64,
    /// Free-stream direction from the x axis [deg].
    #[serde(default)]
    direction_deg: f64,
    /// "constant" (a = axial_induction) or "regulated"; default: the preset's.
    #[serde(default)]
    induction: Option<String>,
}

fn d_wind() -> f64 {
    plant_model::reference::PAPER_MEAN_WIND
}
fn d_a() -> f64 {
    plant_model::reference::EPISODE_INDUCTION
}
fn d_duration() -> f64 {
    plant_model::reference::EPISODE_DURATION
}
fn d_average() -> f64 {
    plant_model::reference::EPISODE_AVERAGE
}
fn d_step() -> f64 {
    plant_model::reference::EPISODE_STEP
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchSection {
    #[serde(default = "d_mesh")]
    initial_mesh_deg: f64,
    #[serde(default = "d_tol")]
    tolerance_deg: f64,
    /// Default: 200 episodes, [`STEADY_BUDGET`] steady evaluations.
    #[serde(default)]
    max_episodes: Option<usize>,
    #[serde(default = "d_bound")]
    bound_deg: f64,
    #[serde(default)]
    threads: usize,
    /// Start points [deg] (one yaw per turbine each); the best result over all starts wins.
    #[serde(default)]
    starts_deg: Vec<Vec<f64>>,
}

fn d_mesh() -> f64 {
    4.0
}
fn d_tol() -> f64 {
    0.05
}
fn d_bound() -> f64 {
    30.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizeFile {
    #[serde(default = "d_preset")]
    preset: String,
    objective: String,
    #[serde(default)]
    demand: Option<f64>,
    #[serde(default = "d_line")]
    line_length: f64,
    layout: toml::Value,
    #[serde(default)]
    episode: Option<EpisodeSection>,
    #[serde(default)]
    search: Option<SearchSection>,
    /// "steady" or "episodes" (default: episodes up to 3 turbines, steady above).
    #[serde(default)]
    method: Option<String>,
}

fn d_preset() -> String {
    "fowfsim".into()
}
fn d_line() -> f64 {
    plant_model::reference::LINE_LENGTH
}

/// The set-points found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Setpoints {
    /// Objective used.
    pub objective: String,
    /// How the objective was evaluated (`episodes`, `steady`).
    pub method: String,
    /// Yaw per turbine \[deg] (in the a-mode episode).
    pub yaw_deg: Vec<f64>,
    /// Target positions \[m] (the episode's equilibrium).
    pub target_x: Vec<f64>,
    /// Target y \[m].
    pub target_y: Vec<f64>,
    /// Power targets \[W]: min(rated, available at the target's rotor-normal wind) for
    /// scenario 1, an equal share of the demand for scenario 2.
    pub power_target: Vec<f64>,
    /// Rotor-normal wind at the targets [m/s].
    pub wind_normal: Vec<f64>,
    /// Episodes run (over every start; steady evaluations for the steady method).
    pub episodes: usize,
    /// Start points searched from.
    pub starts: usize,
    /// Identical rows shared their columns' yaws.
    pub rows_tied: bool,
    /// A start ran out of its episode budget before the mesh reached the tolerance.
    pub budget_hit: bool,
    /// Final cost.
    pub cost: f64,
}

/// Reads an optimisation file and runs the pattern search.
///
/// # Errors
/// Unknown keys, presets or objectives, impossible demands, a layout with no turbine.
pub fn optimize_file(path: &Path) -> Result<Setpoints, OptimizeError> {
    optimize_file_with(path, None)
}

/// As [`optimize_file`], with the file's `method` replaced by `method` when given.
///
/// # Errors
/// As [`optimize_file`].
pub fn optimize_file_with(path: &Path, method: Option<&str>) -> Result<Setpoints, OptimizeError> {
    let f = read_file(path, method)?;
    optimize(f).map_err(|e| e.in_file(path))
}

/// Reads and parses an optimisation file, its `method` replaced by `method` when given.
fn read_file(path: &Path, method: Option<&str>) -> Result<OptimizeFile, OptimizeError> {
    let text = std::fs::read_to_string(path).map_err(|source| OptimizeError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut f: OptimizeFile = toml::from_str(&text).map_err(|e| OptimizeError::Syntax {
        path: path.to_path_buf(),
        line: e
            .span()
            .map_or(0, |s| crate::scenario::line_of(&text, s.start)),
        message: e.message().to_string(),
    })?;
    if let Some(m) = method {
        f.method = Some(m.to_string());
    }
    Ok(f)
}

/// The objective of an optimisation file evaluated at the yaws that reach `target_y`, in
/// words: the yaws, the positions reached, the cost and (power tracking) the power supplied
/// against the demand with its headroom.
///
/// # Errors
/// As [`optimize_file`], and a target list of the wrong length.
pub fn evaluate_file_at(
    path: &Path,
    target_y: &[f64],
    method: Option<&str>,
) -> Result<String, OptimizeError> {
    let f = read_file(path, method)?;
    let (objective, demand) = (f.objective.clone(), f.demand);
    let (episode, gps, _) = setup(f).map_err(|e| e.in_file(path))?;
    let yaw = yaws_for_targets(&episode, target_y, gps.bound)?;
    let o = objective_of(&objective, demand)?;
    let (cost, r) = cost_at(&episode, &objective, demand, &yaw)?;
    let mut s = format!(
        "{objective} by {} at sway targets {target_y:?} m: yaw {:?} deg, positions y {:?} m, cost {cost:.4}",
        episode.method.name(),
        yaw.iter()
            .map(|g| (g.to_degrees() * 100.0).round() / 100.0)
            .collect::<Vec<_>>(),
        r.position
            .iter()
            .map(|p| (p[1] * 10.0).round() / 10.0)
            .collect::<Vec<_>>(),
    );
    if let Objective::PowerTracking { demand, power } = o {
        s.push_str(&format!(
            ", sum of squared yaws {:.1} deg^2, supplied {:.3} MW for {:.3} MW demanded with {:.0} % headroom",
            r.yaw.iter().map(|g| g.to_degrees().powi(2)).sum::<f64>(),
            o.supplied(&r) / 1e6,
            demand * (1.0 + power.headroom) / 1e6,
            100.0 * power.headroom
        ));
    }
    Ok(s)
}

/// The search of a parsed optimisation file.
fn optimize(f: OptimizeFile) -> Result<Setpoints, OptimizeError> {
    let (objective, demand) = (f.objective.clone(), f.demand);
    let (episode, gps, starts) = setup(f)?;
    search_from(&episode, &objective, demand, &gps, &starts)
}

/// The episode, the search settings and the start points of a parsed optimisation file.
fn setup(f: OptimizeFile) -> Result<(Episode, PatternSearch, Vec<Vec<f64>>), OptimizeError> {
    // The layout table is re-read by the layout parser (which checks it).
    let layout_text = toml::to_string(&f.layout).map_err(|e| {
        OptimizeError::Layout(plant_model::ModelError::Data(format!("layout: {e}")))
    })?;
    let layout = Layout::from_toml(&layout_text).map_err(OptimizeError::Layout)?;
    let preset = Preset::resolve(&f.preset, f.line_length)?;
    let mut episode = preset.episode(layout)?;
    if let Some(e) = &f.episode {
        match e.induction.as_deref() {
            None => {}
            Some("constant") => episode.regulated = None,
            Some("regulated") if episode.regulated.is_none() => {
                let p = Preset {
                    regulated_episodes: true,
                    ..preset.clone()
                };
                episode.regulated = p.episode(episode.layout.clone())?.regulated;
            }
            Some("regulated") => {}
            Some(other) => return Err(OptimizeError::Induction(other.to_string())),
        }
        episode.wind = e.wind;
        episode.axial_induction = e.axial_induction;
        episode.duration = e.duration;
        episode.average = e.average;
        episode.step = e.step;
        episode.direction = e.direction_deg.to_radians();
    }
    episode.method = match f.method.as_deref() {
        None => default_method(episode.layout.len()),
        Some(m) => m.parse().map_err(OptimizeError::Objective)?,
    };
    let s = f.search.unwrap_or(SearchSection {
        initial_mesh_deg: d_mesh(),
        tolerance_deg: d_tol(),
        max_episodes: None,
        bound_deg: d_bound(),
        threads: 0,
        starts_deg: Vec::new(),
    });
    let gps = PatternSearch {
        initial_mesh: s.initial_mesh_deg.to_radians(),
        tolerance: s.tolerance_deg.to_radians(),
        max_episodes: s.max_episodes.unwrap_or(match episode.method {
            Method::Steady => STEADY_BUDGET,
            Method::Episodes => PatternSearch::default().max_episodes,
        }),
        bound: s.bound_deg.to_radians(),
        threads: s.threads,
        ..PatternSearch::default()
    };
    let starts: Vec<Vec<f64>> = s
        .starts_deg
        .iter()
        .map(|v| v.iter().map(|g| g.to_radians()).collect())
        .collect();
    Ok((episode, gps, starts))
}

/// Runs the wind farm controller's pattern search for an objective by name (`max_wind`, or
/// `power_tracking` with a `demand` \[W]) over the given episodes, from the default starts.
///
/// # Errors
/// Unknown objectives, a missing or misplaced demand, impossible demands, bad episodes.
pub fn search(
    episode: &Episode,
    objective: &str,
    demand: Option<f64>,
    gps: &PatternSearch,
) -> Result<Setpoints, OptimizeError> {
    search_from(episode, objective, demand, gps, &[])
}

/// Magnitude of the alternating start points \[deg].
pub const START_YAW_DEG: f64 = 15.0;

/// The objective of a name and a demand.
///
/// # Errors
/// Unknown objectives, a missing or misplaced demand.
pub fn objective_of(objective: &str, demand: Option<f64>) -> Result<Objective, OptimizeError> {
    let power = PowerModel::default();
    match (objective, demand) {
        ("max_wind", None) => Ok(Objective::MaxWind),
        ("max_power", None) => Ok(Objective::MaxPower { power }),
        ("max_wind" | "max_power", Some(_)) => Err(OptimizeError::Objective(
            "'demand' is only for objective = \"power_tracking\"".into(),
        )),
        ("power_tracking", Some(d)) => Ok(Objective::PowerTracking { demand: d, power }),
        ("power_tracking", None) => Err(OptimizeError::Objective(
            "objective = \"power_tracking\" needs 'demand' [W]".into(),
        )),
        (other, _) => Err(OptimizeError::Objective(format!(
            "unknown objective '{other}' (known: max_wind, max_power, power_tracking)"
        ))),
    }
}

/// As [`search`], from each of `starts` (yaws \[rad], one per turbine) in turn, keeping the best
/// (the first on ties). The objectives have several local optima (which turbine leaves which
/// wake on which side), so with no `starts` the search is a multi-start:
///
/// * identical rows of a grid (along the wind) are tied, one yaw per column
///   ([`layout_control::identical_rows`]), and get the same answer;
/// * [`Method::Steady`]: from zero yaw and both alternating patterns of +-15 deg;
/// * [`Method::Episodes`]: from zero yaw (the paper's start) and from the steady method's answer
///   (found first, in a thousandth of the time).
///
/// # Errors
/// As [`search`], and start points of the wrong length or outside the bounds.
pub fn search_from(
    episode: &Episode,
    objective: &str,
    demand: Option<f64>,
    gps: &PatternSearch,
    starts: &[Vec<f64>],
) -> Result<Setpoints, OptimizeError> {
    let objective_kind = objective_of(objective, demand)?;
    let n = episode.layout.len();
    let tie = layout_control::identical_rows(&episode.layout, episode.direction);
    let (tie_map, variables) = tie.clone().unwrap_or_else(|| ((0..n).collect(), n));
    // Start points in the search's variables.
    let reduce = |full: &[f64]| -> Vec<f64> {
        (0..variables)
            .map(|v| {
                full[tie_map
                    .iter()
                    .position(|t| *t == v)
                    .expect("every variable has a turbine")]
            })
            .collect()
    };
    let mut variable_starts: Vec<Vec<f64>> = Vec::new();
    let mut episodes = 0;
    if starts.is_empty() {
        match episode.method {
            Method::Steady => {
                variable_starts = layout_control::alternating_starts(
                    variables,
                    START_YAW_DEG.to_radians().min(gps.bound),
                );
            }
            Method::Episodes => {
                variable_starts.push(vec![0.0; variables]);
                let steady = Episode {
                    method: Method::Steady,
                    ..episode.clone()
                };
                let steady_gps = PatternSearch {
                    max_episodes: STEADY_BUDGET,
                    ..gps.clone()
                };
                // The steady answer is only a start: if the steady state cannot be solved, the
                // episodes start from zero alone.
                let s = match search_from(&steady, objective, demand, &steady_gps, &[]) {
                    Ok(s) => s,
                    Err(e) => {
                        eprintln!(
                            "orchestrator: warning: the steady method failed ({e}); the episodes start from zero yaw only"
                        );
                        return search_from(episode, objective, demand, gps, &[vec![0.0; n]]);
                    }
                };
                // Through degrees and back a yaw on the bound can land one ulp outside it.
                let yaw: Vec<f64> = s
                    .yaw_deg
                    .iter()
                    .map(|g| g.to_radians().clamp(-gps.bound, gps.bound))
                    .collect();
                let v = reduce(&yaw);
                if v != variable_starts[0] {
                    variable_starts.push(v);
                }
            }
        }
    } else {
        for s in starts {
            if s.len() != n {
                return Err(OptimizeError::Search(
                    layout_control::LayoutError::Parameter(format!(
                        "start point {s:?} must have {n} yaws within +-{} rad",
                        gps.bound
                    )),
                ));
            }
            variable_starts.push(if tie.is_some() { reduce(s) } else { s.clone() });
        }
    }
    // Complete polls (the paper's) for a few variables; opportunistic sweeps for many, where a
    // complete poll would move one yaw per 2N evaluations.
    let gps = &PatternSearch {
        complete_poll: variables <= 3,
        ..gps.clone()
    };
    let mut best: Option<layout_control::SearchResult> = None;
    let mut budget_hit = false;
    for start in &variable_starts {
        let r = gps.run_tied(episode, &objective_kind, start, &tie_map)?;
        episodes += r.episodes;
        budget_hit |= r.budget_hit;
        if best.as_ref().is_none_or(|b| r.cost < b.cost) {
            best = Some(r);
        }
    }
    let mut r = best.expect("at least one start");
    r.episodes = episodes;
    if let Objective::PowerTracking { demand, power } = objective_kind {
        let supplied = objective_kind.supplied(&r.best);
        let needed = demand * (1.0 + power.headroom);
        if supplied < needed - 1.0 {
            return Err(OptimizeError::DemandNotMet {
                demand,
                supplied,
                episodes: r.episodes,
            });
        }
    }
    // Scenario 1 asks for rated power; scenario 2 splits the demand by capacity.
    let power_target = objective_kind.dispatch(&r.best);
    Ok(Setpoints {
        objective: objective.to_string(),
        method: episode.method.name().to_string(),
        yaw_deg: r.best.yaw.iter().map(|g| g.to_degrees()).collect(),
        target_x: r.best.position.iter().map(|p| p[0]).collect(),
        target_y: r.best.position.iter().map(|p| p[1]).collect(),
        power_target,
        wind_normal: r.best.wind_normal.clone(),
        episodes: r.episodes,
        starts: variable_starts.len(),
        rows_tied: tie.is_some(),
        budget_hit,
        cost: r.cost,
    })
}

/// Evaluation budget of one start of the steady method (it costs about a thousandth of an
/// episode).
pub const STEADY_BUDGET: usize = 20_000;

/// The method for a farm of `n` turbines when none is asked for: the paper's episodes up to
/// three turbines, the steady method above.
pub fn default_method(n: usize) -> Method {
    if n > 3 {
        Method::Steady
    } else {
        Method::Episodes
    }
}

/// The objective value of the episode at given yaws \[rad] (to compare layouts, e.g. the paper's
/// own targets against ours).
///
/// # Errors
/// As [`search`].
pub fn cost_at(
    episode: &Episode,
    objective: &str,
    demand: Option<f64>,
    yaw: &[f64],
) -> Result<(f64, layout_control::EpisodeResult), OptimizeError> {
    let o = objective_of(objective, demand)?;
    let r = episode.run(yaw)?;
    Ok((o.cost(&r), r))
}

/// The yaws \[rad] whose steady equilibrium puts each platform at sway `target_y` \[m] (within
/// 1 cm where the yaw bound allows), found turbine by turbine from upstream by bisection on the
/// steady model (a turbine's position depends only on its own yaw and the wakes upstream).
///
/// # Errors
/// A target list of the wrong length, a model failure.
pub fn yaws_for_targets(
    episode: &Episode,
    target_y: &[f64],
    bound: f64,
) -> Result<Vec<f64>, OptimizeError> {
    let n = episode.layout.len();
    if target_y.len() != n {
        return Err(OptimizeError::Objective(format!(
            "{} sway targets for {n} turbines",
            target_y.len()
        )));
    }
    let steady = Episode {
        method: Method::Steady,
        ..episode.clone()
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|a, b| {
        episode.layout.sites[*a].neutral[0].total_cmp(&episode.layout.sites[*b].neutral[0])
    });
    let mut yaw = vec![0.0; n];
    for &i in &order {
        let y_at = |g: f64, yaw: &mut Vec<f64>| -> Result<f64, OptimizeError> {
            yaw[i] = g;
            Ok(steady.run(yaw)?.position[i][1] - target_y[i])
        };
        // Sway grows with yaw (thrust along the rotor axis): bisect on the bracket.
        let (mut lo, mut hi) = (-bound, bound);
        let (mut f_lo, f_hi) = (y_at(lo, &mut yaw)?, y_at(hi, &mut yaw)?);
        if f_lo.signum() == f_hi.signum() {
            // Out of reach: the nearer bound.
            yaw[i] = if f_lo.abs() < f_hi.abs() { lo } else { hi };
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let f = y_at(mid, &mut yaw)?;
            if f.abs() < 0.01 {
                break;
            }
            if f.signum() == f_lo.signum() {
                lo = mid;
                f_lo = f;
            } else {
                hi = mid;
            }
        }
    }
    Ok(yaw)
}
