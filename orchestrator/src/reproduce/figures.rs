//! The paper's figures 8-15 of one preset, from its four runs: sway positions, rotor-normal
//! winds, velocity contours at the snapshot time, farm power and control inputs; and the
//! charts they are made of, for farms of any size (the study's figures, [`crate::study`]).

use super::run_data::RunData;
use super::study::Run;
use super::{DEMAND, MEAN_WIND, ReproduceError};
use crate::optimize::Setpoints;
use crate::plot::PlotError;
use plotters::prelude::*;
use std::path::Path;

/// The figures of one preset: file name and caption.
pub const FIGURES: [(&str, &str); 8] = [
    ("fig08_s1_sway.png", "Fig. 8: scenario 1 sway positions"),
    ("fig09_s1_wind.png", "Fig. 9: scenario 1 rotor-normal wind"),
    ("fig10_s1_contours.png", "Fig. 10: scenario 1 wind"),
    ("fig11_s1_power.png", "Fig. 11: scenario 1 farm power"),
    ("fig12_s1_inputs.png", "Fig. 12: scenario 1 control inputs"),
    ("fig13_s2_sway.png", "Fig. 13: scenario 2 sway positions"),
    ("fig14_s2_contours.png", "Fig. 14: scenario 2 wind"),
    ("fig15_s2_power.png", "Fig. 15: scenario 2 farm power"),
];

/// One line of a chart (an empty label: no legend entry).
pub(crate) struct Line {
    pub(crate) label: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) color: RGBColor,
    pub(crate) width: u32,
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

/// Most turbines whose lines get legend entries (beyond, the chart has none).
pub(crate) const LEGEND_TURBINES: usize = 8;

/// The colour of turbine `i` (0-based): the paper's three, then a ten-colour cycle.
pub(crate) fn color(i: usize) -> RGBColor {
    const MORE: [RGBColor; 7] = [
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    let k = i % 10;
    if k < 3 { COLORS[k] } else { MORE[k - 3] }
}

/// The light colour of turbine `i` (its targets and comparison lines).
pub(crate) fn light(i: usize) -> RGBColor {
    if i < 3 {
        return LIGHT[i];
    }
    let c = color(i);
    let mix = |x: u8| (f64::from(x) + 0.55 * (255.0 - f64::from(x))).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// Draws line charts stacked vertically, one per panel (title, y label, lines).
pub(crate) fn line_panels(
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
            let series = chart
                .draw_series(LineSeries::new(l.points.iter().copied(), style))
                .map_err(|x| e(&x))?;
            if !l.label.is_empty() {
                series
                    .label(l.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        }
        if lines.iter().all(|l| l.label.is_empty()) {
            continue;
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

pub(crate) fn series(d: &RunData, name: &str, scale: f64) -> Result<Vec<(f64, f64)>, PlotError> {
    Ok(d.t
        .iter()
        .zip(d.col(name)?)
        .map(|(t, v)| (*t, v * scale))
        .collect())
}

pub(crate) fn constant(d: &RunData, v: f64) -> Vec<(f64, f64)> {
    vec![(d.t[0], v), (d.t[d.t.len() - 1], v)]
}

/// The sway positions of every turbine of a run, with their targets.
pub(crate) fn sway(
    path: &Path,
    title: &str,
    d: &RunData,
    targets: &[f64],
) -> Result<(), PlotError> {
    let mut lines = Vec::new();
    let named = targets.len() <= LEGEND_TURBINES;
    for (i, target) in targets.iter().enumerate() {
        lines.push(Line {
            label: if named {
                format!("target {}", i + 1)
            } else {
                String::new()
            },
            points: constant(d, *target),
            color: light(i),
            width: 2,
        });
        lines.push(Line {
            label: if named {
                format!("turbine {}", i + 1)
            } else {
                String::new()
            },
            points: series(d, &format!("plant.turbine[{}].y", i + 1), 1.0)?,
            color: color(i),
            width: 2,
        });
    }
    line_panels(path, title, &[("lateral position y", "y [m]", lines)])
}

/// The control inputs (pitch, generator torque, yaw) of the `n` turbines of a run, one panel
/// each.
pub(crate) fn inputs(path: &Path, title: &str, d: &RunData, n: usize) -> Result<(), PlotError> {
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
        for i in 0..n {
            lines.push(Line {
                label: if n <= LEGEND_TURBINES {
                    format!("turbine {}", i + 1)
                } else {
                    String::new()
                },
                points: series(d, &format!("turbine_{}.{var}", i + 1), scale)?,
                color: color(i),
                width: 2,
            });
        }
        panels.push((label, unit, lines));
    }
    line_panels(path, title, &panels)
}

/// The farm power with and without repositioning (and the demand).
pub(crate) fn farm_power(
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
pub(crate) struct Field {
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

pub(crate) fn color_map(v: f64, lo: f64, hi: f64) -> RGBColor {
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

/// Velocity contours of the plant's snapshots at `snap` s, one panel per run, with every
/// turbine's rotor (colour range up to `free_stream` + 1 m/s).
pub(crate) fn contours(
    path: &Path,
    title: &str,
    snap: f64,
    free_stream: f64,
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
    let (lo, hi) = (
        slowest.clamp(0.0, free_stream - 1.0).floor(),
        free_stream + 1.0,
    );
    for f in &fields {
        for (x, y) in f.xs.iter().zip(&f.ys) {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
    }
    // Panels keep the farm's aspect (within limits), so a square farm is not squashed.
    let aspect = ((y1 - y0) / (x1 - x0).max(1.0)).clamp(0.25, 1.2);
    let panel_height = (1220.0 * aspect + 80.0).round() as u32;
    let root = BitMapBackend::new(path, (1400, panel_height * panels.len() as u32 + 60))
        .into_drawing_area();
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
        for i in (1..).take_while(|i| run.col(&format!("plant.turbine[{i}].x")).is_ok()) {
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
    speed_bar(path, &bar, lo, hi)?;
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

/// The colour bar of the speed maps (`lo`..`hi` m/s, the ramp of [`color_map`]) in `bar`, for
/// the figure at `path`.
pub(crate) fn speed_bar(
    path: &Path,
    bar: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    lo: f64,
    hi: f64,
) -> Result<(), PlotError> {
    let e = PlotError::draw(path);
    let mut cb = ChartBuilder::on(bar)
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
        .y_label_style(("sans-serif", 16))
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
    Ok(())
}

/// Draws the [`FIGURES`] of the preset whose runs are in `dir` (snapshots at `snap` s).
///
/// # Errors
/// A missing time series, column or snapshot, or a drawing failure.
pub fn figures(
    dir: &Path,
    s1: &Setpoints,
    s2: &Setpoints,
    snap: f64,
) -> Result<(), ReproduceError> {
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
        MEAN_WIND,
        &[
            ("without repositioning", &sa, &a),
            ("with repositioning", &sb, &b),
        ],
    )?;
    let (p, t) = f(3);
    farm_power(&p, t, &b, &a, None)?;
    let (p, t) = f(4);
    inputs(&p, t, &b, 3)?;
    let (p, t) = f(5);
    sway(&p, t, &d, &s2.target_y)?;
    let (p, t) = f(6);
    let sc = dir.join(Run::S2Static.name()).join("field.csv");
    let sd = dir.join(Run::S2Repositioned.name()).join("field.csv");
    contours(
        &p,
        t,
        snap,
        MEAN_WIND,
        &[
            ("without repositioning", &sc, &c),
            ("with repositioning", &sd, &d),
        ],
    )?;
    let (p, t) = f(7);
    farm_power(&p, t, &d, &c, Some(DEMAND))?;
    Ok(())
}
