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

use fmi2::abi::{fmi2Boolean, fmi2Component, fmi2Error, fmi2False, fmi2Status, fmi2String};

use crate::instance::{Instance, MAGIC};
use crate::model::CoSimModel;
use crate::state::{self, Mask};

mod access;
mod cosim;
mod fmu_state;
mod instantiate;
mod lifecycle;
#[cfg(test)]
mod tests;

pub use access::*;
pub use cosim::*;
pub use fmu_state::*;
pub use instantiate::*;
pub use lifecycle::*;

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
/// See the [module docs](crate::runtime).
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
