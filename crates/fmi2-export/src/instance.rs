//! [`Instance`]: everything one FMU instance owns, and the safe logic of every FMI call.
//!
//! The runtime layer ([`crate::runtime`]) turns raw pointers into slices and references, then
//! calls one method here. Methods report through [`Instance::log`], which also keeps the worst
//! status of the current call; the runtime returns that status.

use std::collections::HashMap;
use std::ffi::{CStr, CString, c_char};
use std::path::PathBuf;

use fmi2::abi::{
    fmi2Boolean, fmi2Discard, fmi2Error, fmi2FMUstate, fmi2False, fmi2Fatal, fmi2OK, fmi2Status,
    fmi2True, fmi2Warning,
};
use fmi2::{Causality, Initial, ScalarType, VarSpec, VarTable, Variability};

use crate::log::{
    LOG_ALL, LOG_EVENTS, LOG_STATUS_DISCARD, Log, LogEntry, LogLevel, STANDARD_CATEGORIES, Sink,
    category_of,
};
use crate::model::{CoSimModel, ModelError};
use crate::state::{FmiState, Mask};

/// Marks a live instance; checked on entry to catch some pointer mix-ups (best effort).
pub(crate) const MAGIC: u64 = 0x464d_4932_4353_7273; // "FMI2CSrs"

/// What `fmi2GetFMUstate` saves: the model and the runtime's own per-run fields.
pub(crate) struct Snapshot<M> {
    model: M,
    state: FmiState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    experiment_set: bool,
    last_successful_time: f64,
    terminated: bool,
}

/// One FMU instance, boxed behind `fmi2Component`. `repr(C)` so that `magic` is the first
/// field, which the runtime reads before trusting a component pointer.
#[repr(C)]
pub(crate) struct Instance<M: CoSimModel> {
    pub(crate) magic: u64,
    model: M,
    table: VarTable,
    /// vr -> index into `table.variables`.
    index: HashMap<u32, usize>,
    pub(crate) sink: Sink,
    /// The master switch of debug logging (`loggingOn`).
    logging_on: bool,
    /// Per-category debug flags: the standard categories plus the table's.
    categories: Vec<(&'static str, bool)>,
    pub(crate) state: FmiState,
    /// Communication point the FMU is at (`t + h` of the last successful step).
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// `fmi2SetupExperiment` was called since instantiation/reset.
    experiment_set: bool,
    /// Answer to `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    last_successful_time: f64,
    /// Answer to `fmi2GetBooleanStatus(fmi2Terminated)`: true after a discarded step.
    terminated: bool,
    resources: Option<PathBuf>,
    last_error: Option<String>,
    /// Strings returned by the last `fmi2GetString`, valid until the next one.
    strings: Vec<CString>,
    /// Worst status of the current call.
    pub(crate) status: fmi2Status,
    /// Name of the FMI function being executed (prefix of every message).
    func: &'static str,
    /// FMU states handed out by `fmi2GetFMUstate` and not freed yet.
    snapshots: Vec<*mut Snapshot<M>>,
}

impl<M: CoSimModel> Drop for Instance<M> {
    fn drop(&mut self) {
        self.magic = 0;
        for p in self.snapshots.drain(..) {
            // SAFETY: every pointer in `snapshots` came from `Box::into_raw` in
            // `get_fmu_state` and was removed from the list when freed, so it is live and
            // owned by this instance; the importer may not use it after fmi2FreeInstance.
            drop(unsafe { Box::from_raw(p) });
        }
    }
}

fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn fmt_limit(x: Option<f64>, inf: &str) -> String {
    x.map_or_else(|| inf.to_string(), fmt_num)
}

fn unit_suffix(spec: &VarSpec) -> String {
    spec.unit.map(|u| format!(" {u}")).unwrap_or_default()
}

/// Why a `fmi2Get*`/`fmi2Set*` value was refused (the message goes to the FMI log).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(crate) enum ValueError {
    /// No variable has this value reference.
    #[error("unknown value reference {0}")]
    UnknownReference(u32),
    /// The variable has another base type than the function called.
    #[error("variable '{name}' (vr {vr}) is {actual}, not {called}")]
    WrongType {
        /// Variable name.
        name: String,
        /// Value reference.
        vr: u32,
        /// The variable's type.
        actual: &'static str,
        /// The type of the function called.
        called: &'static str,
    },
    /// The causality/variability rules forbid setting it now.
    #[error("{what} cannot be set{when}")]
    NotSettable {
        /// `variability causality 'name'`.
        what: String,
        /// ` after initialization`, ` in state ...` or empty.
        when: String,
    },
    /// Outside `[min, max]`.
    #[error("{name} = {shown}{unit} outside [{min}, {max}]")]
    OutOfRange {
        /// Variable name.
        name: String,
        /// The value as written.
        shown: String,
        /// ` unit` or empty.
        unit: String,
        /// Lower limit as written.
        min: String,
        /// Upper limit as written.
        max: String,
    },
    /// A NaN or infinite Real set by the importer.
    #[error("{name}: value {value} is not finite")]
    NotFinite {
        /// Variable name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A NaN or infinite Real from the model, withheld from the importer.
    #[error("{name} = {value} is not finite (model output withheld)")]
    OutputNotFinite {
        /// Variable name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A String value that is NULL or not UTF-8.
    #[error("{name}: value is {problem}")]
    BadString {
        /// Variable name.
        name: String,
        /// `NULL` or `not valid UTF-8`.
        problem: &'static str,
    },
}

fn range_check(spec: &VarSpec, x: f64, shown: &str) -> Result<(), ValueError> {
    let below = spec.min.is_some_and(|lo| x < lo);
    let above = spec.max.is_some_and(|hi| x > hi);
    if below || above {
        return Err(ValueError::OutOfRange {
            name: spec.name.clone(),
            shown: shown.to_string(),
            unit: unit_suffix(spec),
            min: fmt_limit(spec.min, "-inf"),
            max: fmt_limit(spec.max, "inf"),
        });
    }
    Ok(())
}

fn check_real(spec: &VarSpec, v: f64) -> Result<(), ValueError> {
    if !v.is_finite() {
        return Err(ValueError::NotFinite {
            name: spec.name.clone(),
            value: v,
        });
    }
    range_check(spec, v, &fmt_num(v))
}

fn check_integer(spec: &VarSpec, v: i32) -> Result<(), ValueError> {
    range_check(spec, f64::from(v), &v.to_string())
}

fn type_name(ty: ScalarType) -> &'static str {
    ty.xml_name()
}

impl<M: CoSimModel> Instance<M> {
    pub(crate) fn new(
        model: M,
        table: VarTable,
        sink: Sink,
        logging_on: bool,
        resources: Option<PathBuf>,
    ) -> Self {
        let index = table
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.vr, i))
            .collect();
        let mut categories: Vec<(&'static str, bool)> = STANDARD_CATEGORIES
            .iter()
            .map(|c| (*c, logging_on))
            .collect();
        for c in &table.log_categories {
            if !categories.iter().any(|(n, _)| *n == c.name) {
                categories.push((c.name, logging_on));
            }
        }
        Self {
            magic: MAGIC,
            model,
            table,
            index,
            sink,
            logging_on,
            categories,
            state: FmiState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            experiment_set: false,
            last_successful_time: 0.0,
            terminated: false,
            resources,
            last_error: None,
            strings: Vec::new(),
            status: fmi2OK,
            func: "fmi2Instantiate",
            snapshots: Vec::new(),
        }
    }

    // ----- call bookkeeping and logging -------------------------------------------------

    /// Starts a call: resets the worst status and sets the message prefix.
    pub(crate) fn begin(&mut self, func: &'static str) {
        self.status = fmi2OK;
        self.func = func;
    }

    /// The last error message logged (without the function prefix).
    pub(crate) fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    /// True if info/debug messages of `category` are logged.
    fn enabled(&self, category: &str) -> bool {
        if !self.logging_on {
            return false;
        }
        let flag = |name: &str| self.categories.iter().any(|(n, on)| *n == name && *on);
        flag(category) || flag(LOG_ALL)
    }

    /// Logs `msg` (prefixed with the function name) and raises the call's status. Messages
    /// with status >= Warning are always logged; others only if `category` is enabled.
    pub(crate) fn log(&mut self, status: fmi2Status, category: &str, msg: &str) {
        if status > self.status {
            self.status = status;
        }
        if status >= fmi2Error {
            self.last_error = Some(msg.to_string());
        }
        if status >= fmi2Warning || self.enabled(category) {
            self.sink
                .emit(status, category, &format!("{}: {msg}", self.func));
        }
    }

    pub(crate) fn error(&mut self, msg: impl AsRef<str>) {
        self.log(fmi2Error, category_of(fmi2Error), msg.as_ref());
    }

    fn warning(&mut self, msg: impl AsRef<str>) {
        self.log(fmi2Warning, category_of(fmi2Warning), msg.as_ref());
    }

    fn info(&mut self, msg: impl AsRef<str>) {
        if self.enabled(LOG_EVENTS) {
            self.log(fmi2OK, LOG_EVENTS, msg.as_ref());
        }
    }

    fn debug(&mut self, msg: impl AsRef<str>) {
        if self.enabled(LOG_ALL) {
            self.log(fmi2OK, LOG_ALL, msg.as_ref());
        }
    }

    /// A [`Log`] for one model call, filtered by the current debug flags.
    fn make_log(&self) -> Log {
        if !self.logging_on {
            return Log::filtered(Vec::new());
        }
        Log::filtered(
            self.categories
                .iter()
                .filter(|(_, on)| *on)
                .map(|(n, _)| *n)
                .collect(),
        )
    }

    /// Forwards what the model logged.
    fn flush(&mut self, mut log: Log) {
        for LogEntry {
            level,
            category,
            message,
        } in log.take()
        {
            match level {
                LogLevel::Warning => self.log(fmi2Warning, &category, &message),
                LogLevel::Info | LogLevel::Debug => self.log(fmi2OK, &category, &message),
            }
        }
    }

    /// Maps a model error to the call's status and the next state. `Discard` is passed
    /// through only where the standard allows it (`discard_ok`); elsewhere it is an error.
    fn model_failed(&mut self, e: ModelError, discard_ok: bool) {
        match e {
            ModelError::Discard(m) if discard_ok => self.log(fmi2Discard, LOG_STATUS_DISCARD, &m),
            ModelError::Discard(m) => {
                self.state = FmiState::Error;
                self.error(format!(
                    "{m} (Discard is not allowed here; treated as an error)"
                ));
            }
            ModelError::Error(m) => {
                self.state = FmiState::Error;
                self.error(m);
            }
            ModelError::Fatal(m) => {
                self.state = FmiState::Fatal;
                self.log(fmi2Fatal, category_of(fmi2Fatal), &m);
            }
        }
    }

    /// Checks the call against the state machine; an illegal call is logged and changes
    /// nothing else.
    pub(crate) fn check_state(&mut self, allowed: Mask) -> bool {
        if allowed.contains(self.state) {
            return true;
        }
        let state = self.state;
        self.error(format!("illegal call in state {state}"));
        false
    }

    /// Called after a caught panic: logs it and moves to the error state.
    pub(crate) fn panicked(&mut self, what: &str) {
        self.state = FmiState::Error;
        self.error(format!("internal error (panic): {what}"));
    }

    // ----- logging configuration ------------------------------------------------------------

    /// `fmi2SetDebugLogging`. `categories` is empty for "all categories"; a NULL entry is
    /// `None`.
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[Option<&str>]) {
        if categories.is_empty() {
            self.logging_on = on;
            for (_, flag) in &mut self.categories {
                *flag = on;
            }
            return;
        }
        for (i, c) in categories.iter().enumerate() {
            match c {
                None => self.error(format!("categories[{i}] is NULL")),
                Some(name) => match self.categories.iter_mut().find(|(n, _)| n == name) {
                    Some((_, flag)) => *flag = on,
                    None => self.warning(format!("unknown log category '{name}' ignored")),
                },
            }
        }
        self.logging_on = self.categories.iter().any(|(_, on)| *on);
    }

    // ----- life cycle ---------------------------------------------------------------------

    pub(crate) fn created(&mut self) {
        let guid = fmi2::guid_of(&self.table);
        let res = self
            .resources
            .as_ref()
            .map_or_else(|| "none".to_string(), |p| format!("'{}'", p.display()));
        self.info(format!(
            "instance of '{}' created (GUID {guid}, {} variables, resources {res})",
            self.table.model_name,
            self.table.variables.len()
        ));
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) {
        if !start.is_finite() {
            self.error(format!("startTime = {start} is not finite"));
            return;
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            self.error(format!(
                "stopTime = {stop} must be finite and >= startTime = {start}"
            ));
            return;
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.experiment_set = true;
        let stop_s = stop.map_or_else(|| "undefined".to_string(), fmt_num);
        let tol_s = tolerance.map_or_else(|| "undefined".to_string(), fmt_num);
        self.info(format!(
            "startTime = {}, stopTime = {stop_s}, tolerance = {tol_s} (ignored)",
            fmt_num(start)
        ));
    }

    pub(crate) fn enter_initialization(&mut self) {
        if !self.experiment_set {
            self.info("fmi2SetupExperiment was not called: startTime = 0, no stopTime");
            self.start_time = 0.0;
            self.stop_time = None;
            self.time = 0.0;
        }
        let mut log = self.make_log();
        let r = self
            .model
            .enter_initialization(self.start_time, self.stop_time, &mut log);
        self.flush(log);
        match r {
            Ok(()) => {
                self.state = FmiState::InitializationMode;
                self.time = self.start_time;
                self.info(format!("initialization mode at t = {}", fmt_num(self.time)));
            }
            Err(e) => self.model_failed(e, false),
        }
    }

    pub(crate) fn exit_initialization(&mut self) {
        let mut log = self.make_log();
        let r = self.model.exit_initialization(&mut log);
        self.flush(log);
        match r {
            Ok(()) => {
                self.state = FmiState::StepComplete;
                self.last_successful_time = self.time;
                self.info(format!(
                    "initialized, stepComplete at t = {}",
                    fmt_num(self.time)
                ));
            }
            Err(e) => self.model_failed(e, false),
        }
    }

    pub(crate) fn do_step(&mut self, t: f64, h: f64) {
        if !(h.is_finite() && h > 0.0) {
            self.error(format!(
                "communication step size h = {h} must be finite and > 0 (t = {})",
                fmt_num(t)
            ));
            return;
        }
        if !t.is_finite() {
            self.error(format!(
                "currentCommunicationPoint t = {t} is not finite (h = {h})"
            ));
            return;
        }
        let end = t + h;
        if let Some(stop) = self.stop_time
            && end - stop > 1e-9 * stop.abs().max(1.0)
        {
            self.error(format!(
                "t + h = {} exceeds stopTime = {} (t = {}, h = {h})",
                fmt_num(end),
                fmt_num(stop),
                fmt_num(t)
            ));
            return;
        }
        if (t - self.time).abs() > 1e-9 * t.abs().max(1.0) + 1e-12 {
            let now = self.time;
            self.warning(format!(
                "currentCommunicationPoint t = {t} differs from the FMU time {now}; continuing from t"
            ));
        }
        self.debug(format!("t = {t}, h = {h}"));
        let mut log = self.make_log();
        let r = self.model.do_step(t, h, &mut log);
        self.flush(log);
        match r {
            Ok(()) => {
                self.time = end;
                self.last_successful_time = end;
            }
            Err(ModelError::Discard(m)) => {
                self.state = FmiState::StepFailed;
                self.terminated = true;
                self.time = t;
                self.last_successful_time = t;
                self.log(
                    fmi2Discard,
                    LOG_STATUS_DISCARD,
                    &format!("step from t = {t} discarded: {m}"),
                );
            }
            Err(e) => self.model_failed(e, false),
        }
    }

    pub(crate) fn terminate(&mut self) {
        let mut log = self.make_log();
        let r = self.model.terminate(&mut log);
        self.flush(log);
        match r {
            Ok(()) => {
                self.state = FmiState::Terminated;
                self.info(format!("terminated at t = {}", fmt_num(self.time)));
            }
            Err(e) => self.model_failed(e, false),
        }
    }

    pub(crate) fn reset(&mut self) {
        match M::instantiate(self.resources.as_deref(), &self.table) {
            Ok(model) => {
                self.model = model;
                self.state = FmiState::Instantiated;
                self.time = 0.0;
                self.start_time = 0.0;
                self.stop_time = None;
                self.experiment_set = false;
                self.last_successful_time = 0.0;
                self.terminated = false;
                self.last_error = None;
                self.strings.clear();
                self.info("reset to the instantiated state");
            }
            Err(e) => self.model_failed(e, false),
        }
    }

    // ----- variable access ----------------------------------------------------------------

    fn lookup(&self, vr: u32, ty: ScalarType) -> Result<&VarSpec, ValueError> {
        let spec = self
            .index
            .get(&vr)
            .map(|&i| &self.table.variables[i])
            .ok_or(ValueError::UnknownReference(vr))?;
        if spec.ty != ty {
            return Err(ValueError::WrongType {
                name: spec.name.clone(),
                vr,
                actual: type_name(spec.ty),
                called: type_name(ty),
            });
        }
        Ok(spec)
    }

    /// Causality/variability rules of the FMI guide, section 2, footnotes (1)-(3).
    fn check_settable(&self, spec: &VarSpec) -> Result<(), ValueError> {
        let input = spec.causality == Causality::Input;
        let ok = spec.variability != Variability::Constant
            && match self.state {
                FmiState::Instantiated | FmiState::InitializationMode => {
                    input || matches!(spec.initial, Some(Initial::Exact | Initial::Approx))
                }
                FmiState::StepComplete => {
                    input
                        || (spec.causality == Causality::Parameter
                            && spec.variability == Variability::Tunable)
                }
                _ => false,
            };
        if ok {
            return Ok(());
        }
        let what = format!(
            "{} {} '{}'",
            spec.variability.xml_name(),
            spec.causality.xml_name(),
            spec.name
        );
        let when = match (self.state, spec.causality, spec.variability) {
            (_, _, Variability::Constant) => String::new(),
            (FmiState::StepComplete, Causality::Parameter, Variability::Fixed) => {
                " after initialization".to_string()
            }
            (state, _, _) => format!(" in state {state}"),
        };
        Err(ValueError::NotSettable { what, when })
    }

    /// The shared Set* pipeline: every (vr, value) pair is checked first (unknown vr, type,
    /// causality/variability, value check); if any fails nothing is stored. Then the values
    /// are handed to the model in order.
    fn set_values<T: Copy>(
        &mut self,
        ty: ScalarType,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&VarSpec, T) -> Result<(), ValueError>,
        mut apply: impl FnMut(&mut M, u32, T) -> Result<(), ModelError>,
    ) {
        let mut ok = true;
        for (&vr, &v) in vrs.iter().zip(values) {
            let r = self.lookup(vr, ty).and_then(|spec| {
                self.check_settable(spec)?;
                check(spec, v)
            });
            if let Err(m) = r {
                self.error(m.to_string());
                ok = false;
            }
        }
        if !ok {
            return;
        }
        for (&vr, &v) in vrs.iter().zip(values) {
            if let Err(e) = apply(&mut self.model, vr, v) {
                self.model_failed(e, true);
                return;
            }
        }
    }

    /// The shared Get* pipeline; stops at the first failure.
    fn get_values<T: Copy>(
        &mut self,
        ty: ScalarType,
        vrs: &[u32],
        out: &mut [T],
        get: impl Fn(&M, u32) -> Result<T, ModelError>,
        check: impl Fn(&VarSpec, T) -> Result<(), ValueError>,
    ) {
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let spec = match self.lookup(vr, ty) {
                Ok(spec) => spec,
                Err(m) => return self.error(m.to_string()),
            };
            match get(&self.model, vr) {
                Ok(v) => match check(spec, v) {
                    Ok(()) => *slot = v,
                    Err(m) => return self.error(m.to_string()),
                },
                Err(e) => return self.model_failed(e, false),
            }
        }
    }

    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) {
        self.set_values(
            ScalarType::Real,
            vrs,
            values,
            |spec, v| {
                if !v.is_finite() && M::accepts_non_finite(spec.vr) {
                    // The model handles this input's invalid values itself (e.g. a controller
                    // that holds its plan through a measurement dropout).
                    return Ok(());
                }
                check_real(spec, v)
            },
            |m, vr, v| m.set_real(vr, v),
        );
    }

    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) {
        self.set_values(
            ScalarType::Integer,
            vrs,
            values,
            check_integer,
            |m, vr, v| m.set_integer(vr, v),
        );
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) {
        self.set_values(
            ScalarType::Boolean,
            vrs,
            values,
            |_, _| Ok(()),
            |m, vr, v| m.set_boolean(vr, v != fmi2False),
        );
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[Option<&CStr>]) {
        let check = |spec: &VarSpec, v: Option<&CStr>| match v {
            None => Err(ValueError::BadString {
                name: spec.name.clone(),
                problem: "NULL",
            }),
            Some(s) if s.to_str().is_err() => Err(ValueError::BadString {
                name: spec.name.clone(),
                problem: "not valid UTF-8",
            }),
            Some(_) => Ok(()),
        };
        self.set_values(ScalarType::String, vrs, values, check, |m, vr, v| {
            m.set_string(vr, v.and_then(|s| s.to_str().ok()).unwrap_or_default())
        });
    }

    pub(crate) fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) {
        let check = |spec: &VarSpec, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ValueError::OutputNotFinite {
                    name: spec.name.clone(),
                    value: v,
                })
            }
        };
        self.get_values(ScalarType::Real, vrs, out, |m, vr| m.get_real(vr), check);
    }

    pub(crate) fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) {
        self.get_values(
            ScalarType::Integer,
            vrs,
            out,
            |m, vr| m.get_integer(vr),
            |_, _| Ok(()),
        );
    }

    pub(crate) fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) {
        let get = |m: &M, vr| {
            m.get_boolean(vr)
                .map(|b| if b { fmi2True } else { fmi2False })
        };
        self.get_values(ScalarType::Boolean, vrs, out, get, |_, _| Ok(()));
    }

    pub(crate) fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) {
        self.strings.clear();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            if let Err(m) = self.lookup(vr, ScalarType::String) {
                return self.error(m.to_string());
            }
            match self.model.get_string(vr) {
                Ok(s) => {
                    let c = crate::log::c_string_lossy(&s);
                    *slot = c.as_ptr();
                    // Moving the CString into the Vec does not move its heap buffer.
                    self.strings.push(c);
                }
                Err(e) => return self.model_failed(e, false),
            }
        }
    }

    // ----- status queries -------------------------------------------------------------------

    pub(crate) fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    pub(crate) fn terminated_flag(&self) -> bool {
        self.terminated
    }

    /// Logs that a status kind has no answer and makes the call return `fmi2Discard`.
    pub(crate) fn status_unavailable(&mut self, kind: i32) {
        self.log(
            fmi2Discard,
            LOG_STATUS_DISCARD,
            &format!("status kind {kind} is not available (this FMU never returns fmi2Pending)"),
        );
    }

    // ----- FMU state --------------------------------------------------------------------------

    fn fmu_state_supported(&mut self) -> bool {
        if self.table.can_get_and_set_fmu_state {
            return true;
        }
        self.error("not supported (canGetAndSetFMUstate is false)");
        false
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            experiment_set: self.experiment_set,
            last_successful_time: self.last_successful_time,
            terminated: self.terminated,
        }
    }

    fn find_snapshot(&self, p: fmi2FMUstate) -> Option<*mut Snapshot<M>> {
        self.snapshots.iter().copied().find(|&s| s.cast() == p)
    }

    /// `fmi2GetFMUstate`: a non-NULL `*slot` that this instance handed out is overwritten in
    /// place; any other value gets a new state.
    pub(crate) fn get_fmu_state(&mut self, slot: &mut fmi2FMUstate) {
        if !self.fmu_state_supported() {
            return;
        }
        let snap = self.snapshot();
        match self.find_snapshot(*slot) {
            Some(p) => {
                // SAFETY: `p` is in `snapshots`, so it came from `Box::into_raw` below and has
                // not been freed; this instance is its only owner and no reference to it is live.
                unsafe { *p = snap };
            }
            None => {
                let p = Box::into_raw(Box::new(snap));
                self.snapshots.push(p);
                *slot = p.cast();
            }
        }
        self.debug(format!("FMU state saved at t = {}", fmt_num(self.time)));
    }

    /// `fmi2SetFMUstate`.
    pub(crate) fn set_fmu_state(&mut self, state: fmi2FMUstate) {
        if !self.fmu_state_supported() {
            return;
        }
        let Some(p) = self.find_snapshot(state) else {
            return self.error(format!(
                "FMU state {state:p} was not created by this instance"
            ));
        };
        // SAFETY: `p` is a live snapshot owned by this instance (see `get_fmu_state`); only a
        // shared reference is formed, for the duration of the clone.
        let s = unsafe { &*p };
        self.model = s.model.clone();
        self.state = s.state;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.experiment_set = s.experiment_set;
        self.last_successful_time = s.last_successful_time;
        self.terminated = s.terminated;
        self.debug(format!(
            "FMU state restored: t = {}, state {}",
            fmt_num(self.time),
            self.state
        ));
    }

    /// `fmi2FreeFMUstate`: `*slot == NULL` is a no-op; afterwards `*slot` is NULL.
    pub(crate) fn free_fmu_state(&mut self, slot: &mut fmi2FMUstate) {
        if !self.fmu_state_supported() || slot.is_null() {
            return;
        }
        let Some(p) = self.find_snapshot(*slot) else {
            return self.error(format!(
                "FMU state {:p} was not created by this instance",
                *slot
            ));
        };
        self.snapshots.retain(|&s| s != p);
        // SAFETY: `p` came from `Box::into_raw` in `get_fmu_state`, was live (it was in
        // `snapshots`) and has just been removed from the list, so it is freed exactly once.
        drop(unsafe { Box::from_raw(p) });
        *slot = std::ptr::null_mut();
    }
}
