//! `<ScalarVariable>`: causality, variability, initial, and the type element with its
//! attributes.

use super::de::*;
use serde::Deserialize;
use serde::de::IgnoredAny;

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
    /// `declaredType`: the name of a `TypeDefinitions/SimpleType`.
    pub fn declared_type(&self) -> Option<&str> {
        match self {
            VariableType::Real { declared_type, .. }
            | VariableType::Integer { declared_type, .. }
            | VariableType::Boolean { declared_type, .. }
            | VariableType::String { declared_type, .. }
            | VariableType::Enumeration { declared_type, .. } => declared_type.as_deref(),
        }
    }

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

    /// `initial`, or the default the FMI 2.0 table gives for the causality and variability.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| Initial::default_for(self.causality, self.variability))
    }

    /// Whether a master may set the variable before `fmi2ExitInitializationMode` (FMI 2.0
    /// §4.2.4: an input, or a non-constant variable with `initial` exact or approx).
    pub fn settable_at_start(&self) -> bool {
        self.causality == Causality::Input
            || (self.variability != Variability::Constant
                && matches!(
                    self.effective_initial(),
                    Some(Initial::Exact | Initial::Approx)
                ))
    }

    /// Whether a master may set the variable between steps (FMI 2.0 §4.2.4, slave state
    /// stepComplete: an input, or a tunable parameter).
    pub fn settable_between_steps(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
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
