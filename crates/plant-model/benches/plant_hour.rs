//! One simulated hour of the paper's 1x3 farm and of a 10x10 farm in axial-induction mode
//! (RK4, dt = 0.5 s, communication step 1 s, constant 14 m/s with the wakes initialised steady).
//!
//! Reports the median wall time of repeated runs, the real-time factor, and the ratio against a
//! baseline run in the same process: the same model with pair culling switched off (every
//! upstream wake sampled for every rotor).
//!
//! `cargo bench -p plant-model --bench plant_hour` (set `PLANT_BENCH_QUICK=1` for one repeat).

use plant_model::aero::CpCtTable;
use plant_model::farm::{FarmModel, FarmParams};
use plant_model::wind::{VonKarmanParams, WindField};
use plant_model::{GridLayout, Layout};
use std::sync::Arc;
use std::time::Instant;

fn hour(layout: &Layout, wind: &WindField, culling: bool) -> f64 {
    let mut m = FarmModel::new(
        layout,
        FarmParams::default(),
        wind.clone(),
        Arc::new(CpCtTable::fowfsim()),
    )
    .expect("model");
    m.set_pair_culling(culling);
    m.initialize(0.0).expect("init");
    let t0 = Instant::now();
    for k in 0..3600 {
        m.step(k as f64, 1.0).expect("step");
    }
    let dt = t0.elapsed().as_secs_f64();
    std::hint::black_box(m.farm_power());
    dt
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let quick = std::env::var_os("PLANT_BENCH_QUICK").is_some();
    let wind = WindField::Series(Arc::new(
        VonKarmanParams::default().synthesise(true).expect("wind"),
    ));
    let cases = [
        (
            "1x3 (paper)",
            Layout::paper_1x3(),
            if quick { 1 } else { 15 },
        ),
        (
            "10x10 (7D x 7D)",
            Layout::grid(&GridLayout {
                rows: 10,
                columns: 10,
                spacing_x: 882.0,
                spacing_y: 882.0,
                initial_offset_x: 84.0,
                initial_offset_y: 0.0,
            })
            .expect("layout"),
            if quick { 1 } else { 3 },
        ),
    ];
    println!(
        "{:<18} {:>10} {:>14} {:>16} {:>22}",
        "farm", "states", "wall/hour [s]", "real-time factor", "vs. no culling (same run)"
    );
    for (name, layout, reps) in cases {
        let states = FarmModel::new(
            &layout,
            FarmParams::default(),
            wind.clone(),
            Arc::new(CpCtTable::fowfsim()),
        )
        .expect("model")
        .state_len();
        let fast = median((0..reps).map(|_| hour(&layout, &wind, true)).collect());
        let base = median(
            (0..reps.min(3))
                .map(|_| hour(&layout, &wind, false))
                .collect(),
        );
        println!(
            "{name:<18} {states:>10} {fast:>14.4} {:>16.0} {:>21.2}x",
            3600.0 / fast,
            base / fast
        );
    }
}
