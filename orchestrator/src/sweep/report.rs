//! What `collect` writes besides `sweep.csv`: the summary ([`SUMMARY`](super::SUMMARY), the worst
//! case of each limit) and the
//! worst generator-speed margin over wind x direction as a figure.

use super::{Row, SweepPlan};
use std::path::Path;

/// The axis value at a tick placed on a whole index (`None` between cells).
fn at_index(values: &[Option<f64>], x: f64) -> Option<Option<f64>> {
    let i = x.round();
    ((x - i).abs() < 1e-6 && i >= 0.0)
        .then(|| values.get(i as usize).copied())
        .flatten()
}

/// The worst generator-speed margin \[rpm] of each (wind, direction) cell over the other axes
/// and the turbines, as a coloured grid with the values written in (red: outside the range).
pub(super) fn speed_margin_figure(
    path: &Path,
    plan: &SweepPlan,
    rows: &[Row],
) -> Result<(), String> {
    use plotters::prelude::*;
    let key = |v: Option<f64>| v.map_or("base".to_string(), |x| format!("{x}"));
    let mut winds: Vec<Option<f64>> = plan.cases.iter().map(|c| c.wind_mean).collect();
    let mut dirs: Vec<Option<f64>> = plan.cases.iter().map(|c| c.direction_deg).collect();
    let order =
        |a: &Option<f64>, b: &Option<f64>| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal);
    winds.sort_by(order);
    winds.dedup();
    dirs.sort_by(order);
    dirs.dedup();
    let cell = |w: Option<f64>, d: Option<f64>| -> Option<f64> {
        rows.iter()
            .filter(|r| r.wind_mean == w && r.direction_deg == d)
            .filter_map(|r| r.speed_margin_rpm)
            .reduce(f64::min)
    };
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (nx, ny) = (winds.len(), dirs.len());
    let root = BitMapBackend::new(path, (160 * nx as u32 + 220, 110 * ny as u32 + 160))
        .into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "worst generator-speed margin [rpm] (negative: outside the range)",
            ("sans-serif", 20),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&|x| at_index(&winds, *x).map_or(String::new(), key))
        .y_label_formatter(&|y| at_index(&dirs, *y).map_or(String::new(), key))
        .x_desc("mean wind [m/s]")
        .y_desc("direction [deg]")
        .draw()
        .map_err(|x| e(&x))?;
    for (i, w) in winds.iter().enumerate() {
        for (j, d) in dirs.iter().enumerate() {
            let (x, y) = (i as f64, j as f64);
            let m = cell(*w, *d);
            let colour = match m {
                None => RGBColor(200, 200, 200),
                Some(m) if m < 0.0 => {
                    let k = (m.abs() / 50.0).min(1.0);
                    RGBColor(255, (200.0 * (1.0 - k)) as u8, (200.0 * (1.0 - k)) as u8)
                }
                Some(m) => {
                    let k = (m / 50.0).min(1.0);
                    RGBColor((200.0 * (1.0 - k)) as u8, 220, (200.0 * (1.0 - k)) as u8)
                }
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.47, y - 0.47), (x + 0.47, y + 0.47)],
                    colour.filled(),
                )))
                .map_err(|x| e(&x))?;
            let label = m.map_or("-".to_string(), |m| format!("{m:.1}"));
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    (x - 0.15, y + 0.05),
                    ("sans-serif", 22),
                )))
                .map_err(|x| e(&x))?;
        }
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

/// Relative input margins above minus this count as kept (floating-point rounding of a rate
/// exactly at its limit).
pub const INPUT_MARGIN_TOLERANCE: f64 = 1e-9;

/// Time after the start delay within which a target counts as reached in time [s] (the
/// robust-control envelope's requirement).
pub const ARRIVAL_DEADLINE_S: f64 = 900.0;

/// The summary's text: the matrix, and the worst case of each limit.
pub(super) fn report(plan: &SweepPlan, rows: &[Row]) -> String {
    let cases_where = |f: &dyn Fn(&Row) -> bool| {
        rows.iter()
            .filter(|r| f(r))
            .map(|r| r.case)
            .collect::<std::collections::BTreeSet<_>>()
    };
    let not_run = cases_where(&|r| r.error.starts_with("not run"));
    let failed = cases_where(&|r| !r.error.is_empty() && !r.error.starts_with("not run"));
    let list = |c: &std::collections::BTreeSet<usize>| {
        if c.is_empty() {
            String::new()
        } else {
            format!(
                ": {}",
                c.iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    };
    let mut s = format!(
        "# Sweep of {}\n\n**{} failed cases{}; {} cases not run{}.** {} cases, {} rows.\n\n",
        plan.base.display(),
        failed.len(),
        list(&failed),
        not_run.len(),
        list(&not_run),
        plan.cases.len(),
        rows.len(),
    );
    let worst = |key: &dyn Fn(&Row) -> Option<f64>, low: bool| {
        rows.iter()
            .filter_map(|r| key(r).map(|v| (v, r)))
            .reduce(|a, b| if (b.0 < a.0) == low { b } else { a })
    };
    let line = |what: &str, w: Option<(f64, &Row)>| match w {
        Some((v, r)) => format!(
            "| {what} | {v:.4} | {} | {} |\n",
            r.case,
            r.turbine.map_or("-".to_string(), |t| t.to_string())
        ),
        None => format!("| {what} | - | - | - |\n"),
    };
    s.push_str("| worst | value | case | turbine |\n| --- | ---: | ---: | ---: |\n");
    s.push_str(&line(
        "lowest generator speed [rpm]",
        worst(&|r| r.speed_min_rpm, true),
    ));
    s.push_str(&line(
        "highest generator speed [rpm]",
        worst(&|r| r.speed_max_rpm, false),
    ));
    s.push_str(&line(
        "speed margin [rpm]",
        worst(&|r| r.speed_margin_rpm, true),
    ));
    s.push_str(&line(
        "input margin (relative)",
        worst(&|r| r.worst_input_margin, true),
    ));
    s.push_str(&line(
        "highest power [MW]",
        worst(&|r| r.power_max_mw, false),
    ));
    s.push_str(&line("fallbacks", worst(&|r| r.fallbacks, false)));
    s.push_str(&line(
        "time to target [s]",
        worst(&|r| r.time_to_target_s, false),
    ));
    s.push_str(&line("RMSE after arrival [m]", worst(&|r| r.rmse_m, false)));
    s.push_str(&line(
        "pitch travel [deg/h]",
        worst(&|r| r.pitch_travel_deg_per_h, false),
    ));
    // Pitch travel of each case's busiest turbine over its calmest (chatter shows as a ratio
    // far above 1 on an otherwise quiet row).
    let mut ratio: Option<(f64, usize)> = None;
    for case in rows
        .iter()
        .map(|r| r.case)
        .collect::<std::collections::BTreeSet<_>>()
    {
        let travel: Vec<f64> = rows
            .iter()
            .filter(|r| r.case == case)
            .filter_map(|r| r.pitch_travel_deg_per_h)
            .collect();
        let (lo, hi) = travel.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &t| {
            (lo.min(t), hi.max(t))
        });
        if travel.len() > 1 && lo > 0.0 && ratio.is_none_or(|(r, _)| hi / lo > r) {
            ratio = Some((hi / lo, case));
        }
    }
    s.push_str(&match ratio {
        Some((r, case)) => {
            format!("| pitch travel, busiest / calmest turbine | {r:.4} | {case} | - |\n")
        }
        None => "| pitch travel, busiest / calmest turbine | - | - | - |\n".to_string(),
    });
    // Violations: rows outside a limit, by limit.
    let rated = plant_model::TurbineType::nrel_5mw_oc4()
        .operation
        .rated_power
        / 1e6;
    let count =
        |f: &dyn Fn(&Row) -> bool| rows.iter().filter(|r| r.turbine.is_some() && f(r)).count();
    s.push_str("\n| limit | rows violating |\n| --- | ---: |\n");
    for (what, n) in [
        (
            "generator speed range".to_string(),
            count(&|r| r.speed_margin_rpm.is_some_and(|m| m < 0.0)),
        ),
        (
            "Table 1 inputs and rates".to_string(),
            // (Rounding: a rate exactly at its limit gives -2e-16.)
            count(&|r| {
                r.worst_input_margin
                    .is_some_and(|m| m < -INPUT_MARGIN_TOLERANCE)
            }),
        ),
        (
            format!("electrical power <= rated ({rated} MW)"),
            count(&|r| r.power_max_mw.is_some_and(|p| p > rated)),
        ),
        (
            "fallbacks = 0".to_string(),
            count(&|r| r.fallbacks.is_some_and(|f| f > 0.0)),
        ),
        (
            format!("target reached within {ARRIVAL_DEADLINE_S:.0} s of the start delay"),
            count(&|r| r.time_to_target_s.is_some_and(|t| t > ARRIVAL_DEADLINE_S)),
        ),
    ] {
        s.push_str(&format!("| {what} | {n} |\n"));
    }
    let unreached = rows
        .iter()
        .filter(|r| r.turbine.is_some() && r.reached == 0)
        .count();
    s.push_str(&format!(
        "\n{unreached} turbine rows never reached their target.\n"
    ));
    let failed: Vec<&Row> = rows.iter().filter(|r| !r.error.is_empty()).collect();
    if !failed.is_empty() {
        s.push_str("\n## Failed cases\n\n");
        for r in failed {
            s.push_str(&format!("* case {}: {}\n", r.case, r.error));
        }
    }
    s
}
