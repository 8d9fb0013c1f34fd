//! Writing a resolved scenario as an SSP 1.0 archive or an OSP system structure.

use super::{SspError, real_text};
use crate::master::{Kind, Plan, VarRef};
use crate::scenario::{Algorithm, Value};
use fmi2_host::{Causality, ModelDescription, ScalarVariable, VariableType};
use quick_xml::escape::escape;
use std::fmt::Write as _;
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

/// [`attr`] for the unit tests.
#[cfg(test)]
pub(super) fn attr_for_tests(s: &str) -> String {
    attr(s)
}

fn attr(s: &str) -> String {
    // Parsers turn a raw tab or line break in an attribute into a space: written as
    // references they survive (the characters XML 1.0 cannot hold are refused before).
    escape(s)
        .replace('\t', "&#9;")
        .replace('\n', "&#10;")
        .replace('\r', "&#13;")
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
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\" version=\"1.0\" name=\"{}\" generationTool=\"orchestrator {}\">",
        attr(&name),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(x, "  <ssd:System name=\"{}\">", attr(&name));
    x.push_str("    <ssd:Elements>\n");
    let mut enumerations: Vec<(String, Vec<(String, i32)>)> = Vec::new();
    for (i, ip) in plan.instances.iter().enumerate() {
        let md = plan.model_description(i);
        let _ = writeln!(
            x,
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\">",
            attr(&ip.name),
            attr(&files[ip.fmu].1)
        );
        x.push_str("        <ssd:Connectors>\n");
        for v in &md.model_variables {
            let kind = match v.causality {
                Causality::Input => "input",
                Causality::Output => "output",
                Causality::Parameter => "parameter",
                Causality::CalculatedParameter => "calculatedParameter",
                _ => continue,
            };
            let ty = match &v.ty {
                VariableType::Real { .. } => "<ssc:Real/>".to_string(),
                VariableType::Integer { .. } => "<ssc:Integer/>".to_string(),
                VariableType::Boolean { .. } => "<ssc:Boolean/>".to_string(),
                VariableType::String { .. } => "<ssc:String/>".to_string(),
                VariableType::Enumeration { declared_type, .. } => {
                    let declared_type = declared_type.as_deref().unwrap_or_default();
                    let items: Vec<(String, i32)> = md
                        .items_of(v)
                        .iter()
                        .map(|i| (i.name.clone(), i.value))
                        .collect();
                    let name = enumeration_name(&mut enumerations, declared_type, items);
                    format!("<ssc:Enumeration name=\"{}\"/>", attr(&name))
                }
            };
            let _ = writeln!(
                x,
                "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{ty}</ssd:Connector>",
                attr(&v.name)
            );
        }
        x.push_str("        </ssd:Connectors>\n");
        if !ip.parameters.is_empty() {
            x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            let _ = writeln!(
                x,
                "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>",
                attr(&ip.name)
            );
            for (v, value) in &ip.parameters {
                let _ = writeln!(
                    x,
                    "                  <ssv:Parameter name=\"{}\">{}</ssv:Parameter>",
                    attr(local_name(v)),
                    ssv_value(plan, v, value)
                );
            }
            x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
        }
        if ip.decimation > 1 {
            let _ = writeln!(
                x,
                "        <ssd:Annotations>\n          <ssc:Annotation type=\"com.opensimulationplatform\">\n            <osp:StepSizeHint value=\"{}\"/>\n          </ssc:Annotation>\n        </ssd:Annotations>",
                real_text(plan.h * ip.decimation as f64)
            );
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n");
    if !plan.links.is_empty() {
        x.push_str("    <ssd:Connections>\n");
        for l in &plan.links {
            let _ = writeln!(
                x,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>",
                attr(&plan.instances[l.from.instance].name),
                attr(local_name(&l.from)),
                attr(&plan.instances[l.to.instance].name),
                attr(local_name(&l.to))
            );
        }
        x.push_str("    </ssd:Connections>\n");
    }
    x.push_str("  </ssd:System>\n");
    if !enumerations.is_empty() {
        x.push_str("  <ssd:Enumerations>\n");
        for (name, items) in &enumerations {
            let _ = writeln!(x, "    <ssc:Enumeration name=\"{}\">", attr(name));
            for (item, value) in items {
                let _ = writeln!(
                    x,
                    "      <ssc:Item name=\"{}\" value=\"{value}\"/>",
                    attr(item)
                );
            }
            x.push_str("    </ssc:Enumeration>\n");
        }
        x.push_str("  </ssd:Enumerations>\n");
    }
    let run = &plan.file.scenario.run;
    let _ = writeln!(
        x,
        "  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          <osp:FixedStepAlgorithm baseStepSize=\"{}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>",
        real_text(run.start_time),
        real_text(run.stop_time),
        real_text(plan.h)
    );
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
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
fn ssv_value(plan: &Plan, v: &VarRef, value: &Value) -> String {
    let (md, var) = variable(plan, v);
    match (value, var.map(|s| &s.ty)) {
        (Value::Int(n), Some(VariableType::Enumeration { .. })) => {
            let item = var
                .and_then(|s| md.items_of(s).iter().find(|i| i64::from(i.value) == *n))
                .map(|i| i.name.clone());
            match item {
                Some(name) => format!("<ssv:Enumeration value=\"{}\"/>", attr(&name)),
                None => format!("<ssv:Integer value=\"{n}\"/>"),
            }
        }
        _ => format!("<ssv:{}/>", typed_value(v, value)),
    }
}

/// `Real value="..."` (and Integer, Boolean, String) in the variable's type.
fn typed_value(v: &VarRef, value: &Value) -> String {
    match (v.kind, value) {
        (Kind::Real, v) => format!("Real value=\"{}\"", real_text(v.as_f64())),
        (Kind::Integer, Value::Int(n)) => format!("Integer value=\"{n}\""),
        (Kind::Boolean, Value::Bool(b)) => format!("Boolean value=\"{b}\""),
        (_, Value::Str(s)) => format!("String value=\"{}\"", attr(s)),
        (_, v) => format!("Real value=\"{}\"", real_text(v.as_f64())),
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
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<!-- exported by orchestrator {} -->",
        env!("CARGO_PKG_VERSION")
    );
    x.push_str("<OspSystemStructure xmlns=\"http://opensimulationplatform.com/MSMI/OSPSystemStructure\" version=\"0.1\">\n");
    let run = &plan.file.scenario.run;
    let _ = writeln!(x, "  <StartTime>{}</StartTime>", real_text(run.start_time));
    let _ = writeln!(x, "  <BaseStepSize>{}</BaseStepSize>", real_text(plan.h));
    x.push_str("  <Algorithm>fixedStep</Algorithm>\n  <Simulators>\n");
    for ip in &plan.instances {
        let step = if ip.decimation > 1 {
            format!(" stepSize=\"{}\"", real_text(plan.h * ip.decimation as f64))
        } else {
            String::new()
        };
        let _ = write!(
            x,
            "    <Simulator name=\"{}\" source=\"{}\"{step}",
            attr(&ip.name),
            attr(&files[ip.fmu].1)
        );
        if ip.parameters.is_empty() {
            x.push_str("/>\n");
            continue;
        }
        x.push_str(">\n      <InitialValues>\n");
        for (v, value) in &ip.parameters {
            // OSP has no Enumeration element: an Enumeration takes its number as an Integer.
            let _ = writeln!(
                x,
                "        <InitialValue variable=\"{}\"><{}/></InitialValue>",
                attr(local_name(v)),
                typed_value(v, value)
            );
        }
        x.push_str("      </InitialValues>\n    </Simulator>\n");
    }
    x.push_str("  </Simulators>\n");
    if !plan.links.is_empty() {
        x.push_str("  <Connections>\n");
        for l in &plan.links {
            let _ = writeln!(
                x,
                "    <VariableConnection>\n      <Variable simulator=\"{}\" name=\"{}\"/>\n      <Variable simulator=\"{}\" name=\"{}\"/>\n    </VariableConnection>",
                attr(&plan.instances[l.from.instance].name),
                attr(local_name(&l.from)),
                attr(&plan.instances[l.to.instance].name),
                attr(local_name(&l.to))
            );
        }
        x.push_str("  </Connections>\n");
    }
    x.push_str("</OspSystemStructure>\n");
    std::fs::write(out, x).map_err(|e| SspError::io(out, &e))
}
