//! `orchestrator optimize`: the wind farm controller's set-points for the shipped files, and
//! bad input.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The message of a refused optimisation file.
fn refused(path: &Path) -> String {
    orchestrator::optimize::optimize_file(path)
        .unwrap_err()
        .to_string()
}

#[test]
fn scenario_1_targets_alternate_and_are_near_the_paper() {
    let sp =
        orchestrator::optimize::optimize_file(&root().join("scenarios/optimize_s1.toml")).unwrap();
    let y = &sp.target_y;
    // The aligned row is symmetric: the paper's (+, -, +) or its mirror (-, +, -).
    assert!(
        y[0].signum() == y[2].signum() && y[1].signum() == -y[0].signum(),
        "{y:?}"
    );
    let mirror = if y[0] > 0.0 { 1.0 } else { -1.0 };
    for (got, paper) in y.iter().zip([72.0, -89.0, 70.0]) {
        println!(
            "target y {got:.2} m (paper {paper}, mirrored {})",
            mirror * paper
        );
        assert!(
            (got - mirror * paper).abs() <= 25.0,
            "{got} vs {}",
            mirror * paper
        );
    }
    assert!(
        sp.power_target
            .iter()
            .all(|p| *p > 4.0e6 && *p <= 5.0e6 + 1e-6),
        "{:?}",
        sp.power_target
    );
}

#[test]
fn bad_optimisation_files_are_refused() {
    let base = "objective = \"max_wind\"\n[layout.grid]\nrows = 1\ncolumns = 3\nspacing_x = 882.0\nspacing_y = 882.0\n";
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let e = refused(&write(
        dir,
        "o1.toml",
        &format!("preset = \"nrel\"\n{base}"),
    ));
    assert!(e.contains("unknown preset 'nrel'"), "{e}");
    let e = refused(&write(
        dir,
        "o2.toml",
        &base
            .replace("max_wind", "power_tracking")
            .replace("objective", "demand = 20.0e6\nobjective"),
    ));
    assert!(e.contains("20.000 MW is impossible"), "{e}");
    let e = refused(&write(
        dir,
        "o3.toml",
        &base.replace("rows = 1", "rows = 0"),
    ));
    assert!(e.contains("no turbine"), "{e}");
    let e = refused(&write(dir, "o4.toml", &format!("{base}colour = 1\n")));
    assert!(e.contains("o4.toml:") && e.contains("colour"), "{e}");
}

/// An optimisation file of a grid, with extra lines.
fn grid_file(dir: &Path, name: &str, rows: usize, columns: usize, extra: &str) -> PathBuf {
    write(
        dir,
        name,
        &format!(
            "preset = \"fowfsim\"\nobjective = \"max_power\"\n{extra}\n[layout.grid]\nrows = {rows}\ncolumns = {columns}\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n[episode]\nwind = 10.0\n"
        ),
    )
}

#[test]
fn identical_rows_of_a_grid_get_the_same_answer() {
    let tmp = tempfile::tempdir().unwrap();
    let sp =
        orchestrator::optimize::optimize_file(&grid_file(tmp.path(), "g.toml", 2, 3, "")).unwrap();
    assert_eq!(
        sp.method, "steady",
        "above three turbines the steady method is the default"
    );
    assert!(sp.rows_tied && sp.starts == 3 && !sp.budget_hit, "{sp:?}");
    for c in 0..3 {
        assert_eq!(
            sp.yaw_deg[c],
            sp.yaw_deg[3 + c],
            "column {c}: {:?}",
            sp.yaw_deg
        );
        assert!(
            (sp.target_y[3 + c] - sp.target_y[c] - 882.0).abs() < 1e-6,
            "{:?}",
            sp.target_y
        );
    }
    // Wakes interact along the rows: the search moves them.
    assert!(sp.yaw_deg.iter().any(|g| g.abs() > 3.0), "{:?}", sp.yaw_deg);
    // Off the axis the rows see different wakes: no tie, and still a deterministic answer.
    let off = grid_file(tmp.path(), "o.toml", 2, 2, "");
    let text = std::fs::read_to_string(&off).unwrap() + "direction_deg = 4.0\n";
    std::fs::write(&off, text).unwrap();
    let a = orchestrator::optimize::optimize_file(&off).unwrap();
    let b = orchestrator::optimize::optimize_file(&off).unwrap();
    assert!(!a.rows_tied);
    assert_eq!(a.yaw_deg, b.yaw_deg);
}

#[test]
fn a_search_that_runs_out_of_budget_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let f = grid_file(tmp.path(), "b.toml", 1, 4, "[search]\nmax_episodes = 5");
    let sp = orchestrator::optimize::optimize_file(&f).unwrap();
    assert!(sp.budget_hit, "{sp:?}");
    let full =
        orchestrator::optimize::optimize_file(&grid_file(tmp.path(), "f.toml", 1, 4, "")).unwrap();
    assert!(
        !full.budget_hit && full.cost < sp.cost,
        "{} vs {}",
        full.cost,
        sp.cost
    );
}

#[test]
fn the_steady_method_and_the_episodes_agree_on_the_paper_row() {
    let base = std::fs::read_to_string(root().join("scenarios/optimize_s1.toml")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let steady = write(
        tmp.path(),
        "s.toml",
        &format!("method = \"steady\"\n{base}"),
    );
    let episodes = write(
        tmp.path(),
        "e.toml",
        &format!("method = \"episodes\"\n{base}"),
    );
    let (s, e) = (
        orchestrator::optimize::optimize_file(&steady).unwrap(),
        orchestrator::optimize::optimize_file(&episodes).unwrap(),
    );
    println!("steady {:?} {:?} {}", s.yaw_deg, s.target_y, s.cost);
    println!("episodes {:?} {:?} {}", e.yaw_deg, e.target_y, e.cost);
    // The episodes start from the steady answer (and zero): at least as good, and close.
    for (a, b) in s.target_y.iter().zip(&e.target_y) {
        assert!((a - b).abs() < 5.0, "{:?} vs {:?}", s.target_y, e.target_y);
    }
    assert!((s.cost - e.cost).abs() < 0.1, "{} vs {}", s.cost, e.cost);
}

#[test]
fn a_demand_is_judged_against_every_turbine_of_tied_rows() {
    let tmp = tempfile::tempdir().unwrap();
    // Six turbines in two identical rows (three tied variables): 20 MW is within the farm's
    // 27.3 MW limit with headroom, though above three turbines' 13.6 MW.
    let f = write(
        tmp.path(),
        "d.toml",
        "preset = \"fowfsim\"\nobjective = \"power_tracking\"\ndemand = 20.0e6\n[layout.grid]\nrows = 2\ncolumns = 3\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n",
    );
    let sp = orchestrator::optimize::optimize_file(&f).unwrap();
    assert!(sp.rows_tied);
    assert!(
        (sp.power_target.iter().sum::<f64>() - 20.0e6).abs() < 1.0,
        "{sp:?}"
    );
}

#[test]
fn a_steady_start_on_the_yaw_bound_is_a_valid_episode_start() {
    let tmp = tempfile::tempdir().unwrap();
    // With a 3 deg bound the steady answer sits on the bound; through degrees and back it
    // must stay inside it.
    let f = write(
        tmp.path(),
        "b.toml",
        "preset = \"fowfsim\"\nobjective = \"max_wind\"\nmethod = \"episodes\"\n[layout.grid]\nrows = 1\ncolumns = 3\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n[episode]\nduration = 600.0\naverage = 100.0\nstep = 4.0\n[search]\nbound_deg = 3.0\nmax_episodes = 20\n",
    );
    let sp = orchestrator::optimize::optimize_file(&f).unwrap();
    assert!(
        sp.yaw_deg.iter().all(|g| g.abs() <= 3.0 + 1e-9),
        "{:?}",
        sp.yaw_deg
    );
    assert_eq!(sp.starts, 2);
}
