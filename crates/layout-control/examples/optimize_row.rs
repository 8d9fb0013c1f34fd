//! The wind farm controller on the paper's 1x3 row: scenario 1 (maximise the rotor-normal wind)
//! by pattern search over 2000-s episodes of the farm model; prints the yaws, the equilibrium
//! positions that become the turbines' targets, and the search's effort.
//!
//! `cargo run --release -p layout-control --example optimize_row`

use layout_control::{Episode, Objective, PatternSearch};
use plant_model::Layout;
use plant_model::farm::FarmParams;

fn main() -> Result<(), layout_control::LayoutError> {
    let episode = Episode::paper(Layout::paper_1x3(), FarmParams::default());
    let result = PatternSearch::default().run(&episode, &Objective::MaxWind, &[0.0; 3])?;
    for (i, (yaw, p)) in result
        .best
        .yaw
        .iter()
        .zip(&result.best.position)
        .enumerate()
    {
        println!(
            "turbine {}: yaw {:6.2} deg -> target ({:.1}, {:.1}) m",
            i + 1,
            yaw.to_degrees(),
            p[0],
            p[1]
        );
    }
    println!(
        "sum of rotor-normal winds {:.3} m/s after {} episodes in {} polls",
        -result.cost, result.episodes, result.iterations
    );
    Ok(())
}
