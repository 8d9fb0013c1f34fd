//! A study's table (`study.csv`), its figures and `STUDY.md`.

use super::{FIGURES, StudyError, StudyObjective, StudyOptions, StudyResult, StudyRun, io};
use crate::optimize::Setpoints;
use crate::reproduce::figures::{
    Line, color, contours, farm_power, inputs, light, line_panels, series, sway,
};
use crate::reproduce::run_data::RunData;
use crate::summary::Summary;
use plant_model::Layout;
use std::fmt::Write as _;
use std::path::Path;

/// One row of `study.csv`: a turbine (`turbine` = its number) or the farm (`turbine` = 0,
/// written `farm`). Numbers that do not apply are NaN (empty cells).
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRow {
    /// 1-based turbine number; 0 for the farm.
    pub turbine: usize,
    /// Neutral position \[m].
    pub neutral: [f64; 2],
    /// Start position \[m].
    pub start: [f64; 2],
    /// Target surge position of the wind farm controller \[m].
    pub target_x: f64,
    /// Sway target asked of the controller \[m].
    pub target_y_requested: f64,
    /// Sway target the controller used (its reachable part of the request) \[m].
    pub target_y_used: f64,
    /// Time from the request to the first entry into the 2 m band of the target used \[s]
    /// (NaN: never).
    pub time_to_target: f64,
    /// RMSE of the sway position after arrival \[m].
    pub rmse: f64,
    /// Energy without / with repositioning \[MWh].
    pub energy: [f64; 2],
    /// Energy gain \[%].
    pub gain_pct: f64,
    /// Time above rated power (over both runs) \[s].
    pub above_rated_s: f64,
    /// Limit margins below zero (over both runs).
    pub limit_violations: usize,
    /// Farm demand tracking error without / with repositioning \[%] (the farm row of a demand
    /// study).
    pub tracking_error_pct: [f64; 2],
}

const HEADER: &str = "turbine,neutral_x_m,neutral_y_m,start_x_m,start_y_m,target_x_m,target_y_requested_m,target_y_used_m,time_to_target_s,rmse_after_arrival_m,energy_static_MWh,energy_repositioned_MWh,energy_gain_pct,above_rated_s,limit_violations,tracking_error_static_pct,tracking_error_repositioned_pct";

fn cell(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// Writes `study.csv`.
///
/// # Errors
/// An unwritable file.
pub fn write_study_csv(path: &Path, rows: &[StudyRow]) -> Result<(), StudyError> {
    let mut s = String::from(HEADER);
    s.push('\n');
    for r in rows {
        let name = if r.turbine == 0 {
            "farm".to_string()
        } else {
            r.turbine.to_string()
        };
        let cells = [
            r.neutral[0],
            r.neutral[1],
            r.start[0],
            r.start[1],
            r.target_x,
            r.target_y_requested,
            r.target_y_used,
            r.time_to_target,
            r.rmse,
            r.energy[0],
            r.energy[1],
            r.gain_pct,
            r.above_rated_s,
            r.limit_violations as f64,
            r.tracking_error_pct[0],
            r.tracking_error_pct[1],
        ];
        s.push_str(&name);
        for c in cells {
            s.push(',');
            s.push_str(&cell(c));
        }
        s.push('\n');
    }
    std::fs::write(path, s).map_err(io(path))
}

/// Start-up time left out of the tracking error \[s] (as the paper's study).
const WARM_UP: f64 = crate::reproduce::WARM_UP;

/// The mean |P - demand| / demand over `t >= from` \[%].
fn tracking_error(d: &RunData, demand: f64, from: f64) -> Result<f64, StudyError> {
    let p = d.col("plant.farm.power")?;
    let (s, n) =
        d.t.iter()
            .zip(p)
            .filter(|(t, _)| **t >= from)
            .fold((0.0, 0usize), |a, (_, p)| {
                (a.0 + (p - demand).abs(), a.1 + 1)
            });
    Ok(if n > 0 {
        100.0 * s / n as f64 / demand
    } else {
        f64::NAN
    })
}

/// The rows of `study.csv`.
///
/// # Errors
/// A missing time series (demand studies).
pub(super) fn rows(
    layout: &Layout,
    sp: &Setpoints,
    summaries: &[Summary; 2],
    out: &Path,
    opts: &StudyOptions,
) -> Result<Vec<StudyRow>, StudyError> {
    let n = layout.len();
    let violations = |i: usize| -> usize {
        summaries
            .iter()
            .map(|s| {
                s.turbines[i]
                    .worst_margins
                    .values()
                    .filter(|m| m.margin < 0.0)
                    .count()
            })
            .sum()
    };
    let above = |i: usize| -> f64 {
        summaries
            .iter()
            .map(|s| s.turbines[i].power_above_rated_s.unwrap_or(0.0))
            .sum()
    };
    let mut rows = Vec::with_capacity(n + 1);
    for (i, site) in layout.sites.iter().enumerate() {
        let (a, b) = (&summaries[0].turbines[i], &summaries[1].turbines[i]);
        rows.push(StudyRow {
            turbine: i + 1,
            neutral: site.neutral,
            start: site.initial_position(),
            target_x: sp.target_x[i],
            target_y_requested: b.target_requested.unwrap_or(sp.target_y[i]),
            target_y_used: b.target_y.unwrap_or(f64::NAN),
            time_to_target: b.time_to_target.unwrap_or(f64::NAN),
            rmse: b.rmse_after_arrival.unwrap_or(f64::NAN),
            energy: [a.energy_mwh, b.energy_mwh],
            gain_pct: 100.0 * (b.energy_mwh / a.energy_mwh - 1.0),
            above_rated_s: above(i),
            limit_violations: violations(i),
            tracking_error_pct: [f64::NAN; 2],
        });
    }
    let tracking = match opts.objective {
        StudyObjective::MaxPower | StudyObjective::MaxWind => [f64::NAN; 2],
        StudyObjective::Demand(d) => {
            let settled = rows.iter().map(|r| r.time_to_target).fold(
                WARM_UP.min(0.25 * opts.stop_time),
                |m, t| {
                    if t.is_finite() { m.max(t) } else { m }
                },
            );
            [
                tracking_error(
                    &RunData::load(&out.join(StudyRun::Static.name()))?,
                    d,
                    settled,
                )?,
                tracking_error(
                    &RunData::load(&out.join(StudyRun::Repositioned.name()))?,
                    d,
                    settled,
                )?,
            ]
        }
    };
    let energy = [summaries[0].farm_energy_mwh, summaries[1].farm_energy_mwh];
    rows.push(StudyRow {
        turbine: 0,
        neutral: [f64::NAN; 2],
        start: [f64::NAN; 2],
        target_x: f64::NAN,
        target_y_requested: f64::NAN,
        target_y_used: f64::NAN,
        time_to_target: rows
            .iter()
            .map(|r| r.time_to_target)
            .fold(f64::NEG_INFINITY, f64::max),
        rmse: f64::NAN,
        energy,
        gain_pct: 100.0 * (energy[1] / energy[0] - 1.0),
        above_rated_s: (0..n).map(above).sum(),
        limit_violations: (0..n).map(violations).sum(),
        tracking_error_pct: tracking,
    });
    Ok(rows)
}

/// The time-series figures of a study (all but the layout map).
///
/// # Errors
/// A missing time series, column or snapshot, or a drawing failure.
pub(super) fn figures(
    out: &Path,
    layout: &Layout,
    sp: &Setpoints,
    free_stream: f64,
    snapshot: f64,
) -> Result<(), StudyError> {
    let n = layout.len();
    let named = n <= crate::reproduce::figures::LEGEND_TURBINES;
    let label = |s: String| if named { s } else { String::new() };
    let a = RunData::load(&out.join(StudyRun::Static.name()))?;
    let b = RunData::load(&out.join(StudyRun::Repositioned.name()))?;
    let title = |k: usize| format!("{} turbines: {}", n, FIGURES[k].1);
    sway(&out.join(FIGURES[0].0), &title(0), &b, &sp.target_y)?;
    let mut wind = Vec::new();
    for i in 0..n {
        let name = format!("plant.turbine[{}].wind_normal", i + 1);
        wind.push(Line {
            label: label(format!("turbine {} without", i + 1)),
            points: series(&a, &name, 1.0)?,
            color: light(i),
            width: 2,
        });
        wind.push(Line {
            label: label(format!("turbine {} with", i + 1)),
            points: series(&b, &name, 1.0)?,
            color: color(i),
            width: 2,
        });
    }
    line_panels(
        &out.join(FIGURES[1].0),
        &title(1),
        &[("rotor-normal wind V_perp", "V_perp [m/s]", wind)],
    )?;
    let demand = (sp.objective == "power_tracking").then(|| sp.power_target.iter().sum::<f64>());
    farm_power(&out.join(FIGURES[2].0), &title(2), &b, &a, demand)?;
    inputs(&out.join(FIGURES[3].0), &title(3), &b, n)?;
    let sa = out.join(StudyRun::Static.name()).join("field.csv");
    let sb = out.join(StudyRun::Repositioned.name()).join("field.csv");
    contours(
        &out.join(FIGURES[4].0),
        &title(4),
        snapshot,
        free_stream,
        &[
            ("without repositioning", &sa, &a),
            ("with repositioning", &sb, &b),
        ],
    )?;
    Ok(())
}

fn num(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "-".to_string()
    }
}

/// Writes `STUDY.md`.
///
/// # Errors
/// An unwritable file.
pub(super) fn write_markdown(
    path: &Path,
    opts: &StudyOptions,
    layout: &Layout,
    r: &StudyResult,
    speed: f64,
    direction: f64,
) -> Result<(), StudyError> {
    let sp = &r.setpoints;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Study: {} turbines of `{}`\n",
        layout.len(),
        opts.farm.display()
    );
    let _ = writeln!(
        s,
        "Written by `orchestrator study`. Plant preset `{}`, controllers' prediction model `{}`, {} s per run, \
         {}.\n",
        opts.preset,
        opts.model.name(),
        opts.stop_time,
        super::wind_text(&opts.wind)
    );
    let objective = match opts.objective {
        StudyObjective::MaxPower => "maximum power (the power the controllers can deliver, capped at rated; rated power targets)".to_string(),
        StudyObjective::MaxWind => "the largest sum of rotor-normal winds (the paper's scenario 1; rated power targets)".to_string(),
        StudyObjective::Demand(d) => format!(
            "a farm demand of {:.3} MW with the least yaw (the demand dispatched in proportion to the turbines' capacities)",
            d / 1e6
        ),
    };
    let _ = writeln!(s, "## Wind farm controller\n");
    let _ = writeln!(
        s,
        "Objective: {objective}. Method: `{}` in the mean free stream {speed:.2} m/s at {:.1} deg; \
         {} evaluations from {} start points{}, in {:.2} s; final cost {:.4}.{}\n",
        sp.method,
        direction.to_degrees(),
        sp.episodes,
        sp.starts,
        if sp.rows_tied {
            " (identical rows tied: one yaw per column)"
        } else {
            ""
        },
        r.optimise_time,
        sp.cost,
        if sp.budget_hit {
            " **The search hit its evaluation budget before its mesh reached the tolerance.**"
        } else {
            ""
        }
    );
    let _ = writeln!(s, "## Results\n");
    let farm = r.rows.last().expect("the farm row");
    let _ = writeln!(
        s,
        "Farm energy {:.3} MWh without repositioning, {:.3} MWh with: **{:+.2} %**. \
         Limit margins below zero: {} (over both runs). Time above rated power: {:.0} s.",
        r.energy[0], r.energy[1], r.gain_pct, r.limit_violations, farm.above_rated_s
    );
    if let StudyObjective::Demand(_) = opts.objective {
        let _ = writeln!(
            s,
            "Demand tracking error (mean |P - demand| / demand after the last arrival): {} % without, {} % with repositioning.",
            num(farm.tracking_error_pct[0], 2),
            num(farm.tracking_error_pct[1], 2)
        );
    }
    let _ = writeln!(
        s,
        "\n| turbine | yaw [deg] | target y asked [m] | target y used [m] | time to target [s] | RMSE [m] | energy static [MWh] | energy repositioned [MWh] | gain [%] | violations |"
    );
    let _ = writeln!(
        s,
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    );
    for row in &r.rows[..r.rows.len() - 1] {
        let i = row.turbine - 1;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            row.turbine,
            num(sp.yaw_deg[i], 2),
            num(row.target_y_requested, 1),
            num(row.target_y_used, 1),
            num(row.time_to_target, 0),
            num(row.rmse, 2),
            num(row.energy[0], 3),
            num(row.energy[1], 3),
            num(row.gain_pct, 2),
            row.limit_violations
        );
    }
    let unreached: Vec<String> = r.rows[..r.rows.len() - 1]
        .iter()
        .filter(|row| !row.time_to_target.is_finite())
        .map(|row| row.turbine.to_string())
        .collect();
    if !unreached.is_empty() {
        let _ = writeln!(
            s,
            "\nNot within 2 m of its target by the end: turbine(s) {}.",
            unreached.join(", ")
        );
    }
    let clipped: Vec<String> = r.rows[..r.rows.len() - 1]
        .iter()
        .filter(|row| (row.target_y_used - row.target_y_requested).abs() > 0.5)
        .map(|row| row.turbine.to_string())
        .collect();
    if !clipped.is_empty() {
        let _ = writeln!(
            s,
            "\nTargets the controllers clipped to their reachable range: turbine(s) {}.",
            clipped.join(", ")
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    for (file, caption) in FIGURES {
        if path.with_file_name(file).is_file() {
            let _ = writeln!(s, "![{caption}]({file})\n");
        } else {
            let _ = writeln!(s, "({file}, {caption}: not drawn, see the log)\n");
        }
    }
    let _ = writeln!(
        s,
        "## Files\n\n`study.csv` (this table, machine-readable), `setpoints.json` (the wind farm controller's answer), \
         `static/` and `repositioned/` (each: `scenario.toml`, rerunnable with `orchestrator run`, `timeseries.csv`, \
         `summary.json`, `field.csv`), `fmu/` (the plant FMU of this layout and the controller FMU)."
    );
    std::fs::write(path, s).map_err(io(path))
}
