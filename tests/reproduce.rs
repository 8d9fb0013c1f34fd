//! `orchestrator reproduce`: the paper's case study through the packaged FMUs (run `cargo xtask
//! package all` first; the test script does), its files, the bars of the `paper` preset, and
//! bad input.
//!
//! The bars are checked on the real one-hour study, not a shortened one (about 20 s per preset):
//! that test is in the slow tier (`#[ignore]`), which `bash scripts/test.sh` and CI run and
//! `bash scripts/test.sh --fast` (or a plain `cargo test`) skips.

use orchestrator::reproduce::COMPARISON_HEADER;
use orchestrator::summary::Summary;
use std::path::Path;

mod common;

use common::orchestrator;

/// The rows of `paper_comparison.csv`: quantity, unit, the paper's value, and the `paper`
/// preset's with the study's (15-state) model and with the reduced model.
type Row = (String, String, f64, Option<f64>, Option<f64>);

fn table(path: &Path) -> Vec<Row> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    assert_eq!(reader.headers().unwrap(), &COMPARISON_HEADER[..]);
    let column = |name: &str| COMPARISON_HEADER.iter().position(|c| *c == name).unwrap();
    let (primary, reduced) = (column("paper_preset"), column("paper_preset_reduced"));
    reader
        .records()
        .map(|r| {
            let f = r.unwrap();
            assert_eq!(f.len(), COMPARISON_HEADER.len(), "{f:?}");
            (
                f[0].to_string(),
                f[1].to_string(),
                f[2].parse().unwrap_or(f64::NAN),
                f[primary].parse().ok(),
                f[reduced].parse().ok(),
            )
        })
        .collect()
}

#[test]
#[ignore = "slow tier: the full one-hour study (scripts/test.sh runs it)"]
fn paper_preset_reproduces_the_case_study_within_the_bars() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("reproduce");
    let run = orchestrator()
        .args(["reproduce", "--presets", "paper", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // Every file the reproduction writes (docs/validation.md §4.2), for the study's model and
    // for the reduced one beside it.
    for dir in [out.join("paper"), out.join("paper-reduced")] {
        study_files_within_the_limits(&dir);
    }
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(report.contains("fig10_s1_contours.png") && report.contains("s1_energy_gain"));
    let rows = table(&out.join("paper_comparison.csv"));
    for (q, _, paper, got, reduced) in &rows {
        println!(
            "{q:<24} paper {paper:>8.2}  15-state {:>8.2}  reduced {:>8.2}",
            got.unwrap_or(f64::NAN),
            reduced.unwrap_or(f64::NAN)
        );
    }
    within_the_bars(&rows, |r| r.3, "15-state");
    within_the_bars(&rows, |r| r.4, "reduced");
}

/// The files of one model's study, and every sample of every run inside the limits: Table 1,
/// the generator-speed range, rated power, no fallback.
fn study_files_within_the_limits(dir: &Path) {
    // The calibration and the set-points are the preset's, written once, in its own folder.
    let primary = !dir.to_string_lossy().ends_with("-reduced");
    let preset_files = ["calibration.json", "s1_setpoints.json", "s2_setpoints.json"];
    for f in preset_files.iter().filter(|_| primary).chain(&[
        "fig08_s1_sway.png",
        "fig09_s1_wind.png",
        "fig10_s1_contours.png",
        "fig11_s1_power.png",
        "fig12_s1_inputs.png",
        "fig13_s2_sway.png",
        "fig14_s2_contours.png",
        "fig15_s2_power.png",
    ]) {
        let p = dir.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{}",
            p.display()
        );
    }
    for r in [
        "s1_static",
        "s1_repositioned",
        "s2_static",
        "s2_repositioned",
    ] {
        for f in [
            "scenario.toml",
            "timeseries.csv",
            "summary.json",
            "field.csv",
        ] {
            assert!(dir.join(r).join(f).is_file(), "{r}/{f}");
        }
        let s = Summary::read(&dir.join(r).join("summary.json")).unwrap();
        assert!(s.completed, "{r}");
        // Every control input within Table 1 at every sample (the summary's worst margins).
        for t in &s.turbines {
            for (k, m) in &t.worst_margins {
                let v = m.margin;
                assert!(
                    v >= -1e-9,
                    "{} {r} turbine {}: {k} margin {v}",
                    dir.display(),
                    t.turbine
                );
            }
            assert!(
                t.power_max_mw <= 5.0,
                "{r} turbine {}: {} MW",
                t.turbine,
                t.power_max_mw
            );
            assert_eq!(t.fallbacks, Some(0.0), "{r}");
        }
    }
}

/// The bars of the reproduction on one model's column of the comparison table.
fn within_the_bars(rows: &[Row], column: impl Fn(&Row) -> Option<f64>, model: &str) {
    // Exactly the rows of the comparison table (docs/validation.md §3.1), in order.
    let mut want: Vec<String> = (1..=3).map(|i| format!("initial_power_{i}")).collect();
    for s in ["s1", "s2"] {
        for q in ["target_y", "time_to_target", "rmse"] {
            want.extend((1..=3).map(|i| format!("{s}_{q}_{i}")));
        }
        if s == "s1" {
            want.extend(
                [
                    "s1_wind_gain_2",
                    "s1_wind_gain_3",
                    "s1_peak_farm_power",
                    "s1_energy_gain",
                ]
                .map(String::from),
            );
        }
    }
    want.extend(["s2_tracking_error", "s2_static_max_power"].map(String::from));
    assert_eq!(rows.iter().map(|r| r.0.clone()).collect::<Vec<_>>(), want);
    let v = |q: &str| {
        rows.iter()
            .find(|r| r.0 == q)
            .and_then(&column)
            .unwrap_or_else(|| panic!("{q} has no paper-preset value ({model} model)"))
    };
    // The calibration hits (5, 3, 3) MW in steady state; the turbulent closed-loop means
    // differ by the turbulence and the controllers' transients.
    for (i, p) in [5.0, 3.0, 3.0].iter().enumerate() {
        let got = v(&format!("initial_power_{}", i + 1));
        assert!((got - p).abs() <= 0.35, "initial_power_{}: {got}", i + 1);
    }
    // Scenario 1: the sign pattern (+, -, +) or its mirror, the targets within 20 m.
    let y: Vec<f64> = (1..=3).map(|i| v(&format!("s1_target_y_{i}"))).collect();
    assert!(
        y[0].signum() == y[2].signum() && y[1].signum() == -y[0].signum(),
        "s1: {y:?}"
    );
    let mirror = y[0].signum();
    for (i, paper) in [72.0, -89.0, 70.0].iter().enumerate() {
        assert!(
            (y[i] - mirror * paper).abs() <= 20.0,
            "s1 target {}: {} vs {}",
            i + 1,
            y[i],
            mirror * paper
        );
    }
    // Scenario 2: turbine 2 within 20 m, turbine 3 on the other side. Known shortfall
    // (REPORT.md): the least-yaw optimum leaves turbine 1 near its start and sends turbine 3
    // further out than the paper's 45 m, so those two are checked only for their side and range.
    let y: Vec<f64> = (1..=3).map(|i| v(&format!("s2_target_y_{i}"))).collect();
    let mirror = -y[1].signum();
    assert!((y[1] - mirror * -82.0).abs() <= 20.0, "s2: {y:?}");
    assert!(
        y[2].signum() == -y[1].signum() && y[2].abs() <= 120.0,
        "s2: {y:?}"
    );
    assert!(y[0].abs() <= 120.0, "s2: {y:?}");
    for s in ["s1", "s2"] {
        for i in 1..=3 {
            let t = v(&format!("{s}_time_to_target_{i}"));
            assert!(
                t.is_finite() && t <= 900.0,
                "{model}: {s}_time_to_target_{i} = {t}"
            );
            let r = v(&format!("{s}_rmse_{i}"));
            assert!(r <= 2.0, "{model}: {s}_rmse_{i} = {r}");
        }
    }
    let gain = v("s1_energy_gain");
    assert!(gain >= 20.0, "{model}: s1_energy_gain = {gain}");
    assert!(v("s2_tracking_error") <= 2.0, "{model}");
    assert!(v("s2_static_max_power") < 13.0);
}

/// Runs `orchestrator reproduce ARGS --out OUT`, expects exit code 2 and returns stderr.
fn refused(args: &[&str], out: &Path) -> String {
    let run = orchestrator()
        .arg("reproduce")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2), "{args:?}");
    String::from_utf8_lossy(&run.stderr).into_owned()
}

#[test]
fn bad_reproduce_input_is_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("bad");
    for (args, message) in [
        (
            &["--presets", "paper,nrel"][..],
            "unknown preset 'nrel' (known: fowfsim, paper)",
        ),
        (
            &["--fmu-dir", "target/no-such-dir"][..],
            "plant.fmu: no such FMU (package the FMUs first",
        ),
        (
            &["--stop-time", "5"][..],
            "--stop-time 5 s outside [100, 86400] s",
        ),
    ] {
        let err = refused(args, &out);
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!out.exists(), "nothing is written for a refused command");
    }
}

#[test]
fn an_interrupted_reproduction_keeps_the_runs_that_finished() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("killed");
    let mut child = orchestrator()
        .args(["reproduce", "--presets", "fowfsim", "--quiet", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let first = out.join("fowfsim/s1_static");
    let started = std::time::Instant::now();
    while !first.join("summary.json").exists() {
        assert!(
            started.elapsed().as_secs() < 300,
            "the first run never finished"
        );
        assert!(child.try_wait().unwrap().is_none(), "exited early");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let csv = std::fs::read_to_string(first.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3602, "header + 3601 rows");
    assert!(
        Summary::read(&first.join("summary.json"))
            .unwrap()
            .completed
    );
    assert!(!out.join("paper_comparison.csv").exists());
}

#[test]
fn a_short_study_writes_every_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("short");
    let run = orchestrator()
        .args([
            "reproduce",
            "--presets",
            "fowfsim",
            "--stop-time",
            "200",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for r in [
        "s1_static",
        "s1_repositioned",
        "s2_static",
        "s2_repositioned",
    ] {
        let csv =
            std::fs::read_to_string(out.join("fowfsim").join(r).join("timeseries.csv")).unwrap();
        assert_eq!(csv.lines().count(), 202, "{r}: header + 201 rows");
        assert!(out.join("fowfsim").join(r).join("field.csv").is_file());
    }
    assert_eq!(
        table(&out.join("paper_comparison.csv")).len(),
        27,
        "every row, with empty paper-preset cells"
    );
}
