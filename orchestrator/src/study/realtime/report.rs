//! `REALTIME.md`: the tables of the energies per scenario, change and farm, the verdict and
//! the list of the figures.

use super::{Farm, RealtimeOptions, RealtimeRow, RealtimeScenario, TIE};
use crate::study::StudyError;
use plant_model::Layout;
use std::fmt::Write as _;
use std::path::Path;

/// Mean of a column over the rows selected.
fn mean(rows: &[&RealtimeRow], f: impl Fn(&RealtimeRow) -> f64) -> f64 {
    rows.iter().map(|r| f(r)).sum::<f64>() / rows.len().max(1) as f64
}

pub(super) fn write_markdown(
    path: &Path,
    opts: &RealtimeOptions,
    layout: &Layout,
    rows: &[RealtimeRow],
    shortfalls: &[String],
) -> Result<(), StudyError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The wind farm controller in the loop: realtime study\n"
    );
    let _ = writeln!(
        s,
        "{} turbines; Von Karman wind {} m/s (TI {}, L = {} m), seeds {:?}; runs of {} s; the mean \
         wind changes from t = {} s over {} s. Written by `orchestrator study --realtime --out \
         DIR`; `DIR/runs/` holds every run with its scenario.\n",
        layout.len(),
        opts.mean_wind,
        opts.turbulence_intensity,
        opts.length_scale,
        opts.seeds,
        opts.stop_time,
        opts.change_start(),
        opts.change_duration
    );
    let _ = writeln!(
        s,
        "Farms: **static** (`reposition = false`: unyawed, power targets dispatched), **one-shot** \
         (`reoptimise = false`: the start-up layout for the whole run, the paper's wind farm \
         controller), **re-optimising** (the default). Energy in MWh before the change \
         (0 - {0:.0} s), after it began ({0:.0} - {1:.0} s) and after it ended ({2:.0} - {1:.0} s); \
         scenario 2 also the demand's shortfall after the change began. Means over the seeds; \
         the rows of every seed are in `realtime.csv`.\n",
        opts.change_start(),
        opts.stop_time,
        opts.change_start() + opts.change_duration
    );
    for sc in &opts.scenarios {
        let _ = writeln!(
            s,
            "## Scenario {}{}\n",
            &sc.name()[1..],
            match sc {
                RealtimeScenario::MaxWind => ": the most wind".to_string(),
                RealtimeScenario::Demand(d) => format!(": a demand of {:.1} MW", d / 1e6),
            }
        );
        let _ = writeln!(
            s,
            "| change | farm | before | after | after the change ended | vs the best other, after | shortfall after | optimisations | time in a wake after (per turbine) | limit violations |"
        );
        let _ = writeln!(
            s,
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for change in &opts.changes {
            let sel = |f: Farm| -> Vec<&RealtimeRow> {
                rows.iter()
                    .filter(|r| r.farm == f && r.change == change.name() && r.scenario == sc.name())
                    .collect()
            };
            let best_other = mean(&sel(Farm::Static), |r| r.energy_after)
                .max(mean(&sel(Farm::OneShot), |r| r.energy_after));
            for farm in Farm::ALL {
                let r = sel(farm);
                let after = mean(&r, |r| r.energy_after);
                let n = layout.len();
                let waked: Vec<String> = (0..n)
                    .map(|i| format!("{:.0} %", 100.0 * mean(&r, |r| r.waked_after[i])))
                    .collect();
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.4} | {}{:.4}{} | {:.4} | {} | {} | {:.1} | {} | {} |",
                    change.text(opts.mean_wind),
                    farm.name(),
                    mean(&r, |r| r.energy_before),
                    if farm == Farm::Reoptimising { "**" } else { "" },
                    after,
                    if farm == Farm::Reoptimising { "**" } else { "" },
                    mean(&r, |r| r.energy_settled),
                    if farm == Farm::Reoptimising {
                        format!("{:+.2} %", 100.0 * (after / best_other - 1.0))
                    } else {
                        String::new()
                    },
                    match sc {
                        RealtimeScenario::Demand(_) =>
                            format!("{:.3}", mean(&r, |r| r.shortfall_after)),
                        RealtimeScenario::MaxWind => String::new(),
                    },
                    mean(&r, |r| r.optimisations as f64),
                    waked.join(", "),
                    r.iter().map(|r| r.limit_violations).sum::<usize>(),
                );
            }
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Verdict\n");
    if shortfalls.is_empty() {
        let _ = writeln!(
            s,
            "In every run (each seed, change and scenario) the re-optimising farm made at least as \
             much energy after the change began as the static farm and the one-shot layout \
             (ties within {:.2} %: farms holding the same unyawed layout differ by that much).\n",
            100.0 * TIE
        );
    } else {
        let _ = writeln!(
            s,
            "The re-optimising farm made less energy than another farm in:\n"
        );
        for l in shortfalls {
            let _ = writeln!(s, "- {l}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Figures (seed {})\n", opts.seeds[0]);
    let _ = writeln!(s, "![headline](headline.png)\n");
    for change in &opts.changes {
        for sc in &opts.scenarios {
            let _ = writeln!(
                s,
                "- {}, scenario {}: [sway and targets](sway_{}_{}.png), [farm power](power_{}_{}.png)",
                change.text(opts.mean_wind),
                &sc.name()[1..],
                change.name(),
                sc.name(),
                change.name(),
                sc.name()
            );
        }
        let _ = writeln!(
            s,
            "- {}: contours [before](contours_before_{}.png) and [after](contours_after_{}.png)",
            change.text(opts.mean_wind),
            change.name(),
            change.name()
        );
    }
    std::fs::write(path, s).map_err(crate::study::io(path))
}
