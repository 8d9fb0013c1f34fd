//! `realtime.csv`: one row per run.

use super::RealtimeRow;
use crate::study::StudyError;
use std::path::Path;

fn num(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        String::new()
    }
}

pub(super) fn write_csv(path: &Path, rows: &[RealtimeRow]) -> Result<(), StudyError> {
    let n = rows.first().map_or(0, |r| r.waked_after.len());
    let mut w = csv::Writer::from_path(path).map_err(|e| StudyError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    })?;
    let mut header: Vec<String> = [
        "seed",
        "change",
        "scenario",
        "farm",
        "energy_before_MWh",
        "energy_after_MWh",
        "energy_settled_MWh",
        "shortfall_before_MWh",
        "shortfall_after_MWh",
        "tracking_rms_after_MW",
        "optimisations",
        "limit_violations",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 1..=n {
        header.push(format!("waked_before_{i}"));
        header.push(format!("waked_after_{i}"));
        header.push(format!("final_target_y_{i}_m"));
    }
    let werr = |e: csv::Error| StudyError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    };
    w.write_record(&header).map_err(werr)?;
    for r in rows {
        let mut rec = vec![
            r.seed.to_string(),
            r.change.clone(),
            r.scenario.to_string(),
            r.farm.name().to_string(),
            num(r.energy_before, 4),
            num(r.energy_after, 4),
            num(r.energy_settled, 4),
            num(r.shortfall_before, 4),
            num(r.shortfall_after, 4),
            num(r.tracking_rms_after, 4),
            r.optimisations.to_string(),
            r.limit_violations.to_string(),
        ];
        for i in 0..n {
            rec.push(num(r.waked_before[i], 3));
            rec.push(num(r.waked_after[i], 3));
            rec.push(num(r.final_target_y[i], 1));
        }
        w.write_record(&rec).map_err(werr)?;
    }
    w.flush().map_err(|source| StudyError::Io {
        path: path.to_path_buf(),
        source,
    })
}
