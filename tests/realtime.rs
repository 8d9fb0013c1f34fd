//! The three control tiers in one loop, end to end: `orchestrator study --realtime` on the
//! paper's 1x3 with the packaged FMUs. The re-optimising farm makes at least as much energy
//! after the wind changes as the static farm and the one-shot layout, beats the one-shot
//! layout after each turn, comes closest to the demand after the speed falls, and keeps every
//! limit; bad options are refused before anything runs.

mod common;

use common::{fmu_path, orchestrator, root};
use orchestrator::study::realtime::{Farm, RealtimeOptions, RealtimeRow, study};

fn find<'a>(rows: &'a [RealtimeRow], change: &str, scenario: &str, farm: Farm) -> &'a RealtimeRow {
    rows.iter()
        .find(|r| r.change == change && r.scenario == scenario && r.farm == farm)
        .unwrap_or_else(|| panic!("no row {change} {scenario} {farm:?}"))
}

#[test]
#[ignore = "slow tier: 18 two-hour closed-loop runs (scripts/test.sh runs it)"]
fn the_re_optimising_farm_makes_at_least_as_much_after_the_wind_changes() {
    fmu_path("farm_controller");
    let out = tempfile::tempdir().unwrap();
    let mut opts =
        RealtimeOptions::standard(None, out.path().to_path_buf(), root().join("target/fmu"));
    opts.seeds = vec![1];
    opts.parallel_runs = 2;
    let r = study(&opts, fmi2_host::stderr_sink()).unwrap();
    assert_eq!(r.rows.len(), 18);
    assert!(r.shortfalls.is_empty(), "{:#?}", r.shortfalls);
    for row in &r.rows {
        // Every limit of the robust-control issue, in every run.
        assert_eq!(row.limit_violations, 0, "{row:?}");
        assert!(row.energy_after > 0.0 && row.energy_before > 0.0);
    }
    // After each turn the re-optimising farm beats the one-shot layout in scenario 1: it
    // returns to the unyawed layout, where the turned wakes miss the rotors.
    for turn in ["turn+8deg", "turn-8deg"] {
        let (re, one) = (
            find(&r.rows, turn, "s1", Farm::Reoptimising),
            find(&r.rows, turn, "s1", Farm::OneShot),
        );
        assert!(
            re.energy_after > one.energy_after,
            "{turn}: {re:?} vs {one:?}"
        );
        assert!(re.final_target_y.iter().all(|y| y.abs() < 1.0), "{re:?}");
        // Before the change the two are the same farm.
        assert_eq!(re.energy_before, one.energy_before);
    }
    // Before the change, repositioning beats the static farm in scenario 1 (the paper's claim).
    let (re, st) = (
        find(&r.rows, "turn+8deg", "s1", Farm::Reoptimising),
        find(&r.rows, "turn+8deg", "s1", Farm::Static),
    );
    assert!(
        re.energy_before > 1.01 * st.energy_before,
        "{re:?} vs {st:?}"
    );
    // The speed falls below what the demand needs: the re-optimising farm comes closest.
    let re = find(&r.rows, "speed_to_11ms", "s2", Farm::Reoptimising);
    for farm in [Farm::Static, Farm::OneShot] {
        let other = find(&r.rows, "speed_to_11ms", "s2", farm);
        assert!(
            re.shortfall_after < 0.95 * other.shortfall_after,
            "{re:?} vs {other:?}"
        );
    }
    for f in [
        "realtime.csv",
        "REALTIME.md",
        "headline.png",
        "sway_turn+8deg_s1.png",
        "power_speed_to_11ms_s2.png",
        "contours_before_turn+8deg.png",
        "contours_after_turn-8deg.png",
    ] {
        assert!(out.path().join(f).is_file(), "{f}");
    }
    let md = std::fs::read_to_string(out.path().join("REALTIME.md")).unwrap();
    assert!(
        md.contains("at least as\n") || md.contains("at least as much"),
        "{md}"
    );
    // Every run can be repeated from its scenario, bit for bit.
    let dir = out.path().join("runs/seed1_turn+8deg_s1_re-optimising");
    let again = out.path().join("again");
    let o = orchestrator()
        .args(["run", dir.join("scenario.toml").to_str().unwrap(), "--out"])
        .arg(&again)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(dir.join("timeseries.csv")).unwrap(),
        std::fs::read(again.join("timeseries.csv")).unwrap()
    );
}

#[test]
fn bad_realtime_options_are_refused_before_anything_runs() {
    let out = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = orchestrator()
            .args(["study", "--realtime", "--out"])
            .arg(out.path().join("x"))
            .args(args)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?} succeeded");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let e = run(&["--turn-deg", "40"]);
    assert!(e.contains("--turn-deg 40") && e.contains("30"), "{e}");
    let e = run(&["--stop-time", "600"]);
    assert!(e.contains("--stop-time 600"), "{e}");
    let e = run(&["--fmu-dir", "/nonexistent"]);
    assert!(e.contains("/nonexistent/plant.fmu"), "{e}");
    let e = run(&["--objective", "max-wind"]);
    assert!(e.contains("--realtime runs both scenarios"), "{e}");
    let e = run(&["--seed", "3"]);
    assert!(e.contains("--seed"), "{e}");
    assert!(!out.path().join("x").join("runs").exists());
}
