//! The master (importer) side of FMI 2.0 Co-Simulation.
//!
//! [`Fmu::open`] unpacks a `.fmu` into a private temporary folder (checking every entry name
//! and refusing more than [`archive::MAX_UNPACKED_BYTES`]; [`archive::extract`] does the same
//! for any zip archive, such as an `.ssp`), parses its `modelDescription.xml` ([`md`]), loads
//! `binaries/linux64/<modelIdentifier>.so` and resolves all 34 FMI 2.0 Co-Simulation functions. [`Fmu::instantiate`] creates any number of
//! independent [`Instance`]s from the one loaded library; each instance logs through its own
//! [`LogSink`] and translates every `fmi2Status` into `Ok(`[`Outcome`]`)` (OK, Warning) or
//! `Err(`[`Stop`]`)` (Discard, Error, Fatal, Pending) carrying the FMU's last logged message.
//!
//! ```no_run
//! use fmi2_host::{Fmu, stderr_sink};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let fmu = Fmu::open(std::path::Path::new("target/fmu/controller.fmu"))?;
//! let mut c = fmu.instantiate("turbine_1", false, stderr_sink())?;
//! c.setup_experiment(None, 0.0, Some(10.0))?;
//! c.enter_initialization_mode()?;
//! c.exit_initialization_mode()?;
//! let pitch = fmu.model_description().variable("pitch").unwrap().value_reference;
//! let mut out = [0.0];
//! for k in 0..10 {
//!     c.do_step(k as f64, 1.0)?;
//!     c.get_real(&[pitch], &mut out)?;
//! }
//! c.terminate()?;
//! # Ok(()) }
//! ```
//!
//! Design points (see the FMI guide, sections 2-4 and 10):
//! * The variadic `fmi2CallbackLogger` is a small C shim (`csrc/logger_shim.c`, built by
//!   `build.rs`) that `vsnprintf`s the message and calls back into Rust; the Rust side never
//!   unwinds into C. `allocateMemory`/`freeMemory` are libc `calloc`/`free`.
//! * No process-global mutable state: everything an instance needs hangs off its own
//!   `componentEnvironment`.
//! * The hot calls (`set_real`, `get_real`, `do_step`, ...) pass the slices straight to the C
//!   functions and allocate nothing unless the FMU reports a problem.
//! * The FMI state machine is left to the FMU; the only call this crate refuses is any call on
//!   an instance that returned `fmi2Fatal` (after which the standard forbids every call, even
//!   `fmi2FreeInstance`).

pub mod md;

pub mod archive;
mod error;
mod instance;
mod library;
mod log;

pub use archive::safe_relative_path as safe_entry_path;
pub use error::HostError;
pub use instance::Instance;
pub use log::silent_callbacks;
pub use md::{
    Causality, CoSimulation, DefaultExperiment, EnumerationItem, Initial, ModelDescription,
    ModelStructure, ScalarVariable, SimpleType, TypeDefinition, Unit, Unknown, Variability,
    VariableType,
};

use archive::UnpackedDir;
use fmi2::abi::fmi2Status;
use libloading::Library;
pub use library::Functions;
use std::ffi::CString;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Where an instance's log records go. Called synchronously from inside the FMU's calls,
/// possibly from the thread the instance is used on; must not call back into the instance.
pub type LogSink = Arc<dyn Fn(&LogRecord) + Send + Sync>;

/// One message logged by an FMU (already formatted).
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// The instance name the FMU passed (normally the one given to `instantiate`).
    pub instance: String,
    /// The status the FMU logged with.
    pub status: Status,
    /// The log category, e.g. `logStatusError` (empty if the FMU passed NULL).
    pub category: String,
    /// The message.
    pub message: String,
}

/// A sink that prints `[instance] STATUS category: message` to stderr.
pub fn stderr_sink() -> LogSink {
    Arc::new(|r: &LogRecord| {
        eprintln!(
            "[{}] {} {}: {}",
            r.instance,
            r.status.label(),
            r.category,
            r.message
        );
    })
}

/// A sink that drops every record (the FMU's messages still reach [`Stop::last_message`]).
pub fn null_sink() -> LogSink {
    Arc::new(|_: &LogRecord| {})
}

/// A sink that keeps every record, and the store it keeps them in (for tests and tools that
/// inspect what an FMU logged).
pub fn memory_sink() -> (LogSink, Arc<std::sync::Mutex<Vec<LogRecord>>>) {
    let store = Arc::new(std::sync::Mutex::new(Vec::new()));
    let kept = store.clone();
    let sink: LogSink = Arc::new(move |r: &LogRecord| {
        if let Ok(mut v) = kept.lock() {
            v.push(r.clone());
        }
    });
    (sink, store)
}

/// `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`.
    Warning,
    /// `fmi2Discard`.
    Discard,
    /// `fmi2Error`.
    Error,
    /// `fmi2Fatal`.
    Fatal,
    /// `fmi2Pending`.
    Pending,
}

impl Status {
    /// The status for a raw `fmi2Status`, `None` for a value the standard does not define.
    #[allow(non_upper_case_globals)] // the C constant names
    pub fn from_raw(raw: fmi2Status) -> Option<Status> {
        use fmi2::abi::*;
        Some(match raw {
            fmi2OK => Status::Ok,
            fmi2Warning => Status::Warning,
            fmi2Discard => Status::Discard,
            fmi2Error => Status::Error,
            fmi2Fatal => Status::Fatal,
            fmi2Pending => Status::Pending,
            _ => return None,
        })
    }

    /// The raw `fmi2Status` value.
    pub fn raw(self) -> fmi2Status {
        use fmi2::abi::*;
        match self {
            Status::Ok => fmi2OK,
            Status::Warning => fmi2Warning,
            Status::Discard => fmi2Discard,
            Status::Error => fmi2Error,
            Status::Fatal => fmi2Fatal,
            Status::Pending => fmi2Pending,
        }
    }

    /// The C name, e.g. `fmi2Error`.
    pub fn fmi_name(self) -> &'static str {
        fmi2::abi::status_name(self.raw())
    }

    /// A short upper-case label for log lines: `OK`, `WARNING`, `DISCARD`, `ERROR`, `FATAL`,
    /// `PENDING`.
    pub fn label(self) -> &'static str {
        match self {
            Status::Ok => "OK",
            Status::Warning => "WARNING",
            Status::Discard => "DISCARD",
            Status::Error => "ERROR",
            Status::Fatal => "FATAL",
            Status::Pending => "PENDING",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.fmi_name())
    }
}

/// The result of a call that lets the run continue.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning` (the FMU has logged why).
    Warning,
}

/// A call that returned `fmi2Discard`, `fmi2Error`, `fmi2Fatal` or `fmi2Pending` (or was
/// rejected before reaching the FMU, e.g. for a slice-length mismatch).
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// The status returned (an undefined status value is reported as `Error`).
    pub status: Status,
    /// The C function, e.g. `fmi2DoStep`.
    pub function: &'static str,
    /// The instance name.
    pub instance: String,
    /// The most relevant message the FMU logged *during this call* (the last one with a
    /// status other than OK, else the last one), or this crate's reason when the call was
    /// rejected before reaching the FMU.
    pub last_message: Option<String>,
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "instance '{}': {} returned {}",
            self.instance,
            self.function,
            self.status.fmi_name()
        )?;
        match &self.last_message {
            Some(m) => write!(f, ": {m}"),
            None => f.write_str(" (no message logged)"),
        }
    }
}

impl std::error::Error for Stop {}

/// What every instance of one FMU shares: the loaded library and its functions, the strings
/// passed to `fmi2Instantiate`, and the unpacked folder. Fields drop in declaration order: the
/// library is unloaded before the folder is removed.
pub(crate) struct Loaded {
    pub(crate) fns: Functions,
    pub(crate) fmu_path: PathBuf,
    pub(crate) guid: CString,
    pub(crate) resource_uri: CString,
    _library: Library,
    dir: UnpackedDir,
}

/// An opened FMU: the unpacked archive, its model description and the loaded binary with all
/// 34 FMI functions resolved.
///
/// The temporary folder and the library are shared with the instances: they are removed and
/// unloaded when the `Fmu` *and* all its [`Instance`]s are dropped.
pub struct Fmu {
    md: ModelDescription,
    loaded: Arc<Loaded>,
}

impl fmt::Debug for Fmu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.loaded.fmu_path)
            .field("model_name", &self.md.model_name)
            .field("guid", &self.md.guid)
            .field("unpacked_dir", &self.loaded.dir.path())
            .finish()
    }
}

/// The binaries folder and library suffix of this platform (FMI 2.0 names).
fn platform() -> (&'static str, &'static str) {
    if cfg!(target_os = "windows") {
        (
            if cfg!(target_pointer_width = "64") {
                "win64"
            } else {
                "win32"
            },
            "dll",
        )
    } else if cfg!(target_os = "macos") {
        ("darwin64", "dylib")
    } else if cfg!(target_pointer_width = "64") {
        ("linux64", "so")
    } else {
        ("linux32", "so")
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// What [`check_archive`] found: the parsed model description, its GUID as a C string and the
/// binary's entry name for this platform.
struct Checked {
    md: ModelDescription,
    guid: CString,
    binary: String,
}

/// Everything [`Fmu::open`] checks before it writes a file: the archive's `modelDescription.xml`
/// (FMI 2.0 with `<CoSimulation>`, a C identifier, a GUID without NUL) and the binary for this
/// platform.
fn check_archive<R: std::io::Read + std::io::Seek>(
    path: &Path,
    archive: &mut zip::ZipArchive<R>,
) -> Result<Checked, HostError> {
    let fmu_path = path.to_path_buf();
    let xml = archive::read_model_description(path, archive)?;
    let md = md::parse(&xml).map_err(|e| match e {
        md::ParseError::FmiVersion { found } => HostError::FmiVersion {
            path: fmu_path.clone(),
            found,
        },
        md::ParseError::Xml {
            message,
            line,
            column,
        } => HostError::Xml {
            path: fmu_path.clone(),
            line,
            column,
            message,
        },
        other @ md::ParseError::NotModelDescription { .. } => HostError::Xml {
            path: fmu_path.clone(),
            line: None,
            column: None,
            message: other.to_string(),
        },
    })?;
    let identifier = match &md.co_simulation {
        Some(cs) => cs.model_identifier.clone(),
        None => return Err(HostError::NoCoSimulation { path: fmu_path }),
    };
    if !is_c_identifier(&identifier) {
        return Err(HostError::InvalidModelIdentifier {
            path: fmu_path,
            identifier,
        });
    }
    let guid = CString::new(md.guid.as_str()).map_err(|_| HostError::Xml {
        path: fmu_path.clone(),
        line: None,
        column: None,
        message: "the guid attribute contains a NUL character".to_string(),
    })?;
    let (platform, suffix) = platform();
    let binary = format!("binaries/{platform}/{identifier}.{suffix}");
    if archive.index_for_name(&binary).is_none() {
        return Err(HostError::MissingBinary {
            path: fmu_path,
            binary,
            available: archive::binary_platforms(archive),
        });
    }

    Ok(Checked { md, guid, binary })
}

/// Checks an FMU archive held in memory as [`Fmu::open`] would, short of unpacking it and
/// loading its binary: the model description, the binary's presence, every entry's name and
/// every entry's data (decompression and CRC). `label` names it in errors. For checking
/// untrusted archives (and fuzzing the reader).
///
/// # Errors
/// The first [`HostError`] [`Fmu::open`] would report.
pub fn check_fmu_bytes(bytes: &[u8], label: &Path) -> Result<ModelDescription, HostError> {
    let mut archive =
        zip::ZipArchive::new(std::io::Cursor::new(bytes)).map_err(|source| HostError::NotZip {
            path: label.to_path_buf(),
            source,
        })?;
    let checked = check_archive(label, &mut archive)?;
    archive::read_all(label, &mut archive)?;
    Ok(checked.md)
}

impl Fmu {
    /// Opens `path`: checks the archive, parses `modelDescription.xml` (FMI 2.0 with
    /// `<CoSimulation>`), unpacks everything into a fresh temporary folder and loads
    /// `binaries/linux64/<modelIdentifier>.so`, resolving all 34 FMI functions.
    pub fn open(path: &Path) -> Result<Fmu, HostError> {
        let fmu_path = path.to_path_buf();
        let mut archive = archive::open_archive(path)?;
        let Checked { md, guid, binary } = check_archive(path, &mut archive)?;

        let dir = UnpackedDir::create().map_err(|source| HostError::Unpack {
            path: fmu_path.clone(),
            dir: std::env::temp_dir(),
            source,
        })?;
        archive::extract_all(path, &mut archive, dir.path(), archive::MAX_UNPACKED_BYTES)?;
        drop(archive);
        let so_path = dir.path().join(&binary);
        if !so_path.is_file() {
            return Err(HostError::MissingBinary {
                path: fmu_path,
                binary,
                available: Vec::new(),
            });
        }
        let resource_uri = archive::file_uri(&dir.path().join("resources"));
        let resource_uri = CString::new(resource_uri).map_err(|_| HostError::Unpack {
            path: fmu_path.clone(),
            dir: dir.path().to_path_buf(),
            source: std::io::Error::other("temporary folder path contains a NUL byte"),
        })?;

        // SAFETY: loading runs the library's initialisers. The binary is the FMU the caller
        // chose to open; an FMU binary is trusted code by the nature of co-simulation.
        let library = unsafe { Library::new(&so_path) }.map_err(|source| HostError::Load {
            path: fmu_path.clone(),
            binary: binary.clone(),
            source,
        })?;
        // SAFETY: an FMI 2.0 binary exports these names with the standard's C signatures, which
        // `Functions` declares with the `fmi2::abi` types. The pointers are stored next to the
        // library in `Loaded` and never outlive it.
        let fns =
            unsafe { Functions::load(&library) }.map_err(|missing| HostError::MissingSymbols {
                path: fmu_path.clone(),
                binary: binary.clone(),
                missing,
            })?;
        Ok(Fmu {
            md,
            loaded: Arc::new(Loaded {
                fns,
                fmu_path,
                guid,
                resource_uri,
                _library: library,
                dir,
            }),
        })
    }

    /// The parsed `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription {
        &self.md
    }

    /// The `.fmu` path given to [`Fmu::open`].
    pub fn path(&self) -> &Path {
        &self.loaded.fmu_path
    }

    /// The temporary folder the archive was unpacked into.
    pub fn unpacked_dir(&self) -> &Path {
        self.loaded.dir.path()
    }

    /// The `fmuResourceLocation` passed to `fmi2Instantiate` (`file://` URI of
    /// `<unpacked_dir>/resources`).
    pub fn resource_uri(&self) -> &str {
        self.loaded.resource_uri.to_str().unwrap_or("")
    }

    /// Calls `fmi2Instantiate` (Co-Simulation, not visible, the XML's GUID, the resources
    /// URI). `logging_on` is the FMU's initial debug-logging switch; errors and warnings are
    /// logged to `log` regardless.
    pub fn instantiate(
        &self,
        instance_name: &str,
        logging_on: bool,
        log: LogSink,
    ) -> Result<Instance, HostError> {
        instance::instantiate(&self.loaded, instance_name, logging_on, log)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_round_trips() {
        for raw in 0..6 {
            assert_eq!(Status::from_raw(raw).unwrap().raw(), raw);
        }
        assert_eq!(Status::from_raw(6), None);
        assert_eq!(Status::from_raw(-1), None);
        assert_eq!(Status::Error.to_string(), "fmi2Error");
        assert_eq!(Status::Warning.label(), "WARNING");
    }

    #[test]
    fn stop_display() {
        let s = Stop {
            status: Status::Error,
            function: "fmi2DoStep",
            instance: "turbine_2".into(),
            last_message: Some("h = -1 must be > 0".into()),
        };
        assert_eq!(
            s.to_string(),
            "instance 'turbine_2': fmi2DoStep returned fmi2Error: h = -1 must be > 0"
        );
        let s = Stop {
            last_message: None,
            ..s
        };
        assert_eq!(
            s.to_string(),
            "instance 'turbine_2': fmi2DoStep returned fmi2Error (no message logged)"
        );
    }

    #[test]
    fn c_identifiers() {
        assert!(is_c_identifier("plant"));
        assert!(is_c_identifier("_a1"));
        assert!(!is_c_identifier("1a"));
        assert!(!is_c_identifier("a-b"));
        assert!(!is_c_identifier("../x"));
        assert!(!is_c_identifier(""));
    }

    #[test]
    fn public_types_are_send_and_sync_as_documented() {
        fn send<T: Send>() {}
        fn sync<T: Sync>() {}
        send::<Fmu>();
        sync::<Fmu>();
        send::<Instance>();
        send::<Stop>();
        sync::<Stop>();
        send::<HostError>();
        sync::<HostError>();
    }
}
