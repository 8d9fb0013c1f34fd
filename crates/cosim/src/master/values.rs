//! Scenario values checked against the variable they set, when the scenario is resolved (never
//! inside the FMU): the type, the range of the FMI type and the variable's (or its declared
//! type's) `min`/`max`, enumeration items by name or number, and whether the variable may be set
//! at that moment (FMI 2.0 §4.2.4): before initialisation an input or a non-constant variable
//! with `initial` exact or approx; between steps an input or a tunable parameter. The value comes
//! back converted to the variable's type, so nothing is converted again when it is set.

use crate::scenario::Value;
use fmi2_host::{Causality, ModelDescription, ScalarVariable, Variability, VariableType};

/// When a scenario value reaches its FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Moment {
    /// A parameter or start value: before `fmi2ExitInitializationMode`.
    Start,
    /// An `[[event]]`: between two steps.
    Event,
}

/// Why a value cannot go to its variable: a message naming the variable, the value and the rule
/// it breaks (`'a.n' = 2.5: 'a.n' is an Integer, give a whole number`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ValueError {
    /// The message.
    pub message: String,
}

/// Checks `value` for variable `v` of `md` (named `full` in messages) set at `moment`, and
/// returns it in the variable's type: `Real`, `Int` (Integer and Enumeration, within `i32`),
/// `Bool` or `Str`.
///
/// # Errors
/// A [`ValueError`] naming the variable, the value and the rule it breaks.
pub fn check(
    md: &ModelDescription,
    v: &ScalarVariable,
    full: &str,
    value: &Value,
    moment: Moment,
) -> Result<Value, ValueError> {
    checked(md, v, full, value, moment).map_err(|message| ValueError { message })
}

/// [`check`], with the message as text.
fn checked(
    md: &ModelDescription,
    v: &ScalarVariable,
    full: &str,
    value: &Value,
    moment: Moment,
) -> Result<Value, String> {
    settable(v, full, moment)?;
    let shown = show(value);
    let typed = match &v.ty {
        VariableType::Real { .. } => match value {
            Value::Real(x) if x.is_finite() => Value::Real(*x),
            Value::Int(i) => Value::Real(*i as f64),
            Value::Real(_) => return Err(format!("'{full}' = {shown}: a Real must be finite")),
            _ => {
                return Err(format!(
                    "'{full}' = {shown}: '{full}' is a Real, give a number"
                ));
            }
        },
        VariableType::Integer { .. } => Value::Int(integer(full, value, "an Integer")?),
        VariableType::Enumeration { .. } => {
            let items = md.items_of(v);
            let number = match value {
                Value::Str(name) => match items.iter().find(|i| &i.name == name) {
                    Some(item) => i64::from(item.value),
                    None => {
                        return Err(format!(
                            "'{full}' = {shown}: not an item of its enumeration ({})",
                            list(items)
                        ));
                    }
                },
                other => integer(full, other, "an Enumeration")?,
            };
            if !items.is_empty() && !items.iter().any(|i| i64::from(i.value) == number) {
                return Err(format!(
                    "'{full}' = {shown}: not an item of its enumeration ({})",
                    list(items)
                ));
            }
            Value::Int(number)
        }
        VariableType::Boolean { .. } => match value {
            Value::Bool(b) => Value::Bool(*b),
            Value::Int(0) => Value::Bool(false),
            Value::Int(1) => Value::Bool(true),
            _ => {
                return Err(format!(
                    "'{full}' = {shown}: '{full}' is a Boolean, give true or false"
                ));
            }
        },
        VariableType::String { .. } => match value {
            Value::Str(s) => Value::Str(s.clone()),
            _ => {
                return Err(format!(
                    "'{full}' = {shown}: '{full}' is a String, give a quoted string"
                ));
            }
        },
    };
    if let Value::Real(_) | Value::Int(_) = typed {
        let x = typed.as_f64();
        let (min, max) = md.range_of(v);
        if let Some(lo) = min.filter(|lo| x < *lo) {
            return Err(format!("'{full}' = {shown} is below its min {lo}"));
        }
        if let Some(hi) = max.filter(|hi| x > *hi) {
            return Err(format!("'{full}' = {shown} is above its max {hi}"));
        }
    }
    Ok(typed)
}

/// Whether `v` may be set at `moment`.
fn settable(v: &ScalarVariable, full: &str, moment: Moment) -> Result<(), String> {
    let what = describe(v);
    if v.variability == Variability::Constant {
        return Err(format!("'{full}' is {what}: a constant cannot be set"));
    }
    match moment {
        Moment::Start if !v.settable_at_start() => Err(format!(
            "'{full}' is {what}: only inputs and variables with initial = \"exact\" or \"approx\" can be given a start value"
        )),
        Moment::Event if !v.settable_between_steps() => Err(format!(
            "'{full}' is {what}: an event can set only inputs and tunable parameters{}",
            if v.causality == Causality::Parameter {
                " (a fixed parameter is set before initialisation, in the instance's parameters)"
            } else {
                ""
            }
        )),
        _ => Ok(()),
    }
}

/// "a fixed parameter", "an output with initial = calculated", ...
fn describe(v: &ScalarVariable) -> String {
    let initial = v
        .effective_initial()
        .map(|i| format!(" with initial = \"{}\"", i.xml_name()))
        .unwrap_or_default();
    format!(
        "a {} {} {}{initial}",
        v.variability.xml_name(),
        v.ty.name(),
        v.causality.xml_name()
    )
}

/// A whole number within `i32` (an integral Real is accepted: `3.0` is 3).
fn integer(full: &str, value: &Value, what: &str) -> Result<i64, String> {
    let shown = show(value);
    let n = match value {
        Value::Int(i) => *i,
        Value::Real(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e18 => *x as i64,
        Value::Real(_) => {
            return Err(format!(
                "'{full}' = {shown}: '{full}' is {what}, give a whole number"
            ));
        }
        _ => {
            return Err(format!(
                "'{full}' = {shown}: '{full}' is {what}, give a number"
            ));
        }
    };
    if i32::try_from(n).is_err() {
        return Err(format!(
            "'{full}' = {shown} is outside the range of an FMI Integer [{}, {}]",
            i32::MIN,
            i32::MAX
        ));
    }
    Ok(n)
}

fn list(items: &[fmi2_host::EnumerationItem]) -> String {
    items
        .iter()
        .map(|i| format!("{} = {}", i.name, i.value))
        .collect::<Vec<_>>()
        .join(", ")
}

fn show(value: &Value) -> String {
    match value {
        Value::Bool(b) => b.to_string(),
        Value::Int(i) => i.to_string(),
        Value::Real(x) => format!("{x:?}"),
        Value::Str(s) => format!("\"{s}\""),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
  <CoSimulation modelIdentifier="m"/>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration><Item name="off" value="1"/><Item name="run" value="3"/></Enumeration></SimpleType>
    <SimpleType name="Share"><Real unit="1" min="0" max="1"/></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="e" valueReference="0" causality="parameter" variability="tunable"><Real declaredType="Share" start="0.5"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="2" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="3" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="4" causality="parameter" variability="fixed"><String start="x"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="guess" valueReference="6" causality="local" initial="approx"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="c" valueReference="7" causality="local" variability="constant"><Real start="9"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="8" causality="input"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="6"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    fn run(name: &str, value: Value, moment: Moment) -> Result<Value, String> {
        let md = ModelDescription::from_xml(XML).unwrap();
        let v = md.variable(name).unwrap();
        check(&md, v, &format!("a.{name}"), &value, moment).map_err(|e| e.message)
    }

    #[test]
    fn values_come_back_in_the_variables_type() {
        use Moment::Start;
        assert_eq!(run("e", Value::Int(1), Start), Ok(Value::Real(1.0)));
        assert_eq!(run("n", Value::Real(3.0), Start), Ok(Value::Int(3)));
        assert_eq!(
            run("mode", Value::Str("run".into()), Start),
            Ok(Value::Int(3))
        );
        assert_eq!(run("mode", Value::Int(1), Start), Ok(Value::Int(1)));
        assert_eq!(run("on", Value::Int(1), Start), Ok(Value::Bool(true)));
        assert_eq!(
            run("label", Value::Str("b".into()), Start),
            Ok(Value::Str("b".into()))
        );
        // A local with initial = approx may get a start value (FMI 2.0 §4.2.4).
        assert_eq!(run("guess", Value::Real(1.5), Start), Ok(Value::Real(1.5)));
    }

    #[test]
    fn each_rule_is_named_in_the_message() {
        use Moment::{Event, Start};
        let cases: [(&str, Value, Moment, &str); 12] = [
            (
                "e",
                Value::Str("abc".into()),
                Start,
                "is a Real, give a number",
            ),
            ("e", Value::Real(5.0), Start, "above its max 1"),
            ("e", Value::Real(-0.1), Start, "below its min 0"),
            ("e", Value::Real(f64::NAN), Start, "must be finite"),
            ("n", Value::Real(2.7), Start, "give a whole number"),
            (
                "n",
                Value::Int(3_000_000_000),
                Start,
                "outside the range of an FMI Integer",
            ),
            (
                "mode",
                Value::Str("fast".into()),
                Start,
                "not an item of its enumeration (off = 1, run = 3)",
            ),
            ("mode", Value::Int(2), Start, "not an item"),
            ("on", Value::Real(1.0), Start, "is a Boolean"),
            (
                "y",
                Value::Real(1.0),
                Start,
                "output with initial = \"calculated\"",
            ),
            ("c", Value::Real(1.0), Start, "a constant cannot be set"),
            (
                "n",
                Value::Int(2),
                Event,
                "a fixed parameter is set before initialisation",
            ),
        ];
        for (name, value, moment, expected) in cases {
            let e = run(name, value.clone(), moment).unwrap_err();
            assert!(e.contains(expected), "{name} = {value:?}: {e}");
            assert!(e.contains(&format!("'a.{name}'")), "{e}");
        }
        assert!(run("e", Value::Real(0.2), Event).is_ok(), "tunable");
        assert!(run("u", Value::Real(0.2), Event).is_ok(), "input");
        assert!(run("guess", Value::Real(0.2), Event).is_err(), "local");
    }
}
