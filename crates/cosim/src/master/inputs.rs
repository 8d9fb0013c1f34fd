//! Inputs from files (`[[input]] file = "wind.csv"`), like fmpy's `--input-file`: a CSV whose
//! first column is the time (`time` or `time [s]`) and whose other columns are named
//! `instance.variable`, optionally followed by ` [unit]`. Each column drives an input of an
//! instance before every step and before initialisation (as its start value): continuous Reals
//! are interpolated linearly between rows, every other variable (discrete Reals, Integers,
//! Enumerations, Booleans, Strings) holds the value of the last row at or before the time.
//! Before the first row the first value holds, after the last row the last one.
//!
//! Everything is checked when the scenario is resolved, with the file and line: the header,
//! the variables (inputs, not connected, not set by events, not in two files), the unit in the
//! header against the variable's, every cell against its variable ([`super::values::check`]), and
//! times that never decrease (a repeated time is a jump: the later row holds from it on).

use super::plan::VarRef;
use super::values::{self, Moment};
use crate::scenario::Value;
use fmi2_host::{ModelDescription, ScalarVariable, Variability, VariableType};

/// One column: the variable, its times and values, and whether it is interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct InputSeries {
    /// The input.
    pub var: VarRef,
    /// Row times \[s], non-decreasing.
    pub times: Vec<f64>,
    /// Values, in the variable's type.
    pub values: Vec<Value>,
    /// Linear interpolation (a continuous Real); otherwise the last value holds.
    pub interpolate: bool,
}

impl InputSeries {
    /// The value at time `t`.
    pub fn at(&self, t: f64) -> Value {
        // The first row after t (a repeated time: after the last of them). A tick's time is
        // `t0 + k h` in floating point: a row within a billionth of it counts as reached.
        let reach = t + 1e-9 * t.abs().max(1.0);
        let next = self.times.partition_point(|x| *x <= reach);
        if next == 0 {
            return self.values[0].clone();
        }
        if next == self.times.len() || !self.interpolate {
            return self.values[next - 1].clone();
        }
        let (t0, t1) = (self.times[next - 1], self.times[next]);
        let (v0, v1) = (self.values[next - 1].as_f64(), self.values[next].as_f64());
        let w = (t - t0) / (t1 - t0);
        Value::Real(v0 + w * (v1 - v0))
    }
}

/// A problem of an input file, at a line (1-based; 0 when none applies).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct InputError {
    /// 1-based line of the CSV file.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Why a column's name cannot be one of the file's variables (reported at the header's line).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct LookupError {
    /// What is wrong, naming the column.
    pub message: String,
}

impl LookupError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        LookupError {
            message: message.into(),
        }
    }
}

/// What the file reader needs of the scenario: a variable by full name (with its model
/// description), or why it cannot be one.
pub type Lookup<'a> =
    dyn FnMut(&str) -> Result<(VarRef, &'a ModelDescription, &'a ScalarVariable), LookupError> + 'a;

/// Parses an input file's text into one series per column.
///
/// # Errors
/// The first problem, with its line.
pub fn parse(text: &str, lookup: &mut Lookup<'_>) -> Result<Vec<InputSeries>, InputError> {
    let at = |line: usize, message: String| InputError { line, message };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header_record = reader
        .headers()
        .map_err(|e| at(1, format!("header: {e}")))?
        .clone();
    let header: Vec<String> = header_record.iter().map(str::to_string).collect();
    // The header's own line: comment (and empty) lines may come before it.
    let first_line = text
        .lines()
        .position(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map_or(1, |i| i + 1);
    match header.first().map(|h| split_unit(h)) {
        Some(("time", None | Some("s"))) => {}
        _ => {
            return Err(at(
                first_line,
                format!(
                    "the first column must be the time, named \"time\" or \"time [s]\" (found {:?})",
                    header.first().map_or("", String::as_str)
                ),
            ));
        }
    }
    if header.len() < 2 {
        return Err(at(
            first_line,
            "no input columns after the time".to_string(),
        ));
    }
    let mut columns = Vec::with_capacity(header.len() - 1);
    for h in &header[1..] {
        let (name, unit) = split_unit(h);
        let (var, md, v) = lookup(name).map_err(|e| at(first_line, e.message))?;
        if let Some(u) = unit {
            match md.unit_of(v) {
                Some(declared) if declared == u => {}
                Some(declared) => {
                    return Err(at(
                        first_line,
                        format!(
                            "column '{h}': unit [{u}], but '{name}' is in [{declared}] (convert the column, or name its unit)"
                        ),
                    ));
                }
                None => {
                    return Err(at(
                        first_line,
                        format!(
                            "column '{h}': unit [{u}], but '{name}' has no unit (drop the unit from the header)"
                        ),
                    ));
                }
            }
        }
        let interpolate =
            matches!(v.ty, VariableType::Real { .. }) && v.variability == Variability::Continuous;
        columns.push((var, md, v, interpolate, Vec::new()));
    }
    let mut times: Vec<f64> = Vec::new();
    // The file's line of each record: the csv reader's own count skips comment lines.
    let mut record_lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty())
        .map(|(i, _)| i + 1)
        .skip(1);
    for record in reader.records() {
        let line = record_lines.next().unwrap_or(0);
        let record = record.map_err(|e| at(line, format!("{e}")))?;
        if record.len() != header.len() {
            return Err(at(
                line,
                format!(
                    "{} fields, but the header has {}",
                    record.len(),
                    header.len()
                ),
            ));
        }
        let t: f64 = record[0]
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| {
                at(
                    line,
                    format!("time '{}' is not a finite number", &record[0]),
                )
            })?;
        if let Some(prev) = times.last().filter(|p| t < **p) {
            return Err(at(
                line,
                format!("time {t} s is before the previous row's {prev} s"),
            ));
        }
        times.push(t);
        for (k, (var, md, v, _, values)) in columns.iter_mut().enumerate() {
            let cell = &record[k + 1];
            let value = cell_value(cell, v);
            let checked = values::check(md, v, &var.name, &value, Moment::Start)
                .map_err(|m| at(line, format!("column '{}': {m}", header[k + 1])))?;
            values.push(checked);
        }
    }
    if times.is_empty() {
        return Err(at(first_line, "no rows".to_string()));
    }
    Ok(columns
        .into_iter()
        .map(|(var, _, _, interpolate, values)| InputSeries {
            var,
            times: times.clone(),
            values,
            interpolate,
        })
        .collect())
}

/// `"a.b [m/s]"` -> (`"a.b"`, `Some("m/s")`).
fn split_unit(h: &str) -> (&str, Option<&str>) {
    // " [" and not "[": `a.x[1]` is a structured name, `a.x [m]` a name and a unit.
    match h.trim().strip_suffix(']').and_then(|s| s.rsplit_once(" [")) {
        Some((name, unit)) => (name.trim(), Some(unit.trim())),
        None => (h.trim(), None),
    }
}

/// A cell as a scenario value of the variable's kind (checked afterwards).
fn cell_value(cell: &str, v: &ScalarVariable) -> Value {
    match &v.ty {
        VariableType::String { .. } => Value::Str(cell.to_string()),
        VariableType::Boolean { .. } => match cell {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            other => other
                .parse::<i64>()
                .map_or_else(|_| Value::Str(other.to_string()), Value::Int),
        },
        _ => {
            if let Ok(i) = cell.parse::<i64>() {
                Value::Int(i)
            } else if let Ok(x) = cell.parse::<f64>() {
                Value::Real(x)
            } else {
                Value::Str(cell.to_string())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_host::Causality;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real unit="m/s" start="0" max="50"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="2" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;

    fn series(text: &str) -> Result<Vec<InputSeries>, InputError> {
        let md = ModelDescription::from_xml(XML).unwrap();
        let md = Box::leak(Box::new(md));
        let mut lookup = |full: &str| {
            let name = full
                .strip_prefix("a.")
                .ok_or_else(|| LookupError::new("unknown instance"))?;
            let v = md
                .variable(name)
                .ok_or_else(|| LookupError::new(format!("no variable {name}")))?;
            let kind = match v.ty {
                VariableType::Real { .. } => super::super::Kind::Real,
                VariableType::Boolean { .. } => super::super::Kind::Boolean,
                _ => super::super::Kind::Integer,
            };
            Ok((
                VarRef {
                    instance: 0,
                    vr: v.value_reference,
                    kind,
                    name: full.to_string(),
                    unit: md.unit_of(v).map(str::to_string),
                    causality: Causality::Input,
                },
                &*md,
                v,
            ))
        };
        parse(text, &mut lookup)
    }

    #[test]
    fn continuous_reals_interpolate_and_the_rest_holds() {
        let s = series("time [s],a.u [m/s],a.n,a.on\n0,10,1,false\n10,20,2,true\n10,30,3,false\n20,30,4,true\n").unwrap();
        let (u, n, on) = (&s[0], &s[1], &s[2]);
        assert!(u.interpolate && !n.interpolate && !on.interpolate);
        assert_eq!(u.at(-5.0), Value::Real(10.0));
        assert_eq!(u.at(5.0), Value::Real(15.0));
        // A repeated time is a jump: from 10 s on the later row holds.
        assert_eq!(u.at(10.0), Value::Real(30.0));
        assert_eq!(u.at(99.0), Value::Real(30.0));
        assert_eq!(n.at(9.99), Value::Int(1));
        assert_eq!(n.at(10.0), Value::Int(3));
        assert_eq!(on.at(15.0), Value::Bool(false));
        assert_eq!(on.at(20.0), Value::Bool(true));
    }

    #[test]
    fn structured_names_and_tick_times_are_read_right() {
        assert_eq!(split_unit("a.x[1]"), ("a.x[1]", None));
        assert_eq!(split_unit("a.x[1] [m/s]"), ("a.x[1]", Some("m/s")));
        // 3 x 0.3 is 0.8999999999999999 in floating point: a row at 0.9 has been reached.
        let s = series("time,a.n\n0,1\n0.9,2\n").unwrap();
        assert_eq!(s[0].at(3.0 * 0.3), Value::Int(2));
    }

    #[test]
    fn bad_files_name_the_line_and_the_rule() {
        for (text, line, expected) in [
            ("t,a.u\n0,1\n", 1, "first column must be the time"),
            ("time\n0\n", 1, "no input columns"),
            (
                "time,a.u [km/h]\n0,1\n",
                1,
                "unit [km/h], but 'a.u' is in [m/s]",
            ),
            ("time,a.x\n0,1\n", 1, "no variable x"),
            ("time,a.n [1]\n0,1\n", 1, "'a.n' has no unit"),
            ("time,a.u\n0,1\n1,abc\n", 3, "is a Real, give a number"),
            ("time,a.u\n0,1\n1,60\n", 3, "above its max 50"),
            ("time,a.n\n0,1.5\n", 2, "give a whole number"),
            ("time,a.u\n5,1\n1,2\n", 3, "before the previous row"),
            ("time,a.u\n0,1,2\n", 2, "3 fields, but the header has 2"),
            ("time,a.u\n", 1, "no rows"),
            // Comment lines count: the header and the rows keep their lines in the file.
            (
                "# wind\n# from the mast\ntime,a.x\n0,1\n",
                3,
                "no variable x",
            ),
            (
                "# wind\ntime,a.u\n0,1\n# gust\n1,abc\n",
                5,
                "is a Real, give a number",
            ),
        ] {
            let e = series(text).unwrap_err();
            assert!(e.message.contains(expected), "{text:?}: {e:?}");
            assert_eq!(e.line, line, "{text:?}: {e:?}");
        }
    }
}
