//! `fmi2Instantiate`, `fmi2FreeInstance` and the last error of an instance.

use super::{drop_payload, instance_mut, opt_str, payload_text};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use fmi2::abi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2Error, fmi2False,
    fmi2OK, fmi2String, fmi2Type,
};

use crate::instance::Instance;
use crate::log::{LOG_EVENTS, LOG_STATUS_ERROR, Sink};
use crate::model::CoSimModel;
use crate::uri::resource_uri_to_path;

// ----- instantiation -----------------------------------------------------------------------

/// Why `fmi2Instantiate` returns NULL.
#[derive(Debug, thiserror::Error)]
enum InstantiateError {
    #[error(
        "fmuType {0} is not supported: this FMU implements Co-Simulation only (fmi2CoSimulation = {fmi2CoSimulation})"
    )]
    NotCoSimulation(fmi2Type),
    #[error("cannot build the variable table: {}", .0.message())]
    Table(crate::ModelError),
    #[error(transparent)]
    InvalidTable(#[from] fmi2::table::TableProblems),
    #[error("GUID mismatch: got {got}, expected {expected}")]
    Guid { got: String, expected: String },
    #[error("cannot instantiate the model: {}", .0.message())]
    Model(crate::ModelError),
}

fn instantiate_inner<M: CoSimModel>(
    sink: &Sink,
    fmu_type: fmi2Type,
    guid: Option<String>,
    location: Option<String>,
    logging_on: bool,
) -> Result<Box<Instance<M>>, InstantiateError> {
    if fmu_type != fmi2CoSimulation {
        return Err(InstantiateError::NotCoSimulation(fmu_type));
    }
    // A missing or unusable folder is not an error here (FMPy passes a URI even when the FMU
    // has no resources/ folder); a model that needs resources reports `None` itself. So this
    // is an info message under logEvents, shown only with debug logging on.
    let note = |msg: String| {
        if logging_on {
            sink.emit(fmi2OK, LOG_EVENTS, &format!("fmi2Instantiate: {msg}"));
        }
    };
    let resources: Option<PathBuf> = match &location {
        None => {
            note("no resource location given: continuing without resources".to_string());
            None
        }
        Some(uri) => match resource_uri_to_path(uri) {
            Some(p) if p.is_dir() => Some(p),
            Some(p) => {
                note(format!(
                    "resource location '{uri}' ({}) is not a directory: continuing without resources",
                    p.display()
                ));
                None
            }
            None => {
                note(format!(
                    "resource location '{uri}' is not a local file URI: continuing without resources"
                ));
                None
            }
        },
    };
    let table = M::variables(resources.as_deref()).map_err(InstantiateError::Table)?;
    table.check()?;
    let expected = fmi2::guid_of(&table);
    let got = guid.unwrap_or_else(|| "(NULL)".to_string());
    if got != expected {
        return Err(InstantiateError::Guid { got, expected });
    }
    let model = M::instantiate(resources.as_deref(), &table).map_err(InstantiateError::Model)?;
    let mut inst = Box::new(Instance::new(
        model,
        table,
        sink.clone(),
        logging_on,
        resources,
    ));
    inst.created();
    Ok(inst)
}

/// `fmi2Instantiate`: checks `fmuType` and the GUID, parses the resource URI, builds the table
/// and the model. Every failure is logged through `functions->logger` and returns NULL.
///
/// # Safety
/// Every non-NULL string is NUL-terminated; `functions` is NULL or points to a valid
/// `fmi2CallbackFunctions` whose logger (if any) stays valid for the instance's lifetime.
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let (logger, env) = if functions.is_null() || !functions.is_aligned() {
        (None, std::ptr::null_mut())
    } else {
        // SAFETY: non-NULL, aligned, and a valid struct by the contract; it is `Copy`, so the
        // logger and environment are copied out and the importer's struct is not kept.
        let f = unsafe { *functions };
        (f.logger, f.componentEnvironment)
    };
    // SAFETY: each string argument is NULL or NUL-terminated by the contract.
    let name = unsafe { opt_str(instance_name) }.unwrap_or_default();
    // SAFETY: as above.
    let guid = unsafe { opt_str(fmu_guid) };
    // SAFETY: as above.
    let location = unsafe { opt_str(fmu_resource_location) };
    let sink = Sink::new(logger, env, &name);
    let r = catch_unwind(AssertUnwindSafe(|| {
        instantiate_inner::<M>(&sink, fmu_type, guid, location, logging_on != fmi2False)
    }));
    let msg = match r {
        Ok(Ok(inst)) => return Box::into_raw(inst).cast(),
        Ok(Err(e)) => e.to_string(),
        Err(payload) => {
            let text = payload_text(&*payload);
            drop_payload(payload);
            format!("internal error (panic): {text}")
        }
    };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        sink.emit(
            fmi2Error,
            LOG_STATUS_ERROR,
            &format!("fmi2Instantiate: {msg}"),
        );
    }));
    std::ptr::null_mut()
}

/// `fmi2FreeInstance`: NULL is a no-op; otherwise the instance (and every FMU state it still
/// owns) is dropped.
///
/// # Safety
/// See the [module docs](crate::runtime); `c` must not be used afterwards.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: forwarded contract (module docs).
    let Some(inst) = (unsafe { instance_mut::<M>(c) }) else {
        return;
    };
    let sink = inst.sink.clone();
    // SAFETY: `c` came from `Box::into_raw` in `instantiate` (the magic matched) and the
    // importer hands ownership back here; `inst` is not used after this line.
    let boxed = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    if let Err(payload) = catch_unwind(AssertUnwindSafe(move || drop(boxed))) {
        let text = payload_text(&*payload);
        drop_payload(payload);
        let _ = catch_unwind(AssertUnwindSafe(|| {
            sink.emit(
                fmi2Error,
                LOG_STATUS_ERROR,
                &format!("fmi2FreeInstance: internal error (panic): {text}"),
            );
        }));
    }
}

/// A Rust-side diagnostic (not an FMI function, not exported): the last error message logged
/// by the instance, without the function prefix.
///
/// # Safety
/// See the [module docs](crate::runtime).
pub unsafe fn last_error<M: CoSimModel>(c: fmi2Component) -> Option<String> {
    // SAFETY: forwarded contract (module docs).
    unsafe { instance_mut::<M>(c) }.and_then(|i| i.last_error().map(str::to_string))
}
