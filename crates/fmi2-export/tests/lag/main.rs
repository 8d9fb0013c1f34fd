//! End-to-end tests of the runtime through the real `extern "C"` functions that
//! `export_fmu!(Lag)` emits into this test binary, called the way an importer calls them.
//!
//! The logger is a non-variadic Rust function transmuted to the variadic `fmi2CallbackLogger`
//! type (x86-64/AArch64 pass the fixed arguments identically; our runtime never passes
//! variadic arguments). Messages are collected per instance through `componentEnvironment`,
//! so tests can run in parallel without shared state.

use std::ffi::{CStr, CString, c_char, c_int};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::Mutex;

use fmi2::abi::*;
use fmi2::table::{standard_log_categories, standard_units};
use fmi2::{
    Causality, DefaultExperiment, Initial, ScalarType, Start, VarSpec, VarTable, Variability,
};
use fmi2_export::{CoSimModel, Log, ModelError};

// ----- the toy model: a first-order lag y' = (k*u - y)/tau -------------------------------------

const U: u32 = 0;
const TAU: u32 = 1;
const K: u32 = 2;
const Y: u32 = 3;
const STEPS: u32 = 4;
const CLAMP: u32 = 5;
const LABEL: u32 = 6;
const PANIC_AT: u32 = 7;
const DISCARD_AT: u32 = 8;
const FAIL_AT: u32 = 9;
const NAN_AT: u32 = 10;
const MAX_STEPS: u32 = 11;
const RES_DIR: u32 = 12;
const VERSION: u32 = 13;

#[derive(Clone, Debug)]
struct Lag {
    u: f64,
    tau: f64,
    k: f64,
    y: f64,
    steps: i32,
    clamp: bool,
    label: String,
    panic_at: f64,
    discard_at: f64,
    fail_at: f64,
    nan_at: f64,
    max_steps: i32,
    resources: String,
}

fn lag_table() -> VarTable {
    use Causality as C;
    use Variability as V;
    let never = 1e9;
    VarTable {
        model_name: "Lag".into(),
        model_identifier: "lag".into(),
        description: "first-order lag test model".into(),
        version: "1.0".into(),
        variables: vec![
            VarSpec::real("u", U, C::Input, V::Continuous).start_real(0.0),
            VarSpec::real("tau", TAU, C::Parameter, V::Fixed)
                .start_real(1.0)
                .unit("s", None)
                .range(Some(1e-6), None),
            VarSpec::real("k", K, C::Parameter, V::Tunable)
                .start_real(2.0)
                .range(Some(-10.0), Some(10.0)),
            VarSpec::real("y", Y, C::Output, V::Continuous),
            VarSpec::integer("steps", STEPS, C::Output, V::Discrete),
            VarSpec::boolean("clamp", CLAMP, C::Parameter, V::Fixed).start(Start::Boolean(false)),
            VarSpec {
                ty: ScalarType::String,
                ..VarSpec::real("label", LABEL, C::Parameter, V::Fixed)
                    .start(Start::String("lag".into()))
            },
            VarSpec::real("panic_at", PANIC_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::real("discard_at", DISCARD_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::real("fail_at", FAIL_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::real("nan_at", NAN_AT, C::Parameter, V::Tunable).start_real(never),
            VarSpec::integer("max_steps", MAX_STEPS, C::Parameter, V::Tunable)
                .start(Start::Integer(1000))
                .range(Some(0.0), Some(1000.0)),
            VarSpec {
                ty: ScalarType::String,
                ..VarSpec::real("resources_dir", RES_DIR, C::Output, V::Discrete)
            },
            VarSpec::real("version", VERSION, C::Local, V::Constant)
                .start_real(1.0)
                .initial(Some(Initial::Exact)),
        ],
        units: standard_units(),
        log_categories: standard_log_categories(),
        default_experiment: Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.1,
            tolerance: None,
        }),
        can_get_and_set_fmu_state: true,
    }
}

impl CoSimModel for Lag {
    fn variables(_resources: Option<&Path>) -> Result<VarTable, ModelError> {
        Ok(lag_table())
    }

    fn instantiate(resources: Option<&Path>, _table: &VarTable) -> Result<Self, ModelError> {
        if resources.is_some_and(|p| p.ends_with("panic_dir")) {
            panic!("instantiate was told to panic");
        }
        if resources.is_some_and(|p| p.ends_with("fail_dir")) {
            return Err(ModelError::error("resources folder says no"));
        }
        Ok(Lag {
            u: 0.0,
            tau: 1.0,
            k: 2.0,
            y: 0.0,
            steps: 0,
            clamp: false,
            label: "lag".into(),
            panic_at: 1e9,
            discard_at: 1e9,
            fail_at: 1e9,
            nan_at: 1e9,
            max_steps: 1000,
            resources: resources
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        let slot = match vr {
            U => &mut self.u,
            TAU => &mut self.tau,
            K => &mut self.k,
            PANIC_AT => &mut self.panic_at,
            DISCARD_AT => &mut self.discard_at,
            FAIL_AT => &mut self.fail_at,
            NAN_AT => &mut self.nan_at,
            _ => return Err(ModelError::error(format!("set_real: vr {vr}"))),
        };
        *slot = value;
        Ok(())
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        Ok(match vr {
            U => self.u,
            TAU => self.tau,
            K => self.k,
            Y => self.y,
            PANIC_AT => self.panic_at,
            DISCARD_AT => self.discard_at,
            FAIL_AT => self.fail_at,
            NAN_AT => self.nan_at,
            VERSION => 1.0,
            _ => return Err(ModelError::error(format!("get_real: vr {vr}"))),
        })
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        match vr {
            MAX_STEPS => self.max_steps = value,
            _ => return Err(ModelError::error(format!("set_integer: vr {vr}"))),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        match vr {
            STEPS => Ok(self.steps),
            MAX_STEPS => Ok(self.max_steps),
            _ => Err(ModelError::error(format!("get_integer: vr {vr}"))),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        match vr {
            CLAMP => self.clamp = value,
            _ => return Err(ModelError::error(format!("set_boolean: vr {vr}"))),
        }
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        match vr {
            CLAMP => Ok(self.clamp),
            _ => Err(ModelError::error(format!("get_boolean: vr {vr}"))),
        }
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        match vr {
            LABEL => self.label = value.to_string(),
            _ => return Err(ModelError::error(format!("set_string: vr {vr}"))),
        }
        Ok(())
    }

    fn get_string(&self, vr: u32) -> Result<String, ModelError> {
        match vr {
            LABEL => Ok(self.label.clone()),
            RES_DIR => Ok(self.resources.clone()),
            _ => Err(ModelError::error(format!("get_string: vr {vr}"))),
        }
    }

    fn enter_initialization(
        &mut self,
        start: f64,
        stop: Option<f64>,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        log.info(
            fmi2_export::LOG_EVENTS,
            format!("model: init from {start} to {stop:?}"),
        );
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        if self.tau > 1e4 {
            return Err(ModelError::error(format!(
                "tau = {} s outside [1e-6, 10000]",
                self.tau
            )));
        }
        if self.label == "warn" {
            log.warning("label 'warn' means 100% fine");
        }
        self.y = 0.0;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        if t >= self.panic_at {
            panic!("lag panicked at t = {t}");
        }
        if t >= self.discard_at {
            return Err(ModelError::discard(format!("cannot step from t = {t}")));
        }
        if t >= self.fail_at {
            return Err(ModelError::error(format!("failed at t = {t}")));
        }
        log.debug(format!("model: step {t} + {h}"));
        let target = self.k * self.u;
        self.y = target + (self.y - target) * (-h / self.tau).exp();
        if self.clamp {
            self.y = self.y.clamp(-1.0, 1.0);
        }
        if t + h >= self.nan_at {
            self.y = f64::NAN;
        }
        self.steps += 1;
        Ok(())
    }
}

fmi2_export::export_fmu!(Lag);

mod harness;

mod abi;
mod access;
mod fmu_state;
mod lifecycle;
mod robustness;
