//! FMI 2.0 C ABI types (`fmi2TypesPlatform = "default"`).
//!
//! Enums are plain `c_int` constants, never `#[repr(C)] enum`s: a Rust enum that receives an
//! undeclared value from C is undefined behaviour.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance pointer.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque pointer.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque FMU state pointer.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (an `int`, **not** `bool`).
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String`.
pub type fmi2String = *const c_char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;
/// `fmi2Status` (enum, kept as `c_int`).
pub type fmi2Status = c_int;
/// `fmi2Type` (enum, kept as `c_int`).
pub type fmi2Type = c_int;
/// `fmi2StatusKind` (enum, kept as `c_int`).
pub type fmi2StatusKind = c_int;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2OK`.
pub const fmi2OK: fmi2Status = 0;
/// `fmi2Warning`.
pub const fmi2Warning: fmi2Status = 1;
/// `fmi2Discard`.
pub const fmi2Discard: fmi2Status = 2;
/// `fmi2Error`.
pub const fmi2Error: fmi2Status = 3;
/// `fmi2Fatal`.
pub const fmi2Fatal: fmi2Status = 4;
/// `fmi2Pending`.
pub const fmi2Pending: fmi2Status = 5;

/// `fmi2ModelExchange`.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2DoStepStatus`.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: a C-variadic function pointer. Stable Rust can call it but not define it.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `fmi2StepFinished`.
pub type fmi2StepFinished =
    Option<unsafe extern "C" fn(env: fmi2ComponentEnvironment, status: fmi2Status)>;

/// `fmi2CallbackFunctions` (the header packs it with `#pragma pack(8)`, which `repr(C)` gives on
/// 64-bit targets).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Variadic logger.
    pub logger: fmi2CallbackLogger,
    /// `calloc`-like allocator.
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// `free`-like deallocator.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Asynchronous step callback (unused).
    pub stepFinished: fmi2StepFinished,
    /// Passed back as the first logger argument.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// Human-readable name of an `fmi2Status`.
pub fn status_name(status: fmi2Status) -> &'static str {
    match status {
        fmi2OK => "fmi2OK",
        fmi2Warning => "fmi2Warning",
        fmi2Discard => "fmi2Discard",
        fmi2Error => "fmi2Error",
        fmi2Fatal => "fmi2Fatal",
        fmi2Pending => "fmi2Pending",
        _ => "fmi2Status(invalid)",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn callback_struct_layout_matches_the_c_header() {
        assert_eq!(
            std::mem::size_of::<fmi2CallbackFunctions>(),
            5 * std::mem::size_of::<usize>()
        );
        assert_eq!(
            std::mem::align_of::<fmi2CallbackFunctions>(),
            std::mem::align_of::<usize>()
        );
        assert_eq!(std::mem::size_of::<fmi2Boolean>(), 4);
        assert_eq!(std::mem::size_of::<fmi2ValueReference>(), 4);
    }
}
