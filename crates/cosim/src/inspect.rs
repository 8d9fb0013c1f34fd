//! `orchestrator inspect`: an FMU's model description as a table or as JSON: every variable with
//! its value reference, type (and declared type), causality, variability, `initial` (the
//! attribute, or the FMI 2.0 default for the causality and variability), unit (its own or its
//! declared type's), start value of any type, min and max (its own or its declared type's),
//! enumeration items and description; the Co-Simulation capabilities and the default experiment.

use fmi2_host::{ModelDescription, ScalarVariable, VariableType};
use serde::Serialize;

/// One variable, every attribute resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableRow {
    /// Name.
    pub name: String,
    /// Value reference.
    pub value_reference: u32,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    #[serde(rename = "type")]
    pub ty: &'static str,
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// Causality.
    pub causality: &'static str,
    /// Variability.
    pub variability: &'static str,
    /// `initial`, or the default the standard gives (`initial_is_default`).
    pub initial: Option<&'static str>,
    /// Whether `initial` is the standard's default (the attribute is absent).
    pub initial_is_default: bool,
    /// Unit (Real).
    pub unit: Option<String>,
    /// Start value, as written (Booleans `true`/`false`).
    pub start: Option<String>,
    /// Min.
    pub min: Option<f64>,
    /// Max.
    pub max: Option<f64>,
    /// Enumeration items `(name, value)`.
    pub items: Vec<(String, i32)>,
    /// Description.
    pub description: Option<String>,
}

impl VariableRow {
    /// The row of `v` in `md`.
    pub fn of(md: &ModelDescription, v: &ScalarVariable) -> Self {
        let declared_type = v.ty.declared_type().map(str::to_string);
        let start = match &v.ty {
            VariableType::Real { start, .. } => start.map(|x| format!("{x}")),
            VariableType::Integer { start, .. } | VariableType::Enumeration { start, .. } => {
                start.map(|x| x.to_string())
            }
            VariableType::Boolean { start, .. } => start.map(|b| b.to_string()),
            VariableType::String { start, .. } => start.clone(),
        };
        let (min, max) = md.range_of(v);
        Self {
            name: v.name.clone(),
            value_reference: v.value_reference,
            ty: v.ty.name(),
            declared_type,
            causality: v.causality.xml_name(),
            variability: v.variability.xml_name(),
            initial: v.effective_initial().map(|i| i.xml_name()),
            initial_is_default: v.initial.is_none(),
            unit: md.unit_of(v).map(str::to_string),
            start,
            min,
            max,
            items: md
                .items_of(v)
                .iter()
                .map(|i| (i.name.clone(), i.value))
                .collect(),
            description: v.description.clone(),
        }
    }
}

/// The whole description, as `--json` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct Inspection {
    /// The FMU file.
    pub fmu: String,
    /// `modelName`.
    pub model_name: String,
    /// `fmiVersion`.
    pub fmi_version: String,
    /// `guid`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// Co-Simulation capabilities (`None`: not a Co-Simulation FMU).
    pub co_simulation: Option<CoSimulationRow>,
    /// Default experiment: start, stop, step, tolerance (each when given).
    pub default_experiment: Option<ExperimentRow>,
    /// Every variable in document order.
    pub variables: Vec<VariableRow>,
}

/// The Co-Simulation capabilities a master needs.
#[derive(Debug, Clone, Serialize)]
pub struct CoSimulationRow {
    /// `modelIdentifier`.
    pub model_identifier: String,
    /// `canHandleVariableCommunicationStepSize`.
    pub variable_step: bool,
    /// `canGetAndSetFMUstate`.
    pub fmu_state: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub once_per_process: bool,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentRow {
    /// `startTime` \[s].
    pub start_time: Option<f64>,
    /// `stopTime` \[s].
    pub stop_time: Option<f64>,
    /// `stepSize` \[s].
    pub step_size: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
}

impl Inspection {
    /// Of the FMU at `path` with description `md`.
    pub fn of(path: &std::path::Path, md: &ModelDescription) -> Self {
        Self {
            fmu: path.display().to_string(),
            model_name: md.model_name.clone(),
            fmi_version: md.fmi_version.clone(),
            guid: md.guid.clone(),
            description: md.description.clone(),
            generation_tool: md.generation_tool.clone(),
            co_simulation: md.co_simulation.as_ref().map(|cs| CoSimulationRow {
                model_identifier: cs.model_identifier.clone(),
                variable_step: cs.can_handle_variable_communication_step_size,
                fmu_state: cs.can_get_and_set_fmu_state,
                once_per_process: cs.can_be_instantiated_only_once_per_process,
                needs_execution_tool: cs.needs_execution_tool,
            }),
            default_experiment: md.default_experiment.map(|de| ExperimentRow {
                start_time: de.start_time,
                stop_time: de.stop_time,
                step_size: de.step_size,
                tolerance: de.tolerance,
            }),
            variables: md
                .model_variables
                .iter()
                .map(|v| VariableRow::of(md, v))
                .collect(),
        }
    }

    /// The table `inspect` prints.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} (FMI {}), GUID {}",
            self.fmu, self.model_name, self.fmi_version, self.guid
        );
        if let Some(d) = &self.description {
            let _ = writeln!(s, "  {d}");
        }
        if let Some(t) = &self.generation_tool {
            let _ = writeln!(s, "  generated by {t}");
        }
        match &self.co_simulation {
            Some(cs) => {
                let _ = writeln!(
                    s,
                    "  Co-Simulation: modelIdentifier {}, variable step {}, FMU state {}, once per process {}, needs execution tool {}",
                    cs.model_identifier,
                    cs.variable_step,
                    cs.fmu_state,
                    cs.once_per_process,
                    cs.needs_execution_tool
                );
            }
            None => {
                let _ = writeln!(s, "  no Co-Simulation interface");
            }
        }
        if let Some(de) = &self.default_experiment {
            let part =
                |label: &str, v: Option<f64>, unit: &str| v.map(|x| format!("{label} {x}{unit}"));
            let parts: Vec<String> = [
                part("start", de.start_time, " s"),
                part("stop", de.stop_time, " s"),
                part("step", de.step_size, " s"),
                part("tolerance", de.tolerance, ""),
            ]
            .into_iter()
            .flatten()
            .collect();
            let _ = writeln!(s, "  default experiment: {}", parts.join(", "));
        }
        let header = [
            "variable",
            "vr",
            "type",
            "causality",
            "variability",
            "initial",
            "unit",
            "start",
            "min",
            "max",
            "items",
            "description",
        ];
        let number = |x: Option<f64>| x.map(|x| format!("{x}")).unwrap_or_default();
        let rows: Vec<[String; 12]> = self
            .variables
            .iter()
            .map(|v| {
                [
                    v.name.clone(),
                    v.value_reference.to_string(),
                    match &v.declared_type {
                        Some(d) => format!("{} ({d})", v.ty),
                        None => v.ty.to_string(),
                    },
                    v.causality.to_string(),
                    v.variability.to_string(),
                    match (v.initial, v.initial_is_default) {
                        (Some(i), true) => format!("({i})"),
                        (Some(i), false) => i.to_string(),
                        (None, _) => String::new(),
                    },
                    v.unit.clone().unwrap_or_default(),
                    v.start.clone().unwrap_or_default(),
                    number(v.min),
                    number(v.max),
                    v.items
                        .iter()
                        .map(|(n, i)| format!("{n}={i}"))
                        .collect::<Vec<_>>()
                        .join(" "),
                    v.description.clone().unwrap_or_default(),
                ]
            })
            .collect();
        // Column widths from the content (the description, last, is not padded).
        let mut width = header.map(str::len);
        for r in &rows {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |cells: &[String]| {
            let mut l = String::from(" ");
            for (i, c) in cells.iter().enumerate() {
                if i + 1 == cells.len() {
                    l.push(' ');
                    l.push_str(c);
                } else {
                    let _ = write!(l, " {c:<w$}", w = width[i]);
                }
            }
            l.trim_end().to_string()
        };
        let _ = writeln!(s, "{}", line(&header.map(str::to_string)));
        for r in &rows {
            let _ = writeln!(s, "{}", line(r));
        }
        let _ = writeln!(
            s,
            "  (initial in parentheses: absent, the FMI 2.0 default for the causality and variability)"
        );
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g" generationTool="hand">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration><Item name="off" value="1"/><Item name="run" value="3"/></Enumeration></SimpleType>
    <SimpleType name="Power"><Real unit="W" min="0"/></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.5"/>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="0" causality="output"><Real declaredType="Power"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="1" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="3"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="2" causality="input" variability="discrete" description="switch"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="3" causality="parameter" variability="fixed" initial="exact"><String start="a b"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn every_attribute_is_shown_resolved() {
        let md = ModelDescription::from_xml(XML).unwrap();
        let i = Inspection::of(std::path::Path::new("m.fmu"), &md);
        let p = &i.variables[0];
        assert_eq!((p.unit.as_deref(), p.min), (Some("W"), Some(0.0)));
        assert_eq!(
            (p.initial, p.initial_is_default),
            (Some("calculated"), true)
        );
        let mode = &i.variables[1];
        assert_eq!(mode.items, [("off".to_string(), 1), ("run".to_string(), 3)]);
        assert_eq!(
            (mode.start.as_deref(), mode.min, mode.max),
            (Some("3"), Some(1.0), Some(3.0))
        );
        assert_eq!(i.variables[2].start.as_deref(), Some("true"));
        assert_eq!(i.variables[3].start.as_deref(), Some("a b"));
        let t = i.table();
        assert!(
            t.contains("default experiment: start 0 s, stop 10 s, step 0.5 s"),
            "{t}"
        );
        assert!(
            t.contains("Enumeration (Mode)") && t.contains("off=1 run=3"),
            "{t}"
        );
        assert!(
            t.contains("Real (Power)") && t.contains("(calculated)"),
            "{t}"
        );
        assert!(t.contains("generated by hand"), "{t}");
        assert!(!t.contains("Some("), "no debug text: {t}");
        let json = serde_json::to_value(&i).unwrap();
        assert_eq!(json["variables"][1]["items"][1][0], "run");
        assert_eq!(json["variables"][0]["type"], "Real");
        assert_eq!(json["default_experiment"]["step_size"], 0.5);
    }
}
