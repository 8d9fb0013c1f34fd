//! Reading an SSP 1.0 system (`.ssp` archive, `.ssd` file or unpacked folder) written by any
//! tool, and turning it into a scenario.
//!
//! Elements are matched by local name, so any namespace prefix works. Unknown elements and
//! attributes that change no result (geometry, graphical elements, signal dictionaries, meta
//! data) are ignored; those that would change the result and are not supported are refused.

mod archive;
mod scenario;
mod ssd;
mod ssv;
mod xml;

pub use ssd::{SsvError, SsvSource, parse_ssd};
pub use ssv::parse_parameter_set;

use crate::scenario::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A system file error, with the file and (where known) the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct SspError {
    /// The file (`.ssp`, `.ssd`, `.ssv`, or the scenario being exported).
    pub file: String,
    /// 1-based line.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl SspError {
    pub(crate) fn io(path: &Path, e: &std::io::Error) -> Self {
        SspError {
            file: path.display().to_string(),
            line: None,
            message: e.to_string(),
        }
    }

    fn at(file: &str, line: usize, message: impl Into<String>) -> Self {
        SspError {
            file: file.to_string(),
            line: Some(line),
            message: message.into(),
        }
    }
}

impl From<crate::scenario::ScenarioError> for SspError {
    fn from(e: crate::scenario::ScenarioError) -> Self {
        SspError {
            file: e.file,
            line: (e.line > 0).then_some(e.line),
            message: e.message,
        }
    }
}

/// An SSD's system: what a scenario needs from it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct System {
    /// The system's name.
    pub name: String,
    /// `DefaultExperiment startTime` \[s] (default 0).
    pub start_time: f64,
    /// `DefaultExperiment stopTime` \[s].
    pub stop_time: Option<f64>,
    /// `osp:FixedStepAlgorithm baseStepSize` \[s].
    pub step: Option<f64>,
    /// Components, in file order.
    pub components: Vec<Component>,
    /// Connections, in file order.
    pub connections: Vec<Connection>,
    /// The folder the components' `source` paths are relative to.
    pub base: PathBuf,
    /// The SSD file (for messages).
    pub file: String,
}

/// An FMU component.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Component {
    /// Element name (the instance name).
    pub name: String,
    /// `source`: the FMU, relative to the SSD's folder.
    pub source: String,
    /// `osp:StepSizeHint` \[s].
    pub step_hint: Option<f64>,
    /// Parameter values of its bindings (a later binding overrides an earlier one).
    pub parameters: BTreeMap<String, Value>,
    /// Line of the element.
    pub line: usize,
}

/// A connection from an output connector to an input connector.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Connection {
    /// `startElement`.
    pub start_element: String,
    /// `startConnector`.
    pub start_connector: String,
    /// `endElement`.
    pub end_element: String,
    /// `endConnector`.
    pub end_connector: String,
    /// Line of the element.
    pub line: usize,
}

/// Reads the system of `path`: an `.ssp` (unpacked into `unpack_to`), an `.ssd`, or a folder
/// holding `SystemStructure.ssd`.
///
/// # Errors
/// An unreadable file, an unsafe archive entry, or an SSD the reader refuses.
pub fn read(path: &Path, unpack_to: &Path) -> Result<System, SspError> {
    let ssd_path = if path.is_dir() {
        path.join("SystemStructure.ssd")
    } else if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ssd"))
    {
        path.to_path_buf()
    } else {
        archive::unpack(path, unpack_to)?;
        unpack_to.join("SystemStructure.ssd")
    };
    let text = std::fs::read_to_string(&ssd_path).map_err(|e| SspError {
        file: ssd_path.display().to_string(),
        line: None,
        message: if e.kind() == std::io::ErrorKind::NotFound {
            "no SystemStructure.ssd (an .ssp holds one at its root)".to_string()
        } else {
            e.to_string()
        },
    })?;
    let base = ssd_path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let base = std::fs::canonicalize(&base).unwrap_or(base);
    let file = ssd_path.display().to_string();
    let ssv_base = base.clone();
    let mut system = parse_ssd(&text, &file, &|source: &str| {
        let decoded = fmi2_host::archive::percent_decode(source);
        let Some(rel) = fmi2_host::safe_entry_path(&decoded).filter(|r| !r.as_os_str().is_empty())
        else {
            return Err(SsvError::new(format!(
                "parameter source '{source}' is not a file inside the system's folder"
            )));
        };
        let p = ssv_base.join(rel);
        std::fs::read_to_string(&p)
            .map(|t| (p.display().to_string(), t))
            .map_err(|e| {
                SsvError::new(format!(
                    "cannot read parameter source '{}': {e}",
                    p.display()
                ))
            })
    })?;
    system.base = base;
    Ok(system)
}
