//! The 34 FMI 2.0 Co-Simulation functions of a loaded FMU binary, resolved once at load time.

use fmi2::abi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};
use libloading::Library;
use std::ffi::c_char;

/// Declares [`Functions`] (one raw function pointer per FMI function) and its loader from one
/// list, so the field types and the symbol names cannot drift apart.
macro_rules! functions {
    ($( $field:ident = $name:literal : fn($($arg:ty),* $(,)?) $(-> $ret:ty)? ;)*) => {
        /// Raw pointers to the FMI functions of one loaded binary. They stay valid as long as the
        /// [`Library`] they were resolved from is loaded (both live in the same `Loaded`).
        /// Public for callers that drive an FMU's C functions themselves (the fuzzing harness).
        #[allow(dead_code)] // all 34 are resolved (as FMPy does) although the master uses a few
        #[allow(missing_docs)] // each field is the FMI function of the same name
        #[derive(Clone, Copy)]
        pub struct Functions {
            $( pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?, )*
        }

        /// The C names of the resolved functions, in declaration order.
        #[cfg(test)]
        pub(crate) const FUNCTION_NAMES: &[&str] = &[$($name),*];

        impl Functions {
            /// Resolves every function; on failure returns the names of *all* missing ones.
            ///
            /// # Safety
            /// `lib` must be an FMI 2.0 binary: each symbol that exists must have the C
            /// signature of the standard (the types above), since it is used as such.
            pub unsafe fn load(lib: &Library) -> Result<Functions, Vec<&'static str>> {
                let mut missing: Vec<&'static str> = Vec::new();
                $(
                    // SAFETY: the caller guarantees the symbol, if present, has this signature;
                    // the function pointer is copied out and used only while `lib` is loaded.
                    let $field = match unsafe {
                        lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(
                            concat!($name, "\0").as_bytes(),
                        )
                    } {
                        Ok(sym) => Some(*sym),
                        Err(_) => {
                            missing.push($name);
                            None
                        }
                    };
                )*
                match ($($field,)*) {
                    ($(Some($field),)*) => Ok(Functions { $($field),* }),
                    _ => Err(missing),
                }
            }
        }
    };
}

functions! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging":
        fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    instantiate = "fmi2Instantiate": fn(
        fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions,
        fmi2Boolean, fmi2Boolean,
    ) -> fmi2Component;
    free_instance = "fmi2FreeInstance": fn(fmi2Component);
    setup_experiment = "fmi2SetupExperiment":
        fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(fmi2Component) -> fmi2Status;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(fmi2Component) -> fmi2Status;
    terminate = "fmi2Terminate": fn(fmi2Component) -> fmi2Status;
    reset = "fmi2Reset": fn(fmi2Component) -> fmi2Status;
    get_real = "fmi2GetReal":
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
    get_integer = "fmi2GetInteger":
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status;
    get_boolean = "fmi2GetBoolean":
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status;
    get_string = "fmi2GetString":
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2Status;
    set_real = "fmi2SetReal":
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
    set_integer = "fmi2SetInteger":
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status;
    set_boolean = "fmi2SetBoolean":
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2Status;
    set_string = "fmi2SetString":
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status;
    get_fmu_state = "fmi2GetFMUstate": fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    set_fmu_state = "fmi2SetFMUstate": fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    free_fmu_state = "fmi2FreeFMUstate": fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize":
        fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    serialize_fmu_state = "fmi2SerializeFMUstate":
        fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    de_serialize_fmu_state = "fmi2DeSerializeFMUstate":
        fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    get_directional_derivative = "fmi2GetDirectionalDerivative": fn(
        fmi2Component, *const fmi2ValueReference, usize, *const fmi2ValueReference, usize,
        *const fmi2Real, *mut fmi2Real,
    ) -> fmi2Status;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(
        fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real,
    ) -> fmi2Status;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(
        fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *mut fmi2Real,
    ) -> fmi2Status;
    do_step = "fmi2DoStep": fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    cancel_step = "fmi2CancelStep": fn(fmi2Component) -> fmi2Status;
    get_status = "fmi2GetStatus":
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    get_real_status = "fmi2GetRealStatus":
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    get_integer_status = "fmi2GetIntegerStatus":
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    get_boolean_status = "fmi2GetBooleanStatus":
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    get_string_status = "fmi2GetStringStatus":
        fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_exactly_the_functions_the_exporter_emits() {
        assert_eq!(FUNCTION_NAMES.len(), 34);
        let mut ours: Vec<&str> = FUNCTION_NAMES.to_vec();
        let mut theirs: Vec<&str> = fmi2_export::EXPORTED_FUNCTIONS.to_vec();
        ours.sort_unstable();
        theirs.sort_unstable();
        assert_eq!(ours, theirs);
    }
}
