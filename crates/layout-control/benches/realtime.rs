//! One re-optimisation of the farm controller in the loop ([`layout_control::realtime`]), on
//! one core, steady method: the cold start-up optimisation at 14 m/s along x, then the warm
//! re-optimisation after the wind turned to 8 deg, for the paper's 1x3 and a 10x10 grid
//! (7 D spacing; opportunistic sweeps, a budget of 20 sweeps). The ratio warm / cold is measured in the same process.
//! Bars (issue 13): 1x3 within 0.5 s, 10x10 within 10 s.
//!
//! `cargo bench -p layout-control --bench realtime`

use layout_control::realtime::{Measurement, RealtimeFarmController, RealtimeSettings};
use layout_control::{Episode, Method, Objective, PatternSearch};
use plant_model::farm::FarmParams;
use plant_model::{GridLayout, Layout};
use std::time::Instant;

fn measurements(c: &RealtimeFarmController, direction: f64) -> Vec<Measurement> {
    c.targets()
        .iter()
        .map(|p| Measurement {
            position: *p,
            wind_speed: 14.0,
            wind_direction: direction,
        })
        .collect()
}

fn run(name: &str, layout: Layout, complete_poll: bool, max_episodes: usize) {
    let mut episode = Episode::paper(layout, FarmParams::default());
    episode.method = Method::Steady;
    let search = PatternSearch {
        threads: 1,
        complete_poll,
        max_episodes,
        ..PatternSearch::default()
    };
    let settings = RealtimeSettings {
        optimise_window: 0.0,
        ..RealtimeSettings::default()
    };
    let mut c = RealtimeFarmController::new(episode, search, Objective::MaxWind, settings).unwrap();
    let t0 = Instant::now();
    let cold = c.step(0.0, &measurements(&c, 0.0)).unwrap().unwrap();
    let cold_wall = t0.elapsed().as_secs_f64();
    // Hold 0 deg for the 10-min window, then turn to 8 deg until the trigger fires.
    for k in 1..600 {
        c.step(k as f64, &measurements(&c, 0.0)).unwrap();
    }
    let mut k = 600;
    let (warm, warm_wall) = loop {
        let m = measurements(&c, 8f64.to_radians());
        let t0 = Instant::now();
        if let Some(r) = c.step(k as f64, &m).unwrap() {
            break (r, t0.elapsed().as_secs_f64());
        }
        k += 1;
    };
    println!(
        "{name}: cold {cold_wall:.3} s ({} episodes, sum V_perp {:.2} m/s); warm re-optimisation at t = {} s for {:.1} deg: {warm_wall:.3} s ({} episodes, sum V_perp {:.2} m/s, {} stage(s)); warm/cold {:.2}",
        cold.episodes,
        cold.cost,
        warm.time,
        warm.direction.to_degrees(),
        warm.episodes,
        warm.cost,
        warm.stages,
        warm_wall / cold_wall
    );
}

fn main() {
    run("1x3", Layout::paper_1x3(), true, 200);
    let grid = Layout::grid(&GridLayout {
        rows: 10,
        columns: 10,
        spacing_x: 882.0,
        spacing_y: 882.0,
        initial_offset_x: 0.0,
        initial_offset_y: 0.0,
    })
    .unwrap();
    // 20 sweeps of the 100 yaws.
    run("10x10", grid, false, 4000);
}
