//! Parsing an SSD (`SystemStructure.ssd`): the system, its components with their parameter
//! bindings and step-size hints, its connections and its default experiment.

use super::ssv::{parameter_value, parse_parameter_set};
use super::xml::{Tag, Tags, number, required};
use super::{Component, Connection, SspError, System};
use crate::scenario::Value;
use std::collections::BTreeMap;

/// Reads an `.ssv` file or an inline `ParameterValues` source: `(file name, text)`.
pub type SsvSource<'a> = &'a dyn Fn(&str) -> Result<(String, String), SsvError>;

/// Why an [`SsvSource`] could not give a parameter source (reported at the binding's line).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SsvError {
    /// What is wrong, naming the source.
    pub message: String,
}

impl SsvError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        SsvError {
            message: message.into(),
        }
    }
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
                        ssv(source).map_err(|e| SspError::at(file, line, e.message))?;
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
