//! End-to-end tests of the runtime through the real `extern "C"` functions that
//! `export_fmu!(Lag)` emits into this test binary, called the way an importer calls them.
//!
//! The logger is a non-variadic Rust function transmuted to the variadic `fmi2CallbackLogger`
//! type (x86-64/AArch64 pass the fixed arguments identically; our runtime never passes
//! variadic arguments). Messages are collected per instance through `componentEnvironment`,
//! so tests can run in parallel without shared state.

use std::ffi::{CStr, CString, c_char, c_int};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::Mutex;

use fmi2::abi::*;
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{
    Causality, DefaultExperiment, Initial, ScalarType, Start, VarSpec, VarTable, Variability,
};
use fmi2_export::{CoSimModel, Log, ModelError};

// ----- the toy model: a first-order lag y' = (k*u - y)/tau -------------------------------------

const U: u32 = 0;
const TAU: u32 = 1;
const K: u32 = 2;
const Y: u32 = 3;
const STEPS: u32 = 4;
const CLAMP: u32 = 5;
const LABEL: u32 = 6;
const PANIC_AT: u32 = 7;
const DISCARD_AT: u32 = 8;
const FAIL_AT: u32 = 9;
const NAN_AT: u32 = 10;
const MAX_STEPS: u32 = 11;
const RES_DIR: u32 = 12;
const VERSION: u32 = 13;

#[derive(Clone, Debug)]
struct Lag {
    u: f64,
    tau: f64,
    k: f64,
    y: f64,
    steps: i32,
    clamp: bool,
    label: String,
    panic_at: f64,
    discard_at: f64,
    fail_at: f64,
    nan_at: f64,
    max_steps: i32,
    resources: String,
}

fn lag_table() -> VarTable {
    use Causality as C;
    use Variability as V;
    let never = 1e9;
    VarTable {
        model_name: "Lag".into(),
        model_identifier: "lag".into(),
        description: "first-order lag test model".into(),
        version: "1.0".into(),
        variables: vec![
            VarSpec::real("u", U, C::Input, V::Continuous).start_real(0.0),
            VarSpec::real("tau", TAU, C::Parameter, V::Fixed)
                .start_real(1.0)
                .unit("s", None)
                .range(Some(1e-6), None),
            VarSpec::real("k", K, C::Parameter, V::Tunable)
                .start_real(2.0)
                .range(Some(-10.0), Some(10.0)),
            VarSpec::real("y", Y, C::Output, V::Continuous),
            VarSpec::integer("steps", STEPS, C::Output, V::Discrete),
            VarSpec::boolean("clamp", CLAMP, C::Parameter, V::Fixed).start(Start::Boolean(false)),
            VarSpec {
                ty: ScalarType::String,
                ..VarSpec::real("label", LABEL, C::Parameter, V::Fixed)
                    .start(Start::String("lag".into()))
            },
            VarSpec::real("panic_at", PANIC_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::real("discard_at", DISCARD_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::real("fail_at", FAIL_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::real("nan_at", NAN_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::integer("max_steps", MAX_STEPS, C::Parameter, V::Tunable)
                .start(Start::Integer(1000))
                .range(Some(0.0), Some(1000.0)),
            VarSpec {
                ty: ScalarType::String,
                ..VarSpec::real("resources_dir", RES_DIR, C::Output, V::Discrete)
            },
            VarSpec::real("version", VERSION, C::Local, V::Constant)
                .start_real(1.0)
                .initial(Some(Initial::Exact)),
        ],
        units: standard_units(),
        log_categories: standard_log_categories(),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.1,
            tolerance: None,
        }),
        can_get_and_set_fmu_state: true,
    }
}

impl CoSimModel for Lag {
    fn variables(_resources: Option<&Path>) -> Result<VarTable, ModelError> {
        Ok(lag_table())
    }

    fn instantiate(resources: Option<&Path>, _table: &VarTable) -> Result<Self, ModelError> {
        if resources.is_some_and(|p| p.ends_with("panic_dir")) {
            panic!("instantiate was told to panic");
        }
        if resources.is_some_and(|p| p.ends_with("fail_dir")) {
            return Err(ModelError::error("resources folder says no"));
        }
        Ok(Lag {
            u: 0.0,
            tau: 1.0,
            k: 2.0,
            y: 0.0,
            steps: 0,
            clamp: false,
            label: "lag".into(),
            panic_at: 1e9,
            discard_at: 1e9,
            fail_at: 1e9,
            nan_at: 1e9,
            max_steps: 1000,
            resources: resources
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let slot = match vr {
            U => &mut self.u,
            TAU => &mut self.tau,
            K => &mut self.k,
            PANIC_AT => &mut self.panic_at,
            DISCARD_AT => &mut self.discard_at,
            FAIL_AT => &mut self.fail_at,
            NAN_AT => &mut self.nan_at,
            _ => return Err(ModelError::error(format!("set_real: vr {vr}"))),
        };
        *slot = value;
        Ok(())
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        Ok(match vr {
            U => self.u,
            TAU => self.tau,
            K => self.k,
            Y => self.y,
            PANIC_AT => self.panic_at,
            DISCARD_AT => self.discard_at,
            FAIL_AT => self.fail_at,
            NAN_AT => self.nan_at,
            VERSION => 1.0,
            _ => return Err(ModelError::error(format!("get_real: vr {vr}"))),
        })
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        match vr {
            MAX_STEPS => self.max_steps = value,
            _ => return Err(ModelError::error(format!("set_integer: vr {vr}"))),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            STEPS => Ok(self.steps),
            MAX_STEPS => Ok(self.max_steps),
            _ => Err(ModelError::error(format!("get_integer: vr {vr}"))),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        match vr {
            CLAMP => self.clamp = value,
            _ => return Err(ModelError::error(format!("set_boolean: vr {vr}"))),
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            CLAMP => Ok(self.clamp),
            _ => Err(ModelError::error(format!("get_boolean: vr {vr}"))),
        }
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        match vr {
            LABEL => self.label = value.to_string(),
            _ => return Err(ModelError::error(format!("set_string: vr {vr}"))),
        }
        Ok(())
    }

    fn get_string(&self, vr: u32) -> Result<String, ModelError> {
        match vr {
            LABEL => Ok(self.label.clone()),
            RES_DIR => Ok(self.resources.clone()),
            _ => Err(ModelError::error(format!("get_string: vr {vr}"))),
        }
    }

    fn enter_initialization(
        &mut self,
        start: f64,
        stop: Option<f64>,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        log.info(
            fmi2_export::LOG_EVENTS,
            format!("model: init from {start} to {stop:?}"),
        );
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        if self.tau > 1e4 {
            return Err(ModelError::error(format!(
                "tau = {} s outside [1e-6, 10000]",
                self.tau
            )));
        }
        if self.label == "warn" {
            log.warning("label 'warn' means 100% fine");
        }
        self.y = 0.0;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        if t >= self.panic_at {
            panic!("lag panicked at t = {t}");
        }
        if t >= self.discard_at {
            return Err(ModelError::discard(format!("cannot step from t = {t}")));
        }
        if t >= self.fail_at {
            return Err(ModelError::error(format!("failed at t = {t}")));
        }
        log.debug(format!("model: step {t} + {h}"));
        let target = self.k * self.u;
        self.y = target + (self.y - target) * (-h / self.tau).exp();
        if self.clamp {
            self.y = self.y.clamp(-1.0, 1.0);
        }
        if t + h >= self.nan_at {
            self.y = f64::NAN;
        }
        self.steps += 1;
        Ok(())
    }
}

fmi2_export::export_fmu!(Lag);

// ----- importer-side harness ---------------------------------------------------------------

/// Messages logged to one instance: "status|category|instance|message".
#[derive(Default)]
struct Messages(Mutex<Vec<String>>);

impl Messages {
    fn all(&self) -> Vec<String> {
        self.0.lock().unwrap().clone()
    }
    fn contains(&self, needle: &str) -> bool {
        self.all().iter().any(|m| m.contains(needle))
    }
    fn clear(&self) {
        self.0.lock().unwrap().clear();
    }
}

unsafe extern "C" fn capture_logger(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            "(null)".to_string()
        } else {
            // SAFETY: the runtime passes NUL-terminated strings valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: `env` is the address of a `Messages` that outlives the instance (see `Fmu`).
    let sink = unsafe { &*env.cast::<Messages>() };
    let line = format!("{status}|{}|{}|{}", s(category), s(instance), s(message));
    sink.0.lock().unwrap().push(line);
}

type PlainLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

fn variadic_logger() -> fmi2CallbackLogger {
    let f: PlainLogger = capture_logger;
    // SAFETY: test-only cast of a non-variadic function to the variadic logger type; on the
    // x86-64 and AArch64 C ABIs the five fixed arguments are passed identically, and the runtime
    // never passes variadic arguments.
    Some(unsafe {
        std::mem::transmute::<
            PlainLogger,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(f)
    })
}

fn guid() -> String {
    fmi2::guid_of(&lag_table())
}

/// One instance plus the log it writes to; frees itself on drop.
struct Fmu {
    c: fmi2Component,
    log: Box<Messages>,
}

// SAFETY: an instance may be moved between threads (the model is `Send`); `Messages` is
// `Sync`; calls are never concurrent on one instance in these tests.
unsafe impl Send for Fmu {}

fn instantiate_raw(
    name: &str,
    fmu_type: fmi2Type,
    guid: &str,
    resources: Option<&str>,
    log: &Messages,
    logging_on: bool,
) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(guid).unwrap();
    let res = resources.map(|r| CString::new(r).unwrap());
    // The callbacks struct lives only for the call: the runtime must copy what it needs.
    let cb = Box::new(fmi2CallbackFunctions {
        logger: variadic_logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::from_ref(log).cast_mut().cast(),
    });
    // SAFETY: valid strings and callbacks for the call.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            res.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
            &*cb,
            fmi2False,
            if logging_on { fmi2True } else { fmi2False },
        )
    };
    drop(cb);
    c
}

impl Fmu {
    fn new(name: &str) -> Fmu {
        Fmu::with(name, None, false)
    }

    fn with(name: &str, resources: Option<&str>, logging_on: bool) -> Fmu {
        let log = Box::<Messages>::default();
        let c = instantiate_raw(name, fmi2CoSimulation, &guid(), resources, &log, logging_on);
        assert!(!c.is_null(), "instantiate failed: {:?}", log.all());
        Fmu { c, log }
    }

    fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live instance.
        unsafe {
            fmi2SetupExperiment(
                self.c,
                fmi2False,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }

    fn enter(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    fn exit(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    fn init(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), fmi2OK);
        assert_eq!(self.enter(), fmi2OK);
        assert_eq!(self.exit(), fmi2OK, "{:?}", self.log.all());
    }

    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    fn set_real(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of nvr elements.
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    fn get_real(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![-12345.0; vr.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }

    fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_real(&[vr]);
        assert_eq!(s, fmi2OK, "{:?}", self.log.all());
        v[0]
    }

    fn set_integer(&self, vr: &[u32], v: &[i32]) -> fmi2Status {
        // SAFETY: arrays of nvr elements.
        unsafe { fmi2SetInteger(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    fn integer(&self, vr: u32) -> i32 {
        let mut out = [0];
        // SAFETY: arrays of one element.
        let status = unsafe { fmi2GetInteger(self.c, &vr, 1, out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        out[0]
    }

    fn boolean(&self, vr: u32) -> bool {
        let mut out = [7];
        // SAFETY: arrays of one element.
        let status = unsafe { fmi2GetBoolean(self.c, &vr, 1, out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        assert!(out[0] == fmi2True || out[0] == fmi2False);
        out[0] == fmi2True
    }

    fn string(&self, vr: u32) -> String {
        let mut out = [ptr::null()];
        // SAFETY: arrays of one element.
        let status = unsafe { fmi2GetString(self.c, &vr, 1, out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        // SAFETY: valid until the next GetString on this instance.
        unsafe { CStr::from_ptr(out[0]) }
            .to_str()
            .unwrap()
            .to_string()
    }

    fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = -1.0;
        // SAFETY: live instance, valid out pointer.
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) };
        (s, t)
    }

    fn terminated(&self) -> (fmi2Status, bool) {
        let mut b = 7;
        // SAFETY: live instance, valid out pointer.
        let s = unsafe { fmi2GetBooleanStatus(self.c, fmi2Terminated, &mut b) };
        (s, b == fmi2True)
    }

    fn reset(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Reset(self.c) }
    }

    fn terminate(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Terminate(self.c) }
    }

    /// Runs `n` steps of `h` from `t0` (t = t0 + k*h) and returns y after each.
    fn run(&self, t0: f64, h: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| {
                assert_eq!(
                    self.step(t0 + k as f64 * h, h),
                    fmi2OK,
                    "{:?}",
                    self.log.all()
                );
                self.real(Y)
            })
            .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the instance is live and not used afterwards.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn lag_exact(k: f64, u: f64, tau: f64, t: f64) -> f64 {
    k * u * (1.0 - (-t / tau).exp())
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("fmi2 export test {}", std::process::id()))
        .join(tag);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A `file:///` URI with spaces and other specials percent-encoded.
fn file_uri(p: &Path) -> String {
    let mut s = String::from("file://");
    for b in p.to_str().unwrap().bytes() {
        if b.is_ascii_alphanumeric() || b"/-_.~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

// ----- tests -----------------------------------------------------------------------------------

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

#[test]
fn fmu_state_round_trip() {
    let fmu = Fmu::new("state");
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(&[U], &[1.0]), fmi2OK);
    fmu.run(0.0, 0.1, 10);
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: live instance, valid slot.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, fmi2OK);
    assert!(!s.is_null());
    let ahead = fmu.run(1.0, 0.1, 10);
    assert_eq!(fmu.set_real(&[U], &[-7.0]), fmi2OK);
    // SAFETY: a state from this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, fmi2OK);
    assert_eq!(fmu.real(U), 1.0);
    assert_eq!(fmu.integer(STEPS), 10);
    assert_eq!(fmu.last_successful_time().1, 1.0);
    assert_eq!(fmu.run(1.0, 0.1, 10), ahead);
    // Overwriting a state in place keeps the pointer.
    let before = s;
    // SAFETY: `s` was returned by this instance.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, fmi2OK);
    assert_eq!(s, before);
    // Restore into the error state's opposite: state captured in stepComplete revives after error.
    assert_eq!(fmu.set_real(&[FAIL_AT], &[0.0]), fmi2OK);
    assert_eq!(fmu.step(2.0, 0.1), fmi2Error);
    assert_eq!(fmu.set_real(&[FAIL_AT], &[1e9]), fmi2Error, "error state");
    // SAFETY: a state from this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, s) }, fmi2OK);
    assert_eq!(fmu.step(2.0, 0.1), fmi2OK);
    // Foreign pointers are rejected, NULL is rejected, free sets NULL.
    let mut bogus = 0u64;
    // SAFETY: the runtime never dereferences a state it did not create.
    unsafe {
        assert_eq!(
            fmi2SetFMUstate(fmu.c, ptr::from_mut(&mut bogus).cast()),
            fmi2Error
        );
        assert_eq!(fmi2SetFMUstate(fmu.c, ptr::null_mut()), fmi2Error);
        let mut b: fmi2FMUstate = ptr::from_mut(&mut bogus).cast();
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut b), fmi2Error);
        assert_eq!(fmi2GetFMUstate(fmu.c, ptr::null_mut()), fmi2Error);
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut s), fmi2OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut s), fmi2OK, "NULL state: no-op");
        assert_eq!(fmi2SetFMUstate(fmu.c, before), fmi2Error, "freed");
        // A state not freed by the master is freed with the instance.
        let mut leak: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(fmu.c, &mut leak), fmi2OK);
    }
    assert!(fmu.log.contains("was not created by this instance"));
}

#[test]
fn serialization_and_derivatives_are_unsupported() {
    let fmu = Fmu::new("unsup");
    let mut size = 0usize;
    let mut st: fmi2FMUstate = ptr::null_mut();
    let mut r = [0.0];
    // SAFETY: live instance; the unsupported functions read none of their arguments.
    unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(fmu.c, st, &mut size), fmi2Error);
        assert_eq!(
            fmi2SerializeFMUstate(fmu.c, st, ptr::null_mut(), 0),
            fmi2Error
        );
        assert_eq!(
            fmi2DeSerializeFMUstate(fmu.c, ptr::null(), 0, &mut st),
            fmi2Error
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(fmu.c, &Y, 1, &U, 1, r.as_ptr(), r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(fmu.c, &U, 1, &1, r.as_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &Y, 1, &1, r.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(fmi2CancelStep(fmu.c), fmi2Error);
    }
    for f in [
        "fmi2SerializedFMUstateSize: not supported",
        "fmi2SerializeFMUstate: not supported",
        "fmi2DeSerializeFMUstate: not supported",
        "fmi2GetDirectionalDerivative: not supported",
        "fmi2SetRealInputDerivatives: not supported",
        "fmi2GetRealOutputDerivatives: not supported",
        "fmi2CancelStep: not supported",
    ] {
        assert!(fmu.log.contains(f), "{f}");
    }
    // The instance is still fine.
    fmu.init(0.0, None);
    assert_eq!(fmu.step(0.0, 1.0), fmi2OK);
}

/// A model whose table says `canGetAndSetFMUstate = false`, driven through the generic
/// runtime functions directly (no second `export_fmu!` in this binary).
#[derive(Clone)]
struct NoState(Lag);

impl CoSimModel for NoState {
    fn variables(r: Option<&Path>) -> Result<VarTable, ModelError> {
        Ok(VarTable {
            can_get_and_set_fmu_state: false,
            ..Lag::variables(r)?
        })
    }
    fn instantiate(r: Option<&Path>, t: &VarTable) -> Result<Self, ModelError> {
        Lag::instantiate(r, t).map(NoState)
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        self.0.set_real(vr, v)
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        self.0.get_real(vr)
    }
    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        self.0.exit_initialization(log)
    }
    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        self.0.do_step(t, h, log)
    }
}

#[test]
fn fmu_state_refused_when_the_table_says_so() {
    use fmi2_export::runtime as rt;
    let log = Messages::default();
    let g = CString::new(fmi2::guid_of(&NoState::variables(None).unwrap())).unwrap();
    let cb = fmi2CallbackFunctions {
        logger: variadic_logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::from_ref(&log).cast_mut().cast(),
    };
    // SAFETY: valid strings and callbacks; `log` outlives the instance.
    unsafe {
        let c = rt::instantiate::<NoState>(
            c"ns".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(rt::get_fmu_state::<NoState>(c, &mut s), fmi2Error);
        assert!(s.is_null());
        assert_eq!(rt::set_fmu_state::<NoState>(c, s), fmi2Error);
        assert_eq!(rt::free_fmu_state::<NoState>(c, &mut s), fmi2Error);
        // The default Integer accessors of the trait report "unsupported" as a model error.
        let mut i = 0;
        assert_eq!(rt::get_integer::<NoState>(c, &STEPS, 1, &mut i), fmi2Error);
        rt::free_instance::<NoState>(c);
    }
    assert!(log.contains(
        "3|logStatusError|ns|fmi2GetFMUstate: not supported (canGetAndSetFMUstate is false)"
    ));
    assert!(log.contains("get_integer is not supported by this model"));
}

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
