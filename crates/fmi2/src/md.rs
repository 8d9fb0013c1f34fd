//! `modelDescription.xml` writer and the GUID of a variable table.
//!
//! The XML is written with quick-xml's writer (element order fixed by the FMI 2.0 XSD:
//! CoSimulation, UnitDefinitions, LogCategories, DefaultExperiment, ModelVariables,
//! ModelStructure), every attribute value escaped by quick-xml, in UTF-8, deterministic byte for
//! byte so the committed copy can be diffed.

use crate::table::{Causality, Initial, ScalarType, Start, VarTable};
use crate::xml::XmlWriter as Xml;
use quick_xml::events::{BytesStart, BytesText, Event};
use std::borrow::Cow;

/// Name written into `generationTool`.
pub const GENERATION_TOOL: &str = "fowf-fmu fmi2 (Rust)";

/// A model description ready to be written: the table plus its GUID.
#[derive(Debug, Clone)]
pub struct ModelDescription<'a> {
    /// The variable table.
    pub table: &'a VarTable,
    /// `{UUID}` derived from the table.
    pub guid: String,
}

impl<'a> ModelDescription<'a> {
    /// Wraps a table and computes its GUID.
    pub fn new(table: &'a VarTable) -> Self {
        Self {
            table,
            guid: guid_of(table),
        }
    }
}

/// The GUID of a table: a name-based UUID (version 5, SHA-1) over the table's
/// `modelDescription.xml` as [`write_model_description`] writes it, with an empty `guid`
/// attribute. The XML is deterministic byte for byte and carries every attribute of the table,
/// so an XML and a binary from different tables can never be mixed up silently.
pub fn guid_of(table: &VarTable) -> String {
    let canonical = render(table, "");
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_URL, canonical.as_bytes());
    format!("{{{}}}", id.hyphenated())
}

/// Formats an f64 so that it round-trips exactly and reads naturally (`14`, `0.5`, `1e-06`).
pub fn fmt_real(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x:?}")
    }
}

/// Writes the complete `modelDescription.xml` for a table.
///
/// `generation_date` is omitted on purpose: the file must not change unless the table does.
pub fn write_model_description(table: &VarTable) -> String {
    render(table, &guid_of(table))
}

/// `<name>` with `attributes`, in order. XML 1.0 cannot hold the control characters below
/// U+0020, and a parser turns a raw tab or line break in an attribute into a space anyway:
/// they are written as spaces.
fn element<'a>(name: &'a str, attributes: &[(&str, &str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (key, value) in attributes {
        let value: Cow<'_, str> = if value.chars().any(|c| (c as u32) < 0x20) {
            value
                .chars()
                .map(|c| if (c as u32) < 0x20 { ' ' } else { c })
                .collect::<String>()
                .into()
        } else {
            Cow::Borrowed(value)
        };
        e.push_attribute((*key, value.as_ref()));
    }
    e
}

/// The XML of `table` with the given `guid` attribute.
fn render(t: &VarTable, guid: &str) -> String {
    let mut x = Xml::new();
    x.start(element(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", &t.model_name),
            ("guid", guid),
            ("description", &t.description),
            ("version", &t.version),
            ("generationTool", GENERATION_TOOL),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ],
    ));
    let state = if t.can_get_and_set_fmu_state {
        "true"
    } else {
        "false"
    };
    x.empty(element(
        "CoSimulation",
        &[
            ("modelIdentifier", &t.model_identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", state),
            ("canSerializeFMUstate", "false"),
            ("providesDirectionalDerivative", "false"),
        ],
    ));
    // Only the units in use are written.
    let used: Vec<&crate::table::UnitDef> = t
        .units
        .iter()
        .filter(|u| t.variables.iter().any(|v| v.unit == Some(u.name)))
        .collect();
    if !used.is_empty() {
        x.start(element("UnitDefinitions", &[]));
        const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
        for u in used {
            x.start(element("Unit", &[("name", u.name)]));
            let exponents: Vec<(&str, String)> = BASE
                .iter()
                .zip(u.base)
                .filter(|(_, e)| *e != 0)
                .map(|(name, e)| (*name, e.to_string()))
                .collect();
            let exponents: Vec<(&str, &str)> =
                exponents.iter().map(|(n, e)| (*n, e.as_str())).collect();
            x.empty(element("BaseUnit", &exponents));
            for (name, factor, offset) in &u.display {
                let (factor, offset_text) = (fmt_real(*factor), fmt_real(*offset));
                let mut attributes = vec![("name", *name), ("factor", factor.as_str())];
                if *offset != 0.0 {
                    attributes.push(("offset", offset_text.as_str()));
                }
                x.empty(element("DisplayUnit", &attributes));
            }
            x.end("Unit");
        }
        x.end("UnitDefinitions");
    }
    if !t.log_categories.is_empty() {
        x.start(element("LogCategories", &[]));
        for c in &t.log_categories {
            x.empty(element(
                "Category",
                &[("name", c.name), ("description", c.description)],
            ));
        }
        x.end("LogCategories");
    }
    if let Some(de) = t.default_experiment {
        let (start, stop, step) = (
            fmt_real(de.start_time),
            fmt_real(de.stop_time),
            fmt_real(de.step_size),
        );
        let tolerance = de.tolerance.map(fmt_real);
        let mut attributes = vec![("startTime", start.as_str()), ("stopTime", stop.as_str())];
        if let Some(tol) = &tolerance {
            attributes.push(("tolerance", tol));
        }
        attributes.push(("stepSize", &step));
        x.empty(element("DefaultExperiment", &attributes));
    }
    x.start(element("ModelVariables", &[]));
    for (i, v) in t.variables.iter().enumerate() {
        x.event(Event::Comment(BytesText::new(&format!(
            " index {} ",
            i + 1
        ))));
        let vr = v.vr.to_string();
        let mut attributes = vec![("name", v.name.as_str()), ("valueReference", &vr)];
        if !v.description.is_empty() {
            attributes.push(("description", &v.description));
        }
        attributes.push(("causality", v.causality.xml_name()));
        attributes.push(("variability", v.variability.xml_name()));
        if let Some(init) = v.initial {
            attributes.push(("initial", init.xml_name()));
        }
        x.start(element("ScalarVariable", &attributes));
        let number = |val: f64| {
            if v.ty == ScalarType::Integer {
                format!("{}", val as i64)
            } else {
                fmt_real(val)
            }
        };
        let ranged = matches!(v.ty, ScalarType::Real | ScalarType::Integer);
        let min = v.min.filter(|_| ranged).map(number);
        let max = v.max.filter(|_| ranged).map(number);
        let start = match &v.start {
            Some(Start::Real(s)) => Some(fmt_real(*s)),
            Some(Start::Integer(s)) => Some(s.to_string()),
            Some(Start::Boolean(s)) => Some(s.to_string()),
            Some(Start::String(s)) => Some(s.clone()),
            None => None,
        };
        let mut attributes = Vec::new();
        let optional = [
            ("unit", v.unit),
            ("displayUnit", v.display_unit),
            ("min", min.as_deref()),
            ("max", max.as_deref()),
            ("start", start.as_deref()),
        ];
        for (key, value) in optional {
            if let Some(value) = value {
                attributes.push((key, value));
            }
        }
        x.empty(element(v.ty.xml_name(), &attributes));
        x.end("ScalarVariable");
    }
    x.end("ModelVariables");
    // ModelStructure refers to 1-based indices into ModelVariables.
    let index_of_vr = |vr: u32| t.variables.iter().position(|v| v.vr == vr).map(|p| p + 1);
    x.start(element("ModelStructure", &[]));
    let outputs: Vec<(usize, &crate::table::VarSpec)> = t
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !outputs.is_empty() {
        x.start(element("Outputs", &[]));
        for (idx, v) in &outputs {
            let idx = idx.to_string();
            match &v.dependencies {
                Some(deps) => {
                    let mut d: Vec<usize> = deps.iter().filter_map(|vr| index_of_vr(*vr)).collect();
                    d.sort_unstable();
                    let d: Vec<String> = d.iter().map(|i| i.to_string()).collect();
                    x.empty(element(
                        "Unknown",
                        &[("index", &idx), ("dependencies", &d.join(" "))],
                    ));
                }
                None => x.empty(element("Unknown", &[("index", &idx)])),
            }
        }
        x.end("Outputs");
    }
    // InitialUnknowns: outputs with initial approx/calculated and all calculated parameters,
    // in ascending index order. Dependencies omitted: they may depend on every known.
    let initial_unknowns: Vec<usize> = t
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| i + 1)
        .collect();
    if !initial_unknowns.is_empty() {
        x.start(element("InitialUnknowns", &[]));
        for idx in initial_unknowns {
            x.empty(element("Unknown", &[("index", &idx.to_string())]));
        }
        x.end("InitialUnknowns");
    }
    x.end("ModelStructure");
    x.end("fmiModelDescription");
    x.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::*;

    fn table() -> VarTable {
        VarTable {
            model_name: "lag".into(),
            model_identifier: "lag".into(),
            description: "first-order lag & <test>".into(),
            version: "1".into(),
            variables: vec![
                VarSpec::real("u", 1, Causality::Input, Variability::Continuous).start_real(1.0),
                VarSpec::real("y", 2, Causality::Output, Variability::Continuous)
                    .unit("m", None)
                    .depends_on(vec![]),
                VarSpec::real("tau", 3, Causality::Parameter, Variability::Fixed)
                    .start_real(0.5)
                    .unit("s", None),
            ],
            units: standard_units(),
            log_categories: standard_log_categories(),
            default_experiment: Some(DefaultExperiment {
                start_time: 0.0,
                stop_time: 5.0,
                step_size: 0.01,
                tolerance: None,
            }),
            can_get_and_set_fmu_state: false,
        }
    }

    #[test]
    fn guid_is_stable_and_sensitive_to_the_table() {
        let t = table();
        let g = guid_of(&t);
        assert_eq!(g, guid_of(&t.clone()));
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        let mut t2 = t.clone();
        t2.variables[2].start = Some(Start::Real(0.6));
        assert_ne!(g, guid_of(&t2));
    }

    #[test]
    fn xml_escapes_and_indexes() {
        let t = table();
        assert!(t.check().is_ok());
        let x = write_model_description(&t);
        assert!(x.contains("first-order lag &amp; &lt;test&gt;"));
        assert!(x.contains(r#"<Unknown index="2" dependencies=""/>"#));
        assert!(x.contains(r#"<Unit name="m">"#));
        assert!(
            !x.contains(r#"<Unit name="N">"#),
            "unused units are not written"
        );
        assert!(x.contains(r#"stepSize="0.01""#));
    }

    #[test]
    fn attributes_are_escaped_by_quick_xml_and_control_characters_become_spaces() {
        let mut t = table();
        t.description = "a\tb\r\nc\u{1}\"'<>&".into();
        t.variables.push(VarSpec {
            ty: ScalarType::String,
            start: Some(Start::String("x\ty".into())),
            ..VarSpec::real("s", 4, Causality::Parameter, Variability::Fixed)
        });
        let x = write_model_description(&t);
        assert!(
            x.contains(r#" description="a b  c &quot;&apos;&lt;&gt;&amp;" "#),
            "{x}"
        );
        assert!(x.contains(r#"<String start="x y"/>"#), "{x}");
        assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
        assert!(x.ends_with("  </ModelStructure>\n</fmiModelDescription>\n"));
    }

    #[test]
    fn check_rejects_bad_tables() {
        let mut t = table();
        t.variables.push(VarSpec::real(
            "u",
            1,
            Causality::Input,
            Variability::Continuous,
        ));
        let p = t.check().unwrap_err();
        assert!(p.iter().any(|m| m.contains("duplicate variable name")));
        assert!(p.iter().any(|m| m.contains("duplicate value reference")));
        assert!(p.iter().any(|m| m.contains("start value is required")));
    }
}
