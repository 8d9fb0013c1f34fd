//! `orchestrator plot DIR`: PNG figures from `DIR/timeseries.csv` — platform positions, inflow,
//! power and control inputs — one line per recorded variable, in display units (deg, MW, kN m).

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A loaded time-series CSV.
#[derive(Debug, Clone)]
pub struct Series {
    /// Column names without units (first: time).
    pub names: Vec<String>,
    /// Units from the header (`None` when absent).
    pub units: Vec<Option<String>>,
    /// Columns of values.
    pub columns: Vec<Vec<f64>>,
}

impl Series {
    /// Reads a CSV written by the recorder (any CSV with a header row and numeric cells).
    ///
    /// # Errors
    /// Unreadable file or malformed rows (with the line number).
    pub fn read(path: &Path) -> Result<Self, PlotError> {
        let file = std::fs::File::open(path).map_err(|e| PlotError::io(path, e))?;
        let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(file);
        let csv_err = |e: csv::Error| PlotError::Csv {
            path: path.to_path_buf(),
            source: e,
        };
        let header = reader.headers().map_err(csv_err)?.clone();
        if header.is_empty() {
            return Err(PlotError::Malformed {
                path: path.to_path_buf(),
                line: 1,
                message: "empty file".into(),
            });
        }
        let mut names = Vec::new();
        let mut units = Vec::new();
        for h in &header {
            let (name, unit) = split_unit(h.trim());
            names.push(name.to_string());
            units.push(unit.map(str::to_string));
        }
        let mut columns = vec![Vec::new(); names.len()];
        let mut record = csv::StringRecord::new();
        while reader.read_record(&mut record).map_err(csv_err)? {
            let line = record.position().map_or(0, |p| p.line());
            if record.len() != names.len() {
                return Err(PlotError::Malformed {
                    path: path.to_path_buf(),
                    line,
                    message: format!("{} fields, header has {}", record.len(), names.len()),
                });
            }
            for (c, v) in columns.iter_mut().zip(&record) {
                c.push(v.trim().parse::<f64>().map_err(|e| PlotError::Malformed {
                    path: path.to_path_buf(),
                    line,
                    message: format!("'{v}': {e}"),
                })?);
            }
        }
        Ok(Self {
            names,
            units,
            columns,
        })
    }

    /// The values of the column named `name` (without its unit).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|c| self.columns[c].as_slice())
    }
}

/// Splits a header cell `name [unit]` into the name and the unit.
pub fn split_unit(cell: &str) -> (&str, Option<&str>) {
    match cell.rsplit_once(" [") {
        Some((n, u)) if u.ends_with(']') => (n, Some(&u[..u.len() - 1])),
        _ => (cell, None),
    }
}

/// Errors of reading a time series or drawing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A file that cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Text that is not CSV.
    #[error("{}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// Why (with the line).
        #[source]
        source: csv::Error,
    },
    /// A row that does not fit the header, or a cell that is not a number.
    #[error("{}:{line}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A column that a figure needs is missing.
    #[error("{}: time series has no column '{column}'", path.display())]
    MissingColumn {
        /// The time series.
        path: PathBuf,
        /// The column's name (without its unit).
        column: String,
    },
    /// The drawing backend failed.
    #[error("{}: {message}", path.display())]
    Draw {
        /// The figure.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

impl PlotError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A drawing error on the figure `path`.
    pub fn draw(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> Self + '_ {
        move |e| Self::Draw {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

fn display(unit: Option<&str>) -> (f64, &'static str) {
    match unit {
        Some("rad") => (180.0 / std::f64::consts::PI, "deg"),
        Some("rad/s") => (plant_model::reference::RAD_S_IN_RPM, "rpm"),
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
) -> Result<Option<PathBuf>, PlotError> {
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
    let err = PlotError::draw(&path);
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
    drop(err);
    Ok(Some(path))
}

/// Writes the figures of `dir/timeseries.csv` into `dir` and returns their paths.
///
/// # Errors
/// Unreadable CSV or a drawing failure.
pub fn plot_dir(dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_names_and_units_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        std::fs::write(
            &path,
            "time [s],\"a,b [m]\",\"q\"\"x\"\n0,1.5,-2\n1,NaN,3e-7\n",
        )
        .unwrap();
        let s = Series::read(&path).unwrap();
        assert_eq!(s.names, ["time", "a,b", "q\"x"]);
        assert_eq!(
            s.units,
            [Some("s".to_string()), Some("m".to_string()), None]
        );
        assert_eq!(s.column("a,b").unwrap()[0], 1.5);
        assert!(s.column("a,b").unwrap()[1].is_nan());
        assert_eq!(s.column("q\"x").unwrap(), [-2.0, 3e-7]);
        std::fs::write(&path, "time [s],y\n0,1\n1\n").unwrap();
        let e = Series::read(&path).unwrap_err().to_string();
        assert!(e.ends_with("t.csv:3: 1 fields, header has 2"), "{e}");
    }
}
