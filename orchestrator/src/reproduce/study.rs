//! The study: for each preset, the wind farm controller's set-points of both scenarios, then
//! the four co-simulations, then the preset's metrics and figures; at the end the comparison
//! table and the report.

use super::figures::figures;
use super::metrics::{Metrics, metrics, steady_values, write_comparison};
use super::report::{ReportInputs, write_report};
use super::scenario::{RunSpec, TurbineSetup, WindSpec, reproduce_header, scenario, scenario_text};
use super::{DELAY_T3, DEMAND, Options, ReproduceError, io, rated, snapshot_time};
use crate::optimize::{Setpoints, search};
use crate::presets::{PRESETS, Preset, PresetError};
use layout_control::PatternSearch;
use plant_model::Layout;
use serde_json::json;
use std::path::{Path, PathBuf};

/// One co-simulation of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Run {
    /// Scenario 1 (power maximisation), every turbine held at its start position.
    S1Static,
    /// Scenario 1 with the targets of the wind farm controller.
    S1Repositioned,
    /// Scenario 2 (power tracking), every turbine held at its start position.
    S2Static,
    /// Scenario 2 with the targets of the wind farm controller.
    S2Repositioned,
}

impl Run {
    /// The four runs, in the order they run.
    pub const ALL: [Run; 4] = [
        Run::S1Static,
        Run::S1Repositioned,
        Run::S2Static,
        Run::S2Repositioned,
    ];

    /// The run's folder name.
    pub fn name(self) -> &'static str {
        match self {
            Run::S1Static => "s1_static",
            Run::S1Repositioned => "s1_repositioned",
            Run::S2Static => "s2_static",
            Run::S2Repositioned => "s2_repositioned",
        }
    }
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
    if opts.models.is_empty() {
        return Err(ReproduceError::NoModel);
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
    let yaw_rate_limit = controller_default(&controller_fmu, "yaw_rate_max")?.to_degrees();
    std::fs::create_dir_all(&opts.out).map_err(io(&opts.out))?;
    let out = std::path::absolute(&opts.out).map_err(io(&opts.out))?;
    let mut results = Vec::new();
    for name in &opts.presets {
        let dir = out.join(name);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        eprintln!("[{name}] resolving the preset");
        let preset = Preset::resolve(name, plant_model::reference::LINE_LENGTH)?;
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
        let steady = steady_values(&preset, &layout)?;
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
        let paper_layout = super::metrics::paper_layout_values(&episode, &s2)?;
        let wind = WindSpec::paper(opts.seed);
        let header = reproduce_header(&preset, opts);
        for (k, &model) in opts.models.iter().enumerate() {
            let (dir, result_name) = if k == 0 {
                (dir.clone(), name.clone())
            } else {
                let n = format!("{name}-{}", model.name());
                (out.join(&n), n)
            };
            std::fs::create_dir_all(&dir).map_err(io(&dir))?;
            for run in Run::ALL {
                let run_dir = dir.join(run.name());
                std::fs::create_dir_all(&run_dir).map_err(io(&run_dir))?;
                let setups = setups(&layout, run, &s1, &s2);
                let path = run_dir.join("scenario.toml");
                let field = run_dir.join("field.csv");
                let spec = RunSpec {
                    stop_time: opts.stop_time,
                    wind: &wind,
                    model,
                    snapshot: (
                        &field,
                        snapshot_time(opts.stop_time),
                        super::SNAPSHOT_SPACING,
                    ),
                    threads: 1,
                };
                let scenario = scenario(&preset, &plant_fmu, &controller_fmu, &setups, &spec);
                let text =
                    scenario_text(&scenario, &header).map_err(|source| ReproduceError::Toml {
                        path: path.clone(),
                        source,
                    })?;
                std::fs::write(&path, text).map_err(io(&path))?;
                eprintln!(
                    "[{result_name}] {}: co-simulating {} s",
                    run.name(),
                    opts.stop_time
                );
                let r = crate::run_scenario(&path, &run_dir, None, log.clone()).map_err(|e| {
                    ReproduceError::Run {
                        preset: result_name.clone(),
                        run: run.name(),
                        source: Box::new(e),
                    }
                })?;
                eprintln!(
                    "[{result_name}] {}: {} steps in {:.1} s",
                    run.name(),
                    r.ticks,
                    r.wall_time
                );
            }
            let mut m = metrics(&dir, &s1, &s2, opts.stop_time)?;
            m.values.extend(steady.iter().cloned());
            m.values.extend(paper_layout.iter().cloned());
            figures(&dir, &s1, &s2, snapshot_time(opts.stop_time))?;
            results.push((result_name, m));
        }
    }
    write_comparison(&out.join("paper_comparison.csv"), &results)?;
    let inputs = ReportInputs {
        out: &opts.out,
        stop_time: opts.stop_time,
        yaw_rate_limit,
    };
    write_report(&out.join("REPORT.md"), &inputs, &results)?;
    Ok(results)
}

/// The start value of a Real parameter in an FMU's modelDescription (NaN when it has none).
fn controller_default(fmu: &Path, name: &str) -> Result<f64, ReproduceError> {
    let f = fmi2_host::Fmu::open(fmu).map_err(|source| ReproduceError::Fmu {
        path: fmu.to_path_buf(),
        source: Box::new(source),
    })?;
    Ok(f.model_description()
        .variable(name)
        .and_then(|v| v.start_real())
        .unwrap_or(f64::NAN))
}

/// Writes pretty JSON with the keys of every object in alphabetical order.
fn write_json(path: &Path, v: &impl serde::Serialize) -> Result<(), ReproduceError> {
    let value = serde_json::to_value(v).expect("set-points and calibrations are serialisable");
    let text = serde_json::to_string_pretty(&value).expect("a JSON value is serialisable") + "\n";
    std::fs::write(path, text).map_err(io(path))
}

/// The controller settings of every turbine in a run.
fn setups(layout: &Layout, run: Run, s1: &Setpoints, s2: &Setpoints) -> Vec<TurbineSetup> {
    layout
        .sites
        .iter()
        .enumerate()
        .map(|(i, site)| {
            let start = site.initial_position();
            let (target, power, delay) = match run {
                Run::S1Static => (start, rated(), 0.0),
                Run::S2Static => (start, s2.power_target[i], 0.0),
                Run::S1Repositioned => (
                    [s1.target_x[i], s1.target_y[i]],
                    rated(),
                    if i == 2 { DELAY_T3 } else { 0.0 },
                ),
                Run::S2Repositioned => ([s2.target_x[i], s2.target_y[i]], s2.power_target[i], 0.0),
            };
            TurbineSetup {
                neutral: site.neutral,
                start,
                target,
                power,
                delay,
            }
        })
        .collect()
}
