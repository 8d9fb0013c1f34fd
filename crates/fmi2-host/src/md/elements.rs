//! The elements of `modelDescription.xml` besides the variables: `<CoSimulation>`,
//! `<DefaultExperiment>`, `<UnitDefinitions>`, `<LogCategories>` and `<ModelStructure>`.

use super::de::*;
use super::de_unknowns;
use serde::Deserialize;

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

/// `<SimpleType>` of `<TypeDefinitions>`: a named type whose attributes a variable with
/// `declaredType` inherits unless it gives them itself (FMI 2.0 §2.2.3).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SimpleType {
    /// `name` (what `declaredType` refers to).
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    /// The type element and its attributes.
    #[serde(rename = "$value")]
    pub ty: TypeDefinition,
}

/// The type element of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub enum TypeDefinition {
    /// `<Real>`.
    Real {
        /// `quantity`.
        #[serde(rename = "@quantity", default)]
        quantity: Option<String>,
        /// `unit`.
        #[serde(rename = "@unit", default)]
        unit: Option<String>,
        /// `displayUnit`.
        #[serde(rename = "@displayUnit", default)]
        display_unit: Option<String>,
        /// `min`.
        #[serde(rename = "@min", default)]
        min: Option<f64>,
        /// `max`.
        #[serde(rename = "@max", default)]
        max: Option<f64>,
        /// `nominal`.
        #[serde(rename = "@nominal", default)]
        nominal: Option<f64>,
    },
    /// `<Integer>`.
    Integer {
        /// `quantity`.
        #[serde(rename = "@quantity", default)]
        quantity: Option<String>,
        /// `min`.
        #[serde(rename = "@min", default)]
        min: Option<i32>,
        /// `max`.
        #[serde(rename = "@max", default)]
        max: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {},
    /// `<String>`.
    String {},
    /// `<Enumeration>` with its items.
    Enumeration {
        /// `quantity`.
        #[serde(rename = "@quantity", default)]
        quantity: Option<String>,
        /// `<Item>`s.
        #[serde(rename = "Item", default)]
        items: Vec<EnumerationItem>,
    },
}

/// `<Item>` of an enumeration type.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct EnumerationItem {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `value`.
    #[serde(rename = "@value")]
    pub value: i32,
    /// `description`.
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
}
