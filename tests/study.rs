//! Any farm, end to end: `[farm]` scenario sections, `orchestrator scenario new`, the
//! neutral-position check, Gauss-Seidel controllers in parallel, and `orchestrator study` on a
//! 2x2 grid, a 5x1 row and an irregular 4-turbine list.

mod common;

use common::{fmu_dir, orchestrator, require_fmus, root};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn ok(c: &mut Command) -> String {
    let o = c.output().expect("run orchestrator");
    assert!(
        o.status.success(),
        "{c:?} failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const GRID_2X2: &str = "[grid]\nrows = 2\ncolumns = 2\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n";
const ROW_5: &str = "[grid]\nrows = 1\ncolumns = 5\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n";
const IRREGULAR: &str = "# Two staggered pairs\n\
[[turbine]]\nneutral = [0.0, 0.0]\ninitial = [84.0, 0.0]\n\
[[turbine]]\nneutral = [750.0, 60.0]\ninitial = [834.0, 60.0]\n\
[[turbine]]\nneutral = [1600.0, -40.0]\ninitial = [1684.0, -40.0]\n\
[[turbine]]\nneutral = [700.0, 1100.0]\ninitial = [784.0, 1100.0]\n";

/// The paper's hand-written 1x3 scenario and the same farm from a `[farm]` section give the
/// same bytes: the section generates exactly the instances and connections written by hand.
#[test]
fn a_farm_section_generates_the_hand_written_paper_scenario() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let hand = std::fs::read_to_string(root().join("scenarios/paper_1x3_fixed_targets.toml"))
        .unwrap()
        .replace("../target/fmu/", &fmu_dir())
        .replace("stop_time = 3600.0", "stop_time = 120.0");
    let hand = write(tmp.path(), "hand.toml", &hand);
    write(
        tmp.path(),
        "farm.toml",
        "[grid]\nrows = 1\ncolumns = 3\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n",
    );
    let record = "[record]\ninterval = 1.0\nvariables = [\n    \"plant.farm.power\", \"plant.wind.u\", \"plant.wind.v\",\n    \"plant.turbine[{i}].x\", \"plant.turbine[{i}].y\", \"plant.turbine[{i}].power\",\n    \"plant.turbine[{i}].wind_speed\", \"plant.turbine[{i}].wind_normal\", \"plant.turbine[{i}].generator_speed\",\n    \"turbine_{i}.pitch\", \"turbine_{i}.yaw\", \"turbine_{i}.generator_torque\",\n    \"turbine_{i}.solver_status\", \"turbine_{i}.fallback_count\", \"turbine_{i}.target_y_used\",\n]\nfor_each = [1, 2, 3]\n";
    let farm = write(
        tmp.path(),
        "generated.toml",
        &format!(
            "[run]\nstop_time = 120.0\nstep = 1.0\nalgorithm = \"gauss_seidel\"\n\n[farm]\nlayout = \"farm.toml\"\nplant_fmu = \"{d}plant.fmu\"\ncontroller_fmu = \"{d}controller.fmu\"\n\
             plant_parameters = {{ \"wind.source\" = 3, \"mooring.line_length\" = 920.0 }}\n\
             controller_parameters = {{ power_target = 5.0e6, \"mooring.line_length\" = 920.0 }}\n\n\
             [farm.each]\ntarget_x = [84.0, 966.0, 1848.0]\ntarget_y = [72.0, -89.0, 70.0]\n\n\
             [[farm.turbine]]\nnumber = 3\nparameters = {{ start_delay = 500.0 }}\n\n{record}",
            d = fmu_dir()
        ),
    );
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    ok(orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&a)
        .arg(&hand));
    ok(orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&b)
        .arg(&farm));
    let read = |d: &Path| std::fs::read(d.join("timeseries.csv")).unwrap();
    assert!(
        read(&a) == read(&b),
        "the generated scenario's time series differ"
    );
}

/// A controller whose neutral position is not its turbine's is refused with the names and both
/// positions, before anything is written; a list of the wrong length too.
#[test]
fn a_controller_away_from_its_turbine_is_refused_before_the_first_step() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    write(tmp.path(), "farm.toml", GRID_2X2);
    let base = format!(
        "[run]\nstop_time = 10.0\nstep = 1.0\n[farm]\nlayout = \"farm.toml\"\nplant_fmu = \"{d}plant.fmu\"\ncontroller_fmu = \"{d}controller.fmu\"\n",
        d = fmu_dir()
    );
    let bad = write(
        tmp.path(),
        "bad.toml",
        &format!("{base}[[farm.turbine]]\nnumber = [4]\nparameters = {{ neutral_y = 880.0 }}\n"),
    );
    let out = tmp.path().join("out");
    let o = orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&bad)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("bad.toml:10")
            && e.contains("'turbine_4' has neutral_y = 880 m")
            && e.contains("plant.turbine[4]) has neutral_y = 882 m"),
        "{e}"
    );
    assert!(!out.join("timeseries.csv").exists());
    let short = write(
        tmp.path(),
        "short.toml",
        &format!("{base}[farm.each]\ntarget_y = [1.0, 2.0]\n"),
    );
    let o = orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&short)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("short.toml:9") && e.contains("farm.each.target_y: 2 values for the 4 turbines"),
        "{e}"
    );
}

/// `scenario new --farm` writes a scenario that runs; under Gauss-Seidel its controllers step
/// in parallel with the same bytes for one and two threads.
#[test]
fn scenario_new_runs_and_gauss_seidel_threads_change_no_byte() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let farm = write(tmp.path(), "farm.toml", IRREGULAR);
    let sc = tmp.path().join("new.toml");
    let said = ok(orchestrator()
        .args(["scenario", "new", "--fmu-dir", "target/fmu", "--farm"])
        .arg(&farm)
        .arg("--out")
        .arg(&sc));
    assert!(said.contains("(4 turbines)"), "{said}");
    let text = std::fs::read_to_string(&sc)
        .unwrap()
        .replace("stop_time = 3600.0", "stop_time = 60.0");
    std::fs::write(&sc, text).unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = tmp.path().join(format!("t{threads}"));
        ok(orchestrator()
            .args(["run", "--quiet", "--threads", threads, "--out"])
            .arg(&out)
            .arg(&sc));
        outputs.push((
            std::fs::read(out.join("timeseries.csv")).unwrap(),
            std::fs::read(out.join("summary.json")).unwrap(),
        ));
    }
    assert!(outputs[0] == outputs[1], "1 and 2 threads differ");
    let summary: serde_json::Value = serde_json::from_slice(&outputs[0].1).unwrap();
    assert_eq!(summary["turbines"].as_array().unwrap().len(), 4);
    assert_eq!(summary["end_time_s"], 60.0);
    // A second `scenario new` to the same file needs --force.
    let o = orchestrator()
        .args(["scenario", "new", "--farm"])
        .arg(&farm)
        .arg("--out")
        .arg(&sc)
        .output()
        .unwrap();
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--force"));
}

fn csv_rows(path: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_string))
                .collect()
        })
        .collect()
}

/// Runs a study and checks what every study must give: every file, gain > 0, every target
/// reached, no limit violated, no time above rated. Returns the rows of study.csv.
fn study(
    dir: &Path,
    farm_text: &str,
    args: &[&str],
    turbines: usize,
) -> Vec<HashMap<String, String>> {
    study_in(dir, farm_text, args, turbines, &mut orchestrator())
}

/// As [`study`], with the command given (its folder, environment).
fn study_in(
    dir: &Path,
    farm_text: &str,
    args: &[&str],
    turbines: usize,
    cmd: &mut Command,
) -> Vec<HashMap<String, String>> {
    let farm = write(dir, "farm.toml", farm_text);
    let out = dir.join("study");
    let said = ok(cmd
        .args([
            "study",
            "--quiet",
            "--stop-time",
            "1500",
            "--preset",
            "paper",
            "--farm",
        ])
        .arg(&farm)
        .arg("--out")
        .arg(&out)
        .args(args));
    println!("{said}");
    for f in [
        "study.csv",
        "STUDY.md",
        "setpoints.json",
        "sway.png",
        "wind.png",
        "power.png",
        "inputs.png",
        "contours.png",
        "layout.png",
        "fmu/plant.fmu",
        "fmu/controller.fmu",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for run in ["static", "repositioned"] {
        for f in [
            "scenario.toml",
            "timeseries.csv",
            "summary.json",
            "field.csv",
        ] {
            assert!(out.join(run).join(f).is_file(), "{run}/{f} missing");
        }
    }
    let rows = csv_rows(&out.join("study.csv"));
    assert_eq!(rows.len(), turbines + 1);
    let farm_row = rows.last().unwrap();
    assert_eq!(farm_row["turbine"], "farm");
    let gain: f64 = farm_row["energy_gain_pct"].parse().unwrap();
    assert!(gain > 0.0, "farm energy gain {gain} %");
    assert_eq!(farm_row["limit_violations"], "0");
    assert_eq!(farm_row["above_rated_s"], "0");
    for r in &rows[..turbines] {
        let t: f64 = r["time_to_target_s"].parse().unwrap_or(f64::NAN);
        assert!(
            t.is_finite() && t <= 900.0,
            "turbine {} reached its target {:?} at {t} s",
            r["turbine"],
            r["target_y_used_m"]
        );
    }
    rows
}

#[test]
fn a_study_of_a_2x2_grid_gains_and_reruns_from_its_files() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    // As installed: away from the source tree, with only the two packaged FMUs.
    let fmus = tmp.path().join("fmus");
    std::fs::create_dir_all(&fmus).unwrap();
    for f in ["plant.fmu", "controller.fmu"] {
        std::fs::copy(root().join("target/fmu").join(f), fmus.join(f)).unwrap();
    }
    let mut cmd = orchestrator();
    cmd.current_dir(tmp.path())
        .env("FOWF_FMU_DIR", &fmus)
        .env("FOWF_CACHE", tmp.path().join("cache"));
    let rows = study_in(tmp.path(), GRID_2X2, &["--threads", "2"], 4, &mut cmd);
    // Identical rows got the same answer (one row is the other shifted by 882 m).
    for c in 0..2 {
        let a: f64 = rows[c]["target_y_requested_m"].parse().unwrap();
        let b: f64 = rows[2 + c]["target_y_requested_m"].parse().unwrap();
        assert!((b - a - 882.0).abs() < 1e-6, "column {c}: {a} vs {b}");
    }
    let sp: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("study/setpoints.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(sp["method"], "steady");
    assert_eq!(sp["rows_tied"], true);
    assert_eq!(sp["budget_hit"], false);
    // The repositioned run's scenario.toml repeats the run byte for byte.
    let again = tmp.path().join("again");
    ok(orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&again)
        .arg(tmp.path().join("study/repositioned/scenario.toml")));
    assert!(
        std::fs::read(again.join("timeseries.csv")).unwrap()
            == std::fs::read(tmp.path().join("study/repositioned/timeseries.csv")).unwrap()
    );
}

#[test]
fn a_study_of_a_5x1_row_tracks_a_demand_better_when_repositioned() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let rows = study(tmp.path(), ROW_5, &["--demand-mw", "19"], 5);
    let farm = rows.last().unwrap();
    let (a, b): (f64, f64) = (
        farm["tracking_error_static_pct"].parse().unwrap(),
        farm["tracking_error_repositioned_pct"].parse().unwrap(),
    );
    assert!(
        b < 0.5 * a,
        "tracking error {b} % repositioned vs {a} % static"
    );
}

#[test]
fn a_study_of_an_irregular_list_in_a_wind_file_gains() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let wind = root().join("crates/plant-model/data/vonkarman_u14_ti036_L170_seed1.csv");
    let rows = study(
        tmp.path(),
        IRREGULAR,
        &["--wind-file", wind.to_str().unwrap()],
        4,
    );
    // The waked turbines gain; the free ones keep their power.
    for (i, gains) in [(1usize, true), (2, true)] {
        let g: f64 = rows[i]["energy_gain_pct"].parse().unwrap();
        assert_eq!(g > 5.0, gains, "turbine {}: {g} %", i + 1);
    }
    let md = std::fs::read_to_string(tmp.path().join("study/STUDY.md")).unwrap();
    assert!(
        md.contains("the wind series") && md.contains("vonkarman_u14"),
        "{md}"
    );
}

/// Bad study options are refused naming the option and its limit.
#[test]
fn bad_studies_are_refused() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let farm = write(tmp.path(), "farm.toml", GRID_2X2);
    for (args, want) in [
        (
            vec!["--wind-mean", "40"],
            "--wind-mean 40 m/s outside [4, 25] m/s",
        ),
        (
            vec!["--direction-deg", "-40"],
            "--direction-deg -40 deg outside [-25, 25] deg",
        ),
        (
            vec!["--stop-time", "10"],
            "--stop-time 10 s outside [100, 86400] s",
        ),
        (
            vec!["--objective", "demand"],
            "--objective demand needs --demand-mw",
        ),
        (vec!["--fmu-dir", "/nonexistent"], "no such FMU"),
    ] {
        let o = orchestrator()
            .args(["study", "--quiet", "--farm"])
            .arg(&farm)
            .arg("--out")
            .arg(tmp.path().join("o"))
            .args(&args)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && e.contains(want), "{args:?}: {e}");
    }
    let bad = write(
        tmp.path(),
        "bad.toml",
        "[grid]\nrows = 0\ncolumns = 2\nspacing_x = 1.0\nspacing_y = 1.0\n",
    );
    let o = orchestrator()
        .args(["study", "--quiet", "--farm"])
        .arg(&bad)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("bad.toml") && e.contains("no turbine"), "{e}");
}

/// `orchestrator inspect big.fmu | head` ends quietly when the reader closes the pipe (no
/// panic message): the 10x10 plant's table is far longer than a pipe's buffer.
#[test]
fn a_closed_output_pipe_ends_the_program_quietly() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let layout = plant_model::Layout::from_toml(
        "[grid]\nrows = 10\ncolumns = 10\nspacing_x = 882.0\nspacing_y = 882.0\n",
    )
    .unwrap();
    let fmu = tmp.path().join("plant100.fmu");
    orchestrator::farm_fmu::plant_fmu_for(&common::fmu_path("plant"), &layout, &fmu).unwrap();
    let mut child = orchestrator()
        .arg("inspect")
        .arg(&fmu)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 64];
    use std::io::Read as _;
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // The reading end is dropped here: the next writes fail with a broken pipe.
    let o = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success() && !e.contains("panicked"),
        "{:?}: {e}",
        o.status
    );
    assert!(String::from_utf8_lossy(&first).contains("plant100.fmu"));
}
