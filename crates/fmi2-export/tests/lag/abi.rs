//! The C boundary: NULL components, debug logging and message escaping, resource locations, start values, the 34 exported symbols.

use crate::harness::*;
use crate::*;

#[test]
fn null_component_is_an_error_not_a_crash() {
    let n: fmi2Component = ptr::null_mut();
    let mut r = [0.0];
    let mut i = [0];
    let mut s: [fmi2String; 1] = [ptr::null()];
    let mut st: fmi2FMUstate = ptr::null_mut();
    let mut status = 0;
    let mut size = 0usize;
    // SAFETY: NULL components must be rejected before anything is dereferenced.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(n, 1, 0, ptr::null()), fmi2Error);
        assert_eq!(fmi2SetupExperiment(n, 0, 0.0, 0.0, 0, 0.0), fmi2Error);
        assert_eq!(fmi2EnterInitializationMode(n), fmi2Error);
        assert_eq!(fmi2ExitInitializationMode(n), fmi2Error);
        assert_eq!(fmi2Terminate(n), fmi2Error);
        assert_eq!(fmi2Reset(n), fmi2Error);
        assert_eq!(fmi2GetReal(n, &U, 1, r.as_mut_ptr()), fmi2Error);
        assert_eq!(fmi2GetInteger(n, &STEPS, 1, i.as_mut_ptr()), fmi2Error);
        assert_eq!(fmi2GetBoolean(n, &CLAMP, 1, i.as_mut_ptr()), fmi2Error);
        assert_eq!(fmi2GetString(n, &LABEL, 1, s.as_mut_ptr()), fmi2Error);
        assert_eq!(fmi2SetReal(n, &U, 1, r.as_ptr()), fmi2Error);
        assert_eq!(fmi2SetInteger(n, &MAX_STEPS, 1, i.as_ptr()), fmi2Error);
        assert_eq!(fmi2SetBoolean(n, &CLAMP, 1, i.as_ptr()), fmi2Error);
        assert_eq!(fmi2SetString(n, &LABEL, 1, s.as_ptr()), fmi2Error);
        assert_eq!(fmi2GetFMUstate(n, &mut st), fmi2Error);
        assert_eq!(fmi2SetFMUstate(n, st), fmi2Error);
        assert_eq!(fmi2FreeFMUstate(n, &mut st), fmi2Error);
        assert_eq!(fmi2SerializedFMUstateSize(n, st, &mut size), fmi2Error);
        assert_eq!(fmi2SerializeFMUstate(n, st, ptr::null_mut(), 0), fmi2Error);
        assert_eq!(
            fmi2DeSerializeFMUstate(n, ptr::null(), 0, &mut st),
            fmi2Error
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(n, &Y, 1, &U, 1, r.as_ptr(), r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(n, &U, 1, &1, r.as_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(n, &Y, 1, &1, r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(fmi2DoStep(n, 0.0, 0.1, 0), fmi2Error);
        assert_eq!(fmi2CancelStep(n), fmi2Error);
        assert_eq!(fmi2GetStatus(n, fmi2DoStepStatus, &mut status), fmi2Error);
        assert_eq!(
            fmi2GetRealStatus(n, fmi2LastSuccessfulTime, r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2GetIntegerStatus(n, fmi2DoStepStatus, i.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2GetBooleanStatus(n, fmi2Terminated, i.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2GetStringStatus(n, fmi2PendingStatus, s.as_mut_ptr()),
            fmi2Error
        );
        fmi2FreeInstance(n);
        // A pointer that is not an instance is refused by the magic check.
        let mut junk = vec![0u64; 4096];
        assert_eq!(fmi2DoStep(junk.as_mut_ptr().cast(), 0.0, 0.1, 0), fmi2Error);
        fmi2FreeInstance(junk.as_mut_ptr().cast());
        assert!(junk.iter().all(|&x| x == 0), "untouched");
    }
}

#[test]
fn debug_logging_filters_categories_and_escapes_percent() {
    let fmu = Fmu::new("dbg");
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert!(fmu.log.all().is_empty(), "logging off: no info messages");
    // SAFETY: live instance; category arrays of the given length.
    unsafe {
        let cats = [c"logEvents".as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging(fmu.c, fmi2True, 1, cats.as_ptr()),
            fmi2OK
        );
    }
    assert_eq!(fmu.enter(), fmi2OK);
    assert!(
        fmu.log
            .contains("0|logEvents|dbg|fmi2EnterInitializationMode: model: init from 0")
    );
    assert!(
        fmu.log
            .contains("0|logEvents|dbg|fmi2EnterInitializationMode: initialization mode at t = 0")
    );
    // SAFETY: strings of one element.
    unsafe { assert_eq!(fmi2SetString(fmu.c, &LABEL, 1, &c"warn".as_ptr()), fmi2OK) };
    assert_eq!(fmu.exit(), fmi2Warning, "a model warning raises the status");
    // '%' reaches the printf-style logger doubled.
    assert!(
        fmu.log.contains(
            "1|logStatusWarning|dbg|fmi2ExitInitializationMode: label 'warn' means 100%% fine"
        ),
        "{:?}",
        fmu.log.all()
    );
    // logAll is off: no per-step debug message.
    fmu.log.clear();
    assert_eq!(fmu.step(0.0, 0.1), fmi2OK);
    assert!(fmu.log.all().is_empty(), "{:?}", fmu.log.all());
    // SAFETY: live instance; category arrays of the given length.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 0, ptr::null()), fmi2OK);
        assert_eq!(fmu.step(0.1, 0.1), fmi2OK);
        assert!(
            fmu.log
                .contains("0|logAll|dbg|fmi2DoStep: t = 0.1, h = 0.1")
        );
        assert!(
            fmu.log
                .contains("0|logAll|dbg|fmi2DoStep: model: step 0.1 + 0.1")
        );
        assert_eq!(
            fmi2SetDebugLogging(fmu.c, fmi2False, 0, ptr::null()),
            fmi2OK
        );
        fmu.log.clear();
        assert_eq!(fmu.step(0.2, 0.1), fmi2OK);
        assert!(fmu.log.all().is_empty());
        // Unknown category: a warning, the known ones still apply; NULL entries: error.
        let cats = [c"logNonsense".as_ptr(), c"logAll".as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging(fmu.c, fmi2True, 2, cats.as_ptr()),
            fmi2Warning
        );
        assert!(
            fmu.log
                .contains("unknown log category 'logNonsense' ignored")
        );
        assert_eq!(fmu.step(0.3, 0.1), fmi2OK);
        assert!(fmu.log.contains("model: step 0.3"));
        let cats = [ptr::null()];
        assert_eq!(
            fmi2SetDebugLogging(fmu.c, fmi2True, 1, cats.as_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2SetDebugLogging(fmu.c, fmi2True, 1, ptr::null()),
            fmi2Error
        );
    }
}

#[test]
fn resource_locations_reach_the_model() {
    let dir = temp_dir("res dir é/resources");
    let uri = file_uri(&dir);
    assert!(uri.contains("%20") && uri.contains("%C3%A9"));
    let plain = dir.to_str().unwrap();
    for form in [
        uri.clone(),
        format!("{uri}/"),
        format!("file:{plain}"),
        format!("file://localhost{plain}"),
    ] {
        let fmu = Fmu::with("res", Some(&form), false);
        assert_eq!(fmu.string(RES_DIR), plain, "{form}");
    }
    // Missing folder, other scheme, NULL: no resources, and no warning (FMPy passes a URI even
    // without a resources/ folder); with debug logging on, an info message says why.
    for form in [
        Some("file:///nonexistent/fmi2-export/resources"),
        Some("http://example.invalid/resources"),
        None,
    ] {
        let quiet = Fmu::with("nores", form, false);
        assert_eq!(quiet.string(RES_DIR), "");
        assert!(quiet.log.all().is_empty(), "{:?}", quiet.log.all());
        let chatty = Fmu::with("nores", form, true);
        assert_eq!(chatty.string(RES_DIR), "");
        assert!(
            chatty.log.contains("0|logEvents|nores|fmi2Instantiate: "),
            "{form:?}"
        );
        assert!(
            chatty.log.contains("continuing without resources"),
            "{form:?}"
        );
    }
    // With logging on, the created instance reports its GUID and resources folder.
    let fmu = Fmu::with("res", Some(&uri), true);
    assert!(fmu.log.contains(&format!(
        "fmi2Instantiate: instance of 'Lag' created (GUID {}",
        guid()
    )));
    assert!(fmu.log.contains(&format!("resources '{plain}'")));
}

#[test]
fn start_values_match_the_table() {
    fmi2_export::check_start_values::<Lag>(None).unwrap();
}

#[test]
fn all_34_functions_are_exported_with_their_c_signatures() {
    type Vr = *const fmi2ValueReference;
    // Each line pins one exported item to its exact C signature; a missing or mistyped
    // function fails to compile.
    let table: Vec<(&str, usize)> = vec![
        (
            "fmi2GetTypesPlatform",
            fmi2GetTypesPlatform as unsafe extern "C" fn() -> *const c_char as usize,
        ),
        (
            "fmi2GetVersion",
            fmi2GetVersion as unsafe extern "C" fn() -> *const c_char as usize,
        ),
        (
            "fmi2SetDebugLogging",
            fmi2SetDebugLogging
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2Boolean,
                    usize,
                    *const fmi2String,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2Instantiate",
            fmi2Instantiate
                as unsafe extern "C" fn(
                    fmi2String,
                    fmi2Type,
                    fmi2String,
                    fmi2String,
                    *const fmi2CallbackFunctions,
                    fmi2Boolean,
                    fmi2Boolean,
                ) -> fmi2Component as usize,
        ),
        (
            "fmi2FreeInstance",
            fmi2FreeInstance as unsafe extern "C" fn(fmi2Component) as usize,
        ),
        (
            "fmi2SetupExperiment",
            fmi2SetupExperiment
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2Boolean,
                    fmi2Real,
                    fmi2Real,
                    fmi2Boolean,
                    fmi2Real,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2EnterInitializationMode",
            fmi2EnterInitializationMode as unsafe extern "C" fn(fmi2Component) -> fmi2Status
                as usize,
        ),
        (
            "fmi2ExitInitializationMode",
            fmi2ExitInitializationMode as unsafe extern "C" fn(fmi2Component) -> fmi2Status
                as usize,
        ),
        (
            "fmi2Terminate",
            fmi2Terminate as unsafe extern "C" fn(fmi2Component) -> fmi2Status as usize,
        ),
        (
            "fmi2Reset",
            fmi2Reset as unsafe extern "C" fn(fmi2Component) -> fmi2Status as usize,
        ),
        (
            "fmi2GetReal",
            fmi2GetReal
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2Real) -> fmi2Status
                as usize,
        ),
        (
            "fmi2GetInteger",
            fmi2GetInteger
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2Integer) -> fmi2Status
                as usize,
        ),
        (
            "fmi2GetBoolean",
            fmi2GetBoolean
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2Boolean) -> fmi2Status
                as usize,
        ),
        (
            "fmi2GetString",
            fmi2GetString
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2String) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SetReal",
            fmi2SetReal
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Real) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SetInteger",
            fmi2SetInteger
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Integer) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SetBoolean",
            fmi2SetBoolean
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Boolean) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SetString",
            fmi2SetString
                as unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2String) -> fmi2Status
                as usize,
        ),
        (
            "fmi2GetFMUstate",
            fmi2GetFMUstate as unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SetFMUstate",
            fmi2SetFMUstate as unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status
                as usize,
        ),
        (
            "fmi2FreeFMUstate",
            fmi2FreeFMUstate as unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SerializedFMUstateSize",
            fmi2SerializedFMUstateSize
                as unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status
                as usize,
        ),
        (
            "fmi2SerializeFMUstate",
            fmi2SerializeFMUstate
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2FMUstate,
                    *mut fmi2Byte,
                    usize,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2DeSerializeFMUstate",
            fmi2DeSerializeFMUstate
                as unsafe extern "C" fn(
                    fmi2Component,
                    *const fmi2Byte,
                    usize,
                    *mut fmi2FMUstate,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2GetDirectionalDerivative",
            fmi2GetDirectionalDerivative
                as unsafe extern "C" fn(
                    fmi2Component,
                    Vr,
                    usize,
                    Vr,
                    usize,
                    *const fmi2Real,
                    *mut fmi2Real,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2SetRealInputDerivatives",
            fmi2SetRealInputDerivatives
                as unsafe extern "C" fn(
                    fmi2Component,
                    Vr,
                    usize,
                    *const fmi2Integer,
                    *const fmi2Real,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2GetRealOutputDerivatives",
            fmi2GetRealOutputDerivatives
                as unsafe extern "C" fn(
                    fmi2Component,
                    Vr,
                    usize,
                    *const fmi2Integer,
                    *mut fmi2Real,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2DoStep",
            fmi2DoStep
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2Real,
                    fmi2Real,
                    fmi2Boolean,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2CancelStep",
            fmi2CancelStep as unsafe extern "C" fn(fmi2Component) -> fmi2Status as usize,
        ),
        (
            "fmi2GetStatus",
            fmi2GetStatus
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2StatusKind,
                    *mut fmi2Status,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2GetRealStatus",
            fmi2GetRealStatus
                as unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status
                as usize,
        ),
        (
            "fmi2GetIntegerStatus",
            fmi2GetIntegerStatus
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2StatusKind,
                    *mut fmi2Integer,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2GetBooleanStatus",
            fmi2GetBooleanStatus
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2StatusKind,
                    *mut fmi2Boolean,
                ) -> fmi2Status as usize,
        ),
        (
            "fmi2GetStringStatus",
            fmi2GetStringStatus
                as unsafe extern "C" fn(
                    fmi2Component,
                    fmi2StatusKind,
                    *mut fmi2String,
                ) -> fmi2Status as usize,
        ),
    ];
    assert_eq!(table.len(), 34);
    let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, fmi2_export::EXPORTED_FUNCTIONS);
    let mut addrs: Vec<usize> = table.iter().map(|(_, a)| *a).collect();
    addrs.sort_unstable();
    addrs.dedup();
    assert_eq!(addrs.len(), 34, "34 distinct functions");
}
