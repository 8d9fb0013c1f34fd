//! Writing a resolved scenario as an SSP 1.0 archive or an OSP system structure.

use super::{SspError, real_text};
use crate::master::{Kind, Plan, VarRef};
use crate::scenario::{Algorithm, Value};
use fmi2::xml::XmlWriter as Xml;
use fmi2_host::{Causality, ModelDescription, ScalarVariable, VariableType};
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesStart, BytesText, Event};
use std::borrow::Cow;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Which system file [`export`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// SSP 1.0: one `.ssp` archive with `SystemStructure.ssd` and `resources/*.fmu`.
    Ssp,
    /// OSP: `OspSystemStructure.xml`, with the FMUs copied into its folder.
    Osp,
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ssp" => Ok(Format::Ssp),
            "osp" => Ok(Format::Osp),
            other => Err(format!("unknown format '{other}' (ssp or osp)")),
        }
    }
}

/// What [`export`] wrote.
#[derive(Debug, Clone)]
pub struct ExportReport {
    /// The `.ssp` or the `OspSystemStructure.xml`.
    pub path: PathBuf,
    /// Components (instances).
    pub components: usize,
    /// Connections.
    pub connections: usize,
    /// Parameter and start values.
    pub parameters: usize,
    /// What the other tool will do differently (printed by the CLI).
    pub warnings: Vec<String>,
}

/// Writes the system of `plan` as `format` to `out`.
///
/// # Errors
/// A scenario part the format cannot hold (events, input files, converting connections), with
/// its line; an FMU that cannot be read; an output that cannot be written.
pub fn export(plan: &Plan, format: Format, out: &Path) -> Result<ExportReport, SspError> {
    let warnings = exportable(plan)?;
    let files = fmu_files(plan);
    let parameters = plan.instances.iter().map(|i| i.parameters.len()).sum();
    match format {
        Format::Ssp => write_ssp(plan, &files, out)?,
        Format::Osp => write_osp(plan, &files, out)?,
    }
    Ok(ExportReport {
        path: out.to_path_buf(),
        components: plan.instances.len(),
        connections: plan.links.len(),
        parameters,
        warnings,
    })
}

/// Refuses what no system file holds, and says what another master will do differently.
fn exportable(plan: &Plan) -> Result<Vec<String>, SspError> {
    let f = &plan.file;
    let s = &f.scenario;
    let scenario_error =
        |offset: usize, message: String| SspError::from(f.error_at(offset, message));
    if let Some(e) = s.event.first() {
        return Err(scenario_error(
            e.time.span().start,
            "[[event]]: SSP 1.0 and OSP system structures hold no time events; export the scenario without them (libcosim runs events from its own scenario files)".into(),
        ));
    }
    if let Some(i) = s.input.first() {
        return Err(scenario_error(
            i.file.span().start,
            "[[input]]: SSP 1.0 and OSP system structures hold no input files".into(),
        ));
    }
    if let Some(c) = s.connection.iter().find(|c| c.convert.is_some()) {
        return Err(scenario_error(
            c.from.span().start,
            "convert = \"to_real\": SSP 1.0 connects only connectors of the same type (and OSP has no type conversion)".into(),
        ));
    }
    for ip in &plan.instances {
        for (v, value) in &ip.parameters {
            if let Value::Str(text) = value
                && let Some(c) = text
                    .chars()
                    .find(|c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
            {
                return Err(SspError::from(f.error(format!(
                    "'{}' holds the control character U+{:04X}, which XML 1.0 cannot hold",
                    v.name,
                    u32::from(c)
                ))));
            }
        }
    }
    let mut warnings = Vec::new();
    if s.run.algorithm == Algorithm::GaussSeidel {
        warnings.push(
            "the scenario runs Gauss-Seidel; the system file holds only the fixed step, which other masters (libcosim) run as Jacobi: every instance sees the outputs of the previous communication point".into(),
        );
    }
    let steps = (s.run.stop_time - s.run.start_time) / plan.h;
    if (steps - steps.round()).abs() > 1e-9 {
        warnings.push(format!(
            "the stop time is not a whole number of steps ({steps:.3}): this master shortens the last step, a fixed-step master may stop one step early or late"
        ));
    }
    Ok(warnings)
}

/// The FMU of each `[[fmu]]` entry: its path and the file name it gets in the system file
/// (the entry's name, made safe and unique).
fn fmu_files(plan: &Plan) -> Vec<(PathBuf, String)> {
    let mut names: Vec<String> = Vec::new();
    plan.file
        .scenario
        .fmu
        .iter()
        .map(|f| {
            let safe: String = f
                .name
                .get_ref()
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            let mut name = format!("{safe}.fmu");
            let mut k = 2;
            while names.contains(&name) {
                name = format!("{safe}_{k}.fmu");
                k += 1;
            }
            names.push(name.clone());
            (plan.file.fmu_path(f), name)
        })
        .collect()
}

/// The variable of `v` in its FMU's model description.
fn variable<'a>(plan: &'a Plan, v: &VarRef) -> (&'a ModelDescription, Option<&'a ScalarVariable>) {
    let md = plan.model_description(v.instance);
    let local = v.name.split_once('.').map_or(v.name.as_str(), |(_, n)| n);
    (md, md.variable(local))
}

/// The variable's name inside its instance.
fn local_name(v: &VarRef) -> &str {
    v.name.split_once('.').map_or(v.name.as_str(), |(_, n)| n)
}

/// [`attribute`]'s escaped value, for the unit tests.
#[cfg(test)]
pub(super) fn attr_for_tests(s: &str) -> String {
    String::from_utf8(attribute("v", s).value.into_owned()).expect("UTF-8 in, UTF-8 out")
}

/// `key="value"`, escaped by quick-xml. Parsers turn a raw tab or line break in an attribute into
/// a space: written as character references they survive (the characters XML 1.0 cannot hold
/// are refused before, by [`exportable`]).
fn attribute<'a>(key: &'a str, value: &'a str) -> Attribute<'a> {
    let mut a = Attribute::from((key, value));
    if value.contains(['\t', '\n', '\r']) {
        let mut kept = Vec::with_capacity(a.value.len() + 8);
        for &b in a.value.iter() {
            match b {
                b'\t' => kept.extend_from_slice(b"&#9;"),
                b'\n' => kept.extend_from_slice(b"&#10;"),
                b'\r' => kept.extend_from_slice(b"&#13;"),
                b => kept.push(b),
            }
        }
        a.value = Cow::Owned(kept);
    }
    a
}

/// `<name>` with `attributes`, in order.
fn element<'a>(name: impl Into<Cow<'a, str>>, attributes: &[(&str, &str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (key, value) in attributes {
        e.push_attribute(attribute(key, value));
    }
    e
}

fn write_ssp(plan: &Plan, files: &[(PathBuf, String)], out: &Path) -> Result<(), SspError> {
    let ssd = ssd_text(plan, files);
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| SspError::io(dir, &e))?;
    }
    let file = std::fs::File::create(out).map_err(|e| SspError::io(out, &e))?;
    let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
    let deflate = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    // An FMU is a zip archive already: stored, not compressed again.
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let zip_error = |e: zip::result::ZipError| SspError::io(out, &std::io::Error::other(e));
    zip.start_file("SystemStructure.ssd", deflate)
        .map_err(zip_error)?;
    zip.write_all(ssd.as_bytes())
        .map_err(|e| SspError::io(out, &e))?;
    for (k, (path, name)) in files.iter().enumerate() {
        if !plan.instances.iter().any(|i| i.fmu == k) {
            continue;
        }
        let bytes = std::fs::read(path).map_err(|e| SspError::io(path, &e))?;
        zip.start_file(format!("resources/{name}"), stored)
            .map_err(zip_error)?;
        zip.write_all(&bytes).map_err(|e| SspError::io(out, &e))?;
    }
    zip.finish()
        .map_err(zip_error)?
        .flush()
        .map_err(|e| SspError::io(out, &e))
}

/// `SystemStructure.ssd`.
fn ssd_text(plan: &Plan, files: &[(PathBuf, String)]) -> String {
    let name = system_name(plan);
    let tool = format!("orchestrator {}", env!("CARGO_PKG_VERSION"));
    let mut x = Xml::new();
    x.start(element(
        "ssd:SystemStructureDescription",
        &[
            (
                "xmlns:ssc",
                "http://ssp-standard.org/SSP1/SystemStructureCommon",
            ),
            (
                "xmlns:ssd",
                "http://ssp-standard.org/SSP1/SystemStructureDescription",
            ),
            (
                "xmlns:ssv",
                "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
            ),
            (
                "xmlns:osp",
                "http://opensimulationplatform.com/SSP/OSPAnnotations",
            ),
            ("version", "1.0"),
            ("name", &name),
            ("generationTool", &tool),
        ],
    ));
    x.start(element("ssd:System", &[("name", &name)]));
    x.start(element("ssd:Elements", &[]));
    let mut enumerations: Vec<(String, Vec<(String, i32)>)> = Vec::new();
    for (i, ip) in plan.instances.iter().enumerate() {
        let md = plan.model_description(i);
        x.start(element(
            "ssd:Component",
            &[
                ("name", &ip.name),
                ("type", "application/x-fmu-sharedlibrary"),
                ("source", &format!("resources/{}", files[ip.fmu].1)),
            ],
        ));
        x.start(element("ssd:Connectors", &[]));
        for v in &md.model_variables {
            let kind = match v.causality {
                Causality::Input => "input",
                Causality::Output => "output",
                Causality::Parameter => "parameter",
                Causality::CalculatedParameter => "calculatedParameter",
                _ => continue,
            };
            let ty = match &v.ty {
                VariableType::Real { .. } => element("ssc:Real", &[]),
                VariableType::Integer { .. } => element("ssc:Integer", &[]),
                VariableType::Boolean { .. } => element("ssc:Boolean", &[]),
                VariableType::String { .. } => element("ssc:String", &[]),
                VariableType::Enumeration { declared_type, .. } => {
                    let declared_type = declared_type.as_deref().unwrap_or_default();
                    let items: Vec<(String, i32)> = md
                        .items_of(v)
                        .iter()
                        .map(|i| (i.name.clone(), i.value))
                        .collect();
                    let name = enumeration_name(&mut enumerations, declared_type, items);
                    element("ssc:Enumeration", &[("name", &name)])
                }
            };
            x.inline(
                element("ssd:Connector", &[("name", &v.name), ("kind", kind)]),
                ty,
            );
        }
        x.end("ssd:Connectors");
        if !ip.parameters.is_empty() {
            x.start(element("ssd:ParameterBindings", &[]));
            x.start(element("ssd:ParameterBinding", &[]));
            x.start(element("ssd:ParameterValues", &[]));
            x.start(element(
                "ssv:ParameterSet",
                &[("version", "1.0"), ("name", &ip.name)],
            ));
            x.start(element("ssv:Parameters", &[]));
            for (v, value) in &ip.parameters {
                x.inline(
                    element("ssv:Parameter", &[("name", local_name(v))]),
                    ssv_value(plan, v, value),
                );
            }
            x.end("ssv:Parameters");
            x.end("ssv:ParameterSet");
            x.end("ssd:ParameterValues");
            x.end("ssd:ParameterBinding");
            x.end("ssd:ParameterBindings");
        }
        if ip.decimation > 1 {
            x.start(element("ssd:Annotations", &[]));
            x.start(element(
                "ssc:Annotation",
                &[("type", "com.opensimulationplatform")],
            ));
            let hint = real_text(plan.h * ip.decimation as f64);
            x.empty(element("osp:StepSizeHint", &[("value", &hint)]));
            x.end("ssc:Annotation");
            x.end("ssd:Annotations");
        }
        x.end("ssd:Component");
    }
    x.end("ssd:Elements");
    if !plan.links.is_empty() {
        x.start(element("ssd:Connections", &[]));
        for l in &plan.links {
            x.empty(element(
                "ssd:Connection",
                &[
                    ("startElement", &plan.instances[l.from.instance].name),
                    ("startConnector", local_name(&l.from)),
                    ("endElement", &plan.instances[l.to.instance].name),
                    ("endConnector", local_name(&l.to)),
                ],
            ));
        }
        x.end("ssd:Connections");
    }
    x.end("ssd:System");
    if !enumerations.is_empty() {
        x.start(element("ssd:Enumerations", &[]));
        for (name, items) in &enumerations {
            x.start(element("ssc:Enumeration", &[("name", name)]));
            for (item, value) in items {
                x.empty(element(
                    "ssc:Item",
                    &[("name", item), ("value", &value.to_string())],
                ));
            }
            x.end("ssc:Enumeration");
        }
        x.end("ssd:Enumerations");
    }
    let run = &plan.file.scenario.run;
    let (start, stop, step) = (
        real_text(run.start_time),
        real_text(run.stop_time),
        real_text(plan.h),
    );
    x.start(element(
        "ssd:DefaultExperiment",
        &[("startTime", &start), ("stopTime", &stop)],
    ));
    x.start(element("ssd:Annotations", &[]));
    x.start(element(
        "ssc:Annotation",
        &[("type", "com.opensimulationplatform")],
    ));
    x.start(element("osp:Algorithm", &[]));
    x.empty(element(
        "osp:FixedStepAlgorithm",
        &[("baseStepSize", &step)],
    ));
    x.end("osp:Algorithm");
    x.end("ssc:Annotation");
    x.end("ssd:Annotations");
    x.end("ssd:DefaultExperiment");
    x.end("ssd:SystemStructureDescription");
    x.finish()
}

/// The SSD name of the enumeration type `declared` with `items`: two FMUs may declare types of
/// the same name with different items, which then get distinct names (`Name_2`, ...).
fn enumeration_name(
    known: &mut Vec<(String, Vec<(String, i32)>)>,
    declared: &str,
    items: Vec<(String, i32)>,
) -> String {
    let mut name = declared.to_string();
    let mut k = 2;
    loop {
        match known.iter().find(|(n, _)| *n == name) {
            Some((_, same)) if *same == items => return name,
            Some(_) => {
                name = format!("{declared}_{k}");
                k += 1;
            }
            None => {
                known.push((name.clone(), items));
                return name;
            }
        }
    }
}

/// A parameter's `ssv:` element: its type from the variable (an Enumeration by item name).
fn ssv_value(plan: &Plan, v: &VarRef, value: &Value) -> BytesStart<'static> {
    let (md, var) = variable(plan, v);
    let (ty, text) = match (value, var.map(|s| &s.ty)) {
        (Value::Int(n), Some(VariableType::Enumeration { .. })) => {
            let item = var
                .and_then(|s| md.items_of(s).iter().find(|i| i64::from(i.value) == *n))
                .map(|i| i.name.clone());
            match item {
                Some(name) => ("Enumeration", name),
                None => ("Integer", n.to_string()),
            }
        }
        _ => typed_value(v, value),
    };
    element(format!("ssv:{ty}"), &[("value", &text)])
}

/// The element name (`Real`, `Integer`, `Boolean`, `String`) and the `value` text of `value` in
/// the variable's type.
fn typed_value(v: &VarRef, value: &Value) -> (&'static str, String) {
    match (v.kind, value) {
        (Kind::Real, v) => ("Real", real_text(v.as_f64())),
        (Kind::Integer, Value::Int(n)) => ("Integer", n.to_string()),
        (Kind::Boolean, Value::Bool(b)) => ("Boolean", b.to_string()),
        (_, Value::Str(s)) => ("String", s.clone()),
        (_, v) => ("Real", real_text(v.as_f64())),
    }
}

fn system_name(plan: &Plan) -> String {
    plan.file.path.file_stem().map_or_else(
        || "system".to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

fn write_osp(plan: &Plan, files: &[(PathBuf, String)], out: &Path) -> Result<(), SspError> {
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| SspError::io(dir, &e))?;
    for (k, (path, name)) in files.iter().enumerate() {
        if !plan.instances.iter().any(|i| i.fmu == k) {
            continue;
        }
        let target = dir.join(name);
        let same = std::fs::canonicalize(path).ok() == std::fs::canonicalize(&target).ok()
            && target.exists();
        if !same {
            std::fs::copy(path, &target).map_err(|e| SspError::io(&target, &e))?;
        }
    }
    let x = osp_text(plan, files);
    std::fs::write(out, x).map_err(|e| SspError::io(out, &e))
}

/// `OspSystemStructure.xml`.
fn osp_text(plan: &Plan, files: &[(PathBuf, String)]) -> String {
    let mut x = Xml::new();
    let comment = format!(" exported by orchestrator {} ", env!("CARGO_PKG_VERSION"));
    x.event(Event::Comment(BytesText::new(&comment)));
    x.start(element(
        "OspSystemStructure",
        &[
            (
                "xmlns",
                "http://opensimulationplatform.com/MSMI/OSPSystemStructure",
            ),
            ("version", "0.1"),
        ],
    ));
    let run = &plan.file.scenario.run;
    x.text_element("StartTime", &real_text(run.start_time));
    x.text_element("BaseStepSize", &real_text(plan.h));
    x.text_element("Algorithm", "fixedStep");
    x.start(element("Simulators", &[]));
    for ip in &plan.instances {
        let step = real_text(plan.h * ip.decimation as f64);
        let mut attributes = vec![("name", ip.name.as_str()), ("source", &files[ip.fmu].1)];
        if ip.decimation > 1 {
            attributes.push(("stepSize", &step));
        }
        let simulator = element("Simulator", &attributes);
        if ip.parameters.is_empty() {
            x.empty(simulator);
            continue;
        }
        x.start(simulator);
        x.start(element("InitialValues", &[]));
        for (v, value) in &ip.parameters {
            // OSP has no Enumeration element: an Enumeration takes its number as an Integer.
            let (ty, text) = typed_value(v, value);
            x.inline(
                element("InitialValue", &[("variable", local_name(v))]),
                element(ty, &[("value", &text)]),
            );
        }
        x.end("InitialValues");
        x.end("Simulator");
    }
    x.end("Simulators");
    if !plan.links.is_empty() {
        x.start(element("Connections", &[]));
        for l in &plan.links {
            x.start(element("VariableConnection", &[]));
            for end in [&l.from, &l.to] {
                x.empty(element(
                    "Variable",
                    &[
                        ("simulator", &plan.instances[end.instance].name),
                        ("name", local_name(end)),
                    ],
                ));
            }
            x.end("VariableConnection");
        }
        x.end("Connections");
    }
    x.end("OspSystemStructure");
    x.finish()
}

#[cfg(test)]
mod layout {
    use super::*;
    use crate::master::{Model, Slave};
    use crate::scenario::ScenarioFile;
    use fmi2_host::HostError;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="mock" guid="mock">
  <CoSimulation modelIdentifier="mock" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <SimpleType name="Mode&amp;'"><Enumeration><Item name="slow" value="1"/><Item name="f&lt;st&gt;" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="tag" valueReference="4" causality="parameter" variability="fixed" initial="exact"><String start=""/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Mode&amp;'" start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="6" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="c" valueReference="7" causality="calculatedParameter" variability="fixed" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="hidden" valueReference="8" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="7"/></Outputs></ModelStructure>
</fmiModelDescription>
"#;

    struct Mock(ModelDescription);

    impl Model for Mock {
        fn model_description(&self) -> &ModelDescription {
            &self.0
        }
        fn instantiate(&self, _: &str, _: fmi2_host::LogSink) -> Result<Box<dyn Slave>, HostError> {
            unreachable!("export instantiates nothing")
        }
    }

    /// Both files of a small plan with every parameter type, an enumeration, a decimated
    /// instance, names that need escaping and a string with a tab and line breaks.
    fn exported() -> (String, String) {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(tmp.path().join("mock.fmu"), b"not a zip").unwrap();
        let text = "[run]\nstop_time = 2.5\nstep = 0.1\n\n[[fmu]]\nname = \"m&'<x>\"\npath = \"mock.fmu\"\n\n[[instance]]\nname = \"a\"\nfmu = \"m&'<x>\"\nparameters = { k = 1e-7, n = 3, on = true, tag = \"t\\tq\\n\\r\\\"<&>'\", mode = 2 }\n\n[[instance]]\nname = \"b\"\nfmu = \"m&'<x>\"\ndecimation = 2\n\n[[instance]]\nname = \"c\"\nfmu = \"m&'<x>\"\nparameters = { mode = 1, n = -4 }\n\n[[fmu]]\nname = \"m&'<x)\"\npath = \"mock.fmu\"\n\n[[instance]]\nname = \"d\"\nfmu = \"m&'<x)\"\nparameters = { mode = 3 }\n\n[[connection]]\nfrom = \"a.y\"\nto = \"b.u\"\n";
        let file = ScenarioFile::parse(&tmp.path().join("s&'<x>.toml"), text.to_string()).unwrap();
        let md = ModelDescription::from_xml(XML).unwrap();
        let other = ModelDescription::from_xml(&XML.replace("value=\"2\"", "value=\"3\"")).unwrap();
        let plan = Plan::resolve_with(file, move |name, _| {
            let md = if name.ends_with(')') { &other } else { &md };
            Ok(Box::new(Mock(md.clone())) as Box<dyn Model>)
        })
        .unwrap();
        let ssp = tmp.path().join("x.ssp");
        export(&plan, Format::Ssp, &ssp).unwrap();
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap();
        let mut ssd = String::new();
        std::io::Read::read_to_string(&mut zip.by_name("SystemStructure.ssd").unwrap(), &mut ssd)
            .unwrap();
        let osp = tmp.path().join("osp/OspSystemStructure.xml");
        export(&plan, Format::Osp, &osp).unwrap();
        (ssd, std::fs::read_to_string(&osp).unwrap())
    }

    const OSP: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<!-- exported by orchestrator VERSION -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.1</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="a" source="m___x_.fmu">
      <InitialValues>
        <InitialValue variable="k"><Real value="1e-7"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
        <InitialValue variable="n"><Integer value="3"/></InitialValue>
        <InitialValue variable="on"><Boolean value="true"/></InitialValue>
        <InitialValue variable="tag"><String value="t&#9;q&#10;&#13;&quot;&lt;&amp;&gt;&apos;"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="b" source="m___x_.fmu" stepSize="0.2"/>
    <Simulator name="c" source="m___x_.fmu">
      <InitialValues>
        <InitialValue variable="mode"><Integer value="1"/></InitialValue>
        <InitialValue variable="n"><Integer value="-4"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="d" source="m___x__2.fmu">
      <InitialValues>
        <InitialValue variable="mode"><Integer value="3"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="a" name="y"/>
      <Variable simulator="b" name="u"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
"#;

    /// The layout and the escapes of both files, byte for byte (the SSD by its telling lines),
    /// and the SSD read back by the reader with every value as written.
    #[test]
    fn both_files_keep_their_layout_and_escapes_and_read_back() {
        let (ssd, osp) = exported();
        assert_eq!(
            osp,
            OSP.replace("VERSION", env!("CARGO_PKG_VERSION")),
            "{osp}"
        );
        for line in [
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription xmlns:ssc=",
            " version=\"1.0\" name=\"s&amp;&apos;&lt;x&gt;\" generationTool=\"orchestrator ",
            "\n  <ssd:System name=\"s&amp;&apos;&lt;x&gt;\">\n    <ssd:Elements>\n      <ssd:Component name=\"a\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/m___x_.fmu\">\n        <ssd:Connectors>\n          <ssd:Connector name=\"u\" kind=\"input\"><ssc:Real/></ssd:Connector>\n",
            "\n          <ssd:Connector name=\"mode\" kind=\"parameter\"><ssc:Enumeration name=\"Mode&amp;&apos;\"/></ssd:Connector>\n",
            "\n        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n              <ssv:ParameterSet version=\"1.0\" name=\"a\">\n                <ssv:Parameters>\n                  <ssv:Parameter name=\"k\"><ssv:Real value=\"1e-7\"/></ssv:Parameter>\n                  <ssv:Parameter name=\"mode\"><ssv:Enumeration value=\"f&lt;st&gt;\"/></ssv:Parameter>\n",
            "\n                  <ssv:Parameter name=\"tag\"><ssv:String value=\"t&#9;q&#10;&#13;&quot;&lt;&amp;&gt;&apos;\"/></ssv:Parameter>\n                </ssv:Parameters>\n",
            "\n        <ssd:Annotations>\n          <ssc:Annotation type=\"com.opensimulationplatform\">\n            <osp:StepSizeHint value=\"0.2\"/>\n          </ssc:Annotation>\n        </ssd:Annotations>\n      </ssd:Component>\n",
            "\n    <ssd:Connections>\n      <ssd:Connection startElement=\"a\" startConnector=\"y\" endElement=\"b\" endConnector=\"u\"/>\n    </ssd:Connections>\n  </ssd:System>\n  <ssd:Enumerations>\n    <ssc:Enumeration name=\"Mode&amp;&apos;\">\n      <ssc:Item name=\"slow\" value=\"1\"/>\n      <ssc:Item name=\"f&lt;st&gt;\" value=\"2\"/>\n    </ssc:Enumeration>\n    <ssc:Enumeration name=\"Mode&amp;&apos;_2\">\n",
            "\n  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"2.5\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          <osp:FixedStepAlgorithm baseStepSize=\"0.1\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n",
        ] {
            assert!(ssd.contains(line), "{line}\nnot in\n{ssd}");
        }
        assert_eq!(ssd.lines().count(), 120, "{ssd}");
        let system = super::super::parse_ssd(&ssd, "x.ssd", &|_: &str| unreachable!("no .ssv"))
            .unwrap_or_else(|e| panic!("{e}\n{ssd}"));
        assert_eq!(system.name, "s&'<x>");
        let a = &system.components[0];
        assert_eq!(a.parameters["tag"], Value::Str("t\tq\n\r\"<&>'".into()));
        assert_eq!(a.parameters["mode"], Value::Str("f<st>".into()));
        assert_eq!(a.parameters["k"], Value::Real(1e-7));
        assert_eq!(system.components[1].step_hint, Some(0.2));
        assert_eq!(system.step, Some(0.1));
    }
}
