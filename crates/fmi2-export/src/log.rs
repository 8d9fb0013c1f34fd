//! Logging: the [`Log`] a model writes into during one call, the log categories, and the call
//! into the importer's variadic logger.
//!
//! Messages are formatted in Rust. Before they are handed to the importer, `%` becomes `%%`
//! (the importer treats the message as a printf format) and NUL becomes a space; the logger is
//! then called with no variadic arguments. Errors and warnings are always logged; info and
//! debug messages only when debug logging is on for their category.

use std::ffi::{CString, c_char};

use fmi2::abi::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Discard, fmi2Error, fmi2Fatal, fmi2OK,
    fmi2Status, fmi2Warning,
};

/// Category of initialisation, parameter and mode-change messages.
pub const LOG_EVENTS: &str = "logEvents";
/// Category of warnings.
pub const LOG_STATUS_WARNING: &str = "logStatusWarning";
/// Category of discarded steps.
pub const LOG_STATUS_DISCARD: &str = "logStatusDiscard";
/// Category of errors (illegal calls, bad inputs, model errors, caught panics).
pub const LOG_STATUS_ERROR: &str = "logStatusError";
/// Category of fatal errors.
pub const LOG_STATUS_FATAL: &str = "logStatusFatal";
/// Category of per-step debug messages; enabling it enables every category.
pub const LOG_ALL: &str = "logAll";

/// The categories the runtime always knows, whatever the table declares.
pub(crate) const STANDARD_CATEGORIES: [&str; 6] = [
    LOG_EVENTS,
    LOG_STATUS_WARNING,
    LOG_STATUS_DISCARD,
    LOG_STATUS_ERROR,
    LOG_STATUS_FATAL,
    LOG_ALL,
];

/// Severity of a [`LogEntry`] written by a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    /// Logged with `fmi2Warning` under `logStatusWarning`, always; the call returns at least
    /// `fmi2Warning`.
    Warning,
    /// Logged with `fmi2OK` under the given category, when that category is enabled.
    Info,
    /// Logged with `fmi2OK` under `logAll`, when that category is enabled.
    Debug,
}

/// One message a model wrote into a [`Log`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogEntry {
    /// Severity.
    pub level: LogLevel,
    /// Log category (`logStatusWarning` for warnings, `logAll` for debug messages).
    pub category: String,
    /// The message, unescaped.
    pub message: String,
}

/// Collects the messages a model writes during one runtime call; the runtime forwards them to
/// the importer's logger when the call returns.
///
/// Info and debug messages for disabled categories are dropped at once, so a model may call
/// [`debug`](Log::debug) every step; test [`is_enabled`](Log::is_enabled) first if building
/// the message is expensive. [`Log::default`] enables every category, which is what plain Rust
/// tests of a model want.
#[derive(Debug, Clone)]
pub struct Log {
    entries: Vec<LogEntry>,
    all: bool,
    enabled: Vec<&'static str>,
}

impl Default for Log {
    fn default() -> Self {
        Self {
            entries: Vec::new(),
            all: true,
            enabled: Vec::new(),
        }
    }
}

impl Log {
    /// A log that records everything (same as [`Log::default`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// A log that records warnings and only the info/debug messages of `enabled`.
    pub(crate) fn filtered(enabled: Vec<&'static str>) -> Self {
        let all = enabled.contains(&LOG_ALL);
        Self {
            entries: Vec::new(),
            all,
            enabled,
        }
    }

    /// True if an info message of `category` would be kept (debug messages use `logAll`).
    pub fn is_enabled(&self, category: &str) -> bool {
        self.all || self.enabled.contains(&category)
    }

    /// A warning: always forwarded, and the call returns at least `fmi2Warning`.
    pub fn warning(&mut self, msg: impl Into<String>) {
        self.entries.push(LogEntry {
            level: LogLevel::Warning,
            category: LOG_STATUS_WARNING.to_string(),
            message: msg.into(),
        });
    }

    /// An informational message under `category` (e.g. [`LOG_EVENTS`]).
    pub fn info(&mut self, category: &str, msg: impl Into<String>) {
        if self.is_enabled(category) {
            self.entries.push(LogEntry {
                level: LogLevel::Info,
                category: category.to_string(),
                message: msg.into(),
            });
        }
    }

    /// A debug message under `logAll`.
    pub fn debug(&mut self, msg: impl Into<String>) {
        if self.is_enabled(LOG_ALL) {
            self.entries.push(LogEntry {
                level: LogLevel::Debug,
                category: LOG_ALL.to_string(),
                message: msg.into(),
            });
        }
    }

    /// The messages collected so far.
    pub fn entries(&self) -> &[LogEntry] {
        &self.entries
    }

    /// Takes the collected messages out of the log.
    pub fn take(&mut self) -> Vec<LogEntry> {
        std::mem::take(&mut self.entries)
    }

    /// True if a warning was written.
    pub fn has_warnings(&self) -> bool {
        self.entries.iter().any(|e| e.level == LogLevel::Warning)
    }
}

/// The category a runtime message of the given status goes to.
#[allow(non_upper_case_globals)] // the FMI constants keep their C spelling
pub(crate) fn category_of(status: fmi2Status) -> &'static str {
    match status {
        fmi2Warning => LOG_STATUS_WARNING,
        fmi2Discard => LOG_STATUS_DISCARD,
        fmi2Error => LOG_STATUS_ERROR,
        fmi2Fatal => LOG_STATUS_FATAL,
        _ => LOG_EVENTS,
    }
}

/// Makes a message safe to pass as a printf format string: `%` becomes `%%`, NUL a space.
pub fn escape_message(msg: &str) -> CString {
    let mut out = Vec::with_capacity(msg.len() + 8);
    for &b in msg.as_bytes() {
        match b {
            b'%' => out.extend_from_slice(b"%%"),
            0 => out.push(b' '),
            _ => out.push(b),
        }
    }
    // No NUL is left, so this cannot fail; fall back to an empty string all the same.
    CString::new(out).unwrap_or_default()
}

/// A C string with every NUL replaced by a space (instance names, categories).
pub(crate) fn c_string_lossy(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// The importer's logger, copied out of `fmi2CallbackFunctions`, plus the instance name.
#[derive(Clone)]
pub(crate) struct Sink {
    logger: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    name: CString,
}

impl Sink {
    pub(crate) fn new(
        logger: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        name: &str,
    ) -> Self {
        Self {
            logger,
            env,
            name: c_string_lossy(name),
        }
    }

    /// Calls the importer's logger (nothing happens if it is NULL).
    pub(crate) fn emit(&self, status: fmi2Status, category: &str, msg: &str) {
        let Some(logger) = self.logger else { return };
        let category = c_string_lossy(category);
        let msg = escape_message(msg);
        let status = if (fmi2OK..=fmi2Fatal).contains(&status) {
            status
        } else {
            fmi2Error
        };
        let name: *const c_char = self.name.as_ptr();
        // SAFETY: `logger` is the importer's `fmi2CallbackLogger`, a C function with this
        // (variadic) signature that the importer keeps valid for the instance's lifetime. All
        // three strings are NUL-terminated and outlive the call; the message contains no
        // conversion specification (every `%` is doubled), so no variadic argument is read.
        unsafe { logger(self.env, name, status, category.as_ptr(), msg.as_ptr()) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_doubles_percent_and_replaces_nul() {
        assert_eq!(escape_message("100% fine").to_str().unwrap(), "100%% fine");
        assert_eq!(escape_message("a\0b%s").to_str().unwrap(), "a b%%s");
        assert_eq!(escape_message("").to_str().unwrap(), "");
    }

    #[test]
    fn log_filters_info_and_debug_but_keeps_warnings() {
        let mut log = Log::filtered(vec![LOG_EVENTS]);
        log.info(LOG_EVENTS, "kept");
        log.info("logOther", "dropped");
        log.debug("dropped too");
        log.warning("always");
        let msgs: Vec<_> = log.entries().iter().map(|e| e.message.as_str()).collect();
        assert_eq!(msgs, ["kept", "always"]);
        assert!(log.has_warnings());

        let mut all = Log::filtered(vec![LOG_ALL]);
        all.info("logOther", "kept");
        all.debug("kept");
        assert_eq!(all.take().len(), 2);
        assert!(all.entries().is_empty());

        let mut none = Log::filtered(Vec::new());
        none.debug("x");
        none.info(LOG_EVENTS, "x");
        assert!(none.entries().is_empty());
        assert!(Log::new().is_enabled("anything"));
    }

    #[test]
    fn sink_without_logger_is_silent() {
        let sink = Sink::new(None, std::ptr::null_mut(), "a\0b");
        assert_eq!(sink.name.to_str().unwrap(), "a b");
        sink.emit(fmi2Error, LOG_STATUS_ERROR, "nobody listens");
    }
}
