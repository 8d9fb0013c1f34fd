//! The farm controller adapter through its `CoSimModel` contract: the committed
//! modelDescription, the start-up optimisation after the first 2 min, a direction step in its
//! inputs, noise below the trigger, the return to the unyawed layout at rated wind, the static
//! and the one-shot modes, and bad parameters. (fmpy drives the
//! packaged FMU in `scripts/check_fmu.py --profile farm_controller`.)

use farm_controller_fmi::FarmController;
use farm_controller_fmi::variables::{self, vr};
use fmi2_export::{CoSimModel, Log};

fn committed() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../modelDescription/farm_controller.xml");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn committed_model_description_matches_the_variable_table() {
    let xml =
        fmi2::write_model_description(&variables::variables(&plant_model::Layout::paper_1x3()));
    assert!(
        xml == committed(),
        "modelDescription/farm_controller.xml drifted: run `cargo xtask md`"
    );
}

/// An instance without calibration: the made-up downstream winds of [`measure`] (85 % of the
/// free stream, the platforms at their targets) would otherwise correct its model.
fn instance() -> FarmController {
    let table = FarmController::variables(None).unwrap();
    let mut c = FarmController::instantiate(None, &table).unwrap();
    c.set_boolean(vr::CALIBRATE, false).unwrap();
    c
}

/// Sets the three turbines' inputs: turbine 1 unwaked, the others at 85 % of its speed.
fn measure(c: &mut FarmController, speed: f64, direction: f64) {
    for i in 1..=3u32 {
        let x = c.get_real(i * vr::STRIDE + vr::T_TARGET_X).unwrap();
        let y = c.get_real(i * vr::STRIDE + vr::T_TARGET_Y).unwrap();
        c.set_real(i * vr::STRIDE + vr::T_X, x).unwrap();
        c.set_real(i * vr::STRIDE + vr::T_Y, y).unwrap();
        let s = if i == 1 { speed } else { 0.85 * speed };
        c.set_real(i * vr::STRIDE + vr::T_WIND_SPEED, s).unwrap();
        c.set_real(i * vr::STRIDE + vr::T_WIND_DIRECTION, direction)
            .unwrap();
    }
}

fn targets_y(c: &FarmController) -> Vec<f64> {
    (1..=3u32)
        .map(|i| c.get_real(i * vr::STRIDE + vr::T_TARGET_Y).unwrap())
        .collect()
}

#[test]
fn the_start_up_layout_comes_once_the_estimate_spans_the_optimise_window() {
    let mut c = instance();
    let mut log = Log::new();
    c.exit_initialization(&mut log).unwrap();
    // Until the first sample: the neutral positions (a master may pass the plant's values from
    // before its initialisation, so none are trusted then).
    assert_eq!(targets_y(&c), vec![0.0, 0.0, 0.0]);
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 0);
    assert_eq!(c.get_integer(vr::LAYOUT_CHOICE).unwrap(), -1);
    measure(&mut c, 14.0, 0.0);
    c.do_step(0.0, 1.0, &mut log).unwrap();
    // The first sample dispatches the power targets (scenario 1: rated) and waits for 2 min
    // of estimates before it optimises.
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 0);
    let p: f64 = (1..=3u32)
        .map(|i| c.get_real(i * vr::STRIDE + vr::T_POWER_TARGET).unwrap())
        .sum();
    assert_eq!(p, 15e6);
    run(&mut c, &mut log, 1.0, 120.0, 1.0, |_| (14.0, 0.0));
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 0);
    run(&mut c, &mut log, 120.0, 121.0, 1.0, |_| (14.0, 0.0));
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 1);
    assert_eq!(c.get_real(vr::LAST_TIME).unwrap(), 120.0);
    assert_eq!(c.get_integer(vr::LAYOUT_CHOICE).unwrap(), 0);
    assert!(c.get_real(vr::PREDICTED_GAIN).unwrap() > 0.01);
    let y = targets_y(&c);
    // The paper's scenario-1 pattern: turbines 1 and 3 to one side, turbine 2 to the other.
    assert!(y[0] * y[1] < 0.0 && y[1] * y[2] < 0.0, "{y:?}");
    assert!(y.iter().all(|v| v.abs() > 30.0 && v.abs() < 150.0), "{y:?}");
    assert!(
        log.entries()
            .iter()
            .any(|e| e.message.contains("layout optimised") && e.message.contains("Searched"))
    );
}

fn run(
    c: &mut FarmController,
    log: &mut Log,
    from: f64,
    to: f64,
    h: f64,
    wind: impl Fn(f64) -> (f64, f64),
) {
    let mut t = from;
    while t < to - 1e-9 {
        let (s, d) = wind(t);
        measure(c, s, d);
        c.do_step(t, h, log).unwrap();
        t += h;
    }
}

#[test]
fn a_direction_step_moves_the_targets_and_noise_below_the_trigger_does_not() {
    // Below rated (10 m/s), where moving out of the wakes pays.
    let mut c = instance();
    let mut log = Log::new();
    c.exit_initialization(&mut log).unwrap();
    run(&mut c, &mut log, 0.0, 124.0, 4.0, |_| (10.0, 0.0));
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 1);
    let first = targets_y(&c);
    // 20 min of noise: +-1.5 deg and +-0.6 m/s about 10 m/s along x, in 4-s steps.
    run(&mut c, &mut log, 124.0, 1200.0, 4.0, |t| {
        let k = (t as u64 * 7919) % 200;
        let noise = k as f64 / 100.0 - 1.0;
        (10.0 + 0.6 * noise, (1.5 * noise).to_radians())
    });
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 1);
    assert_eq!(targets_y(&c), first);
    // A step to +8 deg at t = 1200 s.
    run(&mut c, &mut log, 1200.0, 1800.0, 4.0, |_| {
        (10.0, 8f64.to_radians())
    });
    assert!(c.get_integer(vr::REOPTIMISATIONS).unwrap() >= 2);
    let t_last = c.get_real(vr::LAST_TIME).unwrap();
    assert!(t_last > 1200.0 && t_last < 1500.0, "{t_last}");
    let est = c.get_real(vr::ESTIMATE_DIRECTION).unwrap().to_degrees();
    assert!(est > 2.0 && est <= 8.0 + 1e-9, "{est}");
    let after = targets_y(&c);
    assert_ne!(after, first);
    // The wakes deflect toward +y with the turn, and the layout follows: the yaws' centre of
    // the row's targets moves toward +y.
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(mean(&after) > mean(&first), "{first:?} -> {after:?}");
    assert_eq!(c.get_integer(vr::REFUSED).unwrap(), 0);
}

#[test]
fn at_rated_wind_after_a_turn_the_targets_return_to_the_unyawed_layout() {
    // 14 m/s: along x the row gains by moving; turned 8 deg the wakes mostly miss the rotors,
    // all of them at rated, and no yawed layout predicts min_gain (1 %) more.
    let mut c = instance();
    let mut log = Log::new();
    c.exit_initialization(&mut log).unwrap();
    run(&mut c, &mut log, 0.0, 124.0, 4.0, |_| (14.0, 0.0));
    assert_eq!(c.get_integer(vr::LAYOUT_CHOICE).unwrap(), 0);
    assert!(targets_y(&c).iter().all(|y| y.abs() > 30.0));
    run(&mut c, &mut log, 124.0, 1800.0, 4.0, |t| {
        (14.0, if t < 600.0 { 0.0 } else { 8f64.to_radians() })
    });
    assert!(c.get_integer(vr::REOPTIMISATIONS).unwrap() >= 2);
    assert_eq!(c.get_integer(vr::LAYOUT_CHOICE).unwrap(), 2);
    assert_eq!(c.get_real(vr::PREDICTED_GAIN).unwrap(), 0.0);
    assert!(
        targets_y(&c).iter().all(|y| y.abs() < 1.0),
        "{:?}",
        targets_y(&c)
    );
    for i in 1..=3u32 {
        assert_eq!(c.get_real(i * vr::STRIDE + vr::T_YAW_PLAN).unwrap(), 0.0);
    }
    // The static farm (reposition = false) never leaves the unyawed layout.
    let mut c = instance();
    c.set_boolean(vr::REPOSITION, false).unwrap();
    c.exit_initialization(&mut log).unwrap();
    run(&mut c, &mut log, 0.0, 1800.0, 4.0, |t| {
        (14.0, if t < 600.0 { 0.0 } else { 8f64.to_radians() })
    });
    assert!(c.get_integer(vr::REOPTIMISATIONS).unwrap() >= 2);
    assert!(
        targets_y(&c).iter().all(|y| y.abs() < 1.0),
        "{:?}",
        targets_y(&c)
    );
}

#[test]
fn the_model_correction_follows_the_measured_rotor_winds() {
    let table = FarmController::variables(None).unwrap();
    let mut c = FarmController::instantiate(None, &table).unwrap();
    let mut log = Log::new();
    c.exit_initialization(&mut log).unwrap();
    for i in 1..=3u32 {
        assert_eq!(c.get_real(i * vr::STRIDE + vr::T_CORRECTION).unwrap(), 1.0);
    }
    // The platforms at their targets for 2 min; the downstream rotors at 85 % of 10 m/s.
    run(&mut c, &mut log, 0.0, 121.0, 1.0, |_| (10.0, 0.0));
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 1);
    let k: Vec<f64> = (1..=3u32)
        .map(|i| c.get_real(i * vr::STRIDE + vr::T_CORRECTION).unwrap())
        .collect();
    assert!((k[0] - 1.0).abs() < 1e-9, "{k:?}");
    assert!(
        k[1..].iter().all(|v| *v != 1.0 && (0.8..=1.2).contains(v)),
        "{k:?}"
    );
}

#[test]
fn the_one_shot_mode_holds_the_start_up_layout() {
    let mut c = instance();
    c.set_boolean(vr::REOPTIMISE, false).unwrap();
    let mut log = Log::new();
    c.exit_initialization(&mut log).unwrap();
    run(&mut c, &mut log, 0.0, 130.0, 10.0, |_| (14.0, 0.0));
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 1);
    let first = targets_y(&c);
    run(&mut c, &mut log, 130.0, 1800.0, 10.0, |t| {
        (
            if t < 600.0 { 14.0 } else { 11.0 },
            if t < 600.0 { 0.0 } else { 0.14 },
        )
    });
    assert_eq!(c.get_integer(vr::REOPTIMISATIONS).unwrap(), 1);
    assert_eq!(targets_y(&c), first);
}

#[test]
fn bad_parameters_are_named() {
    let mut c = instance();
    c.set_integer(vr::OBJECTIVE, 7).unwrap();
    let e = c.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(e.message().contains("objective = 7"), "{e}");
    let mut c = instance();
    c.set_real(vr::OPTIMISE_WINDOW, 1000.0).unwrap();
    let e = c.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(e.message().contains("optimise_window = 1000"), "{e}");
    let mut c = instance();
    c.set_real(vr::STRIDE + vr::T_NEUTRAL_X, 800.0).unwrap();
    let e = c.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(e.message().contains("turbines 1 and 2"), "{e}");
}
