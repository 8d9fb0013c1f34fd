//! `modelDescription.xml` of an FMI 2.0 FMU, parsed with quick-xml's serde support.
//!
//! Only what a Co-Simulation master needs is modelled; unknown elements and attributes
//! (`ModelExchange`, `TypeDefinitions`, `VendorAnnotations`, tool-specific extensions) are
//! ignored. Attribute defaults follow the FMI 2.0 schema: `causality="local"`,
//! `variability="continuous"`, every `CoSimulation` capability flag `false`. XSD booleans may be
//! written `true`/`false` or `1`/`0`.
//!
//! [`parse`] first checks well-formedness with quick-xml's reader (so syntax errors carry a
//! line and column) and reads `fmiVersion` from the root element (so an FMI 1.0 or 3.0 file is
//! reported as such rather than as a missing attribute), then maps the document with serde.

use serde::Deserialize;
use serde::de::{Deserializer, IgnoredAny};
use std::fmt;

/// Why a `modelDescription.xml` could not be parsed. The caller adds the file name.
#[derive(Debug, Clone, PartialEq)]
pub enum ParseError {
    /// Not well-formed XML, or not the expected structure (missing required attribute,
    /// a number that does not parse...). `line`/`column` are 1-based, when known.
    Xml {
        /// The parser's message.
        message: String,
        /// 1-based line of the error, when the parser gives a position.
        line: Option<usize>,
        /// 1-based column (in characters) of the error, when the parser gives a position.
        column: Option<usize>,
    },
    /// The root element is not `fmiModelDescription`.
    NotModelDescription {
        /// The root element's name.
        root: String,
    },
    /// `fmiVersion` is missing or not `"2.0"`.
    FmiVersion {
        /// The attribute value (`None`: absent).
        found: Option<String>,
    },
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParseError::Xml {
                message,
                line: Some(l),
                column: Some(c),
            } => write!(f, "XML error at line {l}, column {c}: {message}"),
            ParseError::Xml { message, .. } => write!(f, "XML error: {message}"),
            ParseError::NotModelDescription { root } => write!(
                f,
                "root element is <{root}>, expected <fmiModelDescription>"
            ),
            ParseError::FmiVersion { found: Some(v) } => {
                write!(f, "fmiVersion is \"{v}\", expected \"2.0\" (FMI 2.0)")
            }
            ParseError::FmiVersion { found: None } => {
                write!(f, "the fmiVersion attribute is missing (expected \"2.0\")")
            }
        }
    }
}

impl std::error::Error for ParseError {}

/// Parses a `modelDescription.xml` document. Succeeds only for `fmiVersion="2.0"`; a missing
/// `<CoSimulation>` is *not* an error here (see [`ModelDescription::co_simulation`]).
pub fn parse(xml: &str) -> Result<ModelDescription, ParseError> {
    let version = prescan(xml)?;
    if version.as_deref() != Some("2.0") {
        return Err(ParseError::FmiVersion { found: version });
    }
    quick_xml::de::from_str::<ModelDescription>(xml).map_err(|e| ParseError::Xml {
        message: e.to_string(),
        line: None,
        column: None,
    })
}

/// Reads the whole document with the event reader (well-formedness, with positions) and
/// returns the root element's `fmiVersion`.
fn prescan(xml: &str) -> Result<Option<String>, ParseError> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut root: Option<Option<String>> = None;
    loop {
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let pos = usize::try_from(reader.error_position()).unwrap_or(usize::MAX);
                let (line, column) = line_column(xml, pos);
                return Err(ParseError::Xml {
                    message: e.to_string(),
                    line: Some(line),
                    column: Some(column),
                });
            }
        };
        match event {
            Event::Start(ref e) | Event::Empty(ref e) if root.is_none() => {
                let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                if name != "fmiModelDescription" {
                    return Err(ParseError::NotModelDescription { root: name });
                }
                let mut version = None;
                for attr in e.attributes().with_checks(false).flatten() {
                    if attr.key.as_ref() == b"fmiVersion" {
                        version = Some(
                            attr.unescape_value()
                                .map(|v| v.trim().to_string())
                                .unwrap_or_else(|_| {
                                    String::from_utf8_lossy(&attr.value).into_owned()
                                }),
                        );
                    }
                }
                root = Some(version);
            }
            Event::Eof => break,
            _ => {}
        }
    }
    match root {
        Some(v) => Ok(v),
        None => Err(ParseError::Xml {
            message: "the document has no root element".to_string(),
            line: None,
            column: None,
        }),
    }
}

/// 1-based line and column (in characters) of byte offset `pos` in `s`.
fn line_column(s: &str, pos: usize) -> (usize, usize) {
    let mut pos = pos.min(s.len());
    while !s.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &s[..pos];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

// ------------------------------------------------------------------------------------------
// Deserializer helpers
// ------------------------------------------------------------------------------------------

/// An XSD boolean: `true`, `false`, `1`, `0` (surrounding whitespace allowed).
fn parse_xsd_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

fn xsd_bool<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    let s = String::deserialize(d)?;
    parse_xsd_bool(&s).ok_or_else(|| {
        serde::de::Error::custom(format!(
            "invalid boolean \"{s}\" (expected true, false, 1 or 0)"
        ))
    })
}

fn opt_xsd_bool<'de, D: Deserializer<'de>>(d: D) -> Result<Option<bool>, D::Error> {
    xsd_bool(d).map(Some)
}

/// A space-separated list of 1-based indices (`dependencies=""` is the empty list).
fn opt_index_list<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<u32>>, D::Error> {
    let s = String::deserialize(d)?;
    s.split_whitespace()
        .map(|t| {
            t.parse::<u32>().map_err(|_| {
                serde::de::Error::custom(format!("invalid index \"{t}\" in dependencies"))
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// A space-separated list of words.
fn opt_word_list<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<String>>, D::Error> {
    let s = String::deserialize(d)?;
    Ok(Some(s.split_whitespace().map(str::to_string).collect()))
}

fn default_one() -> f64 {
    1.0
}

// ------------------------------------------------------------------------------------------
// The document
// ------------------------------------------------------------------------------------------

/// `<fmiModelDescription>`: the parsed `modelDescription.xml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ModelDescription {
    /// `fmiVersion` (always `"2.0"` after [`parse`]).
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// `modelName`.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// `guid`, passed verbatim to `fmi2Instantiate`.
    #[serde(rename = "@guid")]
    pub guid: String,
    /// `description`.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    /// `author`.
    #[serde(rename = "@author", default)]
    pub author: Option<String>,
    /// `version`.
    #[serde(rename = "@version", default)]
    pub version: Option<String>,
    /// `generationTool`.
    #[serde(rename = "@generationTool", default)]
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`.
    #[serde(rename = "@generationDateAndTime", default)]
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (`flat` when absent).
    #[serde(rename = "@variableNamingConvention", default)]
    pub variable_naming_convention: Option<String>,
    /// `numberOfEventIndicators`.
    #[serde(rename = "@numberOfEventIndicators", default)]
    pub number_of_event_indicators: Option<u32>,
    /// `<CoSimulation>` (`None` for a Model-Exchange-only FMU).
    #[serde(rename = "CoSimulation", default)]
    pub co_simulation: Option<CoSimulation>,
    /// `<UnitDefinitions>`.
    #[serde(
        rename = "UnitDefinitions",
        default,
        deserialize_with = "de_unit_definitions"
    )]
    pub unit_definitions: Vec<Unit>,
    /// `<LogCategories>`.
    #[serde(
        rename = "LogCategories",
        default,
        deserialize_with = "de_log_categories"
    )]
    pub log_categories: Vec<LogCategory>,
    /// `<DefaultExperiment>`.
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`, in document order: variable index `i` (1-based, as used by
    /// `ModelStructure`) is `model_variables[i - 1]`.
    #[serde(
        rename = "ModelVariables",
        default,
        deserialize_with = "de_model_variables"
    )]
    pub model_variables: Vec<ScalarVariable>,
    /// `<ModelStructure>`.
    #[serde(rename = "ModelStructure", default)]
    pub model_structure: ModelStructure,
}

impl ModelDescription {
    /// Parses a document; see [`parse`].
    pub fn from_xml(xml: &str) -> Result<ModelDescription, ParseError> {
        parse(xml)
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables.iter().find(|v| v.name == name)
    }

    /// The variable with the 1-based `index` of `ModelStructure`.
    pub fn variable_by_index(&self, index: u32) -> Option<&ScalarVariable> {
        let i = usize::try_from(index).ok()?.checked_sub(1)?;
        self.model_variables.get(i)
    }

    /// All `causality="output"` variables, in document order.
    pub fn outputs(&self) -> Vec<&ScalarVariable> {
        self.with_causality(Causality::Output)
    }

    /// All `causality="input"` variables, in document order.
    pub fn inputs(&self) -> Vec<&ScalarVariable> {
        self.with_causality(Causality::Input)
    }

    /// All `causality="parameter"` variables (not calculated parameters), in document order.
    pub fn parameters(&self) -> Vec<&ScalarVariable> {
        self.with_causality(Causality::Parameter)
    }

    fn with_causality(&self, c: Causality) -> Vec<&ScalarVariable> {
        self.model_variables
            .iter()
            .filter(|v| v.causality == c)
            .collect()
    }

    /// `CoSimulation/@modelIdentifier`, if there is a `<CoSimulation>`.
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()
            .map(|c| c.model_identifier.as_str())
    }

    /// The unit definition called `name`.
    pub fn unit_definition(&self, name: &str) -> Option<&Unit> {
        self.unit_definitions.iter().find(|u| u.name == name)
    }
}

/// `<CoSimulation>` capability flags (all default to `false`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct CoSimulation {
    /// `modelIdentifier`: the binary's file stem.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(rename = "@needsExecutionTool", default, deserialize_with = "xsd_bool")]
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    #[serde(
        rename = "@canInterpolateInputs",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (sic, as spelled by the FMI 2.0 schema).
    #[serde(
        rename = "@canRunAsynchronuously",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        deserialize_with = "xsd_bool"
    )]
    pub provides_directional_derivative: bool,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
pub struct DefaultExperiment {
    /// `startTime`.
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    /// `stopTime`.
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    /// `tolerance`.
    #[serde(rename = "@tolerance", default)]
    pub tolerance: Option<f64>,
    /// `stepSize` (for Co-Simulation: the preferred communication step).
    #[serde(rename = "@stepSize", default)]
    pub step_size: Option<f64>,
}

/// `<Unit>` of `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Unit {
    /// `name`, e.g. `m/s`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `<BaseUnit>`: SI exponents, factor and offset.
    #[serde(rename = "BaseUnit", default)]
    pub base_unit: Option<BaseUnit>,
    /// `<DisplayUnit>`s.
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: `value_in_unit = factor * value_in_si + offset`, SI exponents default to 0.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[allow(non_snake_case)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    #[serde(rename = "@kg", default)]
    pub kg: i32,
    /// Exponent of metre.
    #[serde(rename = "@m", default)]
    pub m: i32,
    /// Exponent of second.
    #[serde(rename = "@s", default)]
    pub s: i32,
    /// Exponent of ampere.
    #[serde(rename = "@A", default)]
    pub A: i32,
    /// Exponent of kelvin.
    #[serde(rename = "@K", default)]
    pub K: i32,
    /// Exponent of mole.
    #[serde(rename = "@mol", default)]
    pub mol: i32,
    /// Exponent of candela.
    #[serde(rename = "@cd", default)]
    pub cd: i32,
    /// Exponent of radian.
    #[serde(rename = "@rad", default)]
    pub rad: i32,
    /// `factor` (default 1).
    #[serde(rename = "@factor", default = "default_one")]
    pub factor: f64,
    /// `offset` (default 0).
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

/// `<DisplayUnit>`: `display = factor * unit + offset`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct DisplayUnit {
    /// `name`, e.g. `MW`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `factor` (default 1).
    #[serde(rename = "@factor", default = "default_one")]
    pub factor: f64,
    /// `offset` (default 0).
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

/// `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct LogCategory {
    /// `name`, e.g. `logStatusError`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}

/// `causality`, `variability` and `initial`: the very types the FMU side writes.
pub use fmi2::{Causality, Initial, Variability};

/// Defines the public [`VariableType`] and the private `VariableChild` (the same variants plus
/// `Annotations` and a catch-all) from one field list, so the two cannot drift apart.
macro_rules! variable_types {
    ($(
        $(#[doc = $vdoc:literal])*
        $variant:ident {
            $( $(#[doc = $fdoc:literal])* #[serde($($serde:tt)*)] $field:ident : $ty:ty ),* $(,)?
        }
    ),* $(,)?) => {
        /// The type element of a [`ScalarVariable`] with its attributes.
        #[derive(Debug, Clone, PartialEq)]
        pub enum VariableType {
            $( $(#[doc = $vdoc])* $variant { $( $(#[doc = $fdoc])* $field: $ty ),* }, )*
        }

        /// One child element of `<ScalarVariable>`.
        #[derive(Deserialize)]
        enum VariableChild {
            $( $variant { $( #[serde($($serde)*)] $field: $ty ),* }, )*
            Annotations(IgnoredAny),
            #[serde(other)]
            Other,
        }

        impl VariableChild {
            fn into_type(self) -> Option<VariableType> {
                match self {
                    $( VariableChild::$variant { $($field),* } =>
                        Some(VariableType::$variant { $($field),* }), )*
                    VariableChild::Annotations(_) | VariableChild::Other => None,
                }
            }
        }
    };
}

variable_types! {
    /// `<Real>`.
    Real {
        /// `declaredType` (a `TypeDefinitions/SimpleType` name).
        #[serde(rename = "@declaredType", default)]
        declared_type: Option<String>,
        /// `quantity`.
        #[serde(rename = "@quantity", default)]
        quantity: Option<String>,
        /// `unit`.
        #[serde(rename = "@unit", default)]
        unit: Option<String>,
        /// `displayUnit`.
        #[serde(rename = "@displayUnit", default)]
        display_unit: Option<String>,
        /// `relativeQuantity`.
        #[serde(rename = "@relativeQuantity", default, deserialize_with = "opt_xsd_bool")]
        relative_quantity: Option<bool>,
        /// `min`.
        #[serde(rename = "@min", default)]
        min: Option<f64>,
        /// `max`.
        #[serde(rename = "@max", default)]
        max: Option<f64>,
        /// `nominal`.
        #[serde(rename = "@nominal", default)]
        nominal: Option<f64>,
        /// `unbounded`.
        #[serde(rename = "@unbounded", default, deserialize_with = "opt_xsd_bool")]
        unbounded: Option<bool>,
        /// `start`.
        #[serde(rename = "@start", default)]
        start: Option<f64>,
        /// `derivative` (1-based index of the state this is the derivative of).
        #[serde(rename = "@derivative", default)]
        derivative: Option<u32>,
        /// `reinit`.
        #[serde(rename = "@reinit", default, deserialize_with = "opt_xsd_bool")]
        reinit: Option<bool>,
    },
    /// `<Integer>`.
    Integer {
        /// `declaredType`.
        #[serde(rename = "@declaredType", default)]
        declared_type: Option<String>,
        /// `quantity`.
        #[serde(rename = "@quantity", default)]
        quantity: Option<String>,
        /// `min`.
        #[serde(rename = "@min", default)]
        min: Option<i32>,
        /// `max`.
        #[serde(rename = "@max", default)]
        max: Option<i32>,
        /// `start`.
        #[serde(rename = "@start", default)]
        start: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {
        /// `declaredType`.
        #[serde(rename = "@declaredType", default)]
        declared_type: Option<String>,
        /// `start` (`true`/`false`/`1`/`0`).
        #[serde(rename = "@start", default, deserialize_with = "opt_xsd_bool")]
        start: Option<bool>,
    },
    /// `<String>`.
    String {
        /// `declaredType`.
        #[serde(rename = "@declaredType", default)]
        declared_type: Option<String>,
        /// `start`.
        #[serde(rename = "@start", default)]
        start: Option<String>,
    },
    /// `<Enumeration>` (values are exchanged as `fmi2Integer`).
    Enumeration {
        /// `declaredType` (required by the schema).
        #[serde(rename = "@declaredType", default)]
        declared_type: Option<String>,
        /// `quantity`.
        #[serde(rename = "@quantity", default)]
        quantity: Option<String>,
        /// `min`.
        #[serde(rename = "@min", default)]
        min: Option<i32>,
        /// `max`.
        #[serde(rename = "@max", default)]
        max: Option<i32>,
        /// `start`.
        #[serde(rename = "@start", default)]
        start: Option<i32>,
    },
}

impl VariableType {
    /// The element name: `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub fn name(&self) -> &'static str {
        match self {
            VariableType::Real { .. } => "Real",
            VariableType::Integer { .. } => "Integer",
            VariableType::Boolean { .. } => "Boolean",
            VariableType::String { .. } => "String",
            VariableType::Enumeration { .. } => "Enumeration",
        }
    }
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RawScalarVariable")]
pub struct ScalarVariable {
    /// `name` (unique).
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default `local`).
    pub causality: Causality,
    /// `variability` (default `continuous`).
    pub variability: Variability,
    /// `initial` (absent: the schema's default for the causality/variability pair applies).
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant`.
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// The type element (`Real`, `Integer`, ...) with its attributes.
    pub ty: VariableType,
}

impl ScalarVariable {
    /// `start` of a Real variable.
    pub fn start_real(&self) -> Option<f64> {
        match &self.ty {
            VariableType::Real { start, .. } => *start,
            _ => None,
        }
    }

    /// `start` of an Integer or Enumeration variable.
    pub fn start_integer(&self) -> Option<i32> {
        match &self.ty {
            VariableType::Integer { start, .. } | VariableType::Enumeration { start, .. } => *start,
            _ => None,
        }
    }

    /// `start` of a Boolean variable.
    pub fn start_boolean(&self) -> Option<bool> {
        match &self.ty {
            VariableType::Boolean { start, .. } => *start,
            _ => None,
        }
    }

    /// `start` of a String variable.
    pub fn start_string(&self) -> Option<&str> {
        match &self.ty {
            VariableType::String { start, .. } => start.as_deref(),
            _ => None,
        }
    }

    /// `unit` of a Real variable, as written on the variable (a unit given only through
    /// `declaredType` is not resolved).
    pub fn unit(&self) -> Option<&str> {
        match &self.ty {
            VariableType::Real { unit, .. } => unit.as_deref(),
            _ => None,
        }
    }

    /// `displayUnit` of a Real variable.
    pub fn display_unit(&self) -> Option<&str> {
        match &self.ty {
            VariableType::Real { display_unit, .. } => display_unit.as_deref(),
            _ => None,
        }
    }

    /// True for a Real variable.
    pub fn is_real(&self) -> bool {
        matches!(self.ty, VariableType::Real { .. })
    }

    /// True for an Integer or Enumeration variable (both use `fmi2Get/SetInteger`).
    pub fn is_integer(&self) -> bool {
        matches!(
            self.ty,
            VariableType::Integer { .. } | VariableType::Enumeration { .. }
        )
    }

    /// True for a Boolean variable.
    pub fn is_boolean(&self) -> bool {
        matches!(self.ty, VariableType::Boolean { .. })
    }

    /// True for a String variable.
    pub fn is_string(&self) -> bool {
        matches!(self.ty, VariableType::String { .. })
    }
}

/// `<ScalarVariable>` as it is in the document: the type element is one of its children.
#[derive(Deserialize)]
struct RawScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", default)]
    description: Option<String>,
    #[serde(rename = "@causality", default)]
    causality: Causality,
    #[serde(rename = "@variability", default)]
    variability: Variability,
    #[serde(rename = "@initial", default)]
    initial: Option<Initial>,
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        default,
        deserialize_with = "opt_xsd_bool"
    )]
    can_handle_multiple_set_per_time_instant: Option<bool>,
    #[serde(rename = "$value", default)]
    children: Vec<VariableChild>,
}

impl TryFrom<RawScalarVariable> for ScalarVariable {
    type Error = String;

    fn try_from(raw: RawScalarVariable) -> Result<Self, String> {
        let mut types = raw
            .children
            .into_iter()
            .filter_map(VariableChild::into_type);
        let ty = types.next().ok_or_else(|| {
            format!(
                "ScalarVariable \"{}\" has no type element (Real, Integer, Boolean, String or Enumeration)",
                raw.name
            )
        })?;
        if types.next().is_some() {
            return Err(format!(
                "ScalarVariable \"{}\" has more than one type element",
                raw.name
            ));
        }
        Ok(ScalarVariable {
            name: raw.name,
            value_reference: raw.value_reference,
            description: raw.description,
            causality: raw.causality,
            variability: raw.variability,
            initial: raw.initial,
            can_handle_multiple_set_per_time_instant: raw.can_handle_multiple_set_per_time_instant,
            ty,
        })
    }
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct ModelStructure {
    /// `<Outputs>`: one entry per output, in index order.
    #[serde(rename = "Outputs", default, deserialize_with = "de_unknowns")]
    pub outputs: Vec<Unknown>,
    /// `<Derivatives>` (Model Exchange; usually empty for Co-Simulation).
    #[serde(rename = "Derivatives", default, deserialize_with = "de_unknowns")]
    pub derivatives: Vec<Unknown>,
    /// `<InitialUnknowns>`.
    #[serde(rename = "InitialUnknowns", default, deserialize_with = "de_unknowns")]
    pub initial_unknowns: Vec<Unknown>,
}

/// `<Unknown>` of `ModelStructure`.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub struct Unknown {
    /// 1-based index of the variable in `ModelVariables`.
    #[serde(rename = "@index")]
    pub index: u32,
    /// `dependencies`: 1-based indices. `None`: attribute absent ("depends on everything");
    /// `Some(vec![])`: `dependencies=""` (no dependency).
    #[serde(rename = "@dependencies", default, deserialize_with = "opt_index_list")]
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`, one word per dependency.
    #[serde(
        rename = "@dependenciesKind",
        default,
        deserialize_with = "opt_word_list"
    )]
    pub dependencies_kind: Option<Vec<String>>,
}

// Wrappers of repeated children.

#[derive(Deserialize)]
struct UnitList {
    #[serde(rename = "Unit", default)]
    items: Vec<Unit>,
}

#[derive(Deserialize)]
struct CategoryList {
    #[serde(rename = "Category", default)]
    items: Vec<LogCategory>,
}

#[derive(Deserialize)]
struct VariableList {
    #[serde(rename = "ScalarVariable", default)]
    items: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct UnknownList {
    #[serde(rename = "Unknown", default)]
    items: Vec<Unknown>,
}

fn de_unit_definitions<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Unit>, D::Error> {
    UnitList::deserialize(d).map(|l| l.items)
}

fn de_log_categories<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<LogCategory>, D::Error> {
    CategoryList::deserialize(d).map(|l| l.items)
}

fn de_model_variables<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<ScalarVariable>, D::Error> {
    VariableList::deserialize(d).map(|l| l.items)
}

fn de_unknowns<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Unknown>, D::Error> {
    UnknownList::deserialize(d).map(|l| l.items)
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="lag" guid="{8c4e810f-0000-0000-0000-000000000001}"
    variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="lag_me"/>
  <CoSimulation modelIdentifier="lag" canHandleVariableCommunicationStepSize="1"
      canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="0" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/><DisplayUnit name="MW" factor="1e-6"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions><SimpleType name="Power"><Real unit="W"/></SimpleType></TypeDefinitions>
  <LogCategories><Category name="logAll" description="everything"/><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.01"/>
  <VendorAnnotations><Tool name="x"><Anything a="b"><Deeper/></Anything></Tool></VendorAnnotations>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous">
      <Real start="1" min="-INF" unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y" valueReference="1" causality="output" initial="exact" description="the &quot;output&quot; &amp; more">
      <Real start="0" unit="W" displayUnit="MW"/>
      <Annotations><Tool name="t"><Note text="hi"/></Tool></Annotations>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Integer start="-3" min="-10" max="10"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="parameter" variability="tunable" initial="exact" canHandleMultipleSetPerTimeInstant="0">
      <Boolean start="1"/>
    </ScalarVariable>
    <ScalarVariable name="off" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Boolean start="0"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="5" causality="parameter" variability="fixed"><String start="a b"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="6" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
    <ScalarVariable name="internal" valueReference="7"><Annotations/><Real/><VendorExtension x="1"><Deep/></VendorExtension></ScalarVariable>
    <ScalarVariable name="flag" valueReference="8" causality="output" variability="discrete"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="9" dependencies="1 3" dependenciesKind="dependent fixed"/></Outputs>
    <InitialUnknowns><Unknown index="9"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn parses_a_full_document() {
        let md = parse(XML).unwrap();
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.model_name, "lag");
        assert_eq!(md.guid, "{8c4e810f-0000-0000-0000-000000000001}");
        assert_eq!(md.variable_naming_convention.as_deref(), Some("structured"));
        let cs = md.co_simulation.as_ref().unwrap();
        assert_eq!(cs.model_identifier, "lag");
        assert!(cs.can_handle_variable_communication_step_size);
        assert!(cs.can_not_use_memory_management_functions);
        assert!(!cs.can_get_and_set_fmu_state);
        assert!(!cs.needs_execution_tool);
        assert_eq!(md.model_identifier(), Some("lag"));
        assert_eq!(md.unit_definitions.len(), 2);
        let w = md.unit_definition("W").unwrap();
        let bu = w.base_unit.unwrap();
        assert_eq!((bu.kg, bu.m, bu.s, bu.rad), (1, 2, -3, 0));
        assert_eq!(bu.factor, 1.0);
        assert_eq!(w.display_units[0].name, "MW");
        assert_eq!(w.display_units[0].factor, 1e-6);
        assert_eq!(md.log_categories.len(), 2);
        assert_eq!(
            md.log_categories[0].description.as_deref(),
            Some("everything")
        );
        let de = md.default_experiment.unwrap();
        assert_eq!(de.stop_time, Some(5.0));
        assert_eq!(de.step_size, Some(0.01));
        assert_eq!(de.tolerance, None);
        assert_eq!(md.model_variables.len(), 9);
    }

    #[test]
    fn variables_types_defaults_and_annotations() {
        let md = parse(XML).unwrap();
        let u = md.variable("u").unwrap();
        assert_eq!(u.causality, Causality::Input);
        assert_eq!(u.start_real(), Some(1.0));
        assert_eq!(u.unit(), Some("s"));
        match &u.ty {
            VariableType::Real { min, .. } => assert_eq!(*min, Some(f64::NEG_INFINITY)),
            other => panic!("{other:?}"),
        }
        let y = md.variable("y").unwrap();
        assert_eq!(
            y.variability,
            Variability::Continuous,
            "default variability"
        );
        assert_eq!(y.initial, Some(Initial::Exact));
        assert_eq!(y.unit(), Some("W"));
        assert_eq!(y.display_unit(), Some("MW"));
        assert_eq!(y.description.as_deref(), Some("the \"output\" & more"));
        let k = md.variable("k").unwrap();
        assert_eq!(k.start_integer(), Some(-3));
        assert!(k.is_integer());
        assert_eq!(k.ty.name(), "Integer");
        let on = md.variable("on").unwrap();
        assert_eq!(on.start_boolean(), Some(true), "1 is true");
        assert_eq!(on.can_handle_multiple_set_per_time_instant, Some(false));
        assert_eq!(md.variable("off").unwrap().start_boolean(), Some(false));
        assert_eq!(md.variable("label").unwrap().start_string(), Some("a b"));
        let mode = md.variable("mode").unwrap();
        assert_eq!(mode.start_integer(), Some(2));
        assert!(matches!(mode.ty, VariableType::Enumeration { .. }));
        let internal = md.variable("internal").unwrap();
        assert_eq!(internal.causality, Causality::Local, "default causality");
        assert!(internal.is_real());
        assert_eq!(internal.start_real(), None);
        assert!(md.variable("nope").is_none());
        assert_eq!(md.variable_by_index(2).unwrap().name, "y");
        assert!(md.variable_by_index(0).is_none());
        assert!(md.variable_by_index(10).is_none());
    }

    #[test]
    fn causality_helpers_and_model_structure() {
        let md = parse(XML).unwrap();
        let names = |v: Vec<&ScalarVariable>| v.iter().map(|v| v.name.clone()).collect::<Vec<_>>();
        assert_eq!(names(md.inputs()), ["u"]);
        assert_eq!(names(md.outputs()), ["y", "flag"]);
        assert_eq!(names(md.parameters()), ["k", "on", "off", "label", "mode"]);
        let ms = &md.model_structure;
        assert_eq!(ms.outputs.len(), 2);
        assert_eq!(ms.outputs[0].index, 2);
        assert_eq!(ms.outputs[0].dependencies, Some(vec![]));
        assert_eq!(ms.outputs[1].dependencies, Some(vec![1, 3]));
        assert_eq!(
            ms.outputs[1].dependencies_kind,
            Some(vec!["dependent".to_string(), "fixed".to_string()])
        );
        assert_eq!(ms.initial_unknowns.len(), 1);
        assert_eq!(ms.initial_unknowns[0].dependencies, None);
        assert!(ms.derivatives.is_empty());
    }

    #[test]
    fn minimal_document_defaults() {
        let md = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables/><ModelStructure/></fmiModelDescription>"#,
        )
        .unwrap();
        assert!(md.co_simulation.is_none());
        assert!(md.model_variables.is_empty());
        assert!(md.default_experiment.is_none());
        assert!(md.unit_definitions.is_empty());
        assert_eq!(md.model_structure, ModelStructure::default());
        let md =
            parse(r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"/>"#).unwrap();
        assert!(md.model_variables.is_empty());
    }

    #[test]
    fn rejects_other_versions() {
        let e = parse(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t"/>"#,
        )
        .unwrap_err();
        assert_eq!(
            e,
            ParseError::FmiVersion {
                found: Some("3.0".into())
            }
        );
        assert!(e.to_string().contains("\"3.0\""), "{e}");
        let e = parse(r#"<fmiModelDescription modelName="m" guid="g"/>"#).unwrap_err();
        assert_eq!(e, ParseError::FmiVersion { found: None });
        let e = parse(r#"<html/>"#).unwrap_err();
        assert!(matches!(e, ParseError::NotModelDescription { ref root } if root == "html"));
    }

    #[test]
    fn syntax_errors_have_a_position() {
        let xml = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"g\">\n  <ModelVariables>\n  </ModelVariablez>\n</fmiModelDescription>";
        let e = parse(xml).unwrap_err();
        match &e {
            ParseError::Xml {
                line: Some(3),
                column: Some(_),
                ..
            } => {}
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("line 3"), "{e}");
        let e = parse("").unwrap_err();
        assert!(matches!(e, ParseError::Xml { .. }), "{e:?}");
    }

    #[test]
    fn structure_errors_are_reported() {
        // missing guid
        let e = parse(r#"<fmiModelDescription fmiVersion="2.0" modelName="m"/>"#).unwrap_err();
        assert!(e.to_string().contains("guid"), "{e}");
        // a variable without type element
        let e = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables><ScalarVariable name="v" valueReference="1"/></ModelVariables></fmiModelDescription>"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("no type element"), "{e}");
        // a bad boolean
        let e = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables><ScalarVariable name="v" valueReference="1"><Boolean start="yes"/></ScalarVariable></ModelVariables></fmiModelDescription>"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("yes"), "{e}");
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("abc", 0), (1, 1));
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
        assert_eq!(line_column("é\nxé", 6), (2, 3));
        assert_eq!(line_column("é\nxé", 5), (2, 2), "inside a character");
        assert_eq!(line_column("ab", 99), (1, 3));
    }
}
