//! A run's time series read back from its `timeseries.csv`, by column name.

use crate::plot::{PlotError, Series};
use std::path::{Path, PathBuf};

/// Columns of a run's time series.
pub struct RunData {
    path: PathBuf,
    /// Times \[s].
    pub t: Vec<f64>,
    cols: Series,
}

impl RunData {
    /// Reads `dir/timeseries.csv`.
    ///
    /// # Errors
    /// An unreadable or malformed file.
    pub fn load(dir: &Path) -> Result<Self, PlotError> {
        let path = dir.join("timeseries.csv");
        let cols = Series::read(&path)?;
        Ok(Self {
            path,
            t: cols.columns[0].clone(),
            cols,
        })
    }
    /// A column by name (without its unit).
    ///
    /// # Errors
    /// No such column.
    pub fn col(&self, name: &str) -> Result<&[f64], PlotError> {
        self.cols
            .column(name)
            .ok_or_else(|| PlotError::MissingColumn {
                path: self.path.clone(),
                column: name.to_string(),
            })
    }
    /// Mean of a column over `t >= from`.
    ///
    /// # Errors
    /// No such column.
    pub fn mean_from(&self, name: &str, from: f64) -> Result<f64, PlotError> {
        let c = self.col(name)?;
        let (s, n) = self
            .t
            .iter()
            .zip(c)
            .filter(|(t, _)| **t >= from)
            .fold((0.0, 0usize), |a, (_, v)| (a.0 + v, a.1 + 1));
        Ok(if n > 0 { s / n as f64 } else { f64::NAN })
    }
    /// Energy of a column (trapezoid) [J for W].
    ///
    /// # Errors
    /// No such column.
    pub fn integral(&self, name: &str) -> Result<f64, PlotError> {
        Ok(farm_metrics::energy::total(&self.t, self.col(name)?))
    }
}
