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
