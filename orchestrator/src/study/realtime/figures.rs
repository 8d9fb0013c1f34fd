//! The figures: the sway positions with the targets, the farm power of the three farms, the
//! contours before and after the change, and the headline figure.

use super::{Change, Farm, RealtimeOptions, RealtimeScenario, run_name};
use crate::plot::PlotError;
use crate::reproduce::figures::{Line, color, contours, light, line_panels, series};
use crate::reproduce::run_data::RunData;
use crate::study::StudyError;
use plant_model::Layout;
use plotters::style::RGBColor;
use std::path::Path;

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
pub(super) fn figures(
    opts: &RealtimeOptions,
    layout: &Layout,
    out: &Path,
) -> Result<(), StudyError> {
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
