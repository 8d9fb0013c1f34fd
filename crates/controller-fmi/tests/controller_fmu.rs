//! The controller adapter through its `CoSimModel` contract: the committed modelDescription,
//! sampling inside DoStep for any communication step, and a closed loop with the plant adapter
//! (both FMU crates' models, no C ABI; the C ABI is exercised by fmpy in scripts/check_fmu.py).

use controller_fmi::Controller;
use controller_fmi::variables::{self, vr};
use fmi2_export::{CoSimModel, Log};
use std::path::Path;

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription/controller.xml");
    let xml = fmi2::write_model_description(&variables::variables());
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, &xml).unwrap();
    }
    let committed =
        std::fs::read_to_string(&path).expect("modelDescription/controller.xml is committed");
    assert!(
        committed == xml,
        "modelDescription/controller.xml drifted from the Rust table: run `cargo xtask md`"
    );
}

#[test]
fn start_values_are_the_instance_defaults() {
    fmi2_export::check_start_values::<Controller>(None).unwrap_or_else(|p| panic!("{p:#?}"));
}

fn run(h: f64, steps: usize) -> Vec<f64> {
    run_with_line(h, steps, plant_model::reference::LINE_LENGTH)
}

fn run_with_line(h: f64, steps: usize, line_length: f64) -> Vec<f64> {
    let table = Controller::variables(None).unwrap();
    let mut c = Controller::instantiate(None, &table).unwrap();
    let mut log = Log::new();
    c.set_real(vr::TARGET_Y, 40.0).unwrap();
    c.set_real(vr::LINE_LENGTH, line_length).unwrap();
    c.exit_initialization(&mut log).unwrap();
    let mut yaws = Vec::new();
    for k in 0..steps {
        c.do_step(k as f64 * h, h, &mut log).unwrap();
        yaws.push(c.get_real(vr::YAW).unwrap());
    }
    yaws
}

#[test]
fn outputs_follow_the_sample_instants_for_any_communication_step() {
    // Ts = 1 s: 0.25 s steps see each sample once and hold in between; 2 s steps run two
    // samples per call. With held inputs, the yaw after 8 s is the same.
    let fine = run(0.25, 32);
    let coarse = run(2.0, 4);
    let unit = run(1.0, 8);
    assert!((fine[31] - unit[7]).abs() < 1e-12 && (coarse[3] - unit[7]).abs() < 1e-12);
    assert_eq!(fine[0], fine[3], "held between samples");
    assert!(unit[7] > unit[0], "the yaw ramps toward the target");
}

#[test]
fn a_saved_state_continues_as_the_instance_would() {
    // canGetAndSetFMUstate: the runtime's fmi2GetFMUstate is a clone of the model. A clone taken
    // mid-run (schedule, estimator, QP solutions, filters) gives the same outputs bit for bit,
    // through a target change, and restoring it rewinds the instance.
    let table = Controller::variables(None).unwrap();
    let mut a = Controller::instantiate(None, &table).unwrap();
    let mut log = Log::new();
    a.set_real(vr::TARGET_Y, 40.0).unwrap();
    a.exit_initialization(&mut log).unwrap();
    let outputs =
        |c: &Controller| [vr::PITCH, vr::TORQUE, vr::YAW].map(|v| c.get_real(v).unwrap().to_bits());
    for k in 0..30 {
        a.do_step(f64::from(k), 1.0, &mut log).unwrap();
    }
    let saved = a.clone();
    let mut b = saved.clone();
    let mut run = |c: &mut Controller| {
        let mut out = Vec::new();
        for k in 30..90 {
            if k == 60 {
                c.set_real(vr::TARGET_Y, -30.0).unwrap();
            }
            c.do_step(f64::from(k), 1.0, &mut log).unwrap();
            out.push(outputs(c));
        }
        out
    };
    let (ra, rb) = (run(&mut a), run(&mut b));
    assert_eq!(ra, rb);
    let mut rewound = saved;
    assert_eq!(run(&mut rewound), ra);
}

#[test]
fn the_shared_line_length_reaches_the_prediction_model() {
    // `mooring.line_length` is the plant's parameter name too, so one scenario value sets
    // both; a shorter line stiffens the mooring the MPC predicts with, and the plan changes.
    let table = Controller::variables(None).unwrap();
    let shared = table
        .by_name("mooring.line_length")
        .expect("the plant's name");
    assert_eq!(shared.vr, vr::LINE_LENGTH);
    let (paper, short) = (run_with_line(1.0, 60, 920.0), run_with_line(1.0, 60, 880.0));
    assert!(
        paper.iter().zip(&short).any(|(a, b)| (a - b).abs() > 1e-9),
        "the yaw plan ignores the line length"
    );
}

#[test]
fn bad_parameters_fail_at_initialisation_naming_them() {
    let table = Controller::variables(None).unwrap();
    let mut c = Controller::instantiate(None, &table).unwrap();
    c.set_real(vr::SPEED_REF, 200.0).unwrap();
    let e = c.exit_initialization(&mut Log::new()).unwrap_err();
    assert!(e.message().contains("generator_speed_ref = 200"), "{e}");
}

/// Found by the FMI fuzzer: a master that jumped t far ahead made one DoStep run every skipped
/// sample (minutes of QPs); and a step of days ran a sample per second of it. The skipped samples
/// are now not run, and a step of more than an hour of samples is refused, naming the limit.
#[test]
fn a_time_jump_skips_samples_and_an_overlong_step_is_refused() {
    let table = Controller::variables(None).unwrap();
    let mut c = Controller::instantiate(None, &table).unwrap();
    let mut log = Log::new();
    c.set_real(vr::TARGET_Y, 40.0).unwrap();
    c.exit_initialization(&mut log).unwrap();
    c.do_step(0.0, 1.0, &mut log).unwrap();
    let started = std::time::Instant::now();
    c.do_step(1.0e9, 1.0, &mut log).unwrap();
    // One sample, not a billion (generous bound; a sample takes microseconds).
    assert!(started.elapsed().as_secs_f64() < 5.0);
    assert!(c.get_real(vr::YAW).unwrap().is_finite());
    let e = c.do_step(1.0e9 + 1.0, 3601.0, &mut log).unwrap_err();
    assert!(
        e.message().contains("spans 3601 samples") && e.message().contains("limit of 3600"),
        "{}",
        e.message()
    );
    c.do_step(1.0e9 + 1.0, 3600.0, &mut log).unwrap();
}

/// Found by the FMI fuzzer: with a start time of 1e17 s, consecutive sample times round to the
/// same double and DoStep never returned. It now refuses, naming the time and the sample time.
#[test]
fn a_start_time_too_large_for_the_sample_time_is_refused() {
    let table = Controller::variables(None).unwrap();
    let mut c = Controller::instantiate(None, &table).unwrap();
    let mut log = Log::new();
    c.enter_initialization(1.0e17, None, &mut log).unwrap();
    c.exit_initialization(&mut log).unwrap();
    let e = c.do_step(1.0e17, 1000.0, &mut log).unwrap_err();
    assert!(e.message().contains("time too large"), "{}", e.message());
}

/// Found by the FMI fuzzer: an initial torque above `torque_max` left the first sample's rate
/// window empty and `f64::clamp` panicked (caught at the FMI boundary as fmi2Error). Such
/// initial commands are now refused at initialisation, naming the parameter and its limits.
#[test]
fn initial_commands_outside_the_limits_are_refused_naming_them() {
    let table = Controller::variables(None).unwrap();
    for (vr, value, name) in [
        (vr::INITIAL_TORQUE, 9.0e5, "initial_generator_torque"),
        (vr::INITIAL_PITCH, 0.9, "initial_pitch"),
    ] {
        let mut c = Controller::instantiate(None, &table).unwrap();
        let mut log = Log::new();
        c.set_real(vr::TORQUE_MAX, 1.0e5).unwrap();
        c.set_real(vr, value).unwrap();
        let e = c.exit_initialization(&mut log).unwrap_err();
        assert!(e.message().contains(name), "{}", e.message());
    }
}
