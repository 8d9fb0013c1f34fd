//! [`Instance`]: everything one FMU instance owns, and the safe logic of every FMI call.
//!
//! The runtime layer ([`crate::runtime`]) turns raw pointers into slices and references, then
//! calls one method here. Methods report through [`Instance::log`], which also keeps the worst
//! status of the current call; the runtime returns that status.

use std::collections::HashMap;
use std::ffi::CString;
use std::path::PathBuf;

use fmi2::VarTable;
use fmi2::abi::{fmi2Discard, fmi2Error, fmi2FMUstate, fmi2Fatal, fmi2OK, fmi2Status, fmi2Warning};

use crate::log::{
    LOG_ALL, LOG_EVENTS, LOG_STATUS_DISCARD, Log, LogEntry, LogLevel, STANDARD_CATEGORIES, Sink,
    category_of,
};
use crate::model::{CoSimModel, ModelError};
use crate::state::{FmiState, Mask};
mod access;

use access::fmt_num;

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
