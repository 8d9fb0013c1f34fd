//! End-to-end: the packaged plant and controller FMUs (run `cargo xtask package all` first; the
//! test script does) co-simulated by the orchestrator through the C ABI, and an FMU of another
//! exporter (pythonfmu) in the loop.

mod common;

use common::{fmu_dir, require_fmus, root};
use fmi2_host::null_sink as quiet;
use orchestrator::plot::Series;
use orchestrator::summary::Summary;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn tmp() -> TempDir {
    tempfile::tempdir().unwrap()
}

/// A copy of a shipped scenario with some lines replaced, written into `dir` as
/// `{tag}-{name}` (its FMU paths made absolute).
fn variant(dir: &Path, name: &str, edits: &[(&str, &str)], tag: &str) -> PathBuf {
    let src = root().join("scenarios").join(name);
    let mut text = std::fs::read_to_string(&src).unwrap();
    for (from, to) in edits {
        let n = text.matches(from).count();
        assert_eq!(n, 1, "{from} appears {n} times in {name}, not once");
        text = text.replace(from, to);
    }
    let dst = dir.join(format!("{tag}-{name}"));
    std::fs::write(&dst, text.replace("../target/fmu/", &fmu_dir())).unwrap();
    dst
}

fn summary(dir: &Path) -> Summary {
    Summary::read(&dir.join("summary.json")).unwrap()
}

#[test]
fn fixed_targets_are_reached_through_the_fmus() {
    require_fmus();
    let tmp = tmp();
    let out = tmp.path().join("fixed");
    let sc = root().join("scenarios/paper_1x3_fixed_targets.toml");
    let r = orchestrator::run_scenario(&sc, &out, None, quiet()).unwrap();
    assert_eq!(r.ticks, 3600);
    let s = summary(&out);
    assert!(s.completed);
    for (i, target) in [72.0, -89.0, 70.0].iter().enumerate() {
        let t = &s.turbines[i];
        let ttt = t.time_to_target.unwrap_or(f64::INFINITY);
        let rmse = t.rmse_after_arrival.unwrap_or(f64::INFINITY);
        println!(
            "turbine {}: target {target} m, time to target {ttt} s, RMSE {rmse} m, final y {}",
            i + 1,
            t.final_y
        );
        assert!(ttt <= 900.0, "turbine {}: time to target {ttt} s", i + 1);
        assert!(rmse <= 2.0, "turbine {}: RMSE {rmse} m", i + 1);
        for (name, m) in &t.worst_margins {
            assert!(
                m.margin >= -1e-6,
                "turbine {}: {name} violated: {m:?}",
                i + 1
            );
        }
        assert_eq!(t.fallbacks, Some(0.0));
    }
}

#[test]
fn without_repositioning_the_platforms_stay_put() {
    require_fmus();
    let tmp = tmp();
    let out = tmp.path().join("static");
    std::fs::create_dir_all(&out).unwrap();
    // A String parameter through the master: the plant writes its velocity field at 600 s.
    let snapshot = out.join("snapshot_600s.csv");
    let set = format!(
        "\"wind.source\" = 3, \"mooring.line_length\" = 920.0, \"snapshot.time\" = 600.0, \"snapshot.file\" = \"{}\" }}",
        snapshot.display()
    );
    let sc = variant(
        tmp.path(),
        "paper_1x3_static.toml",
        &[
            ("stop_time = 3600.0", "stop_time = 1200.0"),
            (
                "\"wind.source\" = 3, \"mooring.line_length\" = 920.0 }",
                set.as_str(),
            ),
            // Turbine 1's controller runs with its own pitch range (25 deg instead of 30).
            (
                "neutral_x = 0.0, neutral_y = 0.0,",
                "neutral_x = 0.0, neutral_y = 0.0, pitch_min = -0.4363323129985824,",
            ),
        ],
        "static",
    );
    orchestrator::run_scenario(&sc, &out, None, quiet()).unwrap();
    let field = std::fs::read_to_string(&snapshot).unwrap();
    assert!(field.starts_with("# velocity field at t = 600 s") && field.lines().count() > 1000);
    let s = summary(&out);
    for (i, t) in s.turbines.iter().enumerate() {
        assert!(
            t.final_y.abs() < 2.0,
            "turbine {}: y = {} m",
            i + 1,
            t.final_y
        );
    }
    assert_eq!(s.turbines.len(), 3);
    // Each turbine is judged against the limits its controller ran with: the scenario's value,
    // else the controller FMU's default.
    let has = |i: usize, name: &str| s.turbines[i].worst_margins.contains_key(name);
    assert!(has(0, "pitch >= -25 deg") && !has(0, "pitch >= -30 deg"));
    assert!(has(1, "pitch >= -30 deg") && has(2, "pitch >= -30 deg"));
    assert!(has(0, "torque within 0..47.4029 kN m") && has(0, "yaw rate <= 0.3 deg/s"));
}

#[test]
fn the_run_is_deterministic_for_any_thread_count() {
    require_fmus();
    let edits = [
        ("stop_time = 3600.0", "stop_time = 300.0"),
        ("algorithm = \"gauss_seidel\"", "algorithm = \"jacobi\""),
    ];
    let tmp = tmp();
    let sc = variant(tmp.path(), "paper_1x3_fixed_targets.toml", &edits, "det");
    let a = tmp.path().join("det1");
    let b = tmp.path().join("det2");
    orchestrator::run_scenario(&sc, &a, Some(1), quiet()).unwrap();
    orchestrator::run_scenario(&sc, &b, Some(2), quiet()).unwrap();
    let ca = std::fs::read(a.join("timeseries.csv")).unwrap();
    let cb = std::fs::read(b.join("timeseries.csv")).unwrap();
    assert!(
        ca.len() > 1000 && ca == cb,
        "CSV differs between 1 and 2 threads"
    );
}

#[test]
fn a_misspelt_variable_fails_before_the_first_step() {
    require_fmus();
    let tmp = tmp();
    let sc = variant(
        tmp.path(),
        "paper_1x3_static.toml",
        &[(
            "from = \"plant.turbine[{i}].vx\"",
            "from = \"plant.turbine[{i}].v_x\"",
        )],
        "typo",
    );
    let out = tmp.path().join("typo");
    let e = orchestrator::run_scenario(&sc, &out, None, quiet())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("typo-paper_1x3_static.toml:")
            && e.contains("plant.turbine[1].v_x")
            && e.contains("no variable"),
        "{e}"
    );
    assert!(
        !out.join("timeseries.csv").exists(),
        "nothing runs before the names resolve"
    );
}

#[test]
fn a_non_finite_event_value_is_refused_before_the_run() {
    require_fmus();
    // An infinite wind input at t = 20 s: refused when the scenario resolves, with its line
    // (the FMU would refuse it mid-run; a mid-run FMU error is tested in shapes.rs).
    let edits = [
        ("stop_time = 3600.0", "stop_time = 60.0"),
        ("\"wind.source\" = 3", "\"wind.source\" = 2"),
        (
            "[[connection]]\nfrom = \"plant.turbine[{i}].x\"",
            "[[event]]\ntime = 20.0\nset = { \"plant.wind_in.u\" = inf }\n\n[[connection]]\nfrom = \"plant.turbine[{i}].x\"",
        ),
    ];
    let tmp = tmp();
    let sc = variant(tmp.path(), "paper_1x3_static.toml", &edits, "fault");
    let out = tmp.path().join("fault");
    let e = orchestrator::run_scenario(&sc, &out, None, quiet())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("'plant.wind_in.u' = inf: a Real must be finite") && e.contains(".toml:"),
        "{e}"
    );
    assert!(!out.join("timeseries.csv").exists(), "nothing ran");
}

#[test]
fn a_missing_fmu_is_named() {
    let tmp = tmp();
    let sc = variant(
        tmp.path(),
        "paper_1x3_static.toml",
        &[(
            "path = \"../target/fmu/plant.fmu\"",
            "path = \"../target/fmu/nope.fmu\"",
        )],
        "missing",
    );
    let e = orchestrator::run_scenario(&sc, &tmp.path().join("missing"), None, quiet())
        .unwrap_err()
        .to_string();
    assert!(e.contains("nope.fmu") && e.contains("plant"), "{e}");
}

#[test]
fn an_fmu_from_another_exporter_runs_in_the_loop() {
    // target/fmu/Gain.fmu is built by scripts/test.sh with pythonfmu (scripts/thirdparty/Gain.py).
    let gain = root().join("target/fmu/Gain.fmu");
    assert!(
        gain.exists(),
        "{} is missing: run `.venv/bin/pythonfmu build -f scripts/thirdparty/Gain.py -d target/fmu` (scripts/test.sh does)",
        gain.display()
    );
    require_fmus();
    let text = r#"
[run]
stop_time = 20.0
step = 1.0

[[fmu]]
name = "plant"
path = "{FMU_DIR}plant.fmu"

[[fmu]]
name = "gain"
path = "{FMU_DIR}Gain.fmu"

[[instance]]
name = "plant"
fmu = "plant"
parameters = { "wind.source" = 0 }

[[instance]]
name = "gain"
fmu = "gain"
parameters = { k = 0.5 }

[[connection]]
from = "plant.farm.power"
to = "gain.u"

[record]
variables = ["plant.farm.power", "gain.y", "gain.steps"]
"#;
    let tmp = tmp();
    let sc = tmp.path().join("thirdparty.toml");
    std::fs::write(&sc, text.replace("{FMU_DIR}", &fmu_dir())).unwrap();
    let out = tmp.path().join("thirdparty");
    // pythonfmu binaries take the Python runtime from the host process: preload libpython into
    // a CLI run (which also checks the command line and its exit code).
    let python = root().join(".venv/bin/python");
    let libdir = std::process::Command::new(&python)
        .args(["-c", "import sysconfig; print(sysconfig.get_config_var('LIBDIR') + '/' + sysconfig.get_config_var('LDLIBRARY'))"])
        .output()
        .expect("the project venv (scripts/test.sh creates it)");
    let libpython = String::from_utf8(libdir.stdout).unwrap().trim().to_string();
    let run = common::orchestrator()
        .args([
            "run",
            sc.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .env("LD_PRELOAD", &libpython)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "orchestrator failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let s = Series::read(&out.join("timeseries.csv")).unwrap();
    let (power, y, steps) = (
        s.column("plant.farm.power").unwrap(),
        s.column("gain.y").unwrap(),
        s.column("gain.steps").unwrap(),
    );
    assert_eq!(power.len(), 21);
    // Jacobi: the gain at t_(k+1) saw the plant's power of t_k.
    for k in 1..power.len() {
        let (power_prev, y, steps) = (power[k - 1], y[k], steps[k]);
        assert!(
            (y - 0.5 * power_prev).abs() <= 1e-9 * power_prev,
            "row {k}: {y} vs {}",
            0.5 * power_prev
        );
        assert_eq!(steps, k as f64);
    }
}

#[test]
fn the_command_line_reports_bad_scenarios_with_exit_code_2() {
    let tmp = tmp();
    let sc = variant(
        tmp.path(),
        "paper_1x3_static.toml",
        &[("step = 1.0", "step = 1.0\ncolour = \"red\"")],
        "cli",
    );
    let out = tmp.path().join("cli");
    let run = common::orchestrator()
        .args(["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("cli-paper_1x3_static.toml:") && err.contains("colour"),
        "{err}"
    );
    let help = common::orchestrator().arg("--help").output().unwrap();
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("inspect"));
}

/// Under a Jacobi master the plant applies each command one sample after the controller
/// computed it. Above rated that delay makes the speed loop ring (the generator speed leaves its
/// range by well over 100 rpm at 18 m/s); `command_delay = 1` compensates it in the estimator,
/// the MPC's initial state and the torque law.
#[test]
fn the_command_delay_compensation_holds_the_speed_under_jacobi() {
    require_fmus();
    let tmp = tmp();
    let worst_speed_margin = |delay: &str| {
        let sc = variant(
            tmp.path(),
            "paper_1x3_fixed_targets.toml",
            &[
                ("stop_time = 3600.0", "stop_time = 900.0"),
                ("algorithm = \"gauss_seidel\"", "algorithm = \"jacobi\""),
                (
                    "\"wind.source\" = 3,",
                    "\"wind.source\" = 1, \"wind.mean_u\" = 18.0, \"wake.reference_speed\" = 18.0,",
                ),
            ],
            &format!("delay{delay}"),
        );
        let text = std::fs::read_to_string(&sc).unwrap().replace(
            "power_target = 5.0e6,",
            &format!("power_target = 5.0e6, command_delay = {delay},"),
        );
        std::fs::write(&sc, text).unwrap();
        let out = tmp.path().join(format!("out{delay}"));
        orchestrator::run_scenario(&sc, &out, None, quiet()).unwrap();
        summary(&out)
            .turbines
            .iter()
            .flat_map(|t| t.worst_margins.iter())
            .filter(|(k, _)| k.starts_with("generator speed"))
            .map(|(_, m)| m.margin)
            .fold(f64::INFINITY, f64::min)
    };
    let (plain, compensated) = (worst_speed_margin("0"), worst_speed_margin("1"));
    println!("worst speed margin: {plain:.1} rpm uncompensated, {compensated:.1} rpm compensated");
    assert!(
        plain < -100.0,
        "the delay rings the speed loop: {plain} rpm"
    );
    assert!(
        compensated > plain + 100.0 && compensated > -30.0,
        "{compensated} rpm"
    );
}

/// The plant's free stream from a CSV file (`wind.source = 2`, `[[input]]`): a ramp from 12 to
/// 14 m/s over the first minute reaches `plant.wind.u`, interpolated at every step.
#[test]
fn the_plant_wind_comes_from_an_input_file() {
    require_fmus();
    let tmp = tmp();
    std::fs::write(
        tmp.path().join("wind.csv"),
        "time [s],plant.wind_in.u [m/s],plant.wind_in.v [m/s]\n0,12,0\n60,14,0\n",
    )
    .unwrap();
    let edits = [
        ("stop_time = 3600.0", "stop_time = 120.0"),
        ("\"wind.source\" = 3", "\"wind.source\" = 2"),
        (
            "[[connection]]\nfrom = \"plant.turbine[{i}].x\"",
            "[[input]]\nfile = \"wind.csv\"\n\n[[connection]]\nfrom = \"plant.turbine[{i}].x\"",
        ),
    ];
    let sc = variant(tmp.path(), "paper_1x3_static.toml", &edits, "filewind");
    let out = tmp.path().join("filewind");
    orchestrator::run_scenario(&sc, &out, None, quiet()).unwrap();
    let series = Series::read(&out.join("timeseries.csv")).unwrap();
    let u = series.column("plant.wind.u").unwrap();
    let t = series.column("time").unwrap();
    for (ti, ui) in t.iter().zip(u) {
        // The plant's wind over a step is the input set at its start.
        let expected = if *ti <= 60.0 {
            12.0 + 2.0 * ti / 60.0
        } else {
            14.0
        };
        assert!((ui - expected).abs() < 0.04, "t = {ti}: {ui} vs {expected}");
    }
}

/// A mean wind that turns and slows, from a CSV file (`wind.mean_source = 2`, `[[input]]`),
/// with the reference series' turbulence on top: the plant's mean outputs follow the file's
/// ramps (linear between rows, held over each step) and the free stream fluctuates about them.
#[test]
fn the_plant_mean_wind_turns_by_an_input_file() {
    require_fmus();
    let tmp = tmp();
    let six_deg = 6f64.to_radians();
    std::fs::write(
        tmp.path().join("mean.csv"),
        format!(
            "time [s],plant.wind_mean_in.speed [m/s],plant.wind_mean_in.direction [rad]\n0,14,0\n30,14,0\n90,12,{six_deg}\n"
        ),
    )
    .unwrap();
    let edits = [
        ("stop_time = 3600.0", "stop_time = 120.0"),
        (
            "\"wind.source\" = 3",
            "\"wind.source\" = 3, \"wind.mean_source\" = 2",
        ),
        (
            "\"plant.farm.power\", \"plant.wind.u\", \"plant.wind.v\",",
            "\"plant.farm.power\", \"plant.wind.u\", \"plant.wind.v\", \"plant.wind.mean_speed\", \"plant.wind.mean_direction\",",
        ),
        (
            "[[connection]]\nfrom = \"plant.turbine[{i}].x\"",
            "[[input]]\nfile = \"mean.csv\"\n\n[[connection]]\nfrom = \"plant.turbine[{i}].x\"",
        ),
    ];
    let sc = variant(tmp.path(), "paper_1x3_static.toml", &edits, "turning");
    let out = tmp.path().join("turning");
    orchestrator::run_scenario(&sc, &out, None, quiet()).unwrap();
    let series = Series::read(&out.join("timeseries.csv")).unwrap();
    let col = |name: &str| series.column(name).unwrap();
    let (t, speed, dir) = (
        col("time"),
        col("plant.wind.mean_speed"),
        col("plant.wind.mean_direction"),
    );
    let (u, v) = (col("plant.wind.u"), col("plant.wind.v"));
    let mut fluctuation = 0.0f64;
    for k in 1..t.len() {
        // Over the step that ends at t[k], the input set at its start t[k-1] holds.
        let start = t[k - 1];
        let f = ((start - 30.0) / 60.0).clamp(0.0, 1.0);
        let (s_exp, d_exp) = (14.0 - 2.0 * f, six_deg * f);
        assert!(
            (speed[k] - s_exp).abs() < 1e-9 && (dir[k] - d_exp).abs() < 1e-9,
            "t = {}: {} m/s, {} rad vs {s_exp}, {d_exp}",
            t[k],
            speed[k],
            dir[k]
        );
        fluctuation = fluctuation.max((u[k].hypot(v[k]) - speed[k]).abs());
    }
    assert!(fluctuation > 0.1 && fluctuation < 3.0, "{fluctuation}");
    let last = t.len() - 1;
    let turned = v[last].atan2(u[last]).to_degrees();
    assert!((turned - 6.0).abs() < 4.0, "{turned} deg");
}
