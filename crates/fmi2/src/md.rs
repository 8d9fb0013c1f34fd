//! `modelDescription.xml` writer and the GUID of a variable table.
//!
//! The XML is written by hand (element order fixed by the FMI 2.0 XSD: CoSimulation,
//! UnitDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure), with
//! proper escaping, in UTF-8, deterministic byte for byte so the committed copy can be diffed.

use crate::table::{Causality, Initial, ScalarType, Start, VarTable};
use std::fmt::Write as _;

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

/// Escapes text for an XML attribute value.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 => out.push(' '),
            c => out.push(c),
        }
    }
    out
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

/// The XML of `table` with the given `guid` attribute.
fn render(t: &VarTable, guid: &str) -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" version="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        xml_escape(&t.model_name),
        guid,
        xml_escape(&t.description),
        xml_escape(&t.version),
        GENERATION_TOOL
    );
    let state = if t.can_get_and_set_fmu_state {
        "true"
    } else {
        "false"
    };
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="{state}" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#,
        xml_escape(&t.model_identifier)
    );
    // Only the units in use are written.
    let used: Vec<&crate::table::UnitDef> = t
        .units
        .iter()
        .filter(|u| t.variables.iter().any(|v| v.unit == Some(u.name)))
        .collect();
    if !used.is_empty() {
        let _ = writeln!(x, "  <UnitDefinitions>");
        const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
        for u in used {
            let _ = writeln!(x, r#"    <Unit name="{}">"#, xml_escape(u.name));
            let mut base = String::from("      <BaseUnit");
            for (name, e) in BASE.iter().zip(u.base) {
                if e != 0 {
                    let _ = write!(base, r#" {name}="{e}""#);
                }
            }
            base.push_str("/>");
            let _ = writeln!(x, "{base}");
            for (name, factor, offset) in &u.display {
                if *offset == 0.0 {
                    let _ = writeln!(
                        x,
                        r#"      <DisplayUnit name="{}" factor="{}"/>"#,
                        xml_escape(name),
                        fmt_real(*factor)
                    );
                } else {
                    let _ = writeln!(
                        x,
                        r#"      <DisplayUnit name="{}" factor="{}" offset="{}"/>"#,
                        xml_escape(name),
                        fmt_real(*factor),
                        fmt_real(*offset)
                    );
                }
            }
            let _ = writeln!(x, "    </Unit>");
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }
    if !t.log_categories.is_empty() {
        let _ = writeln!(x, "  <LogCategories>");
        for c in &t.log_categories {
            let _ = writeln!(
                x,
                r#"    <Category name="{}" description="{}"/>"#,
                xml_escape(c.name),
                xml_escape(c.description)
            );
        }
        let _ = writeln!(x, "  </LogCategories>");
    }
    if let Some(de) = t.default_experiment {
        let tol = de
            .tolerance
            .map(|v| format!(r#" tolerance="{}""#, fmt_real(v)))
            .unwrap_or_default();
        let _ = writeln!(
            x,
            r#"  <DefaultExperiment startTime="{}" stopTime="{}"{tol} stepSize="{}"/>"#,
            fmt_real(de.start_time),
            fmt_real(de.stop_time),
            fmt_real(de.step_size)
        );
    }
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in t.variables.iter().enumerate() {
        let _ = writeln!(x, "    <!-- index {} -->", i + 1);
        let mut line = format!(
            r#"    <ScalarVariable name="{}" valueReference="{}""#,
            xml_escape(&v.name),
            v.vr
        );
        if !v.description.is_empty() {
            let _ = write!(line, r#" description="{}""#, xml_escape(&v.description));
        }
        let _ = write!(
            line,
            r#" causality="{}" variability="{}""#,
            v.causality.xml_name(),
            v.variability.xml_name()
        );
        if let Some(init) = v.initial {
            let _ = write!(line, r#" initial="{}""#, init.xml_name());
        }
        line.push('>');
        let _ = writeln!(x, "{line}");
        let mut ty = format!("      <{}", v.ty.xml_name());
        if let Some(u) = v.unit {
            let _ = write!(ty, r#" unit="{}""#, xml_escape(u));
        }
        if let Some(u) = v.display_unit {
            let _ = write!(ty, r#" displayUnit="{}""#, xml_escape(u));
        }
        if matches!(v.ty, ScalarType::Real | ScalarType::Integer) {
            let int = v.ty == ScalarType::Integer;
            let f = |val: f64| {
                if int {
                    format!("{}", val as i64)
                } else {
                    fmt_real(val)
                }
            };
            if let Some(m) = v.min {
                let _ = write!(ty, r#" min="{}""#, f(m));
            }
            if let Some(m) = v.max {
                let _ = write!(ty, r#" max="{}""#, f(m));
            }
        }
        match &v.start {
            Some(Start::Real(s)) => {
                let _ = write!(ty, r#" start="{}""#, fmt_real(*s));
            }
            Some(Start::Integer(s)) => {
                let _ = write!(ty, r#" start="{s}""#);
            }
            Some(Start::Boolean(s)) => {
                let _ = write!(ty, r#" start="{s}""#);
            }
            Some(Start::String(s)) => {
                let _ = write!(ty, r#" start="{}""#, xml_escape(s));
            }
            None => {}
        }
        ty.push_str("/>");
        let _ = writeln!(x, "{ty}");
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    // ModelStructure refers to 1-based indices into ModelVariables.
    let index_of_vr = |vr: u32| t.variables.iter().position(|v| v.vr == vr).map(|p| p + 1);
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<(usize, &crate::table::VarSpec)> = t
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(x, "    <Outputs>");
        for (idx, v) in &outputs {
            match &v.dependencies {
                Some(deps) => {
                    let mut d: Vec<usize> = deps.iter().filter_map(|vr| index_of_vr(*vr)).collect();
                    d.sort_unstable();
                    let d: Vec<String> = d.iter().map(|i| i.to_string()).collect();
                    let _ = writeln!(
                        x,
                        r#"      <Unknown index="{idx}" dependencies="{}"/>"#,
                        d.join(" ")
                    );
                }
                None => {
                    let _ = writeln!(x, r#"      <Unknown index="{idx}"/>"#);
                }
            }
        }
        let _ = writeln!(x, "    </Outputs>");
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
        let _ = writeln!(x, "    <InitialUnknowns>");
        for idx in initial_unknowns {
            let _ = writeln!(x, r#"      <Unknown index="{idx}"/>"#);
        }
        let _ = writeln!(x, "    </InitialUnknowns>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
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
