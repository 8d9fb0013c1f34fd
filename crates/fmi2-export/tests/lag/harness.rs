//! The importer side of the tests: a logger that collects messages per instance, and a thin
//! safe wrapper over the exported functions.

use crate::*;

/// Messages logged to one instance: "status|category|instance|message".
#[derive(Default)]
pub(crate) struct Messages(pub(crate) Mutex<Vec<String>>);

impl Messages {
    pub(crate) fn all(&self) -> Vec<String> {
        self.0.lock().unwrap().clone()
    }
    pub(crate) fn contains(&self, needle: &str) -> bool {
        self.all().iter().any(|m| m.contains(needle))
    }
    pub(crate) fn clear(&self) {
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

pub(crate) fn variadic_logger() -> fmi2CallbackLogger {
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

pub(crate) fn guid() -> String {
    fmi2::guid_of(&lag_table())
}

/// One instance plus the log it writes to; frees itself on drop.
pub(crate) struct Fmu {
    pub(crate) c: fmi2Component,
    pub(crate) log: Box<Messages>,
}

// SAFETY: an instance may be moved between threads (the model is `Send`); `Messages` is
// `Sync`; calls are never concurrent on one instance in these tests.
unsafe impl Send for Fmu {}

pub(crate) fn instantiate_raw(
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
    pub(crate) fn new(name: &str) -> Fmu {
        Fmu::with(name, None, false)
    }

    pub(crate) fn with(name: &str, resources: Option<&str>, logging_on: bool) -> Fmu {
        let log = Box::<Messages>::default();
        let c = instantiate_raw(name, fmi2CoSimulation, &guid(), resources, &log, logging_on);
        assert!(!c.is_null(), "instantiate failed: {:?}", log.all());
        Fmu { c, log }
    }

    pub(crate) fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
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

    pub(crate) fn enter(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    pub(crate) fn exit(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    pub(crate) fn init(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), fmi2OK);
        assert_eq!(self.enter(), fmi2OK);
        assert_eq!(self.exit(), fmi2OK, "{:?}", self.log.all());
    }

    pub(crate) fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    pub(crate) fn set_real(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: arrays of nvr elements.
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub(crate) fn get_real(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![-12345.0; vr.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub(crate) fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_real(&[vr]);
        assert_eq!(s, fmi2OK, "{:?}", self.log.all());
        v[0]
    }

    pub(crate) fn set_integer(&self, vr: &[u32], v: &[i32]) -> fmi2Status {
        // SAFETY: arrays of nvr elements.
        unsafe { fmi2SetInteger(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub(crate) fn integer(&self, vr: u32) -> i32 {
        let mut out = [0];
        // SAFETY: arrays of one element.
        let status = unsafe { fmi2GetInteger(self.c, &vr, 1, out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        out[0]
    }

    pub(crate) fn boolean(&self, vr: u32) -> bool {
        let mut out = [7];
        // SAFETY: arrays of one element.
        let status = unsafe { fmi2GetBoolean(self.c, &vr, 1, out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK);
        assert!(out[0] == fmi2True || out[0] == fmi2False);
        out[0] == fmi2True
    }

    pub(crate) fn string(&self, vr: u32) -> String {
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

    pub(crate) fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = -1.0;
        // SAFETY: live instance, valid out pointer.
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) };
        (s, t)
    }

    pub(crate) fn terminated(&self) -> (fmi2Status, bool) {
        let mut b = 7;
        // SAFETY: live instance, valid out pointer.
        let s = unsafe { fmi2GetBooleanStatus(self.c, fmi2Terminated, &mut b) };
        (s, b == fmi2True)
    }

    pub(crate) fn reset(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Reset(self.c) }
    }

    pub(crate) fn terminate(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Terminate(self.c) }
    }

    /// Runs `n` steps of `h` from `t0` (t = t0 + k*h) and returns y after each.
    pub(crate) fn run(&self, t0: f64, h: f64, n: usize) -> Vec<f64> {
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

pub(crate) fn lag_exact(k: f64, u: f64, tau: f64, t: f64) -> f64 {
    k * u * (1.0 - (-t / tau).exp())
}

pub(crate) fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("fmi2 export test {}", std::process::id()))
        .join(tag);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A `file:///` URI with spaces and other specials percent-encoded.
pub(crate) fn file_uri(p: &Path) -> String {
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
