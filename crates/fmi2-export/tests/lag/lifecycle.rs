//! The instance life cycle: the happy path, instantiation failures, illegal call sequences, the experiment set-up.

use crate::harness::*;
use crate::*;

#[test]
fn happy_path() {
    // SAFETY: static strings.
    unsafe {
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
    }
    let fmu = Fmu::new("happy");
    // Instantiated: start values are answered and inputs/parameters can be set.
    assert_eq!(fmu.get_real(&[U, TAU, K]), (fmi2OK, vec![0.0, 1.0, 2.0]));
    assert_eq!(fmu.set_real(&[TAU], &[0.5]), fmi2OK);
    assert_eq!(fmu.integer(MAX_STEPS), 1000);
    assert!(!fmu.boolean(CLAMP));
    assert_eq!(fmu.string(LABEL), "lag");
    fmu.init(0.0, Some(10.0));
    assert_eq!(fmu.set_real(&[U, K], &[1.0, 3.0]), fmi2OK);
    let h = 0.01;
    let ys = fmu.run(0.0, h, 100);
    for (k, y) in ys.iter().enumerate() {
        let t = (k + 1) as f64 * h;
        assert!(
            (y - lag_exact(3.0, 1.0, 0.5, t)).abs() < 1e-12,
            "t = {t}: {y}"
        );
    }
    assert_eq!(fmu.integer(STEPS), 100);
    let (s, t) = fmu.last_successful_time();
    assert_eq!(s, fmi2OK);
    assert!((t - 1.0).abs() < 1e-12);
    assert_eq!(fmu.terminated(), (fmi2OK, false));
    assert_eq!(fmu.terminate(), fmi2OK);
    // Terminated: outputs still readable, stepping not.
    assert!(fmu.real(Y) > 0.0);
    assert_eq!(fmu.step(1.0, h), fmi2Error);
    // Errors were logged only for that illegal DoStep.
    let errors: Vec<_> = fmu
        .log
        .all()
        .into_iter()
        .filter(|m| !m.starts_with("0|"))
        .collect();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].contains("3|logStatusError|happy|fmi2DoStep: illegal call in state terminated")
    );
}

#[test]
fn guid_mismatch_returns_null_and_logs() {
    let log = Messages::default();
    let c = instantiate_raw("g", fmi2CoSimulation, "{not-the-guid}", None, &log, false);
    assert!(c.is_null());
    let want = format!(
        "fmi2Instantiate: GUID mismatch: got {{not-the-guid}}, expected {}",
        guid()
    );
    assert!(log.contains(&want), "{:?}", log.all());
    assert!(log.all()[0].starts_with("3|logStatusError|g|"));
}

#[test]
fn wrong_fmu_type_returns_null() {
    let log = Messages::default();
    let c = instantiate_raw("me", fmi2ModelExchange, &guid(), None, &log, false);
    assert!(c.is_null());
    assert!(
        log.contains("fmuType 0 is not supported"),
        "{:?}",
        log.all()
    );
    let c = instantiate_raw("bad", 42, &guid(), None, &log, false);
    assert!(c.is_null());
}

#[test]
fn instantiate_without_callbacks_or_logger() {
    let name = c"quiet";
    let g = CString::new(guid()).unwrap();
    // SAFETY: valid strings; NULL callbacks are allowed.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            1,
        )
    };
    assert!(!c.is_null());
    // SAFETY: live instance; errors are not logged anywhere but still returned.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), fmi2Error);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), fmi2OK);
        fmi2FreeInstance(c);
    }
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    // SAFETY: valid strings and callbacks with a NULL logger; a wrong GUID must not crash.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            c"x".as_ptr(),
            ptr::null(),
            &cb,
            0,
            1,
        )
    };
    assert!(c.is_null());
    // SAFETY: NULL GUID and NULL name are tolerated (mismatch / empty name).
    let c = unsafe {
        fmi2Instantiate(
            ptr::null(),
            fmi2CoSimulation,
            ptr::null(),
            ptr::null(),
            &cb,
            0,
            1,
        )
    };
    assert!(c.is_null());
}

#[test]
fn illegal_sequences_return_error_and_change_nothing() {
    let fmu = Fmu::new("seq");
    assert_eq!(fmu.step(0.0, 0.1), fmi2Error);
    assert!(
        fmu.log
            .contains("3|logStatusError|seq|fmi2DoStep: illegal call in state instantiated")
    );
    assert_eq!(fmu.exit(), fmi2Error);
    assert!(
        fmu.log
            .contains("fmi2ExitInitializationMode: illegal call in state instantiated")
    );
    assert_eq!(fmu.terminate(), fmi2Error);
    // Still in instantiated: the legal sequence works.
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter(), fmi2OK);
    assert_eq!(fmu.enter(), fmi2Error);
    assert!(
        fmu.log
            .contains("fmi2EnterInitializationMode: illegal call in state initializationMode")
    );
    assert_eq!(fmu.setup(0.0, None), fmi2Error);
    assert_eq!(fmu.step(0.0, 0.1), fmi2Error);
    assert_eq!(fmu.exit(), fmi2OK);
    assert_eq!(fmu.exit(), fmi2Error);
    assert!(fmu.log.contains("illegal call in state stepComplete"));
    // A fixed parameter after initialization: error naming it, value unchanged.
    assert_eq!(fmu.set_real(&[TAU], &[2.0]), fmi2Error);
    assert!(
        fmu.log
            .contains("fmi2SetReal: fixed parameter 'tau' cannot be set after initialization"),
        "{:?}",
        fmu.log.all()
    );
    assert_eq!(fmu.real(TAU), 1.0);
    // SAFETY: arrays of one element.
    let s = unsafe { fmi2SetBoolean(fmu.c, &CLAMP, 1, &fmi2True) };
    assert_eq!(s, fmi2Error);
    assert!(
        fmu.log
            .contains("fixed parameter 'clamp' cannot be set after initialization")
    );
    // An output can never be set; a constant neither.
    assert_eq!(fmu.set_real(&[Y], &[1.0]), fmi2Error);
    assert!(
        fmu.log
            .contains("continuous output 'y' cannot be set in state stepComplete")
    );
    assert_eq!(fmu.set_real(&[VERSION], &[2.0]), fmi2Error);
    assert!(fmu.log.contains("constant local 'version' cannot be set"));
    // Tunable parameter and input are fine, and stepping still works.
    assert_eq!(fmu.set_real(&[K, U], &[1.0, 1.0]), fmi2OK);
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
    assert!((fmu.real(Y) - lag_exact(1.0, 1.0, 1.0, 0.1)).abs() < 1e-12);
    // Status queries are not legal in instantiated.
    assert_eq!(fmu.reset(), fmi2OK);
    assert_eq!(fmu.last_successful_time().0, fmi2Error);
}

#[test]
fn setup_experiment_is_optional() {
    let fmu = Fmu::with("nosetup", None, true);
    assert_eq!(fmu.enter(), fmi2OK);
    assert!(
        fmu.log
            .contains("fmi2SetupExperiment was not called: startTime = 0")
    );
    assert!(fmu.log.contains("model: init from 0 to None"));
    assert_eq!(fmu.exit(), fmi2OK);
    assert_eq!(fmu.step(0.0, 0.5), fmi2OK);
}

#[test]
fn setup_experiment_validates_times() {
    let fmu = Fmu::new("times");
    assert_eq!(fmu.setup(f64::NAN, None), fmi2Error);
    assert_eq!(fmu.setup(5.0, Some(1.0)), fmi2Error);
    assert!(
        fmu.log
            .contains("stopTime = 1 must be finite and >= startTime = 5")
    );
    fmu.init(5.0, Some(6.0));
    assert_eq!(fmu.step(5.0, 0.5), fmi2OK);
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 5.5));
}
