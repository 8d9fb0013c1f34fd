//! Whole-farm system files: `orchestrator export --format ssp|osp` of the closed-loop farm, run
//! in OSP libcosim (libcosimpy in the project venv, `scripts/libcosim_run.py`) and compared with
//! the orchestrator's own Jacobi run of the same scenario value by value; `orchestrator run` of
//! the exported `.ssp`; and what cannot be exported.

mod common;

use common::{orchestrator, require_fmus, root, venv_python};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn ok(c: &mut Command) -> String {
    let o = c.output().expect("run");
    assert!(
        o.status.success(),
        "{c:?} failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn failed(c: &mut Command) -> String {
    let o = c.output().expect("run");
    assert!(!o.status.success(), "{c:?} should fail");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The paper's 1x3 scenario with fixed targets, as Jacobi over `stop` s, recording every output
/// (the default), with `wind` replacing its plant parameters.
fn paper_scenario(dir: &Path, stop: f64, plant_parameters: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper_1x3_fixed_targets.toml"))
        .unwrap()
        .replace("algorithm = \"gauss_seidel\"", "algorithm = \"jacobi\"")
        .replace("stop_time = 3600.0", &format!("stop_time = {stop:?}"))
        .replace(
            "\"../target/fmu/",
            &format!("\"{}/", root().join("target/fmu").display()),
        )
        .replace(
            "parameters = { \"actuation_mode\" = 1, \"wind.source\" = 3, \"mooring.line_length\" = 920.0 }",
            &format!("parameters = {{ {plant_parameters} }}"),
        );
    let cut = text.find("[record]").expect("the scenario records");
    let p = dir.join("farm.toml");
    std::fs::write(&p, &text[..cut]).unwrap();
    p
}

/// `time` -> column -> value of a CSV (headers without their `[unit]`).
fn table(path: &Path) -> (Vec<String>, HashMap<String, Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r
        .headers()
        .unwrap()
        .iter()
        .map(|h| h.split(" [").next().unwrap().to_string())
        .collect();
    let mut cols: HashMap<String, Vec<f64>> = HashMap::new();
    for rec in r.records() {
        for (h, v) in header.iter().zip(rec.unwrap().iter()) {
            cols.entry(h.clone())
                .or_default()
                .push(v.parse().unwrap_or_else(|_| panic!("{h} = {v}")));
        }
    }
    (header, cols)
}

/// Runs `system` in libcosim and checks every output at every step against the orchestrator's
/// CSV `ours` bit for bit; returns the number of values compared.
fn libcosim_matches(system: &Path, stop: f64, ours: &Path, tmp: &Path) -> usize {
    let out = tmp.join(format!(
        "libcosim-{}.csv",
        system.file_name().unwrap().to_string_lossy()
    ));
    ok(Command::new(venv_python())
        .arg(root().join("scripts/libcosim_run.py"))
        .arg(system)
        .arg(stop.to_string())
        .arg(&out));
    let (theirs_header, theirs) = table(&out);
    let (_, mine) = table(ours);
    let times = &mine["time"];
    let mut compared = 0;
    for name in &theirs_header {
        let column = mine
            .get(name)
            .unwrap_or_else(|| panic!("libcosim records '{name}', the orchestrator does not"));
        for (k, v) in theirs[name].iter().enumerate() {
            // libcosim's rows start after the first step; ours at the start time.
            let t = theirs["time"][k];
            let row = times
                .iter()
                .position(|x| *x == t)
                .unwrap_or_else(|| panic!("libcosim time {t} s is not a row of ours"));
            assert!(
                v.to_bits() == column[row].to_bits(),
                "{}: {name} at t = {t} s: libcosim {v:e}, orchestrator {:e}",
                system.display(),
                column[row]
            );
            compared += 1;
        }
    }
    assert_eq!(
        theirs["time"].len() + 1,
        times.len(),
        "rows after every step"
    );
    compared
}

fn check_farm(tmp: &Path, scenario: &Path, stop: f64) {
    let ours = tmp.join("ours");
    ok(orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&ours)
        .arg(scenario));
    let ssp = tmp.join("farm.ssp");
    let osp = tmp.join("osp/OspSystemStructure.xml");
    let said = ok(orchestrator()
        .args(["export", "--format", "ssp", "--out"])
        .arg(&ssp)
        .arg(scenario));
    assert!(said.contains("connections"), "{said}");
    ok(orchestrator()
        .args(["export", "--format", "osp", "--out"])
        .arg(&osp)
        .arg(scenario));
    // The exported .ssp runs in the orchestrator itself with the same bytes.
    let back = tmp.join("back");
    ok(orchestrator()
        .args(["run", "--quiet", "--out"])
        .arg(&back)
        .arg(&ssp));
    // (It records every output; the scenario may record fewer.)
    let (names, mine) = table(&ours.join("timeseries.csv"));
    let (_, again) = table(&back.join("timeseries.csv"));
    for n in &names {
        let (a, b) = (&mine[n], &again[n]);
        assert!(
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{n}: the .ssp run differs from the scenario's"
        );
    }
    // libcosim records every output: compared with the .ssp run, which records them all.
    let csv = back.join("timeseries.csv");
    let a = libcosim_matches(&ssp, stop, &csv, tmp);
    let b = libcosim_matches(&osp, stop, &csv, tmp);
    assert_eq!(a, b);
    assert!(a > 5000, "{a} values compared");
    println!(
        "{}: libcosim from SSP and from OSP: {a} values each, bit-identical",
        scenario.display()
    );
}

/// The closed-loop 1x3 farm (plant and three controller FMUs, 33 connections) in libcosim from
/// the SSP and from the OSP file: every output identical to the orchestrator's Jacobi run.
#[test]
fn the_closed_loop_farm_runs_identically_in_libcosim_from_ssp_and_osp() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let sc = paper_scenario(
        tmp.path(),
        90.0,
        "\"actuation_mode\" = 1, \"wind.source\" = 3, \"mooring.line_length\" = 920.0",
    );
    check_farm(tmp.path(), &sc, 90.0);
}

/// A case the first was not written for: another wind (Von Karman, 11 m/s, seed 7, 8 deg off
/// the axis) and a 2x2 grid generated by `scenario new`, the layout's own plant FMU included.
#[test]
fn a_2x2_farm_in_turned_wind_runs_identically_in_libcosim() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let farm = tmp.path().join("grid.toml");
    std::fs::write(
        &farm,
        "[grid]\nrows = 2\ncolumns = 2\nspacing_x = 882.0\nspacing_y = 882.0\ninitial_offset_x = 84.0\n",
    )
    .unwrap();
    let sc = tmp.path().join("grid_scenario.toml");
    ok(orchestrator()
        .args(["scenario", "new", "--fmu-dir", "target/fmu", "--farm"])
        .arg(&farm)
        .arg("--out")
        .arg(&sc));
    let text = std::fs::read_to_string(&sc).unwrap();
    assert!(text.contains("algorithm = \"gauss_seidel\""), "{text}");
    let text = text
        .replace("algorithm = \"gauss_seidel\"", "algorithm = \"jacobi\"")
        .replace("stop_time = 3600.0", "stop_time = 60.0");
    let text = match text.find("[record]") {
        Some(cut) => text[..cut].to_string(),
        None => text,
    };
    // 11 m/s from 8 deg off the x axis, seed 7, and targets that move every platform.
    let (u, v) = (
        11.0 * 8f64.to_radians().cos(),
        11.0 * 8f64.to_radians().sin(),
    );
    let text = text
        .replace(
            "\"wind.mean_u\" = 14.0, \"wind.mean_v\" = 0.0",
            &format!("\"wind.mean_u\" = {u:?}, \"wind.mean_v\" = {v:?}"),
        )
        .replace("\"wind.seed\" = 1", "\"wind.seed\" = 7")
        .replace(
            "target_y = [0.0, 0.0, 882.0, 882.0]",
            "target_y = [40.0, -40.0, 922.0, 842.0]",
        );
    assert!(text.contains("\"wind.seed\" = 7") && text.contains("922.0"));
    std::fs::write(&sc, &text).unwrap();
    check_farm(tmp.path(), &sc, 60.0);
}

/// What no system file holds is refused with its line; Gauss-Seidel is exported with a warning.
#[test]
fn events_input_files_and_conversions_are_not_exported() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let sc = paper_scenario(
        tmp.path(),
        10.0,
        "\"actuation_mode\" = 1, \"wind.source\" = 3",
    );
    let text = std::fs::read_to_string(&sc).unwrap();
    let with_event = tmp.path().join("event.toml");
    std::fs::write(
        &with_event,
        format!("{text}\n[[event]]\ntime = 5.0\nset = {{ \"turbine_1.target_y\" = 10.0 }}\n"),
    )
    .unwrap();
    let line = text.lines().count() + 3;
    let e = failed(
        orchestrator()
            .args(["export", "--format", "ssp", "--out"])
            .arg(tmp.path().join("x.ssp"))
            .arg(&with_event),
    );
    assert!(
        e.contains(&format!("event.toml:{line}:")) && e.contains("no time events"),
        "{e}"
    );
    let gs = tmp.path().join("gs.toml");
    std::fs::write(
        &gs,
        text.replace("algorithm = \"jacobi\"", "algorithm = \"gauss_seidel\""),
    )
    .unwrap();
    let said = ok(orchestrator()
        .args(["export", "--format", "osp", "--out"])
        .arg(tmp.path().join("gs/OspSystemStructure.xml"))
        .arg(&gs));
    assert!(
        said.contains("warning") && said.contains("Jacobi"),
        "{said}"
    );
    let e = failed(
        orchestrator()
            .args(["export", "--format", "fmi", "--out"])
            .arg(tmp.path().join("x"))
            .arg(&gs),
    );
    assert!(e.contains("ssp or osp"), "{e}");
}

/// The three control tiers in one loop (plant, farm controller, three turbine controllers;
/// 54 connections) on a wind that steps to 8 deg at 60 s. The farm controller optimises at
/// start-up (120 s, on the first 2 min of estimates) and re-optimises at about 420 s (5 min
/// later, the wind settled), both within the run: libcosim from the SSP and from the OSP file
/// gives the orchestrator's Jacobi run bit for bit.
#[test]
fn the_three_tier_farm_runs_identically_in_libcosim() {
    require_fmus();
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/paper_1x3_realtime.toml"))
        .unwrap()
        .replace("algorithm = \"gauss_seidel\"", "algorithm = \"jacobi\"")
        .replace("stop_time = 3600.0", "stop_time = 600.0")
        .replace(
            "\"wind.change.start\" = 1500.0",
            "\"wind.change.start\" = 60.0",
        )
        .replace(
            "\"wind.change.duration\" = 600.0",
            "\"wind.change.duration\" = 0.0",
        )
        .replace(
            "\"../target/fmu/",
            &format!("\"{}/", root().join("target/fmu").display()),
        );
    assert!(text.contains("\"wind.change.start\" = 60.0"));
    let cut = text.find("[record]").expect("the scenario records");
    let sc = tmp.path().join("three_tier.toml");
    std::fs::write(&sc, &text[..cut]).unwrap();
    check_farm(tmp.path(), &sc, 600.0);
    let (_, ours) = table(&tmp.path().join("ours/timeseries.csv"));
    let count = ours["farm.reoptimisations"].last().copied();
    assert_eq!(count, Some(2.0), "the run covers a re-optimisation");
}
