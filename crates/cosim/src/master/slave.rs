//! The master's view of what it co-simulates: a [`Model`] (an FMU: its modelDescription and a
//! way to instantiate it) and its [`Slave`]s (instances). [`fmi2_host::Fmu`] and
//! [`fmi2_host::Instance`] are the real implementations; the master's tests use mocks.

use super::plan::{Kind, VarRef};
use crate::scenario::Value;
use fmi2_host::{HostError, LogSink, ModelDescription, Stop};

/// One co-simulation slave: the FMI 2.0 Co-Simulation calls the master makes, each returning
/// `Err(Stop)` (naming the instance, the function and the message) when the slave refuses.
pub trait Slave: Send {
    /// `fmi2SetupExperiment` without a tolerance.
    ///
    /// # Errors
    /// The slave refused.
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), Stop>;
    /// `fmi2EnterInitializationMode`.
    ///
    /// # Errors
    /// The slave refused.
    fn enter_initialization_mode(&mut self) -> Result<(), Stop>;
    /// `fmi2ExitInitializationMode`.
    ///
    /// # Errors
    /// The slave refused.
    fn exit_initialization_mode(&mut self) -> Result<(), Stop>;
    /// `fmi2SetReal`.
    ///
    /// # Errors
    /// The slave refused.
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Stop>;
    /// `fmi2SetInteger`.
    ///
    /// # Errors
    /// The slave refused.
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Stop>;
    /// `fmi2SetBoolean`.
    ///
    /// # Errors
    /// The slave refused.
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Stop>;
    /// `fmi2SetString`.
    ///
    /// # Errors
    /// The slave refused.
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), Stop>;
    /// `fmi2GetReal`.
    ///
    /// # Errors
    /// The slave refused.
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Stop>;
    /// `fmi2GetInteger`.
    ///
    /// # Errors
    /// The slave refused.
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Stop>;
    /// `fmi2GetBoolean`.
    ///
    /// # Errors
    /// The slave refused.
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Stop>;
    /// `fmi2GetString` (copied into `out`).
    ///
    /// # Errors
    /// The slave refused.
    fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), Stop>;
    /// `fmi2DoStep` from `t` over `h`.
    ///
    /// # Errors
    /// The slave refused.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Stop>;
    /// `fmi2Terminate`.
    ///
    /// # Errors
    /// The slave refused.
    fn terminate(&mut self) -> Result<(), Stop>;
    /// After `do_step` returned Discard: `Some(the last successful time)` when the slave asks
    /// to end the simulation, `None` when it does not or cannot say (FMI 2.0 §4.2.3).
    fn terminated(&mut self) -> Option<f64> {
        None
    }
}

/// What a scenario's `[[fmu]]` stands for: a model description to resolve names against, and
/// instances of it.
pub trait Model: Send + Sync {
    /// The parsed modelDescription.
    fn model_description(&self) -> &ModelDescription;
    /// A new instance named `name`.
    ///
    /// # Errors
    /// The model refused to instantiate.
    fn instantiate(&self, name: &str, log: LogSink) -> Result<Box<dyn Slave>, HostError>;
}

impl Model for fmi2_host::Fmu {
    fn model_description(&self) -> &ModelDescription {
        fmi2_host::Fmu::model_description(self)
    }

    fn instantiate(&self, name: &str, log: LogSink) -> Result<Box<dyn Slave>, HostError> {
        Ok(Box::new(fmi2_host::Fmu::instantiate(
            self, name, false, log,
        )?))
    }
}

impl Slave for fmi2_host::Instance {
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), Stop> {
        fmi2_host::Instance::setup_experiment(self, None, start, stop).map(drop)
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Stop> {
        fmi2_host::Instance::enter_initialization_mode(self).map(drop)
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Stop> {
        fmi2_host::Instance::exit_initialization_mode(self).map(drop)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Stop> {
        fmi2_host::Instance::set_real(self, vrs, values).map(drop)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Stop> {
        fmi2_host::Instance::set_integer(self, vrs, values).map(drop)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Stop> {
        fmi2_host::Instance::set_boolean(self, vrs, values).map(drop)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), Stop> {
        fmi2_host::Instance::set_string(self, vrs, values).map(drop)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Stop> {
        fmi2_host::Instance::get_real(self, vrs, out).map(drop)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Stop> {
        fmi2_host::Instance::get_integer(self, vrs, out).map(drop)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Stop> {
        fmi2_host::Instance::get_boolean(self, vrs, out).map(drop)
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Result<(), Stop> {
        fmi2_host::Instance::get_string(self, vrs, out).map(drop)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Stop> {
        fmi2_host::Instance::do_step(self, t, h).map(drop)
    }
    fn terminate(&mut self) -> Result<(), Stop> {
        fmi2_host::Instance::terminate(self).map(drop)
    }
    fn terminated(&mut self) -> Option<f64> {
        if !fmi2_host::Instance::terminated(self).ok()? {
            return None;
        }
        // A slave that cannot say when its last step ended: NaN, and the master uses the start
        // of the failed step.
        Some(self.last_successful_time().unwrap_or(f64::NAN))
    }
}

/// Sets one parameter, start value or event value, already checked and converted to the
/// variable's type when the plan was resolved ([`super::values::check`]).
///
/// # Errors
/// The slave refused.
///
/// # Panics
/// When the value's type is not the variable's (a plan resolved elsewhere than
/// [`super::Plan::resolve_with`]).
pub fn set_value(slave: &mut dyn Slave, v: &VarRef, val: &Value) -> Result<(), Stop> {
    match (v.kind, val) {
        (Kind::Real, Value::Real(x)) => slave.set_real(&[v.vr], &[*x]),
        (Kind::Integer, Value::Int(i)) => slave.set_integer(
            &[v.vr],
            &[i32::try_from(*i).expect("checked when the plan was resolved")],
        ),
        (Kind::Boolean, Value::Bool(b)) => slave.set_boolean(&[v.vr], &[*b]),
        (Kind::String, Value::Str(s)) => slave.set_string(&[v.vr], &[s.as_str()]),
        (kind, other) => panic!("'{}': a {other:?} for a {kind:?} variable", v.name),
    }
}
