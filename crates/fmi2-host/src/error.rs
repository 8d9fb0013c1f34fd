//! [`HostError`]: why an FMU could not be opened or instantiated.

use std::path::PathBuf;

/// Why [`Fmu::open`](crate::Fmu::open) or [`Fmu::instantiate`](crate::Fmu::instantiate)
/// failed. Every message names the `.fmu` file (and the instance or entry where relevant).
#[derive(Debug, thiserror::Error)]
pub enum HostError {
    /// The `.fmu` file does not exist.
    #[error("FMU file '{}' does not exist", .path.display())]
    NotFound {
        /// The `.fmu` path.
        path: PathBuf,
    },
    /// The `.fmu` file exists but cannot be read.
    #[error("cannot read FMU file '{}': {source}", .path.display())]
    Read {
        /// The `.fmu` path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a zip archive (an FMU is one).
    #[error("'{}' is not an FMU: not a zip archive ({source})", .path.display())]
    NotZip {
        /// The `.fmu` path.
        path: PathBuf,
        /// The zip reader's error.
        source: zip::result::ZipError,
    },
    /// An entry of the archive cannot be read (bad compressed data, CRC mismatch...).
    #[error("'{}': corrupt zip entry '{entry}': {message}", .path.display())]
    CorruptZip {
        /// The `.fmu` path.
        path: PathBuf,
        /// The entry's name (or index).
        entry: String,
        /// What went wrong.
        message: String,
    },
    /// An entry has an absolute path or a `..` component; nothing is unpacked.
    #[error(
        "'{}': zip entry '{entry}' has an absolute path or a '..' component; refusing to unpack",
        .path.display()
    )]
    UnsafeEntry {
        /// The `.fmu` path.
        path: PathBuf,
        /// The entry's name.
        entry: String,
    },
    /// The archive unpacks to more than the cap ([`MAX_UNPACKED_BYTES`](crate::archive::MAX_UNPACKED_BYTES)
    /// unless the caller gave another); extraction stopped there.
    #[error(
        "'{}' unpacks to more than {}: refused",
        .path.display(),
        crate::archive::shown_bytes(*.limit)
    )]
    TooLarge {
        /// The archive's path.
        path: PathBuf,
        /// The cap \[bytes].
        limit: u64,
    },
    /// The temporary folder could not be created or written.
    #[error("cannot unpack '{}' into '{}': {source}", .path.display(), .dir.display())]
    Unpack {
        /// The `.fmu` path.
        path: PathBuf,
        /// The folder (or file in it) being written.
        dir: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// There is no `modelDescription.xml` at the archive root.
    #[error("'{}' has no modelDescription.xml at the archive root", .path.display())]
    NoModelDescription {
        /// The `.fmu` path.
        path: PathBuf,
    },
    /// `modelDescription.xml` is not well-formed or does not have the FMI 2.0 structure.
    #[error(
        "'{}': modelDescription.xml: {}{message}",
        .path.display(),
        position(*.line, *.column)
    )]
    Xml {
        /// The `.fmu` path.
        path: PathBuf,
        /// 1-based line, when the XML parser reports a position.
        line: Option<usize>,
        /// 1-based column, when the XML parser reports a position.
        column: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// `fmiVersion` is not `"2.0"`.
    #[error(
        "'{}': modelDescription.xml has {}; only FMI 2.0 (fmiVersion=\"2.0\") is supported",
        .path.display(),
        match .found { Some(v) => format!("fmiVersion=\"{v}\""), None => "no fmiVersion attribute".to_string() }
    )]
    FmiVersion {
        /// The `.fmu` path.
        path: PathBuf,
        /// The `fmiVersion` found (`None`: absent).
        found: Option<String>,
    },
    /// No `<CoSimulation>` element: a Model-Exchange-only FMU.
    #[error(
        "'{}' is not a Co-Simulation FMU: modelDescription.xml has no <CoSimulation> element",
        .path.display()
    )]
    NoCoSimulation {
        /// The `.fmu` path.
        path: PathBuf,
    },
    /// `modelIdentifier` is not a C identifier (it names the binary).
    #[error(
        "'{}': CoSimulation modelIdentifier \"{identifier}\" is not a valid C identifier",
        .path.display()
    )]
    InvalidModelIdentifier {
        /// The `.fmu` path.
        path: PathBuf,
        /// The identifier.
        identifier: String,
    },
    /// The binary for this platform is missing.
    #[error(
        "'{}': binary '{binary}' is missing (platforms in binaries/: {})",
        .path.display(),
        if .available.is_empty() { "none".to_string() } else { .available.join(", ") }
    )]
    MissingBinary {
        /// The `.fmu` path.
        path: PathBuf,
        /// The expected path inside the archive, e.g. `binaries/linux64/plant.so`.
        binary: String,
        /// The folders found under `binaries/`.
        available: Vec<String>,
    },
    /// `dlopen` failed.
    #[error("'{}': cannot load '{binary}': {source}", .path.display())]
    Load {
        /// The `.fmu` path.
        path: PathBuf,
        /// The binary's path inside the archive.
        binary: String,
        /// The loader's error.
        source: libloading::Error,
    },
    /// Some of the 34 FMI 2.0 functions are not exported.
    #[error(
        "'{}': '{binary}' does not export {} of the 34 FMI 2.0 Co-Simulation functions: {}",
        .path.display(),
        .missing.len(),
        .missing.join(", ")
    )]
    MissingSymbols {
        /// The `.fmu` path.
        path: PathBuf,
        /// The binary's path inside the archive.
        binary: String,
        /// Every missing function name.
        missing: Vec<&'static str>,
    },
    /// The instance name contains a NUL byte.
    #[error("'{}': invalid instance name {instance:?}: contains a NUL byte", .path.display())]
    InvalidInstanceName {
        /// The `.fmu` path.
        path: PathBuf,
        /// The rejected name.
        instance: String,
    },
    /// `fmi2Instantiate` returned NULL.
    #[error(
        "'{}': fmi2Instantiate returned NULL for instance '{instance}': {}",
        .path.display(),
        .message.as_deref().unwrap_or("(the FMU logged no message)")
    )]
    Instantiate {
        /// The `.fmu` path.
        path: PathBuf,
        /// The instance name.
        instance: String,
        /// The FMU's last logged message during `fmi2Instantiate`.
        message: Option<String>,
    },
}

fn position(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("XML error at line {l}, column {c}: "),
        (Some(l), None) => format!("XML error at line {l}: "),
        _ => "XML error: ".to_string(),
    }
}
