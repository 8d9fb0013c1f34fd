//! `fmi2SetupExperiment`, initialization mode, `fmi2Terminate` and `fmi2Reset`.

use super::{instance_mut, run};
use fmi2::abi::{fmi2Boolean, fmi2Component, fmi2False, fmi2Real, fmi2Status};

use crate::model::CoSimModel;
use crate::state;

// ----- life cycle --------------------------------------------------------------------------

/// `fmi2SetupExperiment`: stores the start time and (if defined) the stop time.
///
/// # Safety
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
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
/// See the [module docs](crate::runtime).
pub unsafe fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract (module docs).
    run(
        unsafe { instance_mut::<M>(c) },
        "fmi2Reset",
        state::RESET,
        |i| i.reset(),
    )
}
