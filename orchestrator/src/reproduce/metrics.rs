//! The numbers of the comparison table: per preset, from the four runs' time series and
//! summaries, and `paper_comparison.csv`.

use super::run_data::RunData;
use super::study::Run;
use super::{DELAY_T3, DEMAND, ReproduceError, WARM_UP, io};
use crate::optimize::Setpoints;
use crate::plot::PlotError;
use crate::presets::Preset;
use crate::summary::Summary;
use layout_control::calibrate::{SteadyRegulator, static_farm};
use plant_model::Layout;
use plant_model::aero::CpCtTable;
use std::path::Path;
use std::sync::Arc;

/// The numbers of one preset.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    /// (quantity, value) in the order of [`ROWS`].
    pub values: Vec<(String, f64)>,
    /// Worst Table 1 margin of any control input over the repositioning runs (>= 0: inside).
    pub worst_input_margin: f64,
    /// Which input and run gave it.
    pub worst_input: String,
    /// Worst margin to the generator-speed range over the four runs \[rpm] (>= 0: inside).
    pub worst_speed_margin: f64,
    /// Which run and turbine gave it, with the speed range.
    pub worst_speed: String,
    /// Largest electrical power of any turbine over the four runs \[MW].
    pub peak_power: f64,
    /// Which run and turbine gave it.
    pub peak_power_at: String,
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

/// Quantities reported in REPORT.md only (after the table's rows), with the paper's value.
pub const REPORT_ONLY: [(&str, &str, f64); 1] = [("s1_settled_at", "s", 1335.0)];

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

/// Where a worst value was seen, and the value.
type Worst = (String, f64);

/// Worst generator-speed margin (name, rpm) and peak power (turbine, MW) in a run's summary.
fn speed_and_power(summary: &Summary) -> (Worst, Worst) {
    let mut speed = (String::new(), f64::INFINITY);
    let mut power = (String::new(), f64::NEG_INFINITY);
    for t in &summary.turbines {
        for (k, m) in &t.worst_margins {
            if k.starts_with("generator speed") && m.margin < speed.1 {
                speed = (
                    format!("turbine {} {k}, at {} s", t.turbine, m.at),
                    m.margin,
                );
            }
        }
        if t.power_max_mw > power.1 {
            power = (format!("turbine {}", t.turbine), t.power_max_mw);
        }
    }
    (speed, power)
}

/// Worst Table 1 margin of the control inputs in a run's summary (name, margin).
fn input_margin(summary: &Summary) -> Worst {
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
    worst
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

/// The table's numbers of one preset, from the runs in `dir` (the study's set-points `s1`,
/// `s2`, runs of `stop` seconds), followed by the [`REPORT_ONLY`] ones.
///
/// # Errors
/// A missing or malformed time series or summary.
pub fn metrics(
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
    let warm = WARM_UP.min(0.25 * stop);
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
    // Peaks after the warm-up (see [`WARM_UP`]).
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
    let mut speed = (String::new(), f64::INFINITY);
    let mut power = (String::new(), f64::NEG_INFINITY);
    for r in Run::ALL {
        let summary = Summary::read(&dir.join(r.name()).join("summary.json"))?;
        let (what, m) = input_margin(&summary);
        if m < worst.1 || m.is_nan() {
            worst = (format!("{}: {what}", r.name()), m);
        }
        let ((sw, sm), (pw, pm)) = speed_and_power(&summary);
        if sm < speed.1 {
            speed = (format!("{}: {sw}", r.name()), sm);
        }
        if pm > power.1 {
            power = (format!("{}: {pw}", r.name()), pm);
        }
    }
    Ok(Metrics {
        values: v,
        worst_input_margin: worst.1,
        worst_input: worst.0,
        worst_speed_margin: speed.1,
        worst_speed: speed.0,
        peak_power: power.1,
        peak_power_at: power.0,
    })
}

/// A table cell: two decimals, empty when not finite.
pub fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        String::new()
    }
}

/// The header of `paper_comparison.csv`.
pub const COMPARISON_HEADER: [&str; 7] = [
    "quantity",
    "unit",
    "paper",
    "fowfsim",
    "paper_preset",
    "fowfsim_reduced",
    "paper_preset_reduced",
];

/// Writes `paper_comparison.csv`: the [`ROWS`], with the paper's value and each preset's.
///
/// # Errors
/// I/O.
pub fn write_comparison(path: &Path, results: &[(String, Metrics)]) -> Result<(), ReproduceError> {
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
            get("fowfsim-reduced", q),
            get("paper-reduced", q),
        ])
        .map_err(|e| io(path)(csv_io(e)))?;
    }
    let bytes = w.into_inner().map_err(|e| io(path)(e.into_error()))?;
    std::fs::write(path, bytes).map_err(io(path))
}

/// The steady aligned static farm of a preset at the study's free stream, for the report:
/// `steady_power_i` \[MW], `steady_wind_speed_i` [m/s], `steady_ct_i` per turbine, and the
/// optimiser episodes' induction at that wind (`episode_induction`: the regulated one of the
/// preset, or its constant a).
///
/// # Errors
/// A farm that cannot be trimmed, or a failed induction table.
pub fn steady_values(
    preset: &Preset,
    layout: &Layout,
) -> Result<Vec<(String, f64)>, ReproduceError> {
    let farm = static_farm(
        layout,
        &preset.params,
        &Arc::new(CpCtTable::fowfsim()),
        None,
        super::MEAN_WIND,
        &SteadyRegulator::default(),
    )
    .map_err(ReproduceError::Steady)?;
    let mut v = Vec::new();
    for (i, p) in farm.power.iter().enumerate() {
        v.push((format!("steady_power_{}", i + 1), p / 1e6));
    }
    for (i, w) in farm.wind_speed.iter().enumerate() {
        v.push((format!("steady_wind_speed_{}", i + 1), *w));
    }
    for (i, ct) in farm.ct.iter().enumerate() {
        v.push((format!("steady_ct_{}", i + 1), *ct));
    }
    let episode = preset.episode(layout.clone())?;
    let induction = episode
        .regulated
        .as_ref()
        .map_or(episode.axial_induction, |r| r.at(super::MEAN_WIND));
    v.push(("episode_induction".into(), induction));
    Ok(v)
}

/// The paper's own scenario-2 layout, sway targets \[m].
pub const PAPER_S2_TARGETS: [f64; 3] = [45.0, -82.0, 45.0];

/// Scenario 2's objective at the paper's own layout ([`PAPER_S2_TARGETS`], reached by the yaws
/// `optimize::yaws_for_targets` finds) next to ours: the squared yaws \[deg^2] and the capacity
/// supplied \[MW] at both, and what the objective asks (the demand with its headroom) \[MW].
///
/// # Errors
/// A failed evaluation.
pub fn paper_layout_values(
    episode: &layout_control::Episode,
    ours: &Setpoints,
) -> Result<Vec<(String, f64)>, ReproduceError> {
    let fail = |source| ReproduceError::Optimize {
        preset: String::new(),
        what: "the paper's scenario-2 layout",
        source,
    };
    let power = layout_control::objective::PowerModel::default();
    let objective = layout_control::Objective::PowerTracking {
        demand: DEMAND,
        power,
    };
    let bound = layout_control::PatternSearch::default().bound;
    let yaw = crate::optimize::yaws_for_targets(episode, &PAPER_S2_TARGETS, bound).map_err(fail)?;
    let at_paper = episode
        .run(&yaw)
        .map_err(|e| fail(crate::optimize::OptimizeError::Search(e)))?;
    let ours_yaw: Vec<f64> = ours.yaw_deg.iter().map(|g| g.to_radians()).collect();
    let at_ours = episode
        .run(&ours_yaw)
        .map_err(|e| fail(crate::optimize::OptimizeError::Search(e)))?;
    let squared = |r: &layout_control::EpisodeResult| {
        r.yaw.iter().map(|g| g.to_degrees().powi(2)).sum::<f64>()
    };
    Ok(vec![
        ("s2_paper_layout_yaw2".into(), squared(&at_paper)),
        (
            "s2_paper_layout_supplied".into(),
            objective.supplied(&at_paper) / 1e6,
        ),
        ("s2_our_yaw2".into(), squared(&at_ours)),
        ("s2_our_supplied".into(), objective.supplied(&at_ours) / 1e6),
        ("s2_needed".into(), DEMAND * (1.0 + power.headroom) / 1e6),
    ])
}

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
}
