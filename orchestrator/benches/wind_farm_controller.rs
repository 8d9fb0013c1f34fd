//! The wind farm controller's steady method (`orchestrator optimize`, `study`), in numbers:
//!
//! * scenario 1 of the paper's 1x3 (multi-start, the steady method) on one core, median of 20
//!   searches, against FLORIS's Serial-Refine yaw optimisation of the same row run on this
//!   machine in the same command (`scripts/bench_floris.py` in the project venv; skipped with a
//!   note when FLORIS is not installed: `bash scripts/bench.sh` installs it);
//! * the same for the paper's 2000-s episodes (the method of the paper's 1x3);
//! * scenario 1 of a 10x10 grid (7 D spacing, 10 m/s) on all cores, along the rows (identical rows
//!   tied) and 5 deg off them (no tie).
//!
//! Bars (issue 11): 1x3 steady <= 0.1 s on one core and >= 2x faster than FLORIS SR; 10x10
//! <= 60 s on 2 cores.
//!
//! `cargo bench -p orchestrator --bench wind_farm_controller`

use layout_control::{Episode, Method, PatternSearch};
use orchestrator::optimize::{STEADY_BUDGET, search};
use orchestrator::presets::Preset;
use plant_model::Layout;
use plant_model::layout::GridLayout;
use std::path::Path;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let preset = Preset::resolve("fowfsim", plant_model::reference::LINE_LENGTH).unwrap();
    let one_core = |budget| PatternSearch {
        threads: 1,
        max_episodes: budget,
        ..PatternSearch::default()
    };
    let mut row = preset.episode(Layout::paper_1x3()).unwrap();
    row.method = Method::Steady;
    let mut times = Vec::new();
    let mut sp = None;
    for _ in 0..20 {
        let t0 = Instant::now();
        sp = Some(search(&row, "max_wind", None, &one_core(STEADY_BUDGET)).unwrap());
        times.push(t0.elapsed().as_secs_f64());
    }
    let sp = sp.unwrap();
    let ours = median(times);
    println!(
        "1x3 scenario 1, steady method, one core: {:.4} s median of 20 ({} evaluations from {} starts), yaw {:?} deg, y {:?} m",
        ours,
        sp.episodes,
        sp.starts,
        sp.yaw_deg
            .iter()
            .map(|g| (g * 100.0).round() / 100.0)
            .collect::<Vec<_>>(),
        sp.target_y
            .iter()
            .map(|y| (y * 10.0).round() / 10.0)
            .collect::<Vec<_>>()
    );
    let t0 = Instant::now();
    let ep = search(
        &Episode {
            method: Method::Episodes,
            ..row.clone()
        },
        "max_wind",
        None,
        &one_core(PatternSearch::default().max_episodes),
    )
    .unwrap();
    let episodes = t0.elapsed().as_secs_f64();
    println!(
        "1x3 scenario 1, the paper's episodes (steady start + zero start), one core: {episodes:.2} s ({} episodes); steady is {:.0}x faster; targets y {:?} m",
        ep.episodes,
        episodes / ours,
        ep.target_y
            .iter()
            .map(|y| (y * 10.0).round() / 10.0)
            .collect::<Vec<_>>()
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let python = root.join(".venv/bin/python");
    match std::process::Command::new(&python)
        .arg(root.join("scripts/bench_floris.py"))
        .args(["14.0", "5"])
        .output()
    {
        Ok(o) if o.status.success() => {
            let line = String::from_utf8_lossy(&o.stdout).trim().to_string();
            let floris: f64 = line
                .split_whitespace()
                .nth(1)
                .and_then(|s| s.parse().ok())
                .unwrap_or(f64::NAN);
            println!("FLORIS Serial-Refine, same 1x3 row, this machine: {line}");
            println!(
                "  steady method vs FLORIS SR: {:.1}x faster ({:.4} s vs {:.4} s)",
                floris / ours,
                ours,
                floris
            );
        }
        Ok(o) => println!(
            "FLORIS baseline skipped: {} ({})",
            String::from_utf8_lossy(&o.stderr)
                .lines()
                .last()
                .unwrap_or(""),
            python.display()
        ),
        Err(e) => println!("FLORIS baseline skipped: {} ({e})", python.display()),
    }
    let grid = Layout::grid(&GridLayout {
        rows: 10,
        columns: 10,
        spacing_x: 882.0,
        spacing_y: 882.0,
        initial_offset_x: 84.0,
        initial_offset_y: 0.0,
    })
    .unwrap();
    for direction_deg in [0.0f64, 5.0] {
        let mut e = preset.episode(grid.clone()).unwrap();
        e.method = Method::Steady;
        e.wind = 10.0;
        e.direction = direction_deg.to_radians();
        let t0 = Instant::now();
        let sp = search(
            &e,
            "max_wind",
            None,
            &PatternSearch {
                max_episodes: STEADY_BUDGET,
                ..PatternSearch::default()
            },
        )
        .unwrap();
        println!(
            "10x10 scenario 1 at 10 m/s, {direction_deg} deg, all cores: {:.1} s ({} evaluations, {} starts, rows tied {}, budget hit {})",
            t0.elapsed().as_secs_f64(),
            sp.episodes,
            sp.starts,
            sp.rows_tied,
            sp.budget_hit
        );
    }
}
