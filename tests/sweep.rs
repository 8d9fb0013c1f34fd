//! `orchestrator sweep` through the packaged FMUs: the in-process sweep and the same sweep as a
//! plan whose cases run as separate processes (`xargs -P 2`, as a job-array engine would run
//! them) give the same `sweep.csv`; a case that fails is a row with its error.

mod common;

use common::{orchestrator, require_fmus, root};
use std::process::Command;

const AXES: [&str; 6] = [
    "--wind",
    "2,14",
    "--algorithm",
    "gauss_seidel,jacobi",
    "--stop-time",
    "120",
];

fn ok(c: &mut Command) -> String {
    let out = c.output().expect("run the orchestrator");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{c:?} failed:\n{text}");
    text
}

#[test]
fn a_planned_sweep_run_case_by_case_collects_the_in_process_table() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let (whole, planned) = (tmp.path().join("whole"), tmp.path().join("planned"));
    let base = root().join("scenarios/paper_1x3_fixed_targets.toml");
    ok(orchestrator()
        .args(["sweep", "--base", base.to_str().unwrap()])
        .args(AXES)
        .args(["--jobs", "2", "--quiet", "--out", whole.to_str().unwrap()]));
    ok(orchestrator()
        .args(["sweep", "--base", base.to_str().unwrap()])
        .args(AXES)
        .args(["--plan", planned.to_str().unwrap()]));
    // The job array: each case its own process, two at a time, in any order.
    let exe = orchestrator().get_program().to_owned();
    let xargs = Command::new("sh")
        .arg("-c")
        .arg(format!(
            // (A replacement string no temporary path can contain: `-I K` once replaced the K
            // of a random folder name.)
            "printf '3\\n1\\n2\\n0\\n' | xargs -P 2 -I @CASE@ '{}' sweep --quiet --run-case '{}' @CASE@",
            exe.to_str().unwrap(),
            planned.display()
        ))
        .output()
        .unwrap();
    assert!(
        xargs.status.success(),
        "{}",
        String::from_utf8_lossy(&xargs.stderr)
    );
    ok(orchestrator().args(["sweep", "--collect", planned.to_str().unwrap()]));

    let table = |d: &std::path::Path| std::fs::read_to_string(d.join("sweep.csv")).unwrap();
    assert_eq!(table(&whole), table(&planned));

    let mut reader = csv::Reader::from_path(whole.join("sweep.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "case",
        "wind_mean",
        "ti",
        "direction_deg",
        "seed",
        "algorithm",
        "turbine",
        "target_requested_m",
        "target_used_m",
        "reached",
        "time_to_target_s",
        "rmse_m",
        "speed_min_rpm",
        "speed_max_rpm",
        "power_max_MW",
        "worst_input_margin",
        "fallbacks",
        "energy_MWh",
    ] {
        assert!(
            header.iter().any(|h| h == col),
            "no column {col} in {header:?}"
        );
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 12, "4 cases x 3 turbines");
    for r in &rows {
        let wind: f64 = r[col("wind_mean")].parse().unwrap();
        if wind == 2.0 {
            // Below cut-in: the turbines park (no error), make next to no energy, and leave no
            // sample in the generator-speed range check.
            assert_eq!(&r[col("completed")], "1", "{r:?}");
            assert_eq!(&r[col("error")], "", "{r:?}");
            let energy: f64 = r[col("energy_MWh")].parse().unwrap();
            assert!(energy < 0.01, "{r:?}");
            assert_eq!(&r[col("speed_max_rpm")], "", "{r:?}");
        } else {
            assert_eq!(&r[col("completed")], "1", "{r:?}");
            assert_eq!(&r[col("error")], "");
            let speed: f64 = r[col("speed_max_rpm")].parse().unwrap();
            assert!((1000.0..1300.0).contains(&speed), "{r:?}");
        }
    }
    // Every case folder is complete and rerunnable.
    for k in ["000", "001", "002", "003"] {
        assert!(whole.join("cases").join(k).join("scenario.toml").exists());
    }
    assert!(whole.join("cases/003/summary.json").exists());
    let png = std::fs::read(whole.join("sweep_speed_margin.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 2000,
        "the speed-margin figure"
    );
    let md = std::fs::read_to_string(whole.join(orchestrator::sweep::SUMMARY)).unwrap();
    assert!(
        md.contains("**0 failed cases; 0 cases not run.** 4 cases, 12 rows."),
        "{md}"
    );

    // A job array with holes: a case whose folder is gone and one whose time series is gone are
    // "not run" rows, and collect says which cases to resubmit and exits 4.
    std::fs::remove_dir_all(planned.join("cases/001")).unwrap();
    std::fs::remove_file(planned.join("cases/003/timeseries.csv")).unwrap();
    let out = orchestrator()
        .args(["sweep", "--collect", planned.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains("2 of 4 cases") && stderr.contains("for K in 1 3"),
        "{stderr}"
    );
    let md = std::fs::read_to_string(planned.join(orchestrator::sweep::SUMMARY)).unwrap();
    assert!(md.contains("2 cases not run: 1, 3.**"), "{md}");
    let table = table(&planned);
    assert_eq!(
        table.matches("not run: no timeseries.csv").count(),
        2,
        "{table}"
    );
}

#[test]
fn bad_sweeps_are_refused_naming_the_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let base = root().join("scenarios/paper_1x3_fixed_targets.toml");
    let refused = |args: &[&str]| {
        let out = orchestrator().args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let out = tmp.path().join("s");
    let e = refused(&[
        "sweep",
        "--base",
        base.to_str().unwrap(),
        "--direction",
        "40",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(e.contains("--direction 40") && e.contains("30"), "{e}");
    let e = refused(&["sweep", "--run-case", tmp.path().to_str().unwrap(), "0"]);
    assert!(e.contains("plan.json"), "{e}");
    let e = refused(&["sweep", "--out", out.to_str().unwrap()]);
    assert!(e.contains("--base"), "{e}");
}

/// The rows of `DIR/sweep.csv`, each as column name -> value.
fn sweep_rows(out: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut reader = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

/// Every limit of the envelope kept in a sweep row, and its target reached.
fn assert_limits_kept(r: &std::collections::HashMap<String, String>) {
    let num = |c: &str| -> f64 { r[c].parse().unwrap() };
    assert!(num("speed_margin_rpm") >= 0.0, "speed: {r:?}");
    assert!(num("worst_input_margin") >= -1e-9, "inputs: {r:?}");
    assert!(num("power_max_MW") <= 5.0, "power: {r:?}");
    assert_eq!(num("fallbacks"), 0.0, "{r:?}");
    assert_eq!(r["reached"], "1", "{r:?}");
}

/// The envelope in the suite: 3 winds (below, at and above rated) x 2 wind directions x 2
/// seeds x both master algorithms, 30 minutes each, TI 0.06 — values the controller was not
/// developed on (it was on seed 1, 0 and 10 deg, TI 0.036). Every sample of every case keeps
/// the generator-speed range, Table 1, rated power and has no fallback; every target is reached.
#[test]
#[ignore = "slow tier: 24 half-hour cases (scripts/test.sh runs it)"]
fn the_envelope_sweep_has_no_violation() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("envelope");
    let base = root().join("scenarios/paper_1x3_fixed_targets.toml");
    ok(orchestrator()
        .args(["sweep", "--base", base.to_str().unwrap()])
        .args(["--wind", "11,15,20", "--direction", "-7,4", "--seed", "3,4"])
        .args(["--ti", "0.06", "--algorithm", "gauss_seidel,jacobi"])
        .args(["--stop-time", "1800", "--jobs", "2", "--quiet"])
        .args(["--out", out.to_str().unwrap()]));
    let rows = sweep_rows(&out);
    assert_eq!(rows.len(), 72, "24 cases x 3 turbines");
    for r in &rows {
        assert_eq!(r["completed"], "1", "{r:?}");
        assert_limits_kept(r);
        assert!(
            r["time_to_target_s"].parse::<f64>().unwrap() <= 900.0,
            "{r:?}"
        );
    }
}

/// The two cases of the full envelope (1 h, TI 0.10, Jacobi) that broke a limit before the speed
/// guard's worst case started from the highest recent wind and the target's reachability was
/// judged in a design wind: 22 m/s, seed 3 (a waked inflow dipping 19.7 -> 12.5 -> 16.4 m/s for
/// one sample took turbine 3 to 1210 rpm) and 10 m/s, 10 deg, seed 1 (turbine 2 never reached its
/// -89 m target: the target was clipped in every lull and restored after it). Both now keep
/// every limit and reach every target within 900 s; the time reported is measured from the
/// request (before, it restarted at every new clip and read 0 s).
#[test]
#[ignore = "slow tier: 2 one-hour cases (scripts/test.sh runs it)"]
fn the_envelopes_former_failures_keep_every_limit() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let base = root().join("scenarios/paper_1x3_fixed_targets.toml");
    for (wind, direction, seed) in [("22", "0", "3"), ("10", "10", "1")] {
        let out = tmp.path().join(format!("w{wind}"));
        ok(orchestrator()
            .args(["sweep", "--base", base.to_str().unwrap()])
            .args(["--wind", wind, "--direction", direction, "--seed", seed])
            .args(["--ti", "0.10", "--algorithm", "jacobi"])
            .args(["--stop-time", "3600", "--jobs", "1", "--quiet"])
            .args(["--out", out.to_str().unwrap()]));
        let rows = sweep_rows(&out);
        assert_eq!(rows.len(), 3, "one case x 3 turbines");
        for r in &rows {
            assert_limits_kept(r);
            // Measured from the request, not from the last time a clip moved the target.
            let time: f64 = r["time_to_target_s"].parse().unwrap();
            assert!((300.0..=900.0).contains(&time), "{r:?}");
        }
    }
}
