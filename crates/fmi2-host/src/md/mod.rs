//! `modelDescription.xml` of an FMI 2.0 FMU, parsed with quick-xml's serde support.
//!
//! Only what a Co-Simulation master needs is modelled; unknown elements and attributes
//! (`ModelExchange`, `VendorAnnotations`, tool-specific extensions) are ignored.
//! `TypeDefinitions` are read, and a variable's effective unit, range and enumeration items
//! resolve its `declaredType` ([`ModelDescription::unit_of`], [`ModelDescription::range_of`],
//! [`ModelDescription::items_of`]). Attribute defaults follow the FMI 2.0 schema: `causality="local"`,
//! `variability="continuous"`, every `CoSimulation` capability flag `false`. XSD booleans may be
//! written `true`/`false` or `1`/`0`.
//!
//! [`parse`] first checks well-formedness with quick-xml's reader (so syntax errors carry a
//! line and column) and reads `fmiVersion` from the root element (so an FMI 1.0 or 3.0 file is
//! reported as such rather than as a missing attribute), then maps the document with serde.

use serde::Deserialize;
use serde::de::Deserializer;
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

mod de;
mod elements;
#[cfg(test)]
mod tests;
mod variables;

pub use elements::*;
pub use variables::*;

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
    /// `<TypeDefinitions>`.
    #[serde(
        rename = "TypeDefinitions",
        default,
        deserialize_with = "de_type_definitions"
    )]
    pub type_definitions: Vec<SimpleType>,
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

    /// The type definition called `name`.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions.iter().find(|t| t.name == name)
    }

    /// The `declaredType` of `v`, resolved (`None`: none, or not defined).
    pub fn declared_type_of(&self, v: &ScalarVariable) -> Option<&TypeDefinition> {
        self.simple_type(v.ty.declared_type()?).map(|t| &t.ty)
    }

    /// The unit of a Real variable: its own, else its declared type's.
    pub fn unit_of<'a>(&'a self, v: &'a ScalarVariable) -> Option<&'a str> {
        v.unit().or_else(|| match self.declared_type_of(v)? {
            TypeDefinition::Real { unit, .. } => unit.as_deref(),
            _ => None,
        })
    }

    /// The `[min, max]` of a Real, Integer or Enumeration variable: its own attributes, else its
    /// declared type's, else for an enumeration the range of its items (`None` where unbounded).
    pub fn range_of(&self, v: &ScalarVariable) -> (Option<f64>, Option<f64>) {
        let declared = self.declared_type_of(v);
        let (tmin, tmax) = match declared {
            Some(TypeDefinition::Real { min, max, .. }) => (*min, *max),
            Some(TypeDefinition::Integer { min, max, .. }) => {
                (min.map(f64::from), max.map(f64::from))
            }
            Some(TypeDefinition::Enumeration { items, .. }) => (
                items.iter().map(|i| f64::from(i.value)).reduce(f64::min),
                items.iter().map(|i| f64::from(i.value)).reduce(f64::max),
            ),
            _ => (None, None),
        };
        let (own_min, own_max) = match &v.ty {
            VariableType::Real { min, max, .. } => (*min, *max),
            VariableType::Integer { min, max, .. } | VariableType::Enumeration { min, max, .. } => {
                (min.map(f64::from), max.map(f64::from))
            }
            _ => (None, None),
        };
        (own_min.or(tmin), own_max.or(tmax))
    }

    /// The items of an Enumeration variable's declared type (empty for other variables).
    pub fn items_of(&self, v: &ScalarVariable) -> &[EnumerationItem] {
        match (&v.ty, self.declared_type_of(v)) {
            (VariableType::Enumeration { .. }, Some(TypeDefinition::Enumeration { items, .. })) => {
                items
            }
            _ => &[],
        }
    }
}

// Wrappers of repeated children.

#[derive(Deserialize)]
struct UnitList {
    #[serde(rename = "Unit", default)]
    items: Vec<Unit>,
}

#[derive(Deserialize)]
struct TypeList {
    #[serde(rename = "SimpleType", default)]
    items: Vec<SimpleType>,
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

fn de_type_definitions<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<SimpleType>, D::Error> {
    TypeList::deserialize(d).map(|l| l.items)
}

fn de_log_categories<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<LogCategory>, D::Error> {
    CategoryList::deserialize(d).map(|l| l.items)
}

fn de_model_variables<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<ScalarVariable>, D::Error> {
    VariableList::deserialize(d).map(|l| l.items)
}

pub(super) fn de_unknowns<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Unknown>, D::Error> {
    UnknownList::deserialize(d).map(|l| l.items)
}
