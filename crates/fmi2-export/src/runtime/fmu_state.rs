//! FMU state (get, set, free, serialisation) and the unsupported derivative functions.

use super::{instance_mut, null_args, out_slice, run};
use fmi2::abi::{fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Real, fmi2Status, fmi2ValueReference};

use crate::model::CoSimModel;
use crate::state;

// ----- FMU state ---------------------------------------------------------------------------

/// `fmi2GetFMUstate`: a clone of the model plus the runtime's time and state (only if the
/// table says `canGetAndSetFMUstate`).
///
/// # Safety
/// See the [module docs](crate::runtime); `fmu_state` is NULL or points to a writable `fmi2FMUstate`.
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime); `fmu_state` is NULL or points to a writable `fmi2FMUstate`.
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
/// See the [module docs](crate::runtime).
pub(super) unsafe fn unsupported<M: CoSimModel>(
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
