//! The plant adapter through its `CoSimModel` contract: the committed modelDescription, layouts
//! from resources, and bad input. (The C ABI itself is exercised by `fmi2-export`'s tests and by
//! fmpy in `scripts/check_fmu.py`.)

use fmi2_export::{CoSimModel, Log};
use plant_fmi::Plant;
use plant_fmi::variables::{self, vr};
use plant_model::Layout;
use std::path::Path;

fn committed_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription/plant.xml")
}

#[test]
fn committed_model_description_matches_the_variable_table() {
    let xml = fmi2::write_model_description(&variables::variables(&Layout::paper_1x3()));
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(committed_path(), &xml).unwrap();
    }
    let committed =
        std::fs::read_to_string(committed_path()).expect("modelDescription/plant.xml is committed");
    assert!(
        committed == xml,
        "modelDescription/plant.xml drifted from the Rust table: run `cargo xtask md` (or BLESS=1 cargo test)"
    );
}

#[test]
fn start_values_are_the_instance_defaults() {
    fmi2_export::check_start_values::<Plant>(None).unwrap_or_else(|p| panic!("{p:#?}"));
}

fn resources(farm: &str) -> tempdir::Dir {
    let d = tempdir::Dir::new();
    std::fs::write(d.path().join("farm.toml"), farm).unwrap();
    d
}

mod tempdir {
    /// A scratch folder removed on drop (no extra dependency).
    pub struct Dir(std::path::PathBuf);
    impl Dir {
        pub fn new() -> Self {
            use std::sync::atomic::{AtomicUsize, Ordering};
            static N: AtomicUsize = AtomicUsize::new(0);
            let p = std::env::temp_dir().join(format!(
                "fmu-plant-test-{}-{}",
                std::process::id(),
                N.fetch_add(1, Ordering::Relaxed)
            ));
            std::fs::create_dir_all(&p).unwrap();
            Self(p)
        }
        pub fn path(&self) -> &std::path::Path {
            &self.0
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

#[test]
fn a_corrupt_farm_file_is_named_with_its_line() {
    let d = resources("[grid]\nrows = 1\ncolumns = \n");
    let e = Plant::variables(Some(d.path())).unwrap_err().to_string();
    assert!(e.contains("farm.toml") && e.contains("line 3"), "{e}");
}

#[test]
fn a_farm_with_zero_turbines_is_refused() {
    let d = resources("[grid]\nrows = 0\ncolumns = 3\nspacing_x = 882\nspacing_y = 882\n");
    let e = Plant::variables(Some(d.path())).unwrap_err().to_string();
    assert!(e.contains("no turbine"), "{e}");
}

#[test]
fn any_layout_from_resources_runs() {
    let d = resources(
        "[grid]\nrows = 2\ncolumns = 2\nspacing_x = 630\nspacing_y = 504\ninitial_offset_x = 84\n",
    );
    let table = Plant::variables(Some(d.path())).unwrap();
    assert!(table.by_name("turbine[4].yaw").is_some() && table.by_name("turbine[5].yaw").is_none());
    let mut p = Plant::instantiate(Some(d.path()), &table).unwrap();
    let mut log = Log::new();
    p.exit_initialization(&mut log).unwrap();
    for k in 0..10 {
        p.do_step(10.0 * k as f64, 10.0, &mut log).unwrap();
    }
    let power = p.get_real(vr::FARM_POWER).unwrap();
    assert!(power.is_finite() && power > 1e6, "{power}");
    let x4 = p.get_real(4 * vr::STRIDE + vr::T_X).unwrap();
    assert!((x4 - 714.0).abs() < 20.0, "{x4}");
}

#[test]
fn turbines_placed_on_each_other_fail_at_initialisation() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_real(2 * vr::STRIDE + vr::T_NEUTRAL_X, 40.0).unwrap();
    let e = p.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(
        e.message().contains("turbines 1 and 2") && e.message().contains("minimum 126"),
        "{e}"
    );
}

#[test]
fn the_reference_wind_needs_its_resource() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_integer(vr::WIND_SOURCE, 3).unwrap();
    let e = p.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(e.message().contains("wind_reference.csv"), "{e}");
}

#[test]
fn rotor_mode_with_start_values_runs_at_rated_power() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_integer(vr::ACTUATION_MODE, 1).unwrap();
    p.set_integer(vr::WIND_SOURCE, 0).unwrap();
    p.exit_initialization(&mut Log::new()).unwrap();
    let p1 = p.get_real(vr::STRIDE + vr::T_POWER).unwrap();
    assert!((p1 - 5.0e6).abs() < 3e4, "{p1}");
    let wg = p.get_real(vr::STRIDE + vr::T_GENERATOR_SPEED).unwrap();
    assert!(
        (wg * 60.0 / std::f64::consts::TAU - 1173.7).abs() < 0.5,
        "{wg}"
    );
}

#[test]
fn an_absurd_communication_step_is_refused() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    let mut log = Log::new();
    p.exit_initialization(&mut log).unwrap();
    let e = p.do_step(0.0, 1e9, &mut log).unwrap_err();
    assert!(
        e.message().contains("h = 1000000000 s above the limit"),
        "{e}"
    );
    // The instance is still usable at the model level (the runtime decides the FMI state).
    p.do_step(0.0, 1.0, &mut log).unwrap();
}

#[test]
fn a_velocity_snapshot_shows_the_wakes() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    let path = std::env::temp_dir().join(format!("plant-snapshot-{}.csv", std::process::id()));
    p.set_integer(vr::WIND_SOURCE, 0).unwrap();
    p.set_real(vr::SNAPSHOT_TIME, 20.0).unwrap();
    p.set_real(vr::SNAPSHOT_SPACING, 21.0).unwrap();
    p.set_string(vr::SNAPSHOT_FILE, path.to_str().unwrap())
        .unwrap();
    let mut log = Log::new();
    p.exit_initialization(&mut log).unwrap();
    for k in 0..3 {
        p.do_step(10.0 * k as f64, 10.0, &mut log).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(
        text.starts_with("# velocity field at t = 20 s"),
        "{}",
        &text[..80]
    );
    let rows: Vec<[f64; 4]> = text
        .lines()
        .skip(2)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    // Behind turbine 1, on the centre line, halfway to turbine 2: waked; far to the side: free.
    let near = |x: f64, y: f64| {
        rows.iter()
            .min_by(|a, b| ((a[0] - x).hypot(a[1] - y)).total_cmp(&(b[0] - x).hypot(b[1] - y)))
            .unwrap()[2]
    };
    assert!(near(525.0, 0.0) < 12.5, "{}", near(525.0, 0.0));
    assert!((near(525.0, 480.0) - 14.0).abs() < 1e-9);
}

/// A plant of fixed platforms in a constant wind, with `setup` applied, run to `stop` in 10-s
/// steps; returns it and the log.
fn run_fixed(setup: impl Fn(&mut Plant), stop: f64) -> (Plant, Log) {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_integer(vr::WIND_SOURCE, 0).unwrap();
    p.set_boolean(vr::PLATFORM_FIXED, true).unwrap();
    setup(&mut p);
    let mut log = Log::new();
    p.exit_initialization(&mut log).unwrap();
    let steps = (stop / 10.0).round() as usize;
    for k in 0..steps {
        p.do_step(10.0 * k as f64, 10.0, &mut log).unwrap();
    }
    (p, log)
}

fn inflow_speed(p: &Plant, turbine: u32) -> f64 {
    p.get_real(turbine * vr::STRIDE + vr::T_WIND_SPEED).unwrap()
}

#[test]
fn a_turning_mean_wind_ends_where_the_turned_steady_wind_is() {
    let deg = f64::to_radians;
    let turn = |p: &mut Plant| {
        p.set_integer(vr::WIND_MEAN_SOURCE, 1).unwrap();
        p.set_real(vr::WIND_CHANGE_START, 100.0).unwrap();
        p.set_real(vr::WIND_CHANGE_DURATION, 300.0).unwrap();
        p.set_real(vr::WIND_CHANGE_SPEED, 14.0).unwrap();
        p.set_real(vr::WIND_CHANGE_DIRECTION, deg(10.0)).unwrap();
    };
    // Half way through the ramp: 5 deg, on the mean outputs and on the free stream.
    let (half, _) = run_fixed(turn, 250.0);
    let dir = half.get_real(vr::WIND_MEAN_DIRECTION).unwrap();
    assert!((dir - deg(5.0)).abs() < 1e-12, "{}", dir.to_degrees());
    let (u, v) = (
        half.get_real(vr::WIND_U).unwrap(),
        half.get_real(vr::WIND_V).unwrap(),
    );
    assert!((v.atan2(u) - deg(5.0)).abs() < 1e-12 && (u.hypot(v) - 14.0).abs() < 1e-12);
    // Long after the turn, the wakes have settled where a steady 10-deg wind puts them (the
    // wakes' lateral velocity relaxes with a time constant of about 150 s): turbine 2 leaves
    // turbine 1's wake.
    let (turned, _) = run_fixed(turn, 3000.0);
    let steady = |p: &mut Plant| {
        p.set_real(vr::WIND_MEAN_U, 14.0 * deg(10.0).cos()).unwrap();
        p.set_real(vr::WIND_MEAN_V, 14.0 * deg(10.0).sin()).unwrap();
    };
    let (steady, _) = run_fixed(steady, 3000.0);
    let (straight, _) = run_fixed(|_| {}, 3000.0);
    for t in 1..=3 {
        let (a, b) = (inflow_speed(&turned, t), inflow_speed(&steady, t));
        assert!((a - b).abs() < 1e-3, "turbine {t}: {a} vs {b}");
    }
    let (before, after) = (inflow_speed(&straight, 2), inflow_speed(&turned, 2));
    assert!(after > before + 1.5, "turbine 2: {before} -> {after}");
}

#[test]
fn the_mean_from_inputs_carries_the_turbulence() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_integer(vr::WIND_MEAN_SOURCE, 2).unwrap();
    p.set_real(vr::WIND_MEAN_IN_SPEED, 12.0).unwrap();
    p.set_real(vr::WIND_MEAN_IN_DIRECTION, 4f64.to_radians())
        .unwrap();
    let mut log = Log::new();
    p.exit_initialization(&mut log).unwrap();
    let mut speeds = Vec::new();
    for k in 0..120 {
        if k == 60 {
            // A direction beyond 15 deg runs, with one warning.
            p.set_real(vr::WIND_MEAN_IN_DIRECTION, 20f64.to_radians())
                .unwrap();
        }
        p.do_step(k as f64, 1.0, &mut log).unwrap();
        let (u, v) = (
            p.get_real(vr::WIND_U).unwrap(),
            p.get_real(vr::WIND_V).unwrap(),
        );
        speeds.push((u.hypot(v), v.atan2(u).to_degrees()));
    }
    assert_eq!(p.get_real(vr::WIND_MEAN_SPEED).unwrap(), 12.0);
    // Turbulence on top: the speed varies about 12 m/s (TI 3.6 %), the direction about 20 deg.
    let spread = speeds[..60]
        .iter()
        .map(|s| (s.0 - 12.0).abs())
        .fold(0.0, f64::max);
    assert!(spread > 0.05 && spread < 2.0, "{spread}");
    let turned = speeds[60..].iter().map(|s| s.1).sum::<f64>() / 60.0;
    assert!((turned - 20.0).abs() < 3.0, "{turned}");
    let mean = p.get_real(vr::WIND_MEAN_DIRECTION).unwrap();
    assert!((mean.to_degrees() - 20.0).abs() < 1e-12);
    let warnings: Vec<_> = log
        .entries()
        .iter()
        .filter(|e| e.message.contains("beyond 15 deg"))
        .collect();
    assert_eq!(warnings.len(), 1, "{:?}", log.entries());
    // Beyond 30 deg the step is refused (the FMI runtime refuses the value already, by the
    // variable's max).
    p.set_real(vr::WIND_MEAN_IN_DIRECTION, 31f64.to_radians())
        .unwrap();
    let e = p.do_step(120.0, 1.0, &mut log).unwrap_err();
    assert!(
        e.message().contains("wind_mean_in.direction") && e.message().contains("[-30, 30]"),
        "{e}"
    );
}

#[test]
fn a_changing_mean_needs_a_source_with_a_mean_and_a_valid_direction() {
    let table = Plant::variables(None).unwrap();
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_integer(vr::WIND_SOURCE, 2).unwrap();
    p.set_integer(vr::WIND_MEAN_SOURCE, 1).unwrap();
    let e = p.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(e.message().contains("wind.mean_source = 1 needs"), "{e}");
    // A steady mean 40 deg off the x axis is beyond the wakes' range.
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_real(vr::WIND_MEAN_U, 12.0).unwrap();
    p.set_real(vr::WIND_MEAN_V, 10.0).unwrap();
    let e = p.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(
        e.message().contains("wind.mean_u, wind.mean_v") && e.message().contains("39.8"),
        "{e}"
    );
}

#[test]
fn repeated_snapshots_are_written_at_their_times_and_need_a_time_in_the_name() {
    let table = Plant::variables(None).unwrap();
    let dir = std::env::temp_dir().join(format!("plant-snapshots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pattern = dir.join("field_{t}.csv");
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_integer(vr::WIND_SOURCE, 0).unwrap();
    p.set_real(vr::SNAPSHOT_TIME, 20.0).unwrap();
    p.set_real(vr::SNAPSHOT_EVERY, 30.0).unwrap();
    p.set_real(vr::SNAPSHOT_SPACING, 50.0).unwrap();
    p.set_string(vr::SNAPSHOT_FILE, pattern.to_str().unwrap())
        .unwrap();
    let mut log = Log::new();
    p.exit_initialization(&mut log).unwrap();
    for k in 0..10 {
        p.do_step(10.0 * k as f64, 10.0, &mut log).unwrap();
    }
    let mut written: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(
        written,
        ["field_20.csv", "field_50.csv", "field_80.csv"],
        "snapshots at 20 s and every 30 s up to 100 s"
    );
    // Without '{t}' every snapshot would overwrite the last: refused, naming the parameter.
    let mut p = Plant::instantiate(None, &table).unwrap();
    p.set_real(vr::SNAPSHOT_TIME, 20.0).unwrap();
    p.set_real(vr::SNAPSHOT_EVERY, 30.0).unwrap();
    p.set_string(vr::SNAPSHOT_FILE, "field.csv").unwrap();
    let e = p.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(format!("{e:?}").contains("snapshot.every"), "{e:?}");
}
