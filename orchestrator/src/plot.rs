//! `orchestrator plot DIR`: PNG figures from `DIR/timeseries.csv` — platform positions, inflow,
//! power and control inputs — one line per recorded variable, in display units (deg, MW, kN m).

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A loaded time-series CSV.
pub struct Series {
    /// Column names without units (first: time).
    pub names: Vec<String>,
    /// Units from the header (`None` when absent).
    pub units: Vec<Option<String>>,
    /// Columns of values.
    pub columns: Vec<Vec<f64>>,
}

impl Series {
    /// Reads a CSV written by the recorder.
    ///
    /// # Errors
    /// Unreadable file or malformed rows (with the line number).
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut lines = text.lines();
        let header = lines
            .next()
            .ok_or_else(|| format!("{}: empty file", path.display()))?;
        let mut names = Vec::new();
        let mut units = Vec::new();
        for h in header.split(',') {
            let h = h.trim().trim_matches('"');
            match h.rsplit_once(" [") {
                Some((n, u)) => {
                    names.push(n.to_string());
                    units.push(Some(u.trim_end_matches(']').to_string()));
                }
                None => {
                    names.push(h.to_string());
                    units.push(None);
                }
            }
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (i, l) in lines.enumerate() {
            let vals: Vec<&str> = l.split(',').collect();
            if vals.len() != names.len() {
                return Err(format!(
                    "{}:{}: {} fields, header has {}",
                    path.display(),
                    i + 2,
                    vals.len(),
                    names.len()
                ));
            }
            for (c, v) in columns.iter_mut().zip(vals) {
                c.push(
                    v.trim()
                        .parse::<f64>()
                        .map_err(|e| format!("{}:{}: '{v}': {e}", path.display(), i + 2))?,
                );
            }
        }
        Ok(Self {
            names,
            units,
            columns,
        })
    }
}

fn display(unit: Option<&str>) -> (f64, &'static str) {
    match unit {
        Some("rad") => (180.0 / std::f64::consts::PI, "deg"),
        Some("rad/s") => (60.0 / std::f64::consts::TAU, "rpm"),
        Some("W") => (1e-6, "MW"),
        Some("N.m") => (1e-3, "kN m"),
        Some("N") => (1e-3, "kN"),
        Some("m") => (1.0, "m"),
        Some("m/s") => (1.0, "m/s"),
        _ => (1.0, ""),
    }
}

/// One figure: the columns whose names end with one of `suffixes`.
fn figure(
    s: &Series,
    out: &Path,
    title: &str,
    suffixes: &[&str],
) -> Result<Option<PathBuf>, String> {
    let cols: Vec<usize> = (1..s.names.len())
        .filter(|c| suffixes.iter().any(|x| s.names[*c].ends_with(x)))
        .collect();
    if cols.is_empty() || s.columns[0].len() < 2 {
        return Ok(None);
    }
    let t = &s.columns[0];
    let (factor, unit) = display(s.units[cols[0]].as_deref());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in &cols {
        for v in &s.columns[*c] {
            lo = lo.min(v * factor);
            hi = hi.max(v * factor);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return Ok(None);
    }
    let pad = ((hi - lo) * 0.05).max(1e-3);
    let path = out.join(format!("{}.png", title.to_lowercase().replace(' ', "_")));
    let root = BitMapBackend::new(&path, (1200, 600)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 28))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(t[0]..t[t.len() - 1], (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(if unit.is_empty() {
            "-".to_string()
        } else {
            unit.to_string()
        })
        .draw()
        .map_err(|e| err(&e))?;
    for (k, c) in cols.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let data: Vec<(f64, f64)> = t
            .iter()
            .zip(&s.columns[*c])
            .map(|(a, b)| (*a, b * factor))
            .collect();
        chart
            .draw_series(LineSeries::new(data, color.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(s.names[*c].clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    drop(chart);
    drop(root);
    Ok(Some(path))
}

/// Writes the figures of `dir/timeseries.csv` into `dir` and returns their paths.
///
/// # Errors
/// Unreadable CSV or a drawing failure.
pub fn plot_dir(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let s = Series::read(&dir.join("timeseries.csv"))?;
    let mut written = Vec::new();
    for (title, suffixes) in [
        ("Sway positions", &[".y"][..]),
        ("Surge positions", &[".x"][..]),
        ("Inflow", &[".wind_speed", ".wind_normal"][..]),
        ("Power", &[".power"][..]),
        ("Pitch", &[".pitch"][..]),
        ("Yaw", &[".yaw"][..]),
        ("Generator torque", &[".generator_torque"][..]),
    ] {
        if let Some(p) = figure(&s, dir, title, suffixes)? {
            written.push(p);
        }
    }
    Ok(written)
}
