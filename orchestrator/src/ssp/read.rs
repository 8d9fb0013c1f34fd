//! Reading an SSP 1.0 system (`.ssp` archive, `.ssd` file or unpacked folder) written by any
//! tool, and turning it into a scenario.
//!
//! Elements are matched by local name, so any namespace prefix works. Unknown elements and
//! attributes that change no result (geometry, graphical elements, signal dictionaries, meta
//! data) are ignored; those that would change the result and are not supported are refused.

use super::real_text;
use crate::scenario::Value;
use quick_xml::events::{BytesStart, Event};
use std::collections::BTreeMap;
use std::fmt::Write as _;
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
        unpack(path, unpack_to)?;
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
        let decoded = percent_decoded(source);
        let Some(rel) = fmi2_host::safe_entry_path(&decoded).filter(|r| !r.as_os_str().is_empty())
        else {
            return Err(format!(
                "parameter source '{source}' is not a file inside the system's folder"
            ));
        };
        let p = ssv_base.join(rel);
        std::fs::read_to_string(&p)
            .map(|t| (p.display().to_string(), t))
            .map_err(|e| format!("cannot read parameter source '{}': {e}", p.display()))
    })?;
    system.base = base;
    Ok(system)
}

/// The file that marks a folder as unpacked by [`unpack`] (and so safe to empty).
const UNPACKED_MARK: &str = ".unpacked-by-orchestrator";

/// The most an `.ssp` may unpack to (a guard against zip bombs).
const MAX_UNPACKED_BYTES: u64 = 16 << 30;

/// Unpacks the `.ssp` archive `path` into `dir` (emptied first if an earlier unpack made it),
/// refusing entries that would leave it and archives that unpack to more than 16 GiB.
fn unpack(path: &Path, dir: &Path) -> Result<(), SspError> {
    let err = |message: String| SspError {
        file: path.display().to_string(),
        line: None,
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| {
        err(if e.kind() == std::io::ErrorKind::NotFound {
            "system file does not exist".to_string()
        } else {
            e.to_string()
        })
    })?;
    let mut zip = zip::ZipArchive::new(std::io::BufReader::new(file))
        .map_err(|e| err(format!("not an .ssp: not a zip archive ({e})")))?;
    // Only a folder this function made is emptied: `--out .` must not delete a user's `ssp/`.
    if dir.exists() {
        if !dir.join(UNPACKED_MARK).is_file() {
            return Err(SspError {
                file: dir.display().to_string(),
                line: None,
                message: format!(
                    "exists and was not unpacked by orchestrator (no {UNPACKED_MARK}): remove it or choose another --out"
                ),
            });
        }
        std::fs::remove_dir_all(dir).map_err(|e| SspError::io(dir, &e))?;
    }
    std::fs::create_dir_all(dir).map_err(|e| SspError::io(dir, &e))?;
    std::fs::write(dir.join(UNPACKED_MARK), b"")
        .map_err(|e| SspError::io(&dir.join(UNPACKED_MARK), &e))?;
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip
            .by_index(i)
            .map_err(|e| err(format!("corrupt entry #{i}: {e}")))?;
        let name = entry.name().to_string();
        let Some(rel) =
            fmi2_host::safe_entry_path(&name).filter(|_| entry.enclosed_name().is_some())
        else {
            return Err(err(format!(
                "entry '{name}' would be written outside the folder it is unpacked into"
            )));
        };
        let target = dir.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(|e| SspError::io(&target, &e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| SspError::io(parent, &e))?;
        }
        let mut out = std::fs::File::create(&target).map_err(|e| SspError::io(&target, &e))?;
        // The cap counts the bytes written, not the sizes the archive claims.
        let room = MAX_UNPACKED_BYTES - total;
        let written = std::io::copy(&mut std::io::Read::take(&mut entry, room + 1), &mut out)
            .map_err(|e| err(format!("corrupt entry '{name}': {e}")))?;
        total += written;
        if written > room {
            return Err(err(format!(
                "unpacks to more than {} GiB: refused",
                MAX_UNPACKED_BYTES >> 30
            )));
        }
    }
    Ok(())
}

/// Reads an `.ssv` file or an inline `ParameterValues` source: `(file name, text)`.
pub type SsvSource<'a> = &'a dyn Fn(&str) -> Result<(String, String), String>;

/// The line of byte `offset` of `text`.
fn line_at(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The line where the tag just read starts: its `<` is the last one before the reader's position
/// (`<` cannot appear unescaped inside a tag).
fn tag_line(text: &str, reader: &quick_xml::Reader<&[u8]>) -> usize {
    let end = usize::try_from(reader.buffer_position())
        .unwrap_or(usize::MAX)
        .min(text.len());
    let start = text.as_bytes()[..end]
        .iter()
        .rposition(|&b| b == b'<')
        .unwrap_or(0);
    line_at(text, start)
}

fn local(name: &[u8]) -> String {
    let n = match name.iter().position(|&b| b == b':') {
        Some(i) => &name[i + 1..],
        None => name,
    };
    String::from_utf8_lossy(n).into_owned()
}

/// One step of [`Tags`]: an element opened (with its attributes by local name, its parent's
/// local name and its line; `empty` for `<x/>`), or the element `name` closed.
enum Tag {
    Open {
        name: String,
        parent: String,
        attrs: BTreeMap<String, String>,
        empty: bool,
        line: usize,
    },
    Close(String),
}

/// The elements of an XML text by local name, with the open ones on a stack: an unclosed element
/// at the end, like malformed XML, is an error with its line.
struct Tags<'a> {
    reader: quick_xml::Reader<&'a [u8]>,
    text: &'a str,
    file: &'a str,
    stack: Vec<String>,
}

impl<'a> Tags<'a> {
    fn new(text: &'a str, file: &'a str) -> Self {
        let mut reader = quick_xml::Reader::from_str(text);
        reader.config_mut().trim_text(true);
        Tags {
            reader,
            text,
            file,
            stack: Vec::new(),
        }
    }

    /// The next element event, `None` at the end.
    fn next(&mut self) -> Result<Option<Tag>, SspError> {
        loop {
            let event = self.reader.read_event().map_err(|e| {
                let at = usize::try_from(self.reader.error_position()).unwrap_or(usize::MAX);
                SspError::at(
                    self.file,
                    line_at(self.text, at),
                    format!("malformed XML: {e}"),
                )
            })?;
            let line = tag_line(self.text, &self.reader);
            let (e, empty) = match event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => return Ok(Some(Tag::Close(self.stack.pop().unwrap_or_default()))),
                Event::Eof => {
                    return match self.stack.last() {
                        Some(open) => Err(SspError::at(
                            self.file,
                            line_at(self.text, self.text.len()),
                            format!("malformed XML: <{open}> is not closed"),
                        )),
                        None => Ok(None),
                    };
                }
                _ => continue,
            };
            let name = local(e.name().as_ref());
            let attrs = attributes(&e, self.file, line)?;
            let parent = self.stack.last().cloned().unwrap_or_default();
            if !empty {
                self.stack.push(name.clone());
            }
            return Ok(Some(Tag::Open {
                name,
                parent,
                attrs,
                empty,
                line,
            }));
        }
    }

    /// Whether an element of this name is open (an ancestor of the next one).
    fn inside(&self, name: &str) -> bool {
        self.stack.iter().any(|s| s == name)
    }
}

/// The attributes of `e` by local name.
fn attributes(
    e: &BytesStart<'_>,
    file: &str,
    line: usize,
) -> Result<BTreeMap<String, String>, SspError> {
    let mut out = BTreeMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| SspError::at(file, line, format!("bad attribute: {err}")))?;
        let key = local(a.key.as_ref());
        let value = a
            .unescape_value()
            .map_err(|err| SspError::at(file, line, format!("bad attribute '{key}': {err}")))?
            .into_owned();
        out.insert(key, value);
    }
    Ok(out)
}

/// A finite number attribute.
fn number(
    attrs: &BTreeMap<String, String>,
    key: &str,
    element: &str,
    file: &str,
    line: usize,
) -> Result<Option<f64>, SspError> {
    match attrs.get(key) {
        None => Ok(None),
        Some(s) => match s.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(SspError::at(
                file,
                line,
                format!("{element} {key}=\"{s}\" is not a finite number"),
            )),
        },
    }
}

fn required(
    attrs: &BTreeMap<String, String>,
    key: &str,
    element: &str,
    file: &str,
    line: usize,
) -> Result<String, SspError> {
    attrs
        .get(key)
        .cloned()
        .ok_or_else(|| SspError::at(file, line, format!("{element} has no '{key}' attribute")))
}

/// Parses an SSD's text (`file` names it in messages); `ssv` reads a parameter binding's
/// `source`.
///
/// # Errors
/// Malformed XML, a missing attribute, or a feature the reader refuses (see the module
/// documentation), with the line.
pub fn parse_ssd(text: &str, file: &str, ssv: SsvSource<'_>) -> Result<System, SspError> {
    let mut tags = Tags::new(text, file);
    let mut system = System {
        file: file.to_string(),
        ..System::default()
    };
    let mut seen_root = false;
    let mut systems = 0usize;
    // The parameter set being read inline: (prefix, values).
    let mut binding: Option<(String, BTreeMap<String, Value>)> = None;
    let mut parameter: Option<(String, usize)> = None;
    while let Some(tag) = tags.next()? {
        let (name, parent, attrs, empty, line) = match tag {
            Tag::Close(name) => {
                match name.as_str() {
                    "ParameterBinding" => commit(&mut binding, &mut system),
                    "Parameter" => parameter = None,
                    _ => {}
                }
                continue;
            }
            Tag::Open {
                name,
                parent,
                attrs,
                empty,
                line,
            } => (name, parent, attrs, empty, line),
        };
        let parent = parent.as_str();
        if !seen_root {
            if name != "SystemStructureDescription" {
                return Err(SspError::at(
                    file,
                    line,
                    format!("the root element is <{name}>, not <ssd:SystemStructureDescription>"),
                ));
            }
            seen_root = true;
            system.name = attrs.get("name").cloned().unwrap_or_default();
        }
        let in_component = tags.inside("Component");
        match (parent, name.as_str()) {
            ("SystemStructureDescription", "System") => systems += 1,
            ("Elements", "System") => {
                return Err(SspError::at(
                    file,
                    line,
                    "a nested <ssd:System> (subsystem): only a flat system of FMU components is supported",
                ));
            }
            ("Elements", "SignalDictionaryReference") => {
                return Err(SspError::at(
                    file,
                    line,
                    "signal dictionaries are not supported",
                ));
            }
            ("Elements", "Component") => {
                if let Some(t) = attrs.get("type")
                    && t != "application/x-fmu-sharedlibrary"
                {
                    return Err(SspError::at(
                        file,
                        line,
                        format!(
                            "component type '{t}': only FMUs (application/x-fmu-sharedlibrary) are supported"
                        ),
                    ));
                }
                if let Some(i) = attrs.get("implementation")
                    && !matches!(i.as_str(), "any" | "CoSimulation")
                {
                    return Err(SspError::at(
                        file,
                        line,
                        format!("component implementation '{i}': only CoSimulation is supported"),
                    ));
                }
                let cname = required(&attrs, "name", "<ssd:Component>", file, line)?;
                if cname.is_empty()
                    || !cname
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
                {
                    return Err(SspError::at(
                        file,
                        line,
                        format!(
                            "component name '{cname}': the master's instance names use letters, digits, '_' or '-' (no '.', which separates instance and variable)"
                        ),
                    ));
                }
                if system.components.iter().any(|c| c.name == cname) {
                    return Err(SspError::at(
                        file,
                        line,
                        format!("component name '{cname}' is used twice"),
                    ));
                }
                system.components.push(Component {
                    name: cname,
                    source: required(&attrs, "source", "<ssd:Component>", file, line)?,
                    line,
                    ..Component::default()
                });
            }
            ("ParameterBindings", "ParameterBinding") if !in_component => {
                return Err(SspError::at(
                    file,
                    line,
                    "parameter bindings of the system itself are not supported: bind the values on its components",
                ));
            }
            ("ParameterBindings", "ParameterBinding") => {
                if let Some(t) = attrs.get("type")
                    && t != "application/x-ssp-parameter-set"
                {
                    return Err(SspError::at(
                        file,
                        line,
                        format!(
                            "parameter binding type '{t}': only SSV parameter sets are supported"
                        ),
                    ));
                }
                if attrs.get("sourceBase").is_some_and(|b| b != "SSD") {
                    return Err(SspError::at(
                        file,
                        line,
                        "parameter binding sourceBase=\"component\": only sources relative to the SSD are supported",
                    ));
                }
                let prefix = attrs.get("prefix").cloned().unwrap_or_default();
                let mut values = BTreeMap::new();
                if let Some(source) = attrs.get("source") {
                    let (ssv_file, ssv_text) =
                        ssv(source).map_err(|m| SspError::at(file, line, m))?;
                    values = parse_parameter_set(&ssv_text, &ssv_file)?;
                }
                binding = Some((prefix, values));
            }
            ("ParameterBinding", "ParameterMapping") => {
                return Err(SspError::at(
                    file,
                    line,
                    "parameter mappings (.ssm) are not supported: give the values under the FMU's own variable names",
                ));
            }
            ("Parameters", "Parameter") if in_component => {
                parameter = Some((
                    required(&attrs, "name", "<ssv:Parameter>", file, line)?,
                    line,
                ));
            }
            ("Parameter", ty) if in_component && ty != "Annotations" => {
                let (pname, _) = parameter.clone().unwrap_or_default();
                let value = parameter_value(ty, &attrs, file, line)?;
                if let Some((_, values)) = binding.as_mut() {
                    values.insert(pname, value);
                }
            }
            ("Annotation", "StepSizeHint") if in_component => {
                let hint = number(&attrs, "value", "osp:StepSizeHint", file, line)?;
                if let Some(c) = system.components.last_mut() {
                    c.step_hint = hint;
                }
            }
            ("Connections", "Connection") => {
                let end = |key: &str| {
                    attrs.get(key).cloned().ok_or_else(|| {
                        SspError::at(
                            file,
                            line,
                            format!("connection without '{key}': connections to the system's own connectors are not supported"),
                        )
                    })
                };
                system.connections.push(Connection {
                    start_element: end("startElement")?,
                    start_connector: required(
                        &attrs,
                        "startConnector",
                        "<ssd:Connection>",
                        file,
                        line,
                    )?,
                    end_element: end("endElement")?,
                    end_connector: required(
                        &attrs,
                        "endConnector",
                        "<ssd:Connection>",
                        file,
                        line,
                    )?,
                    line,
                });
            }
            (
                "Connection",
                t @ ("LinearTransformation"
                | "BooleanMappingTransformation"
                | "IntegerMappingTransformation"
                | "EnumerationMappingTransformation"),
            ) => {
                return Err(SspError::at(
                    file,
                    line,
                    format!("<ssc:{t}> on a connection: transformations are not supported"),
                ));
            }
            ("SystemStructureDescription", "DefaultExperiment") => {
                system.start_time =
                    number(&attrs, "startTime", "DefaultExperiment", file, line)?.unwrap_or(0.0);
                system.stop_time = number(&attrs, "stopTime", "DefaultExperiment", file, line)?;
            }
            ("Algorithm", "FixedStepAlgorithm") => {
                system.step = number(&attrs, "baseStepSize", "osp:FixedStepAlgorithm", file, line)?;
            }
            _ => {}
        }
        // `<ssd:ParameterBinding source="..."/>` has no end tag to commit it at.
        if empty && name == "ParameterBinding" {
            commit(&mut binding, &mut system);
        }
    }
    if !seen_root {
        return Err(SspError::at(
            file,
            1,
            "no <ssd:SystemStructureDescription> element",
        ));
    }
    if systems != 1 {
        return Err(SspError::at(
            file,
            1,
            format!("{systems} <ssd:System> elements (an SSD has exactly one)"),
        ));
    }
    Ok(system)
}

/// Adds the values of the parameter binding just read to the current component.
fn commit(binding: &mut Option<(String, BTreeMap<String, Value>)>, system: &mut System) {
    if let (Some((prefix, values)), Some(c)) = (binding.take(), system.components.last_mut()) {
        for (k, v) in values {
            c.parameters.insert(format!("{prefix}{k}"), v);
        }
    }
}

/// A `<ssv:Real value=...>` (Integer, Boolean, String, Enumeration) element's value.
fn parameter_value(
    ty: &str,
    attrs: &BTreeMap<String, String>,
    file: &str,
    line: usize,
) -> Result<Value, SspError> {
    let raw = required(attrs, "value", &format!("<ssv:{ty}>"), file, line)?;
    let bad = |what: &str| SspError::at(file, line, format!("<ssv:{ty} value=\"{raw}\">: {what}"));
    Ok(match ty {
        "Real" => match raw.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Value::Real(x),
            _ => return Err(bad("not a finite number")),
        },
        "Integer" => Value::Int(
            raw.trim()
                .parse::<i32>()
                .map_err(|_| bad("not an Integer (32 bits)"))?
                .into(),
        ),
        "Boolean" => match raw.trim() {
            "true" | "1" => Value::Bool(true),
            "false" | "0" => Value::Bool(false),
            _ => return Err(bad("not true or false")),
        },
        "String" | "Enumeration" => Value::Str(raw),
        other => {
            return Err(SspError::at(
                file,
                line,
                format!(
                    "parameter type <ssv:{other}> is not supported (Real, Integer, Boolean, String, Enumeration)"
                ),
            ));
        }
    })
}

/// Parses an `.ssv` file: its parameters by name.
///
/// # Errors
/// Malformed XML, a missing attribute or a bad value, with the line.
pub fn parse_parameter_set(text: &str, file: &str) -> Result<BTreeMap<String, Value>, SspError> {
    let mut tags = Tags::new(text, file);
    let mut values = BTreeMap::new();
    let mut parameter: Option<String> = None;
    let mut root = false;
    while let Some(tag) = tags.next()? {
        let (name, parent, attrs, line) = match tag {
            Tag::Close(name) => {
                if name == "Parameter" {
                    parameter = None;
                }
                continue;
            }
            Tag::Open {
                name,
                parent,
                attrs,
                line,
                ..
            } => (name, parent, attrs, line),
        };
        if !root {
            if name != "ParameterSet" {
                return Err(SspError::at(
                    file,
                    line,
                    format!("the root element is <{name}>, not <ssv:ParameterSet>"),
                ));
            }
            root = true;
        }
        match (parent.as_str(), name.as_str()) {
            ("Parameters", "Parameter") => {
                parameter = Some(required(&attrs, "name", "<ssv:Parameter>", file, line)?);
            }
            ("Parameter", ty) if ty != "Annotations" => {
                if let Some(p) = &parameter {
                    values.insert(p.clone(), parameter_value(ty, &attrs, file, line)?);
                }
            }
            _ => {}
        }
    }
    if !root {
        return Err(SspError::at(file, 1, "no <ssv:ParameterSet> element"));
    }
    Ok(values)
}

/// `s` as a TOML basic string on one line (valid as a key too): `"` and `\` escaped, control
/// characters as `\uXXXX`.
fn toml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// `s` fit for a `#` comment: control characters (a newline would end the comment) as spaces.
fn comment_text(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// A URI reference's path with its `%XX` escapes decoded (an SSP `source` is an `xs:anyURI`);
/// malformed escapes stay as they are.
fn percent_decoded(s: &str) -> String {
    let b = s.as_bytes();
    let hex = |c: u8| char::from(c).to_digit(16);
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match (
            b[i],
            b.get(i + 1).copied().and_then(hex),
            b.get(i + 2).copied().and_then(hex),
        ) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (c, _, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn toml_value(v: &Value) -> String {
    match v {
        Value::Bool(b) => b.to_string(),
        Value::Int(i) => i.to_string(),
        Value::Real(x) => {
            let t = real_text(*x);
            if t.contains(['.', 'e', 'E']) {
                t
            } else {
                format!("{t}.0")
            }
        }
        Value::Str(s) => toml_string(s),
    }
}

impl System {
    /// The scenario that runs this system (written into folder `out`, so the FMU paths are
    /// relative to it). `step` and `stop_time` override the file's.
    ///
    /// # Errors
    /// No step or stop time, a step-size hint that is not a whole multiple of the step, a
    /// component source outside the system's folder, a connection naming an unknown component.
    pub fn to_scenario(
        &self,
        out: &Path,
        step: Option<f64>,
        stop_time: Option<f64>,
    ) -> Result<String, SspError> {
        let err = |line: usize, m: String| SspError::at(&self.file, line, m);
        let h = step.or(self.step).ok_or_else(|| {
            err(1, "no communication step: the SSD has no osp:FixedStepAlgorithm baseStepSize annotation in its DefaultExperiment; give --step".into())
        })?;
        let stop = stop_time.or(self.stop_time).ok_or_else(|| {
            err(
                1,
                "no stop time: the SSD's DefaultExperiment has no stopTime; give --stop-time"
                    .into(),
            )
        })?;
        if !(h.is_finite() && h > 0.0) {
            return Err(err(
                1,
                format!("communication step {h} s: need a finite step > 0"),
            ));
        }
        if !(stop.is_finite() && stop > self.start_time) {
            return Err(err(
                1,
                format!(
                    "stop time {stop} s: need a finite time after the start time {} s",
                    self.start_time
                ),
            ));
        }
        let mut t = String::new();
        let _ = writeln!(
            t,
            "# Translated by `orchestrator run` from {} (SSP system '{}').\n# Each section's comment gives its line in the SSD.\n",
            comment_text(&self.file),
            comment_text(&self.name)
        );
        let _ = writeln!(
            t,
            "[run]\nstart_time = {}\nstop_time = {}\nstep = {}\nalgorithm = \"jacobi\"\n",
            toml_value(&Value::Real(self.start_time)),
            toml_value(&Value::Real(stop)),
            toml_value(&Value::Real(h))
        );
        let mut sources: Vec<(String, String)> = Vec::new();
        for c in &self.components {
            if sources.iter().any(|(s, _)| s == &c.source) {
                continue;
            }
            let decoded = percent_decoded(&c.source);
            let Some(rel) =
                fmi2_host::safe_entry_path(&decoded).filter(|r| !r.as_os_str().is_empty())
            else {
                return Err(err(
                    c.line,
                    format!(
                        "component '{}': source '{}' is not a path inside the system's folder",
                        c.name, c.source
                    ),
                ));
            };
            let stem = rel
                .file_stem()
                .map_or_else(|| "fmu".to_string(), |s| s.to_string_lossy().into_owned());
            let mut name = stem.clone();
            let mut k = 2;
            while sources.iter().any(|(_, n)| n == &name) {
                name = format!("{stem}_{k}");
                k += 1;
            }
            let path = self.base.join(&rel);
            let shown = path
                .strip_prefix(out)
                .map_or_else(|_| path.display().to_string(), |p| p.display().to_string());
            let _ = writeln!(
                t,
                "[[fmu]]\nname = {}\npath = {}\n",
                toml_string(&name),
                toml_string(&shown)
            );
            sources.push((c.source.clone(), name));
        }
        for c in &self.components {
            let fmu = &sources
                .iter()
                .find(|(s, _)| s == &c.source)
                .map(|(_, n)| n.clone())
                .unwrap_or_default();
            let decimation = match c.step_hint {
                None => 1,
                Some(hint) => {
                    let k = hint / h;
                    if !(k.round() >= 1.0 && (k - k.round()).abs() < 1e-9 && k <= 1e6) {
                        return Err(err(
                            c.line,
                            format!(
                                "component '{}': osp:StepSizeHint {hint} s is not a whole multiple of the step {h} s",
                                c.name
                            ),
                        ));
                    }
                    k.round() as u64
                }
            };
            let _ = writeln!(
                t,
                "[[instance]]  # line {}\nname = {}\nfmu = {}\ndecimation = {decimation}",
                c.line,
                toml_string(&c.name),
                toml_string(fmu)
            );
            let params: Vec<String> = c
                .parameters
                .iter()
                .map(|(k, v)| format!("{} = {}", toml_string(k), toml_value(v)))
                .collect();
            let _ = writeln!(t, "parameters = {{ {} }}\n", params.join(", "));
        }
        for c in &self.connections {
            for e in [&c.start_element, &c.end_element] {
                if !self.components.iter().any(|k| &k.name == e) {
                    return Err(err(
                        c.line,
                        format!("connection names component '{e}', which the system does not have"),
                    ));
                }
            }
            let _ = writeln!(
                t,
                "[[connection]]  # line {}\nfrom = {}\nto = {}\n",
                c.line,
                toml_string(&format!("{}.{}", c.start_element, c.start_connector)),
                toml_string(&format!("{}.{}", c.end_element, c.end_connector))
            );
        }
        Ok(t)
    }
}
