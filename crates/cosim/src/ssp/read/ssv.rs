//! Parsing an SSV (`.ssv` parameter set, or one inline in an SSD): parameter values by name.

use super::SspError;
use super::xml::{Tag, Tags, required};
use crate::scenario::Value;
use std::collections::BTreeMap;

/// A `<ssv:Real value=...>` (Integer, Boolean, String, Enumeration) element's value.
pub(super) fn parameter_value(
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
