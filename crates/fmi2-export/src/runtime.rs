//! The generic bodies of the 34 exported `fmi2*` functions, one per function, with the same
//! parameters as the C signatures.
//!
//! [`export_fmu!`](crate::export_fmu) emits one `#[unsafe(no_mangle)]` wrapper per function
//! that calls the matching function here with the model type filled in. Each function:
//!
//! 1. returns `fmi2Error` for a NULL (or not-an-instance) component, without logging (there is
//!    no logger to log to);
//! 2. runs everything else inside `catch_unwind`: a panic is logged as
//!    `"internal error (panic): <payload>"`, moves the instance to the *error* state and
//!    returns `fmi2Error`, never `fmi2Fatal`, so the master can still free the instance
//!    (`get_types_platform`/`get_version` only return a static literal and cannot panic);
//! 3. checks the FMI state machine; an illegal call is logged and returns `fmi2Error` without
//!    changing anything;
//! 4. turns the C arrays into slices (NULL with `n > 0` is an error; `n == 0` needs no array);
//! 5. calls the safe logic in the instance and returns the worst status of the call.
//!
//! # Safety
//!
//! All functions are `unsafe`: the caller (the importer, through the exported wrappers) must
//! respect the FMI 2.0 C API contract. `c` is NULL or a pointer returned by
//! [`instantiate`] for the same model type and not yet freed; every non-NULL array holds at
//! least the given number of elements; every non-NULL string is NUL-terminated; calls on one
//! instance are not concurrent.

use std::any::Any;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use fmi2::abi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2Error,
    fmi2FMUstate, fmi2False, fmi2Integer, fmi2LastSuccessfulTime, fmi2OK, fmi2Real, fmi2Status,
    fmi2StatusKind, fmi2String, fmi2Terminated, fmi2True, fmi2Type, fmi2ValueReference,
};

use crate::instance::{Instance, MAGIC};
use crate::log::{LOG_EVENTS, LOG_STATUS_ERROR, Sink};
use crate::model::CoSimModel;
use crate::state::{self, Mask};
use crate::uri::resource_uri_to_path;

// ----- helpers ---------------------------------------------------------------------------------

/// Text of a panic payload.
fn payload_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".to_string()
    }
}

/// Drops a panic payload without letting a panicking `Drop` escape.
fn drop_payload(payload: Box<dyn Any + Send>) {
    let _ = catch_unwind(AssertUnwindSafe(move || drop(payload)));
}

/// A C string as Rust text (lossy), `None` for NULL.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string valid for the call.
unsafe fn opt_str(s: fmi2String) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's contract.
    Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// Checks a C array pointer: `n == 0` needs none; otherwise it must be non-NULL, aligned, and
/// `n` elements must fit in `isize`.
fn array_ok<T>(p: *const T, n: usize) -> bool {
    n == 0 || (!p.is_null() && p.is_aligned() && n <= isize::MAX as usize / size_of::<T>().max(1))
}

/// An input array as a slice.
///
/// # Safety
/// If `array_ok(p, n)` holds and `n > 0`, `p` points to `n` initialised `T` that are not
/// written during `'a`.
unsafe fn in_slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if !array_ok(p, n) {
        return None;
    }
    if n == 0 {
        return Some(&[]);
    }
    // SAFETY: non-NULL, aligned, and `n` elements that fit in isize (checked above); valid and
    // not mutated for `'a` by the caller's contract.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// An output array as a mutable slice.
///
/// # Safety
/// If `array_ok(p, n)` holds and `n > 0`, `p` points to `n` writable `T` (initialised, as any
/// C array of these plain types is) that nothing else accesses during `'a`.
unsafe fn out_slice<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if !array_ok(p, n) {
        return None;
    }
    if n == 0 {
        return Some(&mut []);
    }
    // SAFETY: non-NULL, aligned, `n` elements that fit in isize (checked above); exclusively
    // ours for `'a` by the caller's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The instance behind `c`, or `None` for NULL or a pointer that is not a live instance.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate::<M>`] and not yet freed, and no other
/// reference to the instance is live.
unsafe fn instance_mut<'a, M: CoSimModel>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    let p = c.cast::<Instance<M>>();
    if !p.is_aligned() {
        return None;
    }
    // SAFETY: by the contract `p` points to a live `Instance<M>`. The magic number (the first
    // field of the `repr(C)` struct) is read through the raw pointer before any reference is
    // formed, so a stray pointer to some other readable memory is refused without creating a
    // reference to an invalid value (best effort: a dangling pointer stays undefined behaviour).
    let magic = unsafe { std::ptr::addr_of!((*p).magic).read() };
    if magic != MAGIC {
        return None;
    }
    // SAFETY: a live instance (checked above, per the contract), used exclusively by this call.
    Some(unsafe { &mut *p })
}

/// The frame of every instance function: NULL check, panic containment, state check, then
/// `body`; returns the worst status of the call.
fn run<M: CoSimModel>(
    inst: Option<&mut Instance<M>>,
    func: &'static str,
    allowed: Mask,
    body: impl FnOnce(&mut Instance<M>),
) -> fmi2Status {
    let Some(inst) = inst else { return fmi2Error };
    inst.begin(func);
    let r = catch_unwind(AssertUnwindSafe(|| {
        if inst.check_state(allowed) {
            body(inst);
        }
    }));
    if let Err(payload) = r {
        let text = payload_text(&*payload);
        drop_payload(payload);
        let logged = catch_unwind(AssertUnwindSafe(|| inst.panicked(&text)));
        if logged.is_err() {
            inst.status = fmi2Error;
        }
    }
    inst.status
}

/// Status of a request whose arguments are unusable.
fn null_args(inst: &mut Instance<impl CoSimModel>, what: &str, n: usize) {
    inst.error(format!("{what} is NULL or misaligned (n = {n})"));
}

// ----- platform and logging ----------------------------------------------------------------

/// `fmi2GetTypesPlatform`: the static string `"default"`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: the static string `"2.0"`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: `nCategories == 0` switches all categories.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2SetDebugLogging",
        state::ANY,
        |inst| {
            // SAFETY: `categories` holds `n_categories` strings by the contract.
            let Some(cats) = (unsafe { in_slice(categories, n_categories) }) else {
                return null_args(inst, "categories", n_categories);
            };
            // SAFETY: each entry is NULL or a NUL-terminated string by the contract.
            let names: Vec<Option<String>> = cats.iter().map(|&s| unsafe { opt_str(s) }).collect();
            let names: Vec<Option<&str>> = names.iter().map(|s| s.as_deref()).collect();
            inst.set_debug_logging(logging_on != fmi2False, &names);
        },
    )
}

// ----- instantiation -----------------------------------------------------------------------

/// Why `fmi2Instantiate` returns NULL.
#[derive(Debug, thiserror::Error)]
enum InstantiateError {
    #[error(
        "fmuType {0} is not supported: this FMU implements Co-Simulation only (fmi2CoSimulation = {fmi2CoSimulation})"
    )]
    NotCoSimulation(fmi2Type),
    #[error("cannot build the variable table: {}", .0.message())]
    Table(crate::ModelError),
    #[error(transparent)]
    InvalidTable(#[from] fmi2::table::TableProblems),
    #[error("GUID mismatch: got {got}, expected {expected}")]
    Guid { got: String, expected: String },
    #[error("cannot instantiate the model: {}", .0.message())]
    Model(crate::ModelError),
}

fn instantiate_inner<M: CoSimModel>(
    sink: &Sink,
    fmu_type: fmi2Type,
    guid: Option<String>,
    location: Option<String>,
    logging_on: bool,
) -> Result<Box<Instance<M>>, InstantiateError> {
    if fmu_type != fmi2CoSimulation {
        return Err(InstantiateError::NotCoSimulation(fmu_type));
    }
    // A missing or unusable folder is not an error here (FMPy passes a URI even when the FMU
    // has no resources/ folder); a model that needs resources reports `None` itself. So this
    // is an info message under logEvents, shown only with debug logging on.
    let note = |msg: String| {
        if logging_on {
            sink.emit(fmi2OK, LOG_EVENTS, &format!("fmi2Instantiate: {msg}"));
        }
    };
    let resources: Option<PathBuf> = match &location {
        None => {
            note("no resource location given: continuing without resources".to_string());
            None
        }
        Some(uri) => match resource_uri_to_path(uri) {
            Some(p) if p.is_dir() => Some(p),
            Some(p) => {
                note(format!(
                    "resource location '{uri}' ({}) is not a directory: continuing without resources",
                    p.display()
                ));
                None
            }
            None => {
                note(format!(
                    "resource location '{uri}' is not a local file URI: continuing without resources"
                ));
                None
            }
        },
    };
    let table = M::variables(resources.as_deref()).map_err(InstantiateError::Table)?;
    table.check()?;
    let expected = fmi2::guid_of(&table);
    let got = guid.unwrap_or_else(|| "(NULL)".to_string());
    if got != expected {
        return Err(InstantiateError::Guid { got, expected });
    }
    let model = M::instantiate(resources.as_deref(), &table).map_err(InstantiateError::Model)?;
    let mut inst = Box::new(Instance::new(
        model,
        table,
        sink.clone(),
        logging_on,
        resources,
    ));
    inst.created();
    Ok(inst)
}

/// `fmi2Instantiate`: checks `fmuType` and the GUID, parses the resource URI, builds the table
/// and the model. Every failure is logged through `functions->logger` and returns NULL.
///
/// # Safety
/// Every non-NULL string is NUL-terminated; `functions` is NULL or points to a valid
/// `fmi2CallbackFunctions` whose logger (if any) stays valid for the instance's lifetime.
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let (logger, env) = if functions.is_null() || !functions.is_aligned() {
        (None, std::ptr::null_mut())
    } else {
        // SAFETY: non-NULL, aligned, and a valid struct by the contract; it is `Copy`, so the
        // logger and environment are copied out and the importer's struct is not kept.
        let f = unsafe { *functions };
        (f.logger, f.componentEnvironment)
    };
    // SAFETY: each string argument is NULL or NUL-terminated by the contract.
    let name = unsafe { opt_str(instance_name) }.unwrap_or_default();
    // SAFETY: as above.
    let guid = unsafe { opt_str(fmu_guid) };
    // SAFETY: as above.
    let location = unsafe { opt_str(fmu_resource_location) };
    let sink = Sink::new(logger, env, &name);
    let r = catch_unwind(AssertUnwindSafe(|| {
        instantiate_inner::<M>(&sink, fmu_type, guid, location, logging_on != fmi2False)
    }));
    let msg = match r {
        Ok(Ok(inst)) => return Box::into_raw(inst).cast(),
        Ok(Err(e)) => e.to_string(),
        Err(payload) => {
            let text = payload_text(&*payload);
            drop_payload(payload);
            format!("internal error (panic): {text}")
        }
    };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        sink.emit(
            fmi2Error,
            LOG_STATUS_ERROR,
            &format!("fmi2Instantiate: {msg}"),
        );
    }));
    std::ptr::null_mut()
}

/// `fmi2FreeInstance`: NULL is a no-op; otherwise the instance (and every FMU state it still
/// owns) is dropped.
///
/// # Safety
/// See the [module docs](self); `c` must not be used afterwards.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: forwarded contract (module docs).
    let Some(inst) = (unsafe { instance_mut::<M>(c) }) else {
        return;
    };
    let sink = inst.sink.clone();
    // SAFETY: `c` came from `Box::into_raw` in `instantiate` (the magic matched) and the
    // importer hands ownership back here; `inst` is not used after this line.
    let boxed = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    if let Err(payload) = catch_unwind(AssertUnwindSafe(move || drop(boxed))) {
        let text = payload_text(&*payload);
        drop_payload(payload);
        let _ = catch_unwind(AssertUnwindSafe(|| {
            sink.emit(
                fmi2Error,
                LOG_STATUS_ERROR,
                &format!("fmi2FreeInstance: internal error (panic): {text}"),
            );
        }));
    }
}

/// A Rust-side diagnostic (not an FMI function, not exported): the last error message logged
/// by the instance, without the function prefix.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn last_error<M: CoSimModel>(c: fmi2Component) -> Option<String> {
    // SAFETY: forwarded contract (module docs).
    unsafe { instance_mut::<M>(c) }.and_then(|i| i.last_error().map(str::to_string))
}

// ----- life cycle --------------------------------------------------------------------------

/// `fmi2SetupExperiment`: stores the start time and (if defined) the stop time.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2SetupExperiment",
        state::SETUP,
        |inst| {
            let tol = (tolerance_defined != fmi2False).then_some(tolerance);
            let stop = (stop_time_defined != fmi2False).then_some(stop_time);
            inst.setup_experiment(tol, start_time, stop);
        },
    )
}

/// `fmi2EnterInitializationMode`: calls `CoSimModel::enter_initialization`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2EnterInitializationMode",
        state::SETUP,
        |i| i.enter_initialization(),
    )
}

/// `fmi2ExitInitializationMode`: calls `CoSimModel::exit_initialization`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2ExitInitializationMode",
        state::EXIT_INIT,
        |i| i.exit_initialization(),
    )
}

/// `fmi2Terminate`: calls `CoSimModel::terminate`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2Terminate",
        state::TERMINATE,
        |i| i.terminate(),
    )
}

/// `fmi2Reset`: a fresh model from `CoSimModel::instantiate`, state *instantiated*, time 0.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2Reset",
        state::RESET,
        |i| i.reset(),
    )
}

// ----- get / set ---------------------------------------------------------------------------

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $ty:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the [module docs](self).
        pub unsafe fn $name<M: CoSimModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $ty,
        ) -> fmi2Status {
            // SAFETY: forwarded contract (module docs).
            run(unsafe { instance_mut::<M>(c) }, $fname, state::GET, |inst| {
                // SAFETY: `vr` and `value` hold `nvr` elements by the contract, and the
                // importer does not touch `value` during the call.
                let (Some(vrs), Some(out)) = (unsafe { in_slice(vr, nvr) }, unsafe { out_slice(value, nvr) }) else {
                    return null_args(inst, "vr or value array", nvr);
                };
                inst.$method(vrs, out);
            })
        }
    };
}

getter!(
    /// `fmi2GetReal`: non-finite values are reported as errors, never returned.
    get_real, "fmi2GetReal", fmi2Real, get_real
);
getter!(
    /// `fmi2GetInteger`.
    get_integer, "fmi2GetInteger", fmi2Integer, get_integer
);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, "fmi2GetBoolean", fmi2Boolean, get_boolean
);
getter!(
    /// `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on the instance.
    get_string, "fmi2GetString", fmi2String, get_string
);

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $ty:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the [module docs](self).
        pub unsafe fn $name<M: CoSimModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $ty,
        ) -> fmi2Status {
            // SAFETY: forwarded contract (module docs).
            run(unsafe { instance_mut::<M>(c) }, $fname, state::SET, |inst| {
                // SAFETY: `vr` and `value` hold `nvr` elements by the contract.
                let (Some(vrs), Some(vals)) = (unsafe { in_slice(vr, nvr) }, unsafe { in_slice(value, nvr) }) else {
                    return null_args(inst, "vr or value array", nvr);
                };
                inst.$method(vrs, vals);
            })
        }
    };
}

setter!(
    /// `fmi2SetReal`: unknown vr, wrong type, causality/variability, non-finite values and
    /// `min`/`max` are checked for every element first; if one fails nothing is stored.
    set_real, "fmi2SetReal", fmi2Real, set_real
);
setter!(
    /// `fmi2SetInteger`: checked like `fmi2SetReal` (without finiteness).
    set_integer, "fmi2SetInteger", fmi2Integer, set_integer
);
setter!(
    /// `fmi2SetBoolean`: any non-zero value is true.
    set_boolean, "fmi2SetBoolean", fmi2Boolean, set_boolean
);

/// `fmi2SetString`: NULL or non-UTF-8 strings are errors.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2SetString",
        state::SET,
        |inst| {
            // SAFETY: `vr` and `value` hold `nvr` elements by the contract.
            let (Some(vrs), Some(vals)) = (unsafe { in_slice(vr, nvr) }, unsafe {
                in_slice(value, nvr)
            }) else {
                return null_args(inst, "vr or value array", nvr);
            };
            let strs: Vec<Option<&CStr>> = vals
                .iter()
                // SAFETY: each non-NULL entry is NUL-terminated and valid for the call.
                .map(|&s| (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }))
                .collect();
            inst.set_string(vrs, &strs);
        },
    )
}

// ----- FMU state ---------------------------------------------------------------------------

/// `fmi2GetFMUstate`: a clone of the model plus the runtime's time and state (only if the
/// table says `canGetAndSetFMUstate`).
///
/// # Safety
/// See the [module docs](self); `fmu_state` is NULL or points to a writable `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2GetFMUstate",
        state::FMU_STATE,
        |inst| {
            // SAFETY: NULL or a writable slot by the contract.
            match unsafe { out_slice(fmu_state, 1) } {
                Some([slot]) => inst.get_fmu_state(slot),
                _ => null_args(inst, "FMUstate", 1),
            }
        },
    )
}

/// `fmi2SetFMUstate`: restores a state this instance handed out.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn set_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2SetFMUstate",
        state::FMU_STATE,
        |i| i.set_fmu_state(fmu_state),
    )
}

/// `fmi2FreeFMUstate`: frees the state and sets `*fmu_state` to NULL.
///
/// # Safety
/// See the [module docs](self); `fmu_state` is NULL or points to a writable `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2FreeFMUstate",
        state::FMU_STATE,
        |inst| {
            // SAFETY: NULL or a writable slot by the contract.
            match unsafe { out_slice(fmu_state, 1) } {
                Some([slot]) => inst.free_fmu_state(slot),
                _ => null_args(inst, "FMUstate", 1),
            }
        },
    )
}

/// Logs "not supported" and returns `fmi2Error` (after the NULL-component check).
///
/// # Safety
/// See the [module docs](self).
unsafe fn unsupported<M: CoSimModel>(
    c: fmi2Component,
    func: &'static str,
    what: &str,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(unsafe { instance_mut::<M>(c) }, func, state::ANY, |i| {
        i.error(format!("not supported ({what})"))
    })
}

/// `fmi2SerializedFMUstateSize`: not supported.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi2Component,
    _fmu_state: fmi2FMUstate,
    _size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2SerializedFMUstateSize", "FMU state serialization") }
}

/// `fmi2SerializeFMUstate`: not supported.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    _fmu_state: fmi2FMUstate,
    _serialized_state: *mut fmi2Byte,
    _size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2SerializeFMUstate", "FMU state serialization") }
}

/// `fmi2DeSerializeFMUstate`: not supported.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn de_serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    _serialized_state: *const fmi2Byte,
    _size: usize,
    _fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2DeSerializeFMUstate", "FMU state serialization") }
}

/// `fmi2GetDirectionalDerivative`: not supported.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_directional_derivative<M: CoSimModel>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2GetDirectionalDerivative", "directional derivatives") }
}

// ----- Co-Simulation -----------------------------------------------------------------------

/// `fmi2SetRealInputDerivatives`: not supported.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn set_real_input_derivatives<M: CoSimModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2SetRealInputDerivatives", "input derivatives") }
}

/// `fmi2GetRealOutputDerivatives`: not supported.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_real_output_derivatives<M: CoSimModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2GetRealOutputDerivatives", "output derivatives") }
}

/// `fmi2DoStep`: checks `h > 0`, finiteness, the communication point (warning) and the stop
/// time, then calls `CoSimModel::do_step`. The FMU time becomes `t + h` as given.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2DoStep",
        state::DO_STEP,
        |i| i.do_step(current_communication_point, communication_step_size),
    )
}

/// `fmi2CancelStep`: not supported (steps are synchronous).
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2CancelStep", "asynchronous steps") }
}

/// Frame of the status queries: state check, NULL `value` check, then `body`.
///
/// # Safety
/// See the [module docs](self); `value` is NULL or points to a writable `T`.
unsafe fn status_query<M: CoSimModel, T>(
    c: fmi2Component,
    func: &'static str,
    value: *mut T,
    body: impl FnOnce(&mut Instance<M>, &mut T),
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        func,
        state::STATUS,
        |inst| {
            // SAFETY: NULL or a writable `T` by the contract.
            match unsafe { out_slice(value, 1) } {
                Some([v]) => body(inst, v),
                _ => null_args(inst, "value", 1),
            }
        },
    )
}

/// `fmi2GetStatus`: always `fmi2Discard` (no asynchronous steps, so no kind applies).
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe {
        status_query::<M, _>(c, "fmi2GetStatus", value, |inst, _| {
            inst.status_unavailable(s)
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` answers; other kinds return `fmi2Discard`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_real_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe {
        status_query::<M, _>(c, "fmi2GetRealStatus", value, |inst, v| {
            if s == fmi2LastSuccessfulTime {
                *v = inst.last_successful_time();
            } else {
                inst.status_unavailable(s);
            }
        })
    }
}

/// `fmi2GetIntegerStatus`: always `fmi2Discard`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_integer_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe {
        status_query::<M, _>(c, "fmi2GetIntegerStatus", value, |inst, _| {
            inst.status_unavailable(s)
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` answers (true after a discarded step); other
/// kinds return `fmi2Discard`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_boolean_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe {
        status_query::<M, _>(c, "fmi2GetBooleanStatus", value, |inst, v| {
            if s == fmi2Terminated {
                *v = if inst.terminated_flag() {
                    fmi2True
                } else {
                    fmi2False
                };
            } else {
                inst.status_unavailable(s);
            }
        })
    }
}

/// `fmi2GetStringStatus`: always `fmi2Discard`.
///
/// # Safety
/// See the [module docs](self).
pub unsafe fn get_string_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe {
        status_query::<M, _>(c, "fmi2GetStringStatus", value, |inst, _| {
            inst.status_unavailable(s)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_strings() {
        // SAFETY: both are static NUL-terminated literals.
        let (p, v) = unsafe {
            (
                CStr::from_ptr(get_types_platform()),
                CStr::from_ptr(get_version()),
            )
        };
        assert_eq!(p.to_str().unwrap(), "default");
        assert_eq!(v.to_str().unwrap(), "2.0");
    }

    #[test]
    fn array_checks() {
        assert!(array_ok::<f64>(std::ptr::null(), 0));
        assert!(!array_ok::<f64>(std::ptr::null(), 1));
        let x = [1.0f64, 2.0];
        assert!(array_ok(x.as_ptr(), 2));
        assert!(!array_ok(x.as_ptr(), usize::MAX));
        // SAFETY: a valid two-element array.
        assert_eq!(unsafe { in_slice(x.as_ptr(), 2) }, Some(&x[..]));
        let misaligned = x.as_ptr().cast::<u8>().wrapping_add(1).cast::<f64>();
        assert!(!array_ok(misaligned, 1));
    }

    #[test]
    fn panic_payloads() {
        let r = catch_unwind(|| panic!("boom {}", 1)).unwrap_err();
        assert_eq!(payload_text(&*r), "boom 1");
        let r = catch_unwind(|| std::panic::panic_any(7u8)).unwrap_err();
        assert_eq!(payload_text(&*r), "non-string panic payload");
    }
}
