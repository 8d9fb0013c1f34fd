//! `fmi2Get*` and `fmi2Set*` for the four base types.

use super::{in_slice, instance_mut, null_args, out_slice, run};
use std::ffi::CStr;

use fmi2::abi::{
    fmi2Boolean, fmi2Component, fmi2Integer, fmi2Real, fmi2Status, fmi2String, fmi2ValueReference,
};

use crate::model::CoSimModel;
use crate::state;

// ----- get / set ---------------------------------------------------------------------------

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $ty:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the [module docs](crate::runtime).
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
        /// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
