//! The FMU-side runtime of FMI 2.0 Co-Simulation.
//!
//! An FMU crate (a `cdylib`) implements [`CoSimModel`] for its model type and invokes
//! [`export_fmu!`] once; that emits all 34 FMI 2.0 Co-Simulation functions with their exact C
//! signatures. All FMI logic lives here, as generic Rust code; the FMU crate never touches a
//! raw pointer.
//!
//! # Layers
//!
//! ```text
//!  importer (FMPy, libcosim, our master)
//!     |  C ABI: fmi2DoStep(c, t, h, flag) ...
//!  export_fmu!(Model)     34 #[unsafe(no_mangle)] wrappers, one line each        (lib.rs)
//!     |
//!  runtime::do_step::<Model>   NULL check, catch_unwind, state-machine check,   (runtime.rs)
//!     |                        C arrays -> slices, C strings -> &str
//!  Instance<Model>        the boxed instance: table + vr index, FMI state, time,  (instance.rs)
//!     |                   logger, debug flags, FMU states; Set*/Get* checks
//!     |                   (vr, type, causality/variability, finite, min/max)
//!  CoSimModel for Model   plain Rust: variables(), instantiate(), set_/get_*,    (model.rs)
//!                         exit_initialization(), do_step() writing into a Log    (log.rs)
//! ```
//!
//! Supporting modules: `state` (the state enum and one allowed-state mask per
//! function, from section 2 of the FMI guide) and [`uri`] (the `fmuResourceLocation` parser).
//!
//! # Rules the runtime enforces
//!
//! * **State machine.** Every call is checked against the guide's table on entry. An illegal
//!   call logs `"fmi2DoStep: illegal call in state instantiated"` (category `logStatusError`)
//!   and returns `fmi2Error` *without changing anything*; later legal calls keep working.
//!   Lenient where the guide says so: `fmi2Get*` in *instantiated* answers the model's (start)
//!   values, and a missing `fmi2SetupExperiment` means start time 0, no stop time.
//! * **Errors.** Checks done by the runtime (illegal call, unknown vr, wrong type, a fixed
//!   parameter set after initialisation, NaN, range, bad `h`) return `fmi2Error` and leave the
//!   instance as it was. A [`ModelError::Error`] from the model, or a caught panic, moves the
//!   instance to the *error* state, from which only `Get*`, `Reset`, `FreeInstance`,
//!   `SetDebugLogging` (and the FMU-state functions) are legal.
//! * **Panics** never cross the C boundary: a panic is logged as `"internal error (panic):
//!   <payload>"` and returns `fmi2Error` (not `fmi2Fatal`, so the master can still free the
//!   instance); in `fmi2Instantiate` it returns NULL.
//! * **Logging** goes through the importer's variadic logger, called with a message already
//!   formatted in Rust (`%` doubled, NUL replaced) and no variadic arguments. Errors and
//!   warnings are always logged; info and debug messages only when debug logging is on for
//!   their category (`logEvents`, `logStatusWarning`, `logStatusDiscard`, `logStatusError`,
//!   `logStatusFatal`, `logAll`; `logAll` enables every category).
//! * **No process-global mutable state**: everything lives in the boxed instance, so one
//!   loaded library can serve any number of instances, on any threads (one call at a time
//!   per instance).
//!
//! # Refinements of the design brief
//!
//! * [`CoSimModel`] also has `set_string`/`get_string` (default: unsupported), since the
//!   table can declare String variables and `fmi2GetString` needs a source.
//! * `fmi2Set*` is atomic with respect to the runtime's checks: all elements are checked
//!   first, and if any fails nothing is stored.
//! * An unknown category in `fmi2SetDebugLogging` is a warning (the others are applied).
//! * A `ModelError::Discard` from a function other than `do_step`/`set_*` is treated as an
//!   error (the standard allows Discard only there).
//! * Extra public helpers: [`check_start_values`] (for the FMU crates' tests),
//!   [`resource_uri_to_path`], [`escape_message`], [`runtime::last_error`].
//!
//! # Example
//!
//! ```ignore
//! #[derive(Clone)]
//! struct Lag { /* ... */ }
//! impl fmi2_export::CoSimModel for Lag { /* ... */ }
//! fmi2_export::export_fmu!(Lag);
//! ```

#![warn(missing_docs)]

mod instance;
mod log;
mod model;
pub mod runtime;
mod sampling;
mod state;
pub mod uri;
pub mod variables;

pub use fmi2;
pub use fmi2::abi;

pub use crate::log::{
    LOG_ALL, LOG_EVENTS, LOG_STATUS_DISCARD, LOG_STATUS_ERROR, LOG_STATUS_FATAL,
    LOG_STATUS_WARNING, Log, LogEntry, LogLevel, escape_message,
};
pub use crate::model::{CoSimModel, ModelError, check_start_values, check_table_access};
pub use crate::sampling::{SampleClock, StepSamples};
pub use crate::uri::resource_uri_to_path;
pub use crate::variables::FieldValue;

/// The names of the 34 functions [`export_fmu!`] emits, in the order of the FMI guide.
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Emits the 34 FMI 2.0 Co-Simulation functions for a [`CoSimModel`] type, as
/// `#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2...` items in the invoking module.
///
/// Invoke it exactly once per binary, at the crate root of the FMU `cdylib`:
///
/// ```ignore
/// fmi2_export::export_fmu!(Plant);
/// ```
///
/// Each function is a one-line call into [`runtime`]; see there for the behaviour.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// FMI 2.0 `fmi2GetTypesPlatform` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// Always safe; `unsafe` for uniformity with the other FMI functions.
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::core::ffi::c_char {
            $crate::runtime::get_types_platform()
        }

        /// FMI 2.0 `fmi2GetVersion` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// Always safe; `unsafe` for uniformity with the other FMI functions.
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::core::ffi::c_char {
            $crate::runtime::get_version()
        }

        /// FMI 2.0 `fmi2SetDebugLogging` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::abi::fmi2Component,
            logging_on: $crate::abi::fmi2Boolean,
            n_categories: usize,
            categories: *const $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::set_debug_logging::<$model>(
                    c,
                    logging_on,
                    n_categories,
                    categories,
                )
            }
        }

        /// FMI 2.0 `fmi2Instantiate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::abi::fmi2String,
            fmu_type: $crate::abi::fmi2Type,
            fmu_guid: $crate::abi::fmi2String,
            fmu_resource_location: $crate::abi::fmi2String,
            functions: *const $crate::abi::fmi2CallbackFunctions,
            visible: $crate::abi::fmi2Boolean,
            logging_on: $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Component {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    visible,
                    logging_on,
                )
            }
        }

        /// FMI 2.0 `fmi2FreeInstance` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::abi::fmi2Component) {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::free_instance::<$model>(c) }
        }

        /// FMI 2.0 `fmi2SetupExperiment` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::abi::fmi2Component,
            tolerance_defined: $crate::abi::fmi2Boolean,
            tolerance: $crate::abi::fmi2Real,
            start_time: $crate::abi::fmi2Real,
            stop_time_defined: $crate::abi::fmi2Boolean,
            stop_time: $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::setup_experiment::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }

        /// FMI 2.0 `fmi2EnterInitializationMode` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::enter_initialization_mode::<$model>(c) }
        }

        /// FMI 2.0 `fmi2ExitInitializationMode` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::exit_initialization_mode::<$model>(c) }
        }

        /// FMI 2.0 `fmi2Terminate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::terminate::<$model>(c) }
        }

        /// FMI 2.0 `fmi2Reset` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::reset::<$model>(c) }
        }

        /// FMI 2.0 `fmi2GetReal` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_real::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetInteger` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Integer,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_integer::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetBoolean` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_boolean::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetString` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_string::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetReal` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::set_real::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetInteger` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Integer,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::set_integer::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetBoolean` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::set_boolean::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetString` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::set_string::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetFMUstate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::abi::fmi2Component,
            fmu_state: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_fmu_state::<$model>(c, fmu_state) }
        }

        /// FMI 2.0 `fmi2SetFMUstate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::abi::fmi2Component,
            fmu_state: $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::set_fmu_state::<$model>(c, fmu_state) }
        }

        /// FMI 2.0 `fmi2FreeFMUstate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::abi::fmi2Component,
            fmu_state: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::free_fmu_state::<$model>(c, fmu_state) }
        }

        /// FMI 2.0 `fmi2SerializedFMUstateSize` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::abi::fmi2Component,
            fmu_state: $crate::abi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::serialized_fmu_state_size::<$model>(c, fmu_state, size) }
        }

        /// FMI 2.0 `fmi2SerializeFMUstate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::abi::fmi2Component,
            fmu_state: $crate::abi::fmi2FMUstate,
            serialized_state: *mut $crate::abi::fmi2Byte,
            size: usize,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::serialize_fmu_state::<$model>(c, fmu_state, serialized_state, size)
            }
        }

        /// FMI 2.0 `fmi2DeSerializeFMUstate` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::abi::fmi2Component,
            serialized_state: *const $crate::abi::fmi2Byte,
            size: usize,
            fmu_state: *mut $crate::abi::fmi2FMUstate,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::de_serialize_fmu_state::<$model>(
                    c,
                    serialized_state,
                    size,
                    fmu_state,
                )
            }
        }

        /// FMI 2.0 `fmi2GetDirectionalDerivative` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::abi::fmi2Component,
            v_unknown_ref: *const $crate::abi::fmi2ValueReference,
            n_unknown: usize,
            v_known_ref: *const $crate::abi::fmi2ValueReference,
            n_known: usize,
            dv_known: *const $crate::abi::fmi2Real,
            dv_unknown: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::get_directional_derivative::<$model>(
                    c,
                    v_unknown_ref,
                    n_unknown,
                    v_known_ref,
                    n_known,
                    dv_known,
                    dv_unknown,
                )
            }
        }

        /// FMI 2.0 `fmi2SetRealInputDerivatives` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::abi::fmi2Integer,
            value: *const $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::set_real_input_derivatives::<$model>(c, vr, nvr, order, value)
            }
        }

        /// FMI 2.0 `fmi2GetRealOutputDerivatives` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::abi::fmi2Component,
            vr: *const $crate::abi::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::abi::fmi2Integer,
            value: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::get_real_output_derivatives::<$model>(c, vr, nvr, order, value)
            }
        }

        /// FMI 2.0 `fmi2DoStep` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::abi::fmi2Component,
            current_communication_point: $crate::abi::fmi2Real,
            communication_step_size: $crate::abi::fmi2Real,
            no_set_fmu_state_prior_to_current_point: $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe {
                $crate::runtime::do_step::<$model>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                )
            }
        }

        /// FMI 2.0 `fmi2CancelStep` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::abi::fmi2Component,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::cancel_step::<$model>(c) }
        }

        /// FMI 2.0 `fmi2GetStatus` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2Status,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_status::<$model>(c, s, value) }
        }

        /// FMI 2.0 `fmi2GetRealStatus` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2Real,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_real_status::<$model>(c, s, value) }
        }

        /// FMI 2.0 `fmi2GetIntegerStatus` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2Integer,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_integer_status::<$model>(c, s, value) }
        }

        /// FMI 2.0 `fmi2GetBooleanStatus` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2Boolean,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_boolean_status::<$model>(c, s, value) }
        }

        /// FMI 2.0 `fmi2GetStringStatus` (generated by `fmi2_export::export_fmu!`).
        ///
        /// # Safety
        /// The FMI 2.0 C API contract (see `fmi2_export::runtime`).
        #[allow(non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::abi::fmi2Component,
            s: $crate::abi::fmi2StatusKind,
            value: *mut $crate::abi::fmi2String,
        ) -> $crate::abi::fmi2Status {
            // SAFETY: the importer's FMI contract is the runtime function's contract.
            unsafe { $crate::runtime::get_string_status::<$model>(c, s, value) }
        }
    };
}
