//! The scenario-1 optimisation of the paper's 1x3 farm (2000 s episodes in axial-induction mode,
//! a = 0.3, constant 14 m/s, GPS with the default settings and a 200-episode budget) on one core,
//! against the same search on all cores. Bar (docs/validation.md §4.3): <= 5 s on one core.
//!
//! `cargo bench -p layout-control --bench optimize`

use layout_control::{Episode, Objective, PatternSearch};
use plant_model::Layout;
use plant_model::farm::FarmParams;
use std::time::Instant;

fn main() {
    let episode = Episode::paper(Layout::paper_1x3(), FarmParams::default());
    let mut one = 0.0;
    for threads in [1, 0] {
        let gps = PatternSearch {
            threads,
            ..PatternSearch::default()
        };
        let t0 = Instant::now();
        let r = gps.run(&episode, &Objective::MaxWind, &[0.0; 3]).unwrap();
        let wall = t0.elapsed().as_secs_f64();
        if threads == 1 {
            one = wall;
        }
        let yaw: Vec<String> = r
            .best
            .yaw
            .iter()
            .map(|g| format!("{:.2}", g.to_degrees()))
            .collect();
        let y: Vec<String> = r
            .best
            .position
            .iter()
            .map(|p| format!("{:.1}", p[1]))
            .collect();
        println!(
            "{}: {:.2} s, {} episodes, {} polls, yaw [{}] deg, y [{}] m, sum V_perp {:.3} m/s{}",
            if threads == 1 {
                "1 thread "
            } else {
                "all cores"
            },
            wall,
            r.episodes,
            r.iterations,
            yaw.join(", "),
            y.join(", "),
            -r.cost,
            if threads == 1 {
                String::new()
            } else {
                format!(" (speed-up {:.2}x)", one / wall)
            }
        );
    }
}
