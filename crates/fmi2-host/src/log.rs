//! The importer's logger: a C shim (variadic, `csrc/logger_shim.c`) formats the FMU's message
//! and calls [`fmi2_host_log`], which finds the instance's [`LogEnv`] through
//! `componentEnvironment` and forwards a [`LogRecord`] to the instance's [`LogSink`].

use crate::{LogRecord, LogSink, Status};
use fmi2::abi::fmi2Status;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

unsafe extern "C" {
    /// The variadic `fmi2CallbackLogger` of `csrc/logger_shim.c`.
    pub(crate) fn fmi2_host_logger_shim(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    /// libc `calloc`, passed as `allocateMemory`.
    pub(crate) fn calloc(nobj: usize, size: usize) -> *mut c_void;
    /// libc `free`, passed as `freeMemory`.
    pub(crate) fn free(obj: *mut c_void);
}

/// Callbacks for driving an FMU's C functions directly (tests, fuzzing): the variadic logger
/// with a null environment, which formats every message and drops it, and libc `calloc`/`free`.
pub fn silent_callbacks() -> fmi2::abi::fmi2CallbackFunctions {
    fmi2::abi::fmi2CallbackFunctions {
        logger: Some(fmi2_host_logger_shim),
        allocateMemory: Some(calloc),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// What `componentEnvironment` points to: one per instance, owned by the `Instance` (or by
/// `Fmu::instantiate` until `fmi2Instantiate` returns) and freed only after `fmi2FreeInstance`.
pub(crate) struct LogEnv {
    /// Where the records go.
    pub(crate) sink: LogSink,
    /// The instance name given to `fmi2Instantiate`.
    pub(crate) instance: String,
    /// Number of messages logged so far (the sequence number of the last one).
    seq: AtomicU64,
    /// The last messages, for error reports.
    last: Mutex<LastMessages>,
}

#[derive(Default)]
struct LastMessages {
    /// Last message of any status, with its sequence number.
    any: Option<(u64, String)>,
    /// Last message with a status other than `fmi2OK`, with its sequence number.
    problem: Option<(u64, String)>,
}

impl LogEnv {
    pub(crate) fn new(sink: LogSink, instance: String) -> LogEnv {
        LogEnv {
            sink,
            instance,
            seq: AtomicU64::new(0),
            last: Mutex::new(LastMessages::default()),
        }
    }

    /// The sequence number of the last message: take it before a call and pass it to
    /// [`LogEnv::message_since`] afterwards. A plain atomic load (the hot path does this).
    #[inline]
    pub(crate) fn seq(&self) -> u64 {
        self.seq.load(Ordering::Acquire)
    }

    /// The most relevant message logged after `seq` was taken: the last one with a status
    /// other than OK, else the last one of any status, else `None`.
    pub(crate) fn message_since(&self, seq: u64) -> Option<String> {
        let last = self.last.lock().unwrap_or_else(|p| p.into_inner());
        let fresh = |m: &Option<(u64, String)>| {
            m.as_ref()
                .filter(|(s, _)| *s > seq)
                .map(|(_, text)| text.clone())
        };
        fresh(&last.problem).or_else(|| fresh(&last.any))
    }

    fn record(&self, status: fmi2Status, message: &str) {
        let mut last = self.last.lock().unwrap_or_else(|p| p.into_inner());
        let seq = self.seq.fetch_add(1, Ordering::AcqRel) + 1;
        if status != fmi2::abi::fmi2OK {
            last.problem = Some((seq, message.to_string()));
        }
        last.any = Some((seq, message.to_string()));
    }
}

/// Copies a C string, `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string.
unsafe fn lossy(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by the contract.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Called by the C shim with the formatted message. Never unwinds: a panic in the sink is
/// caught and dropped.
///
/// # Safety
/// `env` is NULL or the `componentEnvironment` this crate passed to `fmi2Instantiate` (a live
/// [`LogEnv`]); each string is NULL or NUL-terminated.
#[unsafe(no_mangle)]
unsafe extern "C" fn fmi2_host_log(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: `env` is our `LogEnv`, alive until after fmi2FreeInstance (contract); it is
        // only ever accessed through shared references (its mutable parts are a Mutex and an
        // atomic).
        let env = unsafe { &*env.cast_const().cast::<LogEnv>() };
        // SAFETY: the strings are NULL or NUL-terminated (contract).
        let (instance, category, message) =
            unsafe { (lossy(instance), lossy(category), lossy(message)) };
        let record = LogRecord {
            instance: instance.unwrap_or_else(|| env.instance.clone()),
            status: Status::from_raw(status).unwrap_or(Status::Error),
            category: category.unwrap_or_default(),
            message: message.unwrap_or_default(),
        };
        env.record(status, &record.message);
        (env.sink)(&record);
    }));
    if let Err(payload) = result {
        // Dropping a panic payload can itself panic; never risk unwinding into C.
        std::mem::forget(payload);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;
    use std::sync::Arc;

    fn collecting() -> (LogSink, Arc<Mutex<Vec<LogRecord>>>) {
        let store = Arc::new(Mutex::new(Vec::new()));
        let s = store.clone();
        let sink: LogSink = Arc::new(move |r: &LogRecord| s.lock().unwrap().push(r.clone()));
        (sink, store)
    }

    #[test]
    fn shim_formats_and_forwards_with_the_instance_environment() {
        let (sink, store) = collecting();
        let env = Box::new(LogEnv::new(sink, "inst".to_string()));
        let envp = (&*env as *const LogEnv).cast_mut().cast::<c_void>();
        let inst = CString::new("from_fmu").unwrap();
        let cat = CString::new("logStatusError").unwrap();
        let fmt = CString::new("value %d of %s is 100%%").unwrap();
        let arg = CString::new("x").unwrap();
        let before = env.seq();
        assert_eq!(env.message_since(before), None);
        // SAFETY: envp points to a live LogEnv; all strings are NUL-terminated and the
        // variadic arguments match the format.
        unsafe {
            fmi2_host_logger_shim(
                envp,
                inst.as_ptr(),
                3,
                cat.as_ptr(),
                fmt.as_ptr(),
                42,
                arg.as_ptr(),
            )
        };
        let long = CString::new("y".repeat(5000)).unwrap();
        // SAFETY: as above; the format has no conversions.
        unsafe { fmi2_host_logger_shim(envp, std::ptr::null(), 0, cat.as_ptr(), long.as_ptr()) };
        let recs = store.lock().unwrap().clone();
        assert_eq!(recs.len(), 2);
        assert_eq!(recs[0].instance, "from_fmu");
        assert_eq!(recs[0].status, Status::Error);
        assert_eq!(recs[0].category, "logStatusError");
        assert_eq!(recs[0].message, "value 42 of x is 100%");
        assert_eq!(
            recs[1].instance, "inst",
            "NULL instance name falls back to ours"
        );
        assert_eq!(
            recs[1].message.len(),
            5000,
            "long messages are not truncated"
        );
        // The OK-status message came last, but the error is the more relevant one.
        assert_eq!(
            env.message_since(before).as_deref(),
            Some("value 42 of x is 100%")
        );
        let mid = env.seq();
        assert_eq!(env.message_since(mid), None);
    }

    #[test]
    fn a_panicking_sink_does_not_unwind_into_c() {
        let sink: LogSink = Arc::new(|_: &LogRecord| panic!("sink panics"));
        let env = Box::new(LogEnv::new(sink, "p".to_string()));
        let envp = (&*env as *const LogEnv).cast_mut().cast::<c_void>();
        let msg = CString::new("hello").unwrap();
        // SAFETY: envp is a live LogEnv and the strings are NUL-terminated (or NULL).
        unsafe { fmi2_host_logger_shim(envp, std::ptr::null(), 1, std::ptr::null(), msg.as_ptr()) };
        assert_eq!(env.message_since(0).as_deref(), Some("hello"));
        // A NULL environment is ignored.
        // SAFETY: NULL env is accepted by the callback.
        unsafe {
            fmi2_host_logger_shim(
                std::ptr::null_mut(),
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null(),
            )
        };
    }
}
