//! The numbers of each run (the energies, the demand's shortfall, the time in a wake, the
//! optimisations, the limit violations) and the verdict on them.

use super::{Change, Farm, RealtimeOptions, RealtimeScenario};
use crate::plot::PlotError;
use crate::reproduce::run_data::RunData;
use crate::study::StudyError;
use crate::summary::Summary;
use plant_model::Layout;
use std::path::Path;

/// A run's numbers (a row of `realtime.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct RealtimeRow {
    /// Seed of the turbulence.
    pub seed: u32,
    /// The change.
    pub change: String,
    /// The scenario (`s1`, `s2`).
    pub scenario: &'static str,
    /// The farm.
    pub farm: Farm,
    /// Farm energy before the change \[MWh].
    pub energy_before: f64,
    /// From the start of the change to the end \[MWh].
    pub energy_after: f64,
    /// From the end of the change to the end \[MWh].
    pub energy_settled: f64,
    /// Scenario 2: the demand not met before the change, `int max(0, D - P) dt` \[MWh].
    pub shortfall_before: f64,
    /// Scenario 2: the same from the start of the change.
    pub shortfall_after: f64,
    /// Scenario 2: RMS of `P - D` from the start of the change \[MW].
    pub tracking_rms_after: f64,
    /// Per turbine, the share of the time before the change spent in a wake (its 1-min mean
    /// incident speed more than 5 % below the mean free stream).
    pub waked_before: Vec<f64>,
    /// The same after the change began.
    pub waked_after: Vec<f64>,
    /// Optimisations of the farm controller.
    pub optimisations: i64,
    /// Limit margins below zero (every turbine, every limit of the run's summary).
    pub limit_violations: usize,
    /// Final targets y \[m].
    pub final_target_y: Vec<f64>,
}

/// Relative energy difference below which two farms tie (5e-4): farms that hold the same
/// unyawed layout differ by this much from the times their power targets were re-dispatched.
pub const TIE: f64 = 5e-4;

/// Energy of `p` [W] over the segments ending in `a < t <= b` \[MWh] (the trapezoid rule of
/// every summary, [`farm_metrics::energy`]).
fn energy(t: &[f64], p: &[f64], a: f64, b: f64) -> f64 {
    farm_metrics::energy::between(t, p, a, b) / 3.6e9
}

/// Share of `a < t <= b` turbine `i` spent in a wake: its 1-min mean incident speed more than
/// 5 % below the mean free stream.
fn waked(d: &RunData, i: usize, a: f64, b: f64) -> Result<f64, PlotError> {
    let v = d.col(&format!("plant.turbine[{i}].wind_speed"))?;
    let free = d.col("plant.wind.mean_speed")?;
    let mut sum = 0.0;
    let mut window = std::collections::VecDeque::new();
    let (mut inside, mut count) = (0usize, 0usize);
    for k in 0..d.t.len() {
        window.push_back(v[k]);
        sum += v[k];
        if window.len() > 60 {
            sum -= window.pop_front().unwrap_or(0.0);
        }
        if d.t[k] > a && d.t[k] <= b {
            count += 1;
            if sum / (window.len() as f64) < 0.95 * free[k] {
                inside += 1;
            }
        }
    }
    Ok(if count > 0 {
        inside as f64 / count as f64
    } else {
        0.0
    })
}

pub(super) fn row(
    opts: &RealtimeOptions,
    layout: &Layout,
    seed: u32,
    change: Change,
    sc: RealtimeScenario,
    farm: Farm,
    dir: &Path,
) -> Result<RealtimeRow, StudyError> {
    let d = RunData::load(dir)?;
    let p = d.col("plant.farm.power")?;
    let (t0, t1, end) = (
        opts.change_start(),
        opts.change_start() + opts.change_duration,
        opts.stop_time,
    );
    let (shortfall_before, shortfall_after, tracking_rms_after) = match sc {
        RealtimeScenario::Demand(demand) => {
            let short: Vec<f64> = p.iter().map(|x| (demand - x).max(0.0)).collect();
            let err: Vec<f64> =
                d.t.iter()
                    .zip(p)
                    .filter(|(t, _)| **t > t0)
                    .map(|(_, x)| (x - demand) / 1e6)
                    .collect();
            let rms = (err.iter().map(|e| e * e).sum::<f64>() / err.len().max(1) as f64).sqrt();
            (
                energy(&d.t, &short, 0.0, t0),
                energy(&d.t, &short, t0, end),
                rms,
            )
        }
        RealtimeScenario::MaxWind => (f64::NAN, f64::NAN, f64::NAN),
    };
    let n = layout.len();
    let summary = Summary::read(&dir.join("summary.json"))?;
    let limit_violations = summary
        .turbines
        .iter()
        .flat_map(|t| t.worst_margins.values())
        .filter(|m| m.margin < 0.0)
        .count();
    Ok(RealtimeRow {
        seed,
        change: change.name(),
        scenario: sc.name(),
        farm,
        energy_before: energy(&d.t, p, 0.0, t0),
        energy_after: energy(&d.t, p, t0, end),
        energy_settled: energy(&d.t, p, t1, end),
        shortfall_before,
        shortfall_after,
        tracking_rms_after,
        waked_before: (1..=n)
            .map(|i| waked(&d, i, 0.0, t0))
            .collect::<Result<_, _>>()?,
        waked_after: (1..=n)
            .map(|i| waked(&d, i, t0, end))
            .collect::<Result<_, _>>()?,
        optimisations: d
            .col("farm.reoptimisations")?
            .last()
            .copied()
            .unwrap_or(0.0) as i64,
        limit_violations,
        final_target_y: (1..=n)
            .map(|i| {
                d.col(&format!("farm.turbine[{i}].target_y"))
                    .map(|c| c.last().copied().unwrap_or(f64::NAN))
            })
            .collect::<Result<_, _>>()?,
    })
}

/// The cases where the re-optimising farm made less energy after the change began than the
/// static or the one-shot farm, by more than [`TIE`].
pub fn verdict(rows: &[RealtimeRow]) -> Vec<String> {
    let mut out = Vec::new();
    for r in rows.iter().filter(|r| r.farm == Farm::Reoptimising) {
        for other in rows.iter().filter(|o| {
            o.farm != Farm::Reoptimising
                && o.seed == r.seed
                && o.change == r.change
                && o.scenario == r.scenario
        }) {
            if r.energy_after < other.energy_after * (1.0 - TIE) {
                out.push(format!(
                    "seed {}, {}, {}: re-optimising {:.4} MWh < {} {:.4} MWh after the change",
                    r.seed,
                    r.change,
                    r.scenario,
                    r.energy_after,
                    other.farm.name(),
                    other.energy_after
                ));
            }
        }
    }
    out
}
