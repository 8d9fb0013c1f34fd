//! `REPORT.md`: the template `docs/report_template.md` (embedded in the binary) with its
//! placeholders filled from the computed numbers, so that no number in the prose can drift from
//! the table.
//!
//! A placeholder is `{{name}}` or `{{name:N}}` (a number with N decimals; 2 by default):
//!
//! * `table`, `margins`, `figures`: the comparison table, the worst Table 1 margins and the
//!   figure list;
//! * `paper.Q`, `fowfsim.Q`, `paper_preset.Q`: quantity `Q` of a column of the table (the
//!   paper's value, or a preset's: every row of [`ROWS`] and [`REPORT_ONLY`], and the steady
//!   static farm of [`super::metrics::steady_values`]); `-` when the column has no value, `not
//!   reached` when the value is not finite;
//! * the study's inputs: `out`, `stop_time`, `mean_wind`, `turbulence_intensity`,
//!   `length_scale`, `delay_t3`, `band`, `demand_mw`, `warm_up`, `headroom_pct`,
//!   `generator_speed_rpm`, `paper_induction`, `paper_ct`, `yaw_rate_limit` (deg/s, the
//!   controller FMU's).
//!
//! An unknown placeholder is an error (a unit test renders the template).

use super::figures::FIGURES;
use super::metrics::{Metrics, REPORT_ONLY, ROWS};
use super::{DELAY_T3, DEMAND, LENGTH_SCALE, MEAN_WIND, ReproduceError, TURBULENCE_INTENSITY};
use super::{WARM_UP, io};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The report's text with placeholders.
pub const TEMPLATE: &str = include_str!("../../../docs/report_template.md");

/// The columns of the table: (placeholder prefix and CSV column, preset name).
const PRESET_COLUMNS: [(&str, &str); 4] = [
    ("fowfsim", "fowfsim"),
    ("paper_preset", "paper"),
    ("fowfsim_reduced", "fowfsim-reduced"),
    ("paper_preset_reduced", "paper-reduced"),
];

/// What fills one placeholder.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number (formatted with the placeholder's decimals).
    Number(f64),
    /// Text inserted as it is.
    Text(String),
    /// A quantity the study did not compute (its preset did not run).
    Missing,
}

/// A placeholder that the context does not define.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TemplateError {
    /// No such name.
    #[error("report template: unknown placeholder '{{{{{0}}}}}'")]
    Unknown(String),
    /// A `{{` without `}}`.
    #[error("report template: unclosed placeholder at byte {0}")]
    Unclosed(usize),
    /// A format that is not a number of decimals, or decimals asked of text.
    #[error("report template: bad format in '{{{{{0}}}}}'")]
    Format(String),
}

/// The inputs of a report besides the metrics.
#[derive(Debug, Clone)]
pub struct ReportInputs<'a> {
    /// The output folder, as given on the command line.
    pub out: &'a Path,
    /// Simulated time of every run \[s].
    pub stop_time: f64,
    /// The controllers' yaw rate limit [deg/s] (the controller FMU's default).
    pub yaw_rate_limit: f64,
}

/// Writes `REPORT.md`.
///
/// # Errors
/// I/O, or a template that does not fit the context.
pub fn write_report(
    path: &Path,
    inputs: &ReportInputs<'_>,
    results: &[(String, Metrics)],
) -> Result<(), ReproduceError> {
    let text = render(TEMPLATE, &context(inputs, results))?;
    std::fs::write(path, text).map_err(io(path))
}

/// Every placeholder's value.
pub fn context(inputs: &ReportInputs<'_>, results: &[(String, Metrics)]) -> BTreeMap<String, Cell> {
    let mut c = BTreeMap::new();
    let preset = |name: &str| results.iter().find(|(n, _)| n == name).map(|(_, m)| m);
    for (q, _, paper) in ROWS.iter().chain(&REPORT_ONLY) {
        c.insert(format!("paper.{q}"), Cell::Number(*paper));
    }
    for (column, name) in PRESET_COLUMNS {
        // Every quantity any preset computed, so that a preset that did not run shows '-'.
        for (q, _) in results.iter().flat_map(|(_, m)| &m.values) {
            let v = preset(name).and_then(|m| m.get(q));
            c.insert(
                format!("{column}.{q}"),
                v.map_or(Cell::Missing, Cell::Number),
            );
        }
    }
    let text = |s: String| Cell::Text(s);
    c.insert("out".into(), text(inputs.out.display().to_string()));
    c.insert("table".into(), text(table(results)));
    c.insert("margins".into(), text(margins(results)));
    c.insert("figures".into(), text(figures(results)));
    let power = layout_control::objective::PowerModel::default();
    let episode_a = layout_control::Episode::paper(
        plant_model::Layout::paper_1x3(),
        plant_model::FarmParams::default(),
    )
    .axial_induction;
    let rpm = plant_model::reference::RAD_S_IN_RPM;
    let gear_ratio = plant_model::TurbineType::nrel_5mw_oc4()
        .drivetrain
        .gear_ratio;
    let generator_rpm =
        layout_control::calibrate::SteadyRegulator::default().rotor_speed * gear_ratio * rpm;
    for (k, v) in [
        ("stop_time", inputs.stop_time),
        ("mean_wind", MEAN_WIND),
        ("turbulence_intensity", TURBULENCE_INTENSITY),
        ("length_scale", LENGTH_SCALE),
        ("delay_t3", DELAY_T3),
        ("band", farm_metrics::ARRIVAL_BAND),
        ("demand_mw", DEMAND / 1e6),
        ("warm_up", WARM_UP),
        ("headroom_pct", 100.0 * power.headroom),
        ("generator_speed_rpm", generator_rpm),
        ("paper_induction", episode_a),
        ("paper_ct", 4.0 * episode_a * (1.0 - episode_a)),
        ("yaw_rate_limit", inputs.yaw_rate_limit),
    ] {
        c.insert(k.into(), Cell::Number(v));
    }
    c
}

/// Fills the placeholders of `template` from `context`.
///
/// # Errors
/// An unknown or unclosed placeholder, or a bad format.
pub fn render(template: &str, context: &BTreeMap<String, Cell>) -> Result<String, TemplateError> {
    let mut out = String::with_capacity(template.len() + 4096);
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let close = after
            .find("}}")
            .ok_or(TemplateError::Unclosed(template.len() - rest.len() + open))?;
        let spec = &after[..close];
        let (name, decimals) = match spec.split_once(':') {
            Some((n, d)) => (
                n,
                Some(
                    d.parse::<usize>()
                        .map_err(|_| TemplateError::Format(spec.into()))?,
                ),
            ),
            None => (spec, None),
        };
        match context.get(name) {
            None => return Err(TemplateError::Unknown(name.into())),
            Some(Cell::Text(_)) if decimals.is_some() => {
                return Err(TemplateError::Format(spec.into()));
            }
            Some(Cell::Text(t)) => out.push_str(t),
            Some(Cell::Missing) => out.push('-'),
            Some(Cell::Number(v)) => out.push_str(&number(*v, decimals.unwrap_or(2))),
        }
        rest = &after[close + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// A number of the report: `decimals` decimals, "not reached" when not finite.
fn number(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "not reached".into()
    }
}

/// The comparison table (the rows of `paper_comparison.csv` and the report-only ones).
fn table(results: &[(String, Metrics)]) -> String {
    let mut s = String::from(
        "| quantity | unit | paper | fowfsim | paper preset | fowfsim, reduced model | paper preset, reduced model |\n| --- | --- | ---: | ---: | ---: | ---: | ---: |\n",
    );
    let get = |p: &str, q: &str| {
        results
            .iter()
            .find(|(n, _)| n == p)
            .and_then(|(_, m)| m.get(q))
            .map_or("-".to_string(), |v| number(v, 2))
    };
    for (q, unit, paper) in ROWS.iter().chain(&REPORT_ONLY) {
        let paper = if paper.is_finite() {
            number(*paper, 2)
        } else {
            "-".into()
        };
        let cells: Vec<String> = PRESET_COLUMNS.iter().map(|(_, p)| get(p, q)).collect();
        let _ = writeln!(s, "| {q} | {unit} | {paper} | {} |", cells.join(" | "));
    }
    s.trim_end().to_string()
}

/// The worst Table 1 margin, generator-speed margin and peak power of each preset.
fn margins(results: &[(String, Metrics)]) -> String {
    results
        .iter()
        .map(|(name, m)| {
            format!(
                "`{name}`, all four runs: worst Table 1 margin of any control input {:.4} ({}); \
                 worst generator-speed margin {:.1} rpm ({}; negative: outside the range); \
                 peak electrical power {:.3} MW ({}; rated {:.0} MW).",
                m.worst_input_margin,
                m.worst_input,
                m.worst_speed_margin,
                m.worst_speed,
                m.peak_power,
                m.peak_power_at,
                plant_model::TurbineType::nrel_5mw_oc4()
                    .operation
                    .rated_power
                    / 1e6
            )
        })
        .collect::<Vec<_>>()
        .join("\n\n")
}

/// The figures of each preset.
fn figures(results: &[(String, Metrics)]) -> String {
    let mut s = String::new();
    for (name, _) in results {
        let _ = writeln!(s, "### preset `{name}`\n");
        for (file, caption) in FIGURES {
            let _ = writeln!(s, "![{caption}]({name}/{file})\n");
        }
    }
    s.trim_end().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(values: &[(&str, f64)]) -> Metrics {
        Metrics {
            values: values.iter().map(|(q, v)| (q.to_string(), *v)).collect(),
            worst_input_margin: 0.0,
            worst_input: "s1_static: turbine 2 pitch <= 0 deg".into(),
            worst_speed_margin: 1.5,
            worst_speed: "s1_static: turbine 1 generator speed within 669.3..1173.7 rpm".into(),
            peak_power: 5.0,
            peak_power_at: "s1_static: turbine 1".into(),
        }
    }

    #[test]
    fn placeholders_are_filled_and_unknown_ones_refused() {
        let c = BTreeMap::from([
            ("a".to_string(), Cell::Number(1.23456)),
            ("t".to_string(), Cell::Text("x|y".into())),
            ("m".to_string(), Cell::Missing),
            ("n".to_string(), Cell::Number(f64::NAN)),
        ]);
        assert_eq!(
            render("{{a}} {{a:0}} {{a:3}} {{t}} {{m}} {{n:1}}.", &c).unwrap(),
            "1.23 1 1.235 x|y - not reached."
        );
        assert_eq!(render("{{b}}", &c), Err(TemplateError::Unknown("b".into())));
        assert_eq!(render("x {{a", &c), Err(TemplateError::Unclosed(2)));
        assert!(matches!(
            render("{{a:x}}", &c),
            Err(TemplateError::Format(_))
        ));
        assert!(matches!(
            render("{{t:1}}", &c),
            Err(TemplateError::Format(_))
        ));
    }

    #[test]
    fn the_template_renders_with_one_preset_or_both() {
        let inputs = ReportInputs {
            out: Path::new("out/reproduce"),
            stop_time: 3600.0,
            yaw_rate_limit: 0.3,
        };
        let mut values: Vec<(&str, f64)> = ROWS
            .iter()
            .chain(&REPORT_ONLY)
            .map(|(q, _, _)| (*q, 1.0))
            .collect();
        let steady = [
            "steady_power_1",
            "steady_power_2",
            "steady_power_3",
            "steady_wind_speed_1",
            "steady_wind_speed_2",
            "steady_wind_speed_3",
            "steady_ct_1",
            "steady_ct_2",
            "steady_ct_3",
            "episode_induction",
            "s2_paper_layout_yaw2",
            "s2_paper_layout_supplied",
            "s2_our_yaw2",
            "s2_our_supplied",
            "s2_needed",
        ];
        values.extend(steady.iter().map(|q| (*q, 0.5)));
        let both = [
            ("fowfsim".to_string(), metrics(&values)),
            ("paper".to_string(), metrics(&values)),
        ];
        let text = render(TEMPLATE, &context(&inputs, &both)).unwrap();
        assert!(text.starts_with("# Reproduction of the paper's 1x3 case study\n"));
        assert!(text.contains("`orchestrator reproduce --out out/reproduce`"));
        assert!(text.contains("| s1_energy_gain | % | 25.05 | 1.00 | 1.00 |"));
        assert!(text.contains("| s2_tracking_error | % | - | 1.00 | 1.00 |"));
        let prose = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(prose.contains("the paper's (5, 3, 3) MW"));
        assert!(prose.contains("the 0.3 deg/s yaw rate limit"));
        assert!(prose.contains("a = 0.3 (Ct 0.84)"));
        assert!(text.contains("![Fig. 8: scenario 1 sway positions](paper/fig08_s1_sway.png)"));
        assert!(!text.contains("{{"));
        let one = [("paper".to_string(), metrics(&values))];
        let text = render(TEMPLATE, &context(&inputs, &one)).unwrap();
        assert!(text.contains("| s1_energy_gain | % | 25.05 | - | 1.00 |"));
        let prose = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(prose.contains("gains only - % of energy"));
    }
}
