//! Reset, independent and threaded instances, panics, Discard, model errors and non-finite outputs.

use crate::harness::*;
use crate::*;

#[test]
fn reset_then_rerun_gives_identical_outputs() {
    let fmu = Fmu::new("reset");
    let run = |fmu: &Fmu| {
        fmu.init(0.0, Some(5.0));
        assert_eq!(fmu.set_real(&[U, K], &[1.5, -3.0]), fmi2OK);
        let mut ys = fmu.run(0.0, 0.05, 40);
        assert_eq!(fmu.set_real(&[U], &[-0.5]), fmi2OK);
        ys.extend(fmu.run(2.0, 0.05, 40));
        ys.push(f64::from(fmu.integer(STEPS)));
        ys
    };
    let first = run(&fmu);
    assert_eq!(fmu.terminate(), fmi2OK);
    assert_eq!(fmu.reset(), fmi2OK);
    // Start values are back.
    assert_eq!(fmu.get_real(&[U, K, Y]), (fmi2OK, vec![0.0, 2.0, 0.0]));
    assert_eq!(fmu.integer(STEPS), 0);
    let second = run(&fmu);
    assert_eq!(
        first.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        second.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    // Reset from the middle of a run works too (and from initializationMode).
    assert_eq!(fmu.reset(), fmi2OK);
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter(), fmi2OK);
    assert_eq!(fmu.reset(), fmi2OK);
    assert_eq!(run(&fmu), first);
}

#[test]
fn two_instances_are_independent() {
    let a = Fmu::new("a");
    let b = Fmu::new("b");
    assert_eq!(b.set_real(&[TAU], &[0.25]), fmi2OK);
    a.init(0.0, None);
    b.init(0.0, None);
    assert_eq!(a.set_real(&[U], &[1.0]), fmi2OK);
    assert_eq!(b.set_real(&[U], &[-1.0]), fmi2OK);
    let mut ya = Vec::new();
    let mut yb = Vec::new();
    for k in 0..30 {
        let t = k as f64 * 0.1;
        assert_eq!(a.step(t, 0.1), fmi2OK);
        assert_eq!(b.step(t, 0.1), fmi2OK);
        ya.push(a.real(Y));
        yb.push(b.real(Y));
    }
    // Same as each instance alone.
    let solo = Fmu::new("solo");
    solo.init(0.0, None);
    assert_eq!(solo.set_real(&[U], &[1.0]), fmi2OK);
    assert_eq!(solo.run(0.0, 0.1, 30), ya);
    for (k, y) in yb.iter().enumerate() {
        assert!((y - lag_exact(2.0, -1.0, 0.25, (k + 1) as f64 * 0.1)).abs() < 1e-12);
    }
    // Errors of one are not seen by the other.
    assert_eq!(a.step(0.0, -1.0), fmi2Error);
    assert!(a.log.contains("fmi2DoStep"));
    assert!(!b.log.all().iter().any(|m| !m.starts_with("0|")));
}

#[test]
fn instances_run_on_worker_threads() {
    let fmus: Vec<Fmu> = (0..4).map(|i| Fmu::new(&format!("thread{i}"))).collect();
    let handles: Vec<_> = fmus
        .into_iter()
        .enumerate()
        .map(|(i, fmu)| {
            std::thread::spawn(move || {
                fmu.init(0.0, None);
                assert_eq!(fmu.set_real(&[U], &[i as f64]), fmi2OK);
                let y = *fmu.run(0.0, 0.01, 200).last().unwrap();
                (y, fmu)
            })
        })
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        let (y, _fmu) = h.join().unwrap();
        assert!((y - lag_exact(2.0, i as f64, 1.0, 2.0)).abs() < 1e-9);
    }
}

#[test]
fn panic_in_do_step_is_an_error_not_an_abort() {
    let fmu = Fmu::new("panic");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[PANIC_AT, U], &[0.25, 1.0]), fmi2OK);
    fmu.run(0.0, 0.1, 3);
    assert_eq!(fmu.step(0.3, 0.1), fmi2Error);
    assert!(
        fmu.log.contains(
            "3|logStatusError|panic|fmi2DoStep: internal error (panic): lag panicked at t = 0.3"
        ),
        "{:?}",
        fmu.log.all()
    );
    // Error state: no more stepping or setting, but Get* works for diagnostics.
    assert_eq!(fmu.step(0.4, 0.1), fmi2Error);
    assert!(fmu.log.contains("fmi2DoStep: illegal call in state error"));
    assert_eq!(fmu.set_real(&[U], &[0.0]), fmi2Error);
    assert!(fmu.real(Y) > 0.0);
    assert_eq!(fmu.terminate(), fmi2Error);
    // SAFETY: live instance.
    let last = unsafe { fmi2_export::runtime::last_error::<Lag>(fmu.c) }.unwrap();
    assert_eq!(last, "illegal call in state error");
    // Reset recovers.
    assert_eq!(fmu.reset(), fmi2OK);
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
}

#[test]
fn panic_in_instantiate_returns_null() {
    let dir = temp_dir("panic_dir");
    let log = Messages::default();
    let c = instantiate_raw(
        "p",
        fmi2CoSimulation,
        &guid(),
        Some(&file_uri(&dir)),
        &log,
        false,
    );
    assert!(c.is_null());
    assert!(
        log.contains("fmi2Instantiate: internal error (panic): instantiate was told to panic"),
        "{:?}",
        log.all()
    );
    let dir = temp_dir("fail_dir");
    let c = instantiate_raw(
        "f",
        fmi2CoSimulation,
        &guid(),
        Some(&file_uri(&dir)),
        &log,
        false,
    );
    assert!(c.is_null());
    assert!(log.contains("cannot instantiate the model: resources folder says no"));
}

#[test]
fn discard_ends_the_run_at_the_last_good_time() {
    let fmu = Fmu::new("discard");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[DISCARD_AT], &[0.5]), fmi2OK);
    fmu.run(0.0, 0.25, 2);
    assert_eq!(fmu.terminated(), (fmi2OK, false));
    assert_eq!(fmu.step(0.5, 0.25), fmi2Discard);
    assert!(fmu.log.contains("2|logStatusDiscard|discard|fmi2DoStep: step from t = 0.5 discarded: cannot step from t = 0.5"));
    assert_eq!(fmu.terminated(), (fmi2OK, true));
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 0.5));
    // Other status kinds have no answer.
    let mut st = -1;
    // SAFETY: live instance, valid out pointers.
    unsafe {
        assert_eq!(fmi2GetStatus(fmu.c, fmi2DoStepStatus, &mut st), fmi2Discard);
        let mut i = 0;
        assert_eq!(
            fmi2GetIntegerStatus(fmu.c, fmi2DoStepStatus, &mut i),
            fmi2Discard
        );
        let mut s: fmi2String = ptr::null();
        assert_eq!(
            fmi2GetStringStatus(fmu.c, fmi2PendingStatus, &mut s),
            fmi2Discard
        );
        let mut r = 0.0;
        assert_eq!(
            fmi2GetRealStatus(fmu.c, fmi2Terminated, &mut r),
            fmi2Discard
        );
    }
    // stepFailed: no DoStep, but outputs and Terminate.
    assert_eq!(fmu.step(0.5, 0.25), fmi2Error);
    assert!(fmu.log.contains("illegal call in state stepFailed"));
    assert_eq!(fmu.integer(STEPS), 2);
    assert_eq!(fmu.terminate(), fmi2OK);
}

#[test]
fn model_error_moves_to_error_state() {
    let fmu = Fmu::new("fail");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[FAIL_AT], &[0.1]), fmi2OK);
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
    assert_eq!(fmu.step(0.1, 0.1), fmi2Error);
    assert!(fmu.log.contains("fmi2DoStep: failed at t = 0.1"));
    assert_eq!(fmu.step(0.1, 0.1), fmi2Error);
    assert!(fmu.log.contains("illegal call in state error"));
    assert_eq!(fmu.integer(STEPS), 1);
    // SAFETY: SetDebugLogging is legal in every state.
    let status = unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 0, ptr::null()) };
    assert_eq!(status, fmi2OK);
    assert_eq!(fmu.reset(), fmi2OK);
    fmu.init(0.0, None);
}

#[test]
fn exit_initialization_errors_carry_the_model_message() {
    let fmu = Fmu::new("exit");
    assert_eq!(fmu.set_real(&[TAU], &[1e5]), fmi2OK);
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter(), fmi2OK);
    assert_eq!(fmu.exit(), fmi2Error);
    assert!(fmu.log.contains(
        "3|logStatusError|exit|fmi2ExitInitializationMode: tau = 100000 s outside [1e-6, 10000]"
    ));
    assert_eq!(fmu.step(0.0, 0.1), fmi2Error);
}

#[test]
fn non_finite_outputs_are_never_returned_silently() {
    let fmu = Fmu::new("nanout");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[NAN_AT], &[0.2]), fmi2OK);
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
    assert_eq!(fmu.step(0.1, 0.1), fmi2OK);
    let (s, v) = fmu.get_real(&[U, Y]);
    assert_eq!(s, fmi2Error);
    assert_eq!(v[1], -12345.0, "the NaN is not written");
    assert!(
        fmu.log.contains("fmi2GetReal: y = NaN is not finite"),
        "{:?}",
        fmu.log.all()
    );
}
