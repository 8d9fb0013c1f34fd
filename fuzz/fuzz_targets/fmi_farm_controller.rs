//! libFuzzer target: FMI 2.0 call sequences on the farm controller FMU's C functions
//! (`fmi2_sequence::fmi_sequence`).
#![no_main]

include!("functions_of.rs");

use std::sync::LazyLock;

static DESCRIBED: LazyLock<fmi2_sequence::Described> =
    LazyLock::new(|| fmi2_sequence::Described::from_xml(fmi2_sequence::FARM_CONTROLLER_MD));
static FUNCTIONS: LazyLock<fmi2_host::Functions> = LazyLock::new(|| {
    let f = functions_of!(fmu_farm_controller);
    // SAFETY: the farm controller FMU's own functions and description.
    unsafe { fmi2_sequence::assert_instantiates(&f, &DESCRIBED) };
    f
});

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // SAFETY: the functions are the farm controller FMU's own, described by its committed model description.
    unsafe { fmi2_sequence::fmi_sequence(&FUNCTIONS, &DESCRIBED, data) }
});
