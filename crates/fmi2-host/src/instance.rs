//! [`Instance`]: one `fmi2Component` and the calls a Co-Simulation master makes on it.

use crate::log::{LogEnv, calloc, fmi2_host_logger_shim, free};
use crate::{HostError, Loaded, LogSink, Outcome, Status, Stop};
use fmi2::abi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2False, fmi2OK,
    fmi2Status, fmi2True, fmi2Warning,
};
use std::ffi::{CString, c_void};
use std::fmt;
use std::ptr::NonNull;
use std::sync::Arc;

/// Booleans up to this many per call are converted on the stack (no allocation).
const BOOL_STACK: usize = 64;

/// One FMU instance.
///
/// Holds the loaded library (shared with the [`Fmu`](crate::Fmu) and its other instances), so it
/// may outlive the `Fmu`. Dropping it calls `fmi2FreeInstance`, unless the instance returned
/// `fmi2Fatal` (after which no call is allowed; its memory is then leaked).
///
/// `Send` (calls on one instance are serialised by `&mut self`), not `Sync`.
pub struct Instance {
    component: NonNull<c_void>,
    /// Our `componentEnvironment`; freed after `fmi2FreeInstance`.
    env: NonNull<LogEnv>,
    /// The callbacks struct (some FMUs keep the pointer); freed after `fmi2FreeInstance`.
    callbacks: NonNull<fmi2CallbackFunctions>,
    /// The instance name as passed to the FMU (kept alive for FMUs that keep the pointer).
    _name: CString,
    fatal: bool,
    loaded: Arc<Loaded>,
}

// SAFETY: the instance exclusively owns its fmi2Component, LogEnv and callbacks struct; all
// FMU calls take `&mut self`, so they are never concurrent, which is all FMI 2.0 requires of a
// master that uses an instance from more than one thread (and our FMUs keep no thread-local
// state). The shared `LogEnv` is Sync (a `Send + Sync` sink, a Mutex and an atomic), and
// `Arc<Loaded>` is Send + Sync.
unsafe impl Send for Instance {}

impl fmt::Debug for Instance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name())
            .field("fmu", &self.loaded.fmu_path)
            .field("fatal", &self.fatal)
            .finish()
    }
}

pub(crate) fn instantiate(
    loaded: &Arc<Loaded>,
    instance_name: &str,
    logging_on: bool,
    log: LogSink,
) -> Result<Instance, HostError> {
    let name = CString::new(instance_name).map_err(|_| HostError::InvalidInstanceName {
        path: loaded.fmu_path.clone(),
        instance: instance_name.to_string(),
    })?;
    let env = NonNull::from(Box::leak(Box::new(LogEnv::new(
        log,
        instance_name.to_string(),
    ))));
    let callbacks = NonNull::from(Box::leak(Box::new(fmi2CallbackFunctions {
        logger: Some(fmi2_host_logger_shim),
        allocateMemory: Some(calloc),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: env.as_ptr().cast::<c_void>(),
    })));
    // SAFETY: all strings are NUL-terminated and live at least as long as the instance (`name`
    // moves into it, `guid` and `resource_uri` live in `Loaded`, which it keeps); `callbacks`
    // and its environment stay valid until after fmi2FreeInstance (or are freed below if
    // instantiation fails). `fmi2Instantiate` has the declared signature (resolved at load).
    let component = unsafe {
        (loaded.fns.instantiate)(
            name.as_ptr(),
            fmi2CoSimulation,
            loaded.guid.as_ptr(),
            loaded.resource_uri.as_ptr(),
            callbacks.as_ptr(),
            fmi2False,
            if logging_on { fmi2True } else { fmi2False },
        )
    };
    match NonNull::new(component) {
        Some(component) => Ok(Instance {
            component,
            env,
            callbacks,
            _name: name,
            fatal: false,
            loaded: loaded.clone(),
        }),
        None => {
            // SAFETY: `env` came from Box::leak above and is still live.
            let message = unsafe { env.as_ref() }.message_since(0);
            // SAFETY: both came from Box::leak above; the FMU created no instance, so nothing
            // refers to them any more. Each is freed exactly once.
            unsafe {
                drop(Box::from_raw(callbacks.as_ptr()));
                drop(Box::from_raw(env.as_ptr()));
            }
            Err(HostError::Instantiate {
                path: loaded.fmu_path.clone(),
                instance: instance_name.to_string(),
                message,
            })
        }
    }
}

impl Instance {
    /// The instance name given to `instantiate`.
    pub fn name(&self) -> &str {
        &self.env().instance
    }

    /// The `.fmu` path this instance comes from.
    pub fn fmu_path(&self) -> &std::path::Path {
        &self.loaded.fmu_path
    }

    /// True once a call returned `fmi2Fatal`: every further call is refused and `Drop` will
    /// not call `fmi2FreeInstance`.
    pub fn is_fatal(&self) -> bool {
        self.fatal
    }

    #[inline]
    fn env(&self) -> &LogEnv {
        // SAFETY: `env` is a live Box-allocated LogEnv owned by this instance; it is freed only
        // in Drop, and only accessed through shared references.
        unsafe { self.env.as_ref() }
    }

    /// Runs one FMI call and translates its status. `f` gets the function table and the
    /// component. No allocation unless the status is a problem.
    #[inline]
    #[allow(non_upper_case_globals)] // the C constant names
    fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(&crate::library::Functions, fmi2Component) -> fmi2Status,
    ) -> Result<Outcome, Stop> {
        if self.fatal {
            return Err(self.refused_after_fatal(function));
        }
        let before = self.env().seq();
        let status = f(&self.loaded.fns, self.component.as_ptr());
        match status {
            fmi2OK => Ok(Outcome::Ok),
            fmi2Warning => Ok(Outcome::Warning),
            other => Err(self.stop(function, other, before)),
        }
    }

    #[cold]
    #[inline(never)]
    fn stop(&mut self, function: &'static str, raw: fmi2Status, before: u64) -> Stop {
        let logged = self.env().message_since(before);
        let (status, last_message) = match Status::from_raw(raw) {
            Some(s) => (s, logged),
            None => {
                let note = format!("undefined fmi2Status value {raw}");
                (
                    Status::Error,
                    Some(match logged {
                        Some(m) => format!("{note}; {m}"),
                        None => note,
                    }),
                )
            }
        };
        if status == Status::Fatal {
            self.fatal = true;
        }
        Stop {
            status,
            function,
            instance: self.name().to_string(),
            last_message,
        }
    }

    #[cold]
    #[inline(never)]
    fn refused_after_fatal(&self, function: &'static str) -> Stop {
        Stop {
            status: Status::Fatal,
            function,
            instance: self.name().to_string(),
            last_message: Some(
                "not called: the instance returned fmi2Fatal earlier; no further calls are allowed"
                    .to_string(),
            ),
        }
    }

    #[cold]
    #[inline(never)]
    fn length_mismatch(&self, function: &'static str, nvr: usize, nvalues: usize) -> Stop {
        Stop {
            status: Status::Error,
            function,
            instance: self.name().to_string(),
            last_message: Some(format!(
                "not called: {nvr} value references but {nvalues} values"
            )),
        }
    }

    /// `fmi2SetupExperiment(toleranceDefined, tolerance, startTime, stopTimeDefined,
    /// stopTime)`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Outcome, Stop> {
        let flag = |o: Option<f64>| if o.is_some() { fmi2True } else { fmi2False };
        self.call("fmi2SetupExperiment", |f, c| {
            // SAFETY: `c` is this instance's live component; plain value arguments.
            unsafe {
                (f.setup_experiment)(
                    c,
                    flag(tolerance),
                    tolerance.unwrap_or(0.0),
                    start,
                    flag(stop),
                    stop.unwrap_or(0.0),
                )
            }
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Outcome, Stop> {
        self.call("fmi2EnterInitializationMode", |f, c| {
            // SAFETY: `c` is this instance's live component.
            unsafe { (f.enter_initialization_mode)(c) }
        })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Outcome, Stop> {
        self.call("fmi2ExitInitializationMode", |f, c| {
            // SAFETY: `c` is this instance's live component.
            unsafe { (f.exit_initialization_mode)(c) }
        })
    }

    /// `fmi2SetReal` of all `vrs` in one call. A length mismatch is reported as a [`Stop`]
    /// (status Error) without calling the FMU.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Outcome, Stop> {
        if vrs.len() != values.len() {
            return Err(self.length_mismatch("fmi2SetReal", vrs.len(), values.len()));
        }
        self.call("fmi2SetReal", |f, c| {
            // SAFETY: both arrays hold `vrs.len()` elements and are only read by the FMU for
            // the duration of the call.
            unsafe { (f.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
        })
    }

    /// `fmi2GetReal` of all `vrs` in one call into `out` (same length).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Outcome, Stop> {
        if vrs.len() != out.len() {
            return Err(self.length_mismatch("fmi2GetReal", vrs.len(), out.len()));
        }
        self.call("fmi2GetReal", |f, c| {
            // SAFETY: `vrs` and `out` hold `vrs.len()` elements; the FMU writes at most that
            // many f64s into `out`, which is exclusively borrowed for the call.
            unsafe { (f.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
        })
    }

    /// `fmi2SetInteger` of all `vrs` in one call (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Outcome, Stop> {
        if vrs.len() != values.len() {
            return Err(self.length_mismatch("fmi2SetInteger", vrs.len(), values.len()));
        }
        self.call("fmi2SetInteger", |f, c| {
            // SAFETY: both arrays hold `vrs.len()` elements (`i32` is `fmi2Integer`).
            unsafe { (f.set_integer)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
        })
    }

    /// `fmi2SetString` of all `vrs` in one call (parameters and start values; not a hot path:
    /// the strings are copied into NUL-terminated buffers).
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Outcome, Stop> {
        if vrs.len() != values.len() {
            return Err(self.length_mismatch("fmi2SetString", vrs.len(), values.len()));
        }
        let owned: Vec<CString> = match values.iter().map(|v| CString::new(*v)).collect() {
            Ok(o) => o,
            Err(_) => {
                return Err(self.length_mismatch(
                    "fmi2SetString (a value contains NUL)",
                    vrs.len(),
                    0,
                ));
            }
        };
        let ptrs: Vec<*const std::ffi::c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        self.call("fmi2SetString", |f, c| {
            // SAFETY: `vrs` and `ptrs` hold `vrs.len()` elements; each pointer is a NUL-terminated
            // string owned by `owned`, alive for the whole call.
            unsafe { (f.set_string)(c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
        })
    }

    /// `fmi2GetString` of all `vrs` in one call into `out` (same length). The FMU's strings are
    /// copied at once (they are valid only until its next call); invalid UTF-8 is replaced, and
    /// a null pointer reads as the empty string.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<Outcome, Stop> {
        if vrs.len() != out.len() {
            return Err(self.length_mismatch("fmi2GetString", vrs.len(), out.len()));
        }
        let mut ptrs: Vec<*const std::ffi::c_char> = vec![std::ptr::null(); vrs.len()];
        let result = self.call("fmi2GetString", |f, c| {
            // SAFETY: `vrs` and `ptrs` hold `vrs.len()` elements; `ptrs` is exclusively borrowed.
            unsafe { (f.get_string)(c, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr()) }
        });
        if result.is_ok() {
            for (o, p) in out.iter_mut().zip(&ptrs) {
                o.clear();
                if !p.is_null() {
                    // SAFETY: a non-null fmi2String from the FMU is a NUL-terminated string that
                    // stays valid until the next call into the FMU; it is copied here, before any.
                    let text = unsafe { std::ffi::CStr::from_ptr(*p) };
                    o.push_str(&text.to_string_lossy());
                }
            }
        }
        result
    }

    /// `fmi2GetInteger` of all `vrs` in one call into `out` (same length).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Outcome, Stop> {
        if vrs.len() != out.len() {
            return Err(self.length_mismatch("fmi2GetInteger", vrs.len(), out.len()));
        }
        self.call("fmi2GetInteger", |f, c| {
            // SAFETY: `vrs` and `out` hold `vrs.len()` elements; `out` is exclusively borrowed.
            unsafe { (f.get_integer)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
        })
    }

    /// `fmi2SetBoolean` of all `vrs` in one call. The values are converted to `fmi2Boolean`
    /// on the stack for up to 64 values (a heap buffer beyond).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Outcome, Stop> {
        if vrs.len() != values.len() {
            return Err(self.length_mismatch("fmi2SetBoolean", vrs.len(), values.len()));
        }
        let mut stack = [fmi2False; BOOL_STACK];
        let mut heap = Vec::new();
        let buf: &mut [fmi2Boolean] = if values.len() <= BOOL_STACK {
            &mut stack[..values.len()]
        } else {
            heap.resize(values.len(), fmi2False);
            &mut heap
        };
        for (b, &v) in buf.iter_mut().zip(values) {
            *b = if v { fmi2True } else { fmi2False };
        }
        let buf: &[fmi2Boolean] = buf;
        self.call("fmi2SetBoolean", |f, c| {
            // SAFETY: `vrs` and `buf` hold `vrs.len()` elements.
            unsafe { (f.set_boolean)(c, vrs.as_ptr(), vrs.len(), buf.as_ptr()) }
        })
    }

    /// `fmi2GetBoolean` of all `vrs` in one call into `out` (same length); any non-zero
    /// `fmi2Boolean` is `true`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Outcome, Stop> {
        if vrs.len() != out.len() {
            return Err(self.length_mismatch("fmi2GetBoolean", vrs.len(), out.len()));
        }
        let mut stack = [fmi2False; BOOL_STACK];
        let mut heap = Vec::new();
        let buf: &mut [fmi2Boolean] = if out.len() <= BOOL_STACK {
            &mut stack[..out.len()]
        } else {
            heap.resize(out.len(), fmi2False);
            &mut heap
        };
        let result = self.call("fmi2GetBoolean", |f, c| {
            // SAFETY: `vrs` and `buf` hold `vrs.len()` elements; `buf` is exclusively borrowed.
            unsafe { (f.get_boolean)(c, vrs.as_ptr(), vrs.len(), buf.as_mut_ptr()) }
        });
        if result.is_ok() {
            for (o, &b) in out.iter_mut().zip(buf.iter()) {
                *o = b != fmi2False;
            }
        }
        result
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Outcome, Stop> {
        self.call("fmi2DoStep", |f, c| {
            // SAFETY: `c` is this instance's live component; plain value arguments.
            unsafe { (f.do_step)(c, t, h, fmi2True) }
        })
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: whether the slave asks the master to end the
    /// simulation (FMI 2.0 §4.2.3, asked after `fmi2DoStep` returned `fmi2Discard`).
    pub fn terminated(&mut self) -> Result<bool, Stop> {
        let mut value = fmi2False;
        self.call("fmi2GetBooleanStatus", |f, c| {
            // SAFETY: `c` is this instance's live component; `value` outlives the call.
            unsafe { (f.get_boolean_status)(c, fmi2::abi::fmi2Terminated, &mut value) }
        })?;
        Ok(value != fmi2False)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the end of the last completed step.
    pub fn last_successful_time(&mut self) -> Result<f64, Stop> {
        let mut value = f64::NAN;
        self.call("fmi2GetRealStatus", |f, c| {
            // SAFETY: `c` is this instance's live component; `value` outlives the call.
            unsafe { (f.get_real_status)(c, fmi2::abi::fmi2LastSuccessfulTime, &mut value) }
        })?;
        Ok(value)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Outcome, Stop> {
        self.call("fmi2Terminate", |f, c| {
            // SAFETY: `c` is this instance's live component.
            unsafe { (f.terminate)(c) }
        })
    }

    /// `fmi2Reset`: back to the just-instantiated state.
    pub fn reset(&mut self) -> Result<Outcome, Stop> {
        self.call("fmi2Reset", |f, c| {
            // SAFETY: `c` is this instance's live component.
            unsafe { (f.reset)(c) }
        })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.fatal {
            // The standard forbids every call after fmi2Fatal, even fmi2FreeInstance, so the
            // component is never freed and may still point at our environment: leak both.
            return;
        }
        // SAFETY: the component is live and freed exactly once, here; the FMU may still log
        // during the call, so env and callbacks are freed only afterwards.
        unsafe { (self.loaded.fns.free_instance)(self.component.as_ptr()) };
        // SAFETY: both came from Box::leak in `instantiate`, the FMU instance that referred to
        // them is gone, and they are freed exactly once.
        unsafe {
            drop(Box::from_raw(self.callbacks.as_ptr()));
            drop(Box::from_raw(self.env.as_ptr()));
        }
    }
}
