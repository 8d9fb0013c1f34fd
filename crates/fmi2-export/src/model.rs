//! The contract between an FMU crate and the runtime: [`CoSimModel`] and [`ModelError`].
//!
//! A model is a plain Rust value. It never sees a raw pointer, a C string or an FMI state: the
//! runtime has already checked the call sequence, the value references, the types, the
//! causality/variability rules, finiteness and the `min`/`max` range of every value before it
//! calls a `set_*` method, and it checks every Real a `get_real` returns.

use std::fmt;
use std::path::Path;

use fmi2::abi::{fmi2Discard, fmi2Error, fmi2Fatal, fmi2Status};
use fmi2::{ScalarType, Start, VarTable};

use crate::log::Log;

/// An error raised by model code. Each variant maps 1:1 to an `fmi2Status`.
///
/// * [`Discard`](ModelError::Discard): only meaningful from `do_step` (and `set_*`): the step
///   could not be completed; the instance goes to *stepFailed*, `fmi2GetBooleanStatus
///   (fmi2Terminated)` answers true and the master ends the run at the last successful time.
///   Returned from any other method it is treated as `Error`.
/// * [`Error`](ModelError::Error): this instance is unusable (the runtime moves it to the
///   *error* state; only `Get*`, `Reset`, `FreeInstance` and `SetDebugLogging` remain legal).
/// * [`Fatal`](ModelError::Fatal): the whole process is corrupt. Practically never the right
///   choice; a caught panic is mapped to `Error`, not `Fatal`.
///
/// The message should name the variable, the value and the limit, e.g.
/// `"tau = 0 s outside [1e-6, inf]"`; the runtime prefixes the FMI function name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelError {
    /// `fmi2Discard`: the step failed, the run has to end.
    Discard(String),
    /// `fmi2Error`: this instance is done.
    Error(String),
    /// `fmi2Fatal`: the process is corrupt.
    Fatal(String),
}

impl ModelError {
    /// Shorthand for [`ModelError::Error`].
    pub fn error(msg: impl Into<String>) -> Self {
        ModelError::Error(msg.into())
    }

    /// Shorthand for [`ModelError::Discard`].
    pub fn discard(msg: impl Into<String>) -> Self {
        ModelError::Discard(msg.into())
    }

    /// Shorthand for [`ModelError::Fatal`].
    pub fn fatal(msg: impl Into<String>) -> Self {
        ModelError::Fatal(msg.into())
    }

    /// The error every default `get_*`/`set_*` method returns: `"<what> is not supported by
    /// this model"`.
    pub fn unsupported(what: &str) -> Self {
        ModelError::Error(format!("{what} is not supported by this model"))
    }

    /// The matching `fmi2Status` (`fmi2Discard`, `fmi2Error` or `fmi2Fatal`).
    pub fn status(&self) -> fmi2Status {
        match self {
            ModelError::Discard(_) => fmi2Discard,
            ModelError::Error(_) => fmi2Error,
            ModelError::Fatal(_) => fmi2Fatal,
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        match self {
            ModelError::Discard(m) | ModelError::Error(m) | ModelError::Fatal(m) => m,
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self {
            ModelError::Discard(_) => "discard",
            ModelError::Error(_) => "error",
            ModelError::Fatal(_) => "fatal",
        };
        write!(f, "{kind}: {}", self.message())
    }
}

impl std::error::Error for ModelError {}

/// A Co-Simulation model exported through [`export_fmu!`](crate::export_fmu).
///
/// `Send` because importers (libcosim) call an instance from worker threads; `Clone` because
/// `fmi2GetFMUstate` is a clone of the model; `'static` because the instance lives behind a raw
/// pointer owned by the importer.
///
/// Value references passed to the `get_*`/`set_*` methods always belong to a variable of the
/// matching type in the table returned by [`variables`](CoSimModel::variables); a `set_*` value
/// has already passed the causality/variability, finiteness and `min`/`max` checks.
pub trait CoSimModel: Sized + Send + Clone + 'static {
    /// The variable table for the given resources folder (`None` if the importer gave no usable
    /// resource location). Must be deterministic: the GUID is a hash of it.
    ///
    /// # Errors
    /// A message saying why no table can be built (e.g. an unreadable farm file); the runtime
    /// logs it and `fmi2Instantiate` returns NULL.
    fn variables(resources: Option<&Path>) -> Result<VarTable, ModelError>;

    /// A new instance whose variable values equal the table's start values (an importer that
    /// never calls `fmi2Set*` runs with exactly those). Also called by `fmi2Reset`.
    ///
    /// # Errors
    /// Any [`ModelError`]: `fmi2Instantiate` returns NULL, `fmi2Reset` returns `fmi2Error`.
    fn instantiate(resources: Option<&Path>, table: &VarTable) -> Result<Self, ModelError>;

    /// True when the Real input `vr` may receive NaN or infinity: the runtime then passes such a
    /// value to [`set_real`](CoSimModel::set_real) instead of refusing it (default: never).
    fn accepts_non_finite(vr: u32) -> bool {
        let _ = vr;
        false
    }

    /// Sets a Real variable.
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError>;

    /// Reads a Real variable. A non-finite value is reported by the runtime as an error naming
    /// the variable and is never handed to the importer.
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn get_real(&self, vr: u32) -> Result<f64, ModelError>;

    /// Sets an Integer variable (default: unsupported).
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        let _ = (vr, value);
        Err(ModelError::unsupported("set_integer"))
    }

    /// Reads an Integer variable (default: unsupported).
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        let _ = vr;
        Err(ModelError::unsupported("get_integer"))
    }

    /// Sets a Boolean variable (default: unsupported).
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        let _ = (vr, value);
        Err(ModelError::unsupported("set_boolean"))
    }

    /// Reads a Boolean variable (default: unsupported).
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        let _ = vr;
        Err(ModelError::unsupported("get_boolean"))
    }

    /// Sets a String variable (default: unsupported).
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        let _ = (vr, value);
        Err(ModelError::unsupported("set_string"))
    }

    /// Reads a String variable (default: unsupported). The runtime keeps the C copy alive
    /// until the next `fmi2GetString` on the instance.
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn get_string(&self, vr: u32) -> Result<String, ModelError> {
        let _ = vr;
        Err(ModelError::unsupported("get_string"))
    }

    /// Called by `fmi2EnterInitializationMode` with the experiment of `fmi2SetupExperiment`
    /// (start time 0 and no stop time if the master skipped it).
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn enter_initialization(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        let _ = (start_time, stop_time, log);
        Ok(())
    }

    /// Called by `fmi2ExitInitializationMode`: validate parameters (the error names the
    /// parameter, its value and the limit) and build the internal state.
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError>;

    /// Advances from `t` to `t + h`. `h > 0` and both are finite (checked by the runtime);
    /// inputs are held constant over the step; outputs read afterwards belong to `t + h`.
    ///
    /// # Errors
    /// [`ModelError::Discard`] ends the run at `t`; `Error` and `Fatal` as documented there.
    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError>;

    /// Called by `fmi2Terminate`.
    ///
    /// # Errors
    /// A [`ModelError`] the runtime maps to the call's status.
    fn terminate(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let _ = log;
        Ok(())
    }
}

/// Checks rule 4 of the FMI guide for a model: a freshly instantiated model reports exactly
/// the table's start values (Real, Integer, Boolean and String variables that have one).
///
/// Meant for the FMU crates' own tests: `fmi2_export::check_start_values::<Plant>(None)`.
///
/// # Errors
/// Every mismatch (or failure to build the table or the instance), one message each.
pub fn check_start_values<M: CoSimModel>(resources: Option<&Path>) -> Result<(), Vec<String>> {
    let table =
        M::variables(resources).map_err(|e| vec![format!("variables(): {}", e.message())])?;
    let model =
        M::instantiate(resources, &table).map_err(|e| vec![format!("instantiate(): {e}")])?;
    let mut problems = Vec::new();
    for v in &table.variables {
        let Some(start) = &v.start else { continue };
        let mismatch = match (v.ty, start) {
            (ScalarType::Real, Start::Real(s)) => match model.get_real(v.vr) {
                Ok(x) if x == *s || (x.is_nan() && s.is_nan()) => None,
                Ok(x) => Some(format!("{x}, start {s}")),
                Err(e) => Some(e.to_string()),
            },
            (ScalarType::Integer, Start::Integer(s)) => match model.get_integer(v.vr) {
                Ok(x) if x == *s => None,
                Ok(x) => Some(format!("{x}, start {s}")),
                Err(e) => Some(e.to_string()),
            },
            (ScalarType::Boolean, Start::Boolean(s)) => match model.get_boolean(v.vr) {
                Ok(x) if x == *s => None,
                Ok(x) => Some(format!("{x}, start {s}")),
                Err(e) => Some(e.to_string()),
            },
            (ScalarType::String, Start::String(s)) => match model.get_string(v.vr) {
                Ok(x) if x == *s => None,
                Ok(x) => Some(format!("{x:?}, start {s:?}")),
                Err(e) => Some(e.to_string()),
            },
            _ => Some("start value type does not match the variable type".to_string()),
        };
        if let Some(m) = mismatch {
            problems.push(format!("{} (vr {}): {m}", v.name, v.vr));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems)
    }
}

/// Reads every variable of `table` through the model's `get_*` methods and sets every start
/// value through its `set_*` methods, as the runtime would, so that a type the adapter does not
/// forward to its variable table fails in a unit test, not at run time.
///
/// # Errors
/// Each variable whose getter or setter failed, with the error.
pub fn check_table_access<M: CoSimModel>(
    model: &mut M,
    table: &VarTable,
) -> Result<(), Vec<String>> {
    let mut failed = Vec::new();
    for v in &table.variables {
        let got = match v.ty {
            fmi2::ScalarType::Real => model.get_real(v.vr).map(|_| ()),
            fmi2::ScalarType::Integer => model.get_integer(v.vr).map(|_| ()),
            fmi2::ScalarType::Boolean => model.get_boolean(v.vr).map(|_| ()),
            fmi2::ScalarType::String => model.get_string(v.vr).map(|_| ()),
        };
        if let Err(e) = got {
            failed.push(format!("get {}: {e}", v.name));
        }
        if let Some(start) = &v.start {
            let set = match start {
                fmi2::Start::Real(x) => model.set_real(v.vr, *x),
                fmi2::Start::Integer(x) => model.set_integer(v.vr, *x),
                fmi2::Start::Boolean(x) => model.set_boolean(v.vr, *x),
                fmi2::Start::String(x) => model.set_string(v.vr, x),
            };
            if let Err(e) = set {
                failed.push(format!("set {}: {e}", v.name));
            }
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(failed)
    }
}
