// The 34 FMI functions of an FMU crate linked into the fuzzer (instrumented, so libFuzzer sees
// its coverage): the same `#[no_mangle]` C functions its shared library exports.
macro_rules! functions_of {
    ($fmu:ident) => {
        fmi2_host::Functions {
            get_types_platform: $fmu::fmi2GetTypesPlatform,
            get_version: $fmu::fmi2GetVersion,
            set_debug_logging: $fmu::fmi2SetDebugLogging,
            instantiate: $fmu::fmi2Instantiate,
            free_instance: $fmu::fmi2FreeInstance,
            setup_experiment: $fmu::fmi2SetupExperiment,
            enter_initialization_mode: $fmu::fmi2EnterInitializationMode,
            exit_initialization_mode: $fmu::fmi2ExitInitializationMode,
            terminate: $fmu::fmi2Terminate,
            reset: $fmu::fmi2Reset,
            get_real: $fmu::fmi2GetReal,
            get_integer: $fmu::fmi2GetInteger,
            get_boolean: $fmu::fmi2GetBoolean,
            get_string: $fmu::fmi2GetString,
            set_real: $fmu::fmi2SetReal,
            set_integer: $fmu::fmi2SetInteger,
            set_boolean: $fmu::fmi2SetBoolean,
            set_string: $fmu::fmi2SetString,
            get_fmu_state: $fmu::fmi2GetFMUstate,
            set_fmu_state: $fmu::fmi2SetFMUstate,
            free_fmu_state: $fmu::fmi2FreeFMUstate,
            serialized_fmu_state_size: $fmu::fmi2SerializedFMUstateSize,
            serialize_fmu_state: $fmu::fmi2SerializeFMUstate,
            de_serialize_fmu_state: $fmu::fmi2DeSerializeFMUstate,
            get_directional_derivative: $fmu::fmi2GetDirectionalDerivative,
            set_real_input_derivatives: $fmu::fmi2SetRealInputDerivatives,
            get_real_output_derivatives: $fmu::fmi2GetRealOutputDerivatives,
            do_step: $fmu::fmi2DoStep,
            cancel_step: $fmu::fmi2CancelStep,
            get_status: $fmu::fmi2GetStatus,
            get_real_status: $fmu::fmi2GetRealStatus,
            get_integer_status: $fmu::fmi2GetIntegerStatus,
            get_boolean_status: $fmu::fmi2GetBooleanStatus,
            get_string_status: $fmu::fmi2GetStringStatus,
        }
    };
}
