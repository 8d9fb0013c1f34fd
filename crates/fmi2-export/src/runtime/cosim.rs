//! Co-Simulation: input and output derivatives, `fmi2DoStep`, `fmi2CancelStep` and the status queries.

use super::fmu_state::unsupported;
use super::{instance_mut, null_args, out_slice, run};
use fmi2::abi::{
    fmi2Boolean, fmi2Component, fmi2False, fmi2Integer, fmi2LastSuccessfulTime, fmi2Real,
    fmi2Status, fmi2StatusKind, fmi2String, fmi2Terminated, fmi2True, fmi2ValueReference,
};

use crate::instance::Instance;
use crate::model::CoSimModel;
use crate::state;

// ----- Co-Simulation -----------------------------------------------------------------------

/// `fmi2SetRealInputDerivatives`: not supported.
///
/// # Safety
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
pub unsafe fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    unsafe { unsupported::<M>(c, "fmi2CancelStep", "asynchronous steps") }
}

/// Frame of the status queries: state check, NULL `value` check, then `body`.
///
/// # Safety
/// See the [module docs](crate::runtime); `value` is NULL or points to a writable `T`.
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
