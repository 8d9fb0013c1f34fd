//! The variable table: one source of truth for an FMU's interface.
//!
//! The FMU runtime dispatches `fmi2Get*`/`fmi2Set*` on it, checks causality and variability
//! against the FMI state, takes its start values as the instance defaults, and the packager
//! writes `modelDescription.xml` (and the GUID) from the very same table.

/// FMI 2.0 base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (i32).
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl ScalarType {
    /// The XML element name.
    pub fn xml_name(self) -> &'static str {
        match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
        }
    }
}

/// `causality` attribute (written by the table, read by the importer; default `local`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// Set before initialisation (and during it), fixed or tunable afterwards.
    Parameter,
    /// Computed from parameters.
    CalculatedParameter,
    /// Set by the master every step.
    Input,
    /// Read by the master.
    Output,
    /// Internal (exposed for inspection only).
    #[default]
    Local,
    /// The independent variable (time); read from other exporters' FMUs, never written here.
    Independent,
}

impl Causality {
    /// The XML attribute value.
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// `variability` attribute (default `continuous`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialisation.
    Fixed,
    /// May change at event instants (between steps) when the master sets it.
    Tunable,
    /// Changes only at discrete instants.
    Discrete,
    /// Changes continuously (Real only).
    #[default]
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// The start value is a guess.
    Approx,
    /// Computed during initialisation; no start value.
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

impl Initial {
    /// The `initial` a variable has when the attribute is absent (FMI 2.0 §2.2.7, the table of
    /// causality and variability): `None` where no `initial` applies (inputs, the independent
    /// variable) or the combination is not allowed.
    pub fn default_for(causality: Causality, variability: Variability) -> Option<Initial> {
        use Causality as C;
        use Variability as V;
        match (causality, variability) {
            (C::Parameter, V::Fixed | V::Tunable) => Some(Initial::Exact),
            (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(Initial::Calculated),
            (C::Output | C::Local, V::Constant) => Some(Initial::Exact),
            (C::Local, V::Fixed | V::Tunable) => Some(Initial::Calculated),
            (C::Output | C::Local, V::Discrete | V::Continuous) => Some(Initial::Calculated),
            _ => None,
        }
    }
}

/// A start value (its type must match the variable's [`ScalarType`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Real start value.
    Real(f64),
    /// Integer start value.
    Integer(i32),
    /// Boolean start value.
    Boolean(bool),
    /// String start value.
    String(String),
}

/// An optional (unit, display unit) pair, e.g. `Some(("rad", Some("deg")))`.
pub type Unit = Option<(&'static str, Option<&'static str>)>;

/// One scalar variable of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct VarSpec {
    /// Structured name, e.g. `turbine[2].yaw`.
    pub name: String,
    /// Value reference, unique across all types of the table.
    pub vr: u32,
    /// Base type.
    pub ty: ScalarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` attribute (`None`: the attribute is omitted, as for inputs).
    pub initial: Option<Initial>,
    /// Start value (required for inputs, parameters, exact and approx).
    pub start: Option<Start>,
    /// SI unit name (must be in the table's [`UnitDef`]s).
    pub unit: Option<&'static str>,
    /// Display unit (deg, rpm, kN, MW...), a display unit of `unit`.
    pub display_unit: Option<&'static str>,
    /// Lower limit (Real and Integer), checked by the runtime on every set.
    pub min: Option<f64>,
    /// Upper limit (Real and Integer), checked by the runtime on every set.
    pub max: Option<f64>,
    /// Human-readable description (ASCII).
    pub description: String,
    /// Outputs only: value references of the inputs this output depends on *directly*
    /// (`Some(vec![])` = no direct feedthrough, written as `dependencies=""`; `None` = all).
    pub dependencies: Option<Vec<u32>>,
}

impl VarSpec {
    /// A Real variable with the given name, vr, causality and variability; other fields empty.
    pub fn real(
        name: impl Into<String>,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        let initial = default_initial(causality, variability);
        Self {
            name: name.into(),
            vr,
            ty: ScalarType::Real,
            causality,
            variability,
            initial,
            start: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: String::new(),
            dependencies: None,
        }
    }

    /// An Integer variable (discrete or fixed/tunable parameter).
    pub fn integer(
        name: impl Into<String>,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        Self {
            ty: ScalarType::Integer,
            ..Self::real(name, vr, causality, variability)
        }
    }

    /// A Boolean variable.
    pub fn boolean(
        name: impl Into<String>,
        vr: u32,
        causality: Causality,
        variability: Variability,
    ) -> Self {
        Self {
            ty: ScalarType::Boolean,
            ..Self::real(name, vr, causality, variability)
        }
    }

    /// A fixed Real parameter with start value, optional (unit, display unit), range and
    /// description.
    pub fn real_parameter(
        name: &str,
        vr: u32,
        start: f64,
        unit: Unit,
        lo: f64,
        hi: f64,
        description: &str,
    ) -> Self {
        Self::real(name, vr, Causality::Parameter, Variability::Fixed)
            .start_real(start)
            .with_unit(unit)
            .range(Some(lo), Some(hi))
            .describe(description)
    }

    /// A fixed Integer parameter with start value, range and description.
    pub fn integer_parameter(
        name: &str,
        vr: u32,
        start: i32,
        lo: i32,
        hi: i32,
        description: &str,
    ) -> Self {
        Self::integer(name, vr, Causality::Parameter, Variability::Fixed)
            .start(Start::Integer(start))
            .range(Some(f64::from(lo)), Some(f64::from(hi)))
            .describe(description)
    }

    /// A fixed Boolean parameter.
    pub fn boolean_parameter(name: &str, vr: u32, start: bool, description: &str) -> Self {
        Self::boolean(name, vr, Causality::Parameter, Variability::Fixed)
            .start(Start::Boolean(start))
            .describe(description)
    }

    /// A fixed String parameter.
    pub fn string_parameter(name: &str, vr: u32, start: &str, description: &str) -> Self {
        Self {
            ty: ScalarType::String,
            ..Self::real(name, vr, Causality::Parameter, Variability::Fixed)
        }
        .start(Start::String(start.to_string()))
        .describe(description)
    }

    /// A continuous Real input with start value, optional unit and description.
    pub fn real_input(name: &str, vr: u32, start: f64, unit: Unit, description: &str) -> Self {
        Self::real(name, vr, Causality::Input, Variability::Continuous)
            .start_real(start)
            .with_unit(unit)
            .describe(description)
    }

    /// Sets the base type (the constructors start from Real).
    pub fn of_type(mut self, ty: ScalarType) -> Self {
        self.ty = ty;
        self
    }

    /// Sets both limits of the range.
    pub fn limits(self, min: f64, max: f64) -> Self {
        self.range(Some(min), Some(max))
    }

    /// Sets an optional (unit, display unit).
    pub fn with_unit(self, unit: Unit) -> Self {
        match unit {
            Some((u, d)) => self.unit(u, d),
            None => self,
        }
    }

    /// Sets the start value.
    pub fn start(mut self, start: Start) -> Self {
        self.start = Some(start);
        self
    }

    /// Sets a Real start value.
    pub fn start_real(self, v: f64) -> Self {
        self.start(Start::Real(v))
    }

    /// Sets the unit and optional display unit.
    pub fn unit(mut self, unit: &'static str, display_unit: Option<&'static str>) -> Self {
        self.unit = Some(unit);
        self.display_unit = display_unit;
        self
    }

    /// Sets the range.
    pub fn range(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    /// Sets the description.
    pub fn describe(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// Sets the `initial` attribute.
    pub fn initial(mut self, initial: Option<Initial>) -> Self {
        self.initial = initial;
        self
    }

    /// Sets the direct dependencies of an output.
    pub fn depends_on(mut self, deps: Vec<u32>) -> Self {
        self.dependencies = Some(deps);
        self
    }

    /// The start value as f64 (Real, Integer and Boolean), if any.
    pub fn start_as_f64(&self) -> Option<f64> {
        match &self.start {
            Some(Start::Real(v)) => Some(*v),
            Some(Start::Integer(v)) => Some(f64::from(*v)),
            Some(Start::Boolean(b)) => Some(if *b { 1.0 } else { 0.0 }),
            _ => None,
        }
    }
}

/// The default `initial` for a causality/variability pair, as the standard's table gives it.
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    match (causality, variability) {
        (Causality::Parameter, _) => Some(Initial::Exact),
        (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
        (Causality::Input, _) => None,
        (Causality::Output, Variability::Constant) => Some(Initial::Exact),
        (Causality::Output, _) => Some(Initial::Calculated),
        (Causality::Local, Variability::Constant) => Some(Initial::Exact),
        (Causality::Local, _) => Some(Initial::Calculated),
        (Causality::Independent, _) => None,
    }
}

/// A unit with its SI base-unit exponents and display units.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDef {
    /// Unit name as used in `unit=`.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i8; 8],
    /// Display units: (name, factor, offset); display = factor*value + offset.
    pub display: Vec<(&'static str, f64, f64)>,
}

/// A log category declared in `<LogCategories>`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    /// Category name.
    pub name: &'static str,
    /// Description.
    pub description: &'static str,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time \[s].
    pub start_time: f64,
    /// Stop time \[s].
    pub stop_time: f64,
    /// Preferred communication step \[s].
    pub step_size: f64,
    /// Relative tolerance (omitted when `None`).
    pub tolerance: Option<f64>,
}

/// The whole interface of one FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct VarTable {
    /// `modelName`.
    pub model_name: String,
    /// `modelIdentifier` (a C identifier; the binary's file stem).
    pub model_identifier: String,
    /// Model description.
    pub description: String,
    /// Model version.
    pub version: String,
    /// The variables, in `ModelVariables` order (index = position + 1).
    pub variables: Vec<VarSpec>,
    /// Unit definitions (only the used ones are written).
    pub units: Vec<UnitDef>,
    /// Log categories.
    pub log_categories: Vec<LogCategory>,
    /// Default experiment.
    pub default_experiment: Option<DefaultExperiment>,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
}

impl VarTable {
    /// Finds a variable by value reference.
    pub fn by_vr(&self, vr: u32) -> Option<&VarSpec> {
        self.variables.iter().find(|v| v.vr == vr)
    }

    /// Finds a variable by name.
    pub fn by_name(&self, name: &str) -> Option<&VarSpec> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Checks the table's internal consistency (unique names and value references, legal
    /// causality/variability/initial combinations, start rules, declared units).
    ///
    /// # Errors
    /// [`TableProblems`]: every problem found, one message each.
    pub fn check(&self) -> Result<(), TableProblems> {
        let mut problems = Vec::new();
        let mut names = std::collections::HashSet::new();
        let mut vrs = std::collections::HashSet::new();
        if !is_c_identifier(&self.model_identifier) {
            problems.push(format!(
                "modelIdentifier '{}' is not a C identifier",
                self.model_identifier
            ));
        }
        for v in &self.variables {
            if !names.insert(v.name.as_str()) {
                problems.push(format!("duplicate variable name '{}'", v.name));
            }
            if !vrs.insert(v.vr) {
                problems.push(format!("duplicate value reference {} ('{}')", v.vr, v.name));
            }
            if !v.name.is_ascii() || !v.description.is_ascii() {
                problems.push(format!(
                    "variable '{}': name and description must be ASCII",
                    v.name
                ));
            }
            if let Err(e) = check_combination(v) {
                problems.push(format!("variable '{}': {e}", v.name));
            }
            for u in v.unit.iter().chain(v.display_unit.iter()) {
                let known = self
                    .units
                    .iter()
                    .any(|d| d.name == *u || d.display.iter().any(|x| x.0 == *u));
                if !known {
                    problems.push(format!("variable '{}': unit '{u}' is not defined", v.name));
                }
            }
            if let Some(du) = v.display_unit {
                let ok = v
                    .unit
                    .and_then(|u| self.units.iter().find(|d| d.name == u))
                    .is_some_and(|d| d.display.iter().any(|x| x.0 == du));
                if !ok {
                    problems.push(format!(
                        "variable '{}': display unit '{du}' is not a display unit of its unit",
                        v.name
                    ));
                }
            }
        }
        if let Some(de) = self.default_experiment
            && !(de.stop_time > de.start_time && de.step_size > 0.0)
        {
            problems
                .push("DefaultExperiment needs stopTime > startTime and stepSize > 0".to_string());
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(TableProblems(problems))
        }
    }
}

/// The problems [`VarTable::check`] found, one message each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid variable table: {}", .0.join("; "))]
pub struct TableProblems(pub Vec<String>);

impl TableProblems {
    /// The messages.
    pub fn iter(&self) -> impl Iterator<Item = &String> {
        self.0.iter()
    }
}

/// Why a variable's causality/variability/initial/start combination is illegal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum CombinationError {
    #[error("non-Real variables cannot be continuous")]
    ContinuousNonReal,
    #[error("illegal combination {0:?}/{1:?}")]
    Illegal(Causality, Variability),
    #[error("initial {0:?} not allowed for {1:?}/{2:?}")]
    Initial(Option<Initial>, Causality, Variability),
    #[error("a start value is required")]
    StartRequired,
    #[error("a start value is forbidden with initial=calculated")]
    StartForbidden,
    #[error("start value type does not match the variable type")]
    StartType,
    #[error("start {0} below min {1}")]
    StartBelowMin(f64, f64),
    #[error("start {0} above max {1}")]
    StartAboveMax(f64, f64),
    #[error("only outputs carry dependencies")]
    Dependencies,
}

fn check_combination(v: &VarSpec) -> Result<(), CombinationError> {
    use Causality as C;
    use Variability as V;
    if v.ty != ScalarType::Real && v.variability == V::Continuous {
        return Err(CombinationError::ContinuousNonReal);
    }
    let allowed: &[Option<Initial>] = match (v.causality, v.variability) {
        (C::Parameter, V::Fixed | V::Tunable) => &[Some(Initial::Exact)],
        (C::CalculatedParameter, V::Fixed | V::Tunable) => {
            &[Some(Initial::Calculated), Some(Initial::Approx)]
        }
        (C::Input, V::Discrete | V::Continuous) => &[None],
        (C::Output, V::Constant) => &[Some(Initial::Exact)],
        (C::Output, V::Discrete | V::Continuous) => &[
            Some(Initial::Calculated),
            Some(Initial::Exact),
            Some(Initial::Approx),
        ],
        (C::Local, V::Constant) => &[Some(Initial::Exact)],
        (C::Local, V::Fixed | V::Tunable) => &[Some(Initial::Calculated), Some(Initial::Approx)],
        (C::Local, V::Discrete | V::Continuous) => &[
            Some(Initial::Calculated),
            Some(Initial::Exact),
            Some(Initial::Approx),
        ],
        _ => {
            return Err(CombinationError::Illegal(v.causality, v.variability));
        }
    };
    if !allowed.contains(&v.initial) {
        return Err(CombinationError::Initial(
            v.initial,
            v.causality,
            v.variability,
        ));
    }
    let needs_start =
        v.causality == C::Input || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
    let forbids_start = v.initial == Some(Initial::Calculated);
    if needs_start && v.start.is_none() {
        return Err(CombinationError::StartRequired);
    }
    if forbids_start && v.start.is_some() {
        return Err(CombinationError::StartForbidden);
    }
    if let Some(s) = &v.start {
        let ok = matches!(
            (s, v.ty),
            (Start::Real(_), ScalarType::Real)
                | (Start::Integer(_), ScalarType::Integer)
                | (Start::Boolean(_), ScalarType::Boolean)
                | (Start::String(_), ScalarType::String)
        );
        if !ok {
            return Err(CombinationError::StartType);
        }
        if let (Some(x), Some(lo)) = (v.start_as_f64(), v.min)
            && x < lo
        {
            return Err(CombinationError::StartBelowMin(x, lo));
        }
        if let (Some(x), Some(hi)) = (v.start_as_f64(), v.max)
            && x > hi
        {
            return Err(CombinationError::StartAboveMax(x, hi));
        }
    }
    if v.causality != C::Output && v.dependencies.is_some() {
        return Err(CombinationError::Dependencies);
    }
    Ok(())
}

/// True for a valid C identifier (the `modelIdentifier` rule).
pub fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The SI units (with display units) used across this workspace's FMUs.
pub fn standard_units() -> Vec<UnitDef> {
    use std::f64::consts::PI;
    let deg = 180.0 / PI;
    vec![
        UnitDef {
            name: "m",
            base: [0, 1, 0, 0, 0, 0, 0, 0],
            display: vec![],
        },
        UnitDef {
            name: "s",
            base: [0, 0, 1, 0, 0, 0, 0, 0],
            display: vec![],
        },
        UnitDef {
            name: "m/s",
            base: [0, 1, -1, 0, 0, 0, 0, 0],
            display: vec![],
        },
        UnitDef {
            name: "m/s2",
            base: [0, 1, -2, 0, 0, 0, 0, 0],
            display: vec![],
        },
        UnitDef {
            name: "rad",
            base: [0, 0, 0, 0, 0, 0, 0, 1],
            display: vec![("deg", deg, 0.0)],
        },
        UnitDef {
            name: "rad/s",
            base: [0, 0, -1, 0, 0, 0, 0, 1],
            display: vec![("rpm", 60.0 / (2.0 * PI), 0.0), ("deg/s", deg, 0.0)],
        },
        UnitDef {
            name: "N",
            base: [1, 1, -2, 0, 0, 0, 0, 0],
            display: vec![("kN", 1e-3, 0.0)],
        },
        UnitDef {
            name: "N.m",
            base: [1, 2, -2, 0, 0, 0, 0, 0],
            display: vec![("kN.m", 1e-3, 0.0)],
        },
        UnitDef {
            name: "N.m/s",
            base: [1, 2, -3, 0, 0, 0, 0, 0],
            display: vec![("kN.m/s", 1e-3, 0.0)],
        },
        UnitDef {
            name: "W",
            base: [1, 2, -3, 0, 0, 0, 0, 0],
            display: vec![("kW", 1e-3, 0.0), ("MW", 1e-6, 0.0)],
        },
        UnitDef {
            name: "kg",
            base: [1, 0, 0, 0, 0, 0, 0, 0],
            display: vec![],
        },
        UnitDef {
            name: "N.s/m",
            base: [1, 0, -1, 0, 0, 0, 0, 0],
            display: vec![],
        },
        UnitDef {
            name: "1/s",
            base: [0, 0, -1, 0, 0, 0, 0, 0],
            display: vec![],
        },
    ]
}

/// The log categories every FMU of this workspace declares.
pub fn standard_log_categories() -> Vec<LogCategory> {
    vec![
        LogCategory {
            name: "logEvents",
            description: "Initialisation, parameter and mode changes",
        },
        LogCategory {
            name: "logStatusWarning",
            description: "Warnings (clipped inputs, fallbacks)",
        },
        LogCategory {
            name: "logStatusDiscard",
            description: "Discarded steps",
        },
        LogCategory {
            name: "logStatusError",
            description: "Errors (illegal calls, bad inputs)",
        },
        LogCategory {
            name: "logStatusFatal",
            description: "Fatal errors",
        },
        LogCategory {
            name: "logAll",
            description: "Everything, including per-step debug messages",
        },
    ]
}
