//! Get and set: refused values (non-finite, out of range, unknown references, wrong types, NULL arrays), strings and booleans, step sizes.

use crate::harness::*;
use crate::*;

#[test]
fn non_finite_inputs_are_rejected_and_not_stored() {
    let fmu = Fmu::new("nan");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[U], &[0.25]), fmi2OK);
    assert_eq!(fmu.set_real(&[U], &[f64::NAN]), fmi2Error);
    assert!(
        fmu.log
            .contains("3|logStatusError|nan|fmi2SetReal: u: value NaN is not finite"),
        "{:?}",
        fmu.log.all()
    );
    assert_eq!(fmu.set_real(&[U], &[f64::INFINITY]), fmi2Error);
    assert!(fmu.log.contains("u: value inf is not finite"));
    assert_eq!(fmu.set_real(&[K], &[f64::NEG_INFINITY]), fmi2Error);
    assert!(fmu.log.contains("k: value -inf is not finite"));
    assert_eq!(fmu.real(U), 0.25);
    // Atomic: one bad element and nothing of the call is stored.
    assert_eq!(fmu.set_real(&[U, K], &[0.75, f64::NAN]), fmi2Error);
    assert_eq!(fmu.get_real(&[U, K]), (fmi2OK, vec![0.25, 2.0]));
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
}

#[test]
fn range_violations_are_rejected_and_not_stored() {
    let fmu = Fmu::new("range");
    assert_eq!(fmu.set_real(&[TAU], &[0.0]), fmi2Error);
    assert!(
        fmu.log
            .contains("fmi2SetReal: tau = 0 s outside [1e-6, inf]"),
        "{:?}",
        fmu.log.all()
    );
    assert_eq!(fmu.set_real(&[K], &[11.0]), fmi2Error);
    assert!(fmu.log.contains("k = 11 outside [-10, 10]"));
    assert_eq!(fmu.set_integer(&[MAX_STEPS], &[-1]), fmi2Error);
    assert!(
        fmu.log
            .contains("fmi2SetInteger: max_steps = -1 outside [0, 1000]"),
        "{:?}",
        fmu.log.all()
    );
    assert_eq!(fmu.get_real(&[TAU, K]), (fmi2OK, vec![1.0, 2.0]));
    assert_eq!(fmu.integer(MAX_STEPS), 1000);
    // Limits themselves are inside.
    assert_eq!(fmu.set_real(&[K, TAU], &[-10.0, 1e-6]), fmi2OK);
    assert_eq!(fmu.set_integer(&[MAX_STEPS], &[0]), fmi2OK);
    assert_eq!(fmu.integer(MAX_STEPS), 0);
}

#[test]
fn unknown_vr_wrong_type_and_null_arrays() {
    let fmu = Fmu::new("vr");
    assert_eq!(fmu.set_real(&[999], &[1.0]), fmi2Error);
    assert!(fmu.log.contains("fmi2SetReal: unknown value reference 999"));
    assert_eq!(fmu.get_real(&[U, 999]).0, fmi2Error);
    assert!(fmu.log.contains("fmi2GetReal: unknown value reference 999"));
    let mut i = [0];
    // SAFETY: arrays of one element.
    let status = unsafe { fmi2GetInteger(fmu.c, &U, 1, i.as_mut_ptr()) };
    assert_eq!(status, fmi2Error);
    assert!(fmu.log.contains("variable 'u' (vr 0) is Real, not Integer"));
    assert_eq!(fmu.set_integer(&[U], &[1]), fmi2Error);
    // SAFETY: nvr = 0 with NULL arrays is legal; nvr > 0 with NULL must be rejected.
    unsafe {
        assert_eq!(fmi2SetReal(fmu.c, ptr::null(), 0, ptr::null()), fmi2OK);
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 0, ptr::null_mut()), fmi2OK);
        assert_eq!(fmi2SetReal(fmu.c, ptr::null(), 2, ptr::null()), fmi2Error);
        assert_eq!(fmi2GetReal(fmu.c, &U, 1, ptr::null_mut()), fmi2Error);
        assert_eq!(fmi2SetString(fmu.c, &LABEL, 1, ptr::null()), fmi2Error);
        let null_str: fmi2String = ptr::null();
        assert_eq!(fmi2SetString(fmu.c, &LABEL, 1, &null_str), fmi2Error);
        assert_eq!(
            fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, ptr::null_mut()),
            fmi2Error
        );
    }
    assert!(
        fmu.log
            .contains("vr or value array is NULL or misaligned (n = 2)")
    );
    assert!(fmu.log.contains("label: value is NULL"));
    assert_eq!(fmu.string(LABEL), "lag");
}

#[test]
fn string_and_boolean_variables() {
    let fmu = Fmu::new("str");
    let v = c"hello 100% world";
    // SAFETY: arrays of one element.
    unsafe {
        assert_eq!(fmi2SetString(fmu.c, &LABEL, 1, &v.as_ptr()), fmi2OK);
        assert_eq!(fmi2SetBoolean(fmu.c, &CLAMP, 1, &5), fmi2OK);
    }
    assert!(fmu.boolean(CLAMP));
    // Several strings in one call all stay valid until the next GetString.
    let mut out = [ptr::null(); 2];
    // SAFETY: arrays of two elements.
    let status = unsafe { fmi2GetString(fmu.c, [LABEL, RES_DIR].as_ptr(), 2, out.as_mut_ptr()) };
    assert_eq!(status, fmi2OK);
    // SAFETY: pointers valid until the next GetString.
    let (a, b) = unsafe { (CStr::from_ptr(out[0]), CStr::from_ptr(out[1])) };
    assert_eq!(a.to_str().unwrap(), "hello 100% world");
    assert_eq!(b.to_str().unwrap(), "");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[U], &[10.0]), fmi2OK);
    fmu.run(0.0, 1.0, 10);
    assert_eq!(fmu.real(Y), 1.0, "clamped");
}

#[test]
fn bad_step_sizes_are_errors_naming_h() {
    let fmu = Fmu::new("h");
    fmu.init(0.0, None);
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(fmu.step(0.0, h), fmi2Error, "h = {h}");
    }
    assert!(
        fmu.log
            .contains("fmi2DoStep: communication step size h = 0 must be finite and > 0")
    );
    assert!(fmu.log.contains("h = -0.1 must be finite"));
    assert!(fmu.log.contains("h = NaN must be finite"));
    assert_eq!(fmu.step(f64::NAN, 0.1), fmi2Error);
    assert!(
        fmu.log
            .contains("currentCommunicationPoint t = NaN is not finite")
    );
    assert_eq!(fmu.integer(STEPS), 0);
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
    assert_eq!(fmu.integer(STEPS), 1);
}

#[test]
fn float_noise_in_h_and_t_is_accepted() {
    let fmu = Fmu::new("noise");
    fmu.init(0.0, Some(2.0));
    assert_eq!(fmu.set_real(&[U], &[1.0]), fmi2OK);
    let hs = [
        0.1999999999999993,
        0.010000000000000231,
        0.009999999999999998,
        0.010000000000000002,
    ];
    let mut t = 0.0;
    for &h in hs.iter().cycle().take(20) {
        assert_eq!(fmu.step(t, h), fmi2OK, "{:?}", fmu.log.all());
        t += h;
    }
    // libcosim-style time from integer nanoseconds: t = k * 10 ms with noise in h.
    let t0 = t;
    for k in 0..50 {
        let tk = t0 + k as f64 * 0.01;
        let h = (t0 + (k + 1) as f64 * 0.01) - tk;
        assert_eq!(fmu.step(tk, h), fmi2OK);
    }
    let t_end = t0 + 0.5;
    assert!((fmu.real(Y) - lag_exact(2.0, 1.0, 1.0, t_end)).abs() < 1e-9);
    assert!(
        fmu.log.all().iter().all(|m| m.starts_with("0|")),
        "{:?}",
        fmu.log.all()
    );
    // The stop time tolerates noise but not a real overshoot.
    let (_, last) = fmu.last_successful_time();
    assert_eq!(fmu.step(last, 2.0 - last + 1e-12), fmi2OK);
    assert_eq!(fmu.step(2.0, 0.1), fmi2Error);
    assert!(
        fmu.log.contains("exceeds stopTime = 2"),
        "{:?}",
        fmu.log.all()
    );
}

#[test]
fn communication_point_mismatch_warns_and_continues() {
    let fmu = Fmu::new("tmis");
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
    assert_eq!(fmu.step(0.2, 0.1), fmi2Warning);
    assert!(fmu.log.contains("1|logStatusWarning|tmis|fmi2DoStep: currentCommunicationPoint t = 0.2 differs from the FMU time 0.1"));
    // The FMU time is now t + h as given.
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 0.2 + 0.1));
    assert_eq!(fmu.step(0.2 + 0.1, 0.1), fmi2OK);
}
