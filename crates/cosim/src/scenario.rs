//! Scenario files (TOML): the FMUs, their instances, parameters and start values, connections
//! by variable name, the communication step and per-instance decimation, events, and what to
//! record. Unknown keys are errors; names are resolved against the parsed modelDescriptions
//! before the run ([`crate::master::Plan`]), and every mistake names the file, the line and the
//! offending name.
//!
//! ```toml
//! [run]
//! start_time = 0.0          # s, default 0
//! stop_time = 3600.0        # s
//! step = 1.0                # communication step h [s]
//! algorithm = "jacobi"      # or "gauss_seidel" (instances in file order)
//! threads = 1               # >1: independent instances stepped in parallel (same bytes)
//!
//! [[fmu]]
//! name = "plant"
//! path = "../target/fmu/plant.fmu"   # relative to this file
//!
//! [[instance]]
//! name = "plant"
//! fmu = "plant"
//! decimation = 1            # steps every `decimation` communication steps
//! parameters = { "actuation_mode" = 1, "wind.source" = 0 }
//!
//! [[connection]]
//! from = "plant.turbine[{i}].y"      # {i} is replaced by each value of `for_each`
//! to = "turbine_{i}.y"
//! for_each = [1, 2, 3]
//!
//! [[connection]]                     # Real, Integer (and Enumeration), Boolean and String
//! from = "a.count"                   # variables connect to their own type; an Integer, Enumeration or
//! to = "b.level"                     # Boolean output feeds a Real input only with
//! convert = "to_real"                # convert = "to_real" (true is 1)
//!
//! [[input]]
//! file = "wind.csv"         # time [s], then instance.variable [unit] columns (like fmpy's
//!                           # --input-file: continuous Reals interpolated, the rest held)
//!
//! [[event]]
//! time = 500.0              # s, a communication point (others are refused unless
//!                           # run.round_events = true), applied before the step from it
//! set = { "turbine_3.target_y" = 70.0 }
//!
//! [record]                  # outputs of every type (String ones when named: quoted)
//! interval = 1.0            # s, a multiple of the step
//! variables = ["plant.farm.power", "plant.turbine[{i}].y"]   # default: every output
//! for_each = [1, 2, 3]
//! ```

//!
//! Every value is checked against its variable when the scenario is resolved, with the file and
//! line ([`crate::master::values`]): a Real takes a finite number, an Integer a whole number
//! within the FMI Integer range, an Enumeration an item's name or number, a Boolean true or
//! false (or 1, 0), a String a quoted string; each within the variable's (or its declared
//! type's) min and max. Parameters and start values go to inputs and to non-constant variables
//! with `initial` exact or approx (the FMI 2.0 default applies when the attribute is absent);
//! events set only inputs and tunable parameters. A slave that returns `fmi2Discard` from
//! `fmi2DoStep` and says `fmi2Terminated` ends the run cleanly, with a last row at its last
//! successful time; a Discard without it is an error.
//!
//! Time: the row at `t` holds the values valid at `t`. The last step ends at the stop time. A
//! decimated instance's outputs reach the other instances and the recording at the end of its
//! macro step, when they are valid. The `t = start` row comes after initialisation, in this
//! order: start values; every instance into initialization mode; the start-time events and file
//! inputs; then in file order each instance gets its connected inputs from instances before it,
//! leaves initialization mode and publishes its outputs.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// Errors in a scenario file, with its path and (where known) the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct ScenarioError {
    /// The scenario file.
    pub file: String,
    /// 1-based line (0 when unknown).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// `[run]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    /// Start time \[s] (default 0).
    #[serde(default)]
    pub start_time: f64,
    /// Stop time \[s].
    pub stop_time: f64,
    /// Communication step h \[s].
    pub step: f64,
    /// `jacobi` (default) or `gauss_seidel`.
    #[serde(default)]
    pub algorithm: Algorithm,
    /// Worker threads for parallel instance stepping (Jacobi: every instance; Gauss-Seidel:
    /// neighbours that do not read each other; default 1). The output is the same for any count.
    #[serde(default = "one")]
    pub threads: usize,
    /// Apply an event whose time is not a communication point at the nearest one (with a
    /// warning) instead of refusing it (default false).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub round_events: bool,
}

fn one() -> usize {
    1
}

/// Master algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Every instance sees the outputs of the previous communication point.
    #[default]
    Jacobi,
    /// Instances in file order; each sees the outputs its predecessors just produced.
    GaussSeidel,
}

/// `[[fmu]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuSection {
    /// Name used by instances.
    pub name: Spanned<String>,
    /// Path of the .fmu (relative to the scenario file).
    pub path: Spanned<String>,
}

/// A parameter or start value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// Boolean.
    Bool(bool),
    /// Integer.
    Int(i64),
    /// Real.
    Real(f64),
    /// String (String parameters, e.g. a file name).
    Str(String),
}

impl Value {
    /// As f64.
    pub fn as_f64(&self) -> f64 {
        match self {
            Value::Bool(b) => f64::from(u8::from(*b)),
            Value::Int(i) => *i as f64,
            Value::Real(r) => *r,
            Value::Str(_) => f64::NAN,
        }
    }
}

/// `[[instance]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceSection {
    /// Instance name (unique).
    pub name: Spanned<String>,
    /// The `[[fmu]]` it instantiates.
    pub fmu: Spanned<String>,
    /// Step every `decimation` communication steps (default 1).
    #[serde(default = "one")]
    pub decimation: usize,
    /// Parameters and start values, set before initialisation (variable name -> value).
    #[serde(default)]
    pub parameters: BTreeMap<String, Spanned<Value>>,
}

/// `[[connection]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSection {
    /// `instance.variable` of an output.
    pub from: Spanned<String>,
    /// `instance.variable` of an input.
    pub to: Spanned<String>,
    /// Values substituted for `{i}` (the connection is repeated for each).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub for_each: Vec<i64>,
    /// `"to_real"`: an Integer, Enumeration or Boolean output feeds a Real input (its value as a
    /// number; true is 1). Without it the two variables must have the same type.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convert: Option<Spanned<String>>,
}

/// `[[input]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputSection {
    /// A CSV file (relative to the scenario file): `time [s]`, then `instance.variable [unit]`
    /// columns.
    pub file: Spanned<String>,
}

/// `[[event]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSection {
    /// Time \[s]; applied before the step that starts at this time (rounded to a tick).
    pub time: Spanned<f64>,
    /// `instance.variable` -> value.
    pub set: BTreeMap<String, Spanned<Value>>,
}

/// `[record]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSection {
    /// Interval \[s] (a multiple of the step; default: the step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interval: Option<f64>,
    /// `instance.variable` names (with `{i}` expanded over `for_each`); default: every output
    /// of every instance.
    #[serde(default)]
    pub variables: Vec<Spanned<String>>,
    /// Values substituted for `{i}`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub for_each: Vec<i64>,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[run]`.
    pub run: RunSection,
    /// `[[fmu]]`.
    #[serde(default)]
    pub fmu: Vec<FmuSection>,
    /// `[[instance]]`.
    #[serde(default)]
    pub instance: Vec<InstanceSection>,
    /// `[[connection]]`.
    #[serde(default)]
    pub connection: Vec<ConnectionSection>,
    /// `[[event]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub event: Vec<EventSection>,
    /// `[[input]]`: inputs from CSV files ([`crate::master::inputs`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub input: Vec<InputSection>,
    /// `[record]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record: Option<RecordSection>,
}

/// A top-level section that an application adds to the scenario format (the orchestrator's
/// `[farm]`, which generates a farm's FMUs, instances and connections). The engine reads the
/// file without the sections its expanders own, then each expander whose section is present
/// replaces it by what it stands for in [`ScenarioFile::scenario`] (reading it with
/// [`ScenarioFile::section`]), and only then is the scenario checked. A section no expander
/// owns is an unknown key.
pub trait Expander {
    /// The section's key: `farm` for `[farm]`.
    fn key(&self) -> &str;
    /// Replaces the section by the FMUs, instances, connections and recording it stands for.
    ///
    /// # Errors
    /// A mistake in the section, with the file and line.
    fn expand(&self, file: &mut ScenarioFile) -> Result<(), ScenarioError>;
}

/// A parsed scenario with its file name and text (for line numbers).
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    /// The file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The content.
    pub scenario: Scenario,
}

impl ScenarioFile {
    /// Reads and parses a scenario, checking value ranges.
    ///
    /// # Errors
    /// Unreadable file, TOML errors (with line), unknown keys, out-of-range values.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with(path, &[])
    }

    /// A scenario built in code, with no file: `path` names it in messages and its folder
    /// anchors relative FMU and input paths. Checked as a parsed file is (without lines).
    ///
    /// # Errors
    /// Out-of-range values of `[run]`, `[[instance]]` and `[record]`.
    pub fn from_scenario(path: &Path, scenario: Scenario) -> Result<Self, ScenarioError> {
        let f = Self {
            path: path.to_path_buf(),
            text: String::new(),
            scenario,
        };
        f.check()?;
        Ok(f)
    }

    /// As [`ScenarioFile::load`], with the sections of `expanders` ([`Expander`]).
    ///
    /// # Errors
    /// As [`ScenarioFile::load`], and the expanders' errors.
    pub fn load_with(path: &Path, expanders: &[&dyn Expander]) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.display().to_string(),
            line: 0,
            message: format!("cannot read: {e}"),
        })?;
        Self::parse_with(path, text, expanders)
    }

    /// Parses scenario text (`path` is used for messages and relative FMU paths).
    ///
    /// # Errors
    /// As [`ScenarioFile::load`].
    pub fn parse(path: &Path, text: String) -> Result<Self, ScenarioError> {
        Self::parse_with(path, text, &[])
    }

    /// As [`ScenarioFile::parse`], with the sections of `expanders` ([`Expander`]).
    ///
    /// # Errors
    /// As [`ScenarioFile::load_with`].
    pub fn parse_with(
        path: &Path,
        text: String,
        expanders: &[&dyn Expander],
    ) -> Result<Self, ScenarioError> {
        let toml_error = |e: toml::de::Error| {
            let line = e.span().map(|s| line_of(&text, s.start)).unwrap_or(0);
            ScenarioError {
                file: path.display().to_string(),
                line,
                message: e.message().to_string(),
            }
        };
        let mut present = vec![false; expanders.len()];
        let scenario: Scenario = {
            let mut doc = toml::de::DeTable::parse(&text).map_err(toml_error)?;
            let owned: Vec<_> = doc
                .get_ref()
                .keys()
                .filter_map(|key| {
                    let i = expanders.iter().position(|e| e.key() == key.get_ref())?;
                    present[i] = true;
                    Some(key.clone())
                })
                .collect();
            for key in &owned {
                doc.get_mut().remove(key);
            }
            Scenario::deserialize(toml::de::Deserializer::from(doc)).map_err(toml_error)?
        };
        let mut f = Self {
            path: path.to_path_buf(),
            text,
            scenario,
        };
        for (expander, _) in expanders.iter().zip(&present).filter(|(_, p)| **p) {
            expander.expand(&mut f)?;
        }
        f.check()?;
        Ok(f)
    }

    /// The top-level section `key` of the file (an [`Expander`]'s), read as `T` with its
    /// positions; `None` when the file has none.
    ///
    /// # Errors
    /// TOML errors and unknown keys of `T`, with the line.
    pub fn section<T: serde::de::DeserializeOwned>(
        &self,
        key: &str,
    ) -> Result<Option<T>, ScenarioError> {
        let toml_error = |e: toml::de::Error| {
            let line = e.span().map(|s| line_of(&self.text, s.start)).unwrap_or(0);
            self.error_at_line(line, e.message())
        };
        let mut doc = toml::de::DeTable::parse(&self.text).map_err(toml_error)?;
        let others: Vec<_> = doc
            .get_ref()
            .keys()
            .filter(|k| k.get_ref() != key)
            .cloned()
            .collect();
        for k in &others {
            doc.get_mut().remove(k);
        }
        let mut only: BTreeMap<String, T> =
            BTreeMap::deserialize(toml::de::Deserializer::from(doc)).map_err(toml_error)?;
        Ok(only.remove(key))
    }

    fn error_at_line(&self, line: usize, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.path.display().to_string(),
            line,
            message: message.into(),
        }
    }

    /// An error at a byte offset.
    pub fn error_at(&self, offset: usize, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.path.display().to_string(),
            line: line_of(&self.text, offset),
            message: message.into(),
        }
    }

    /// An error without a position.
    pub fn error(&self, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.path.display().to_string(),
            line: 0,
            message: message.into(),
        }
    }

    /// Line of the `[run]` key `key`, for range errors.
    pub(crate) fn line_of_key(&self, key: &str) -> usize {
        self.text
            .lines()
            .position(|l| l.trim_start().starts_with(key))
            .map_or(0, |i| i + 1)
    }

    fn check(&self) -> Result<(), ScenarioError> {
        let r = &self.scenario.run;
        let bad = |key: &str, msg: String| ScenarioError {
            file: self.path.display().to_string(),
            line: self.line_of_key(key),
            message: msg,
        };
        if !(r.step.is_finite() && r.step > 0.0 && r.step <= 3600.0) {
            return Err(bad(
                "step",
                format!("run.step = {} s outside (0, 3600] s", r.step),
            ));
        }
        if !r.start_time.is_finite() {
            return Err(bad(
                "start_time",
                format!("run.start_time = {} s is not finite", r.start_time),
            ));
        }
        if !(r.stop_time.is_finite() && r.stop_time > r.start_time) {
            return Err(bad(
                "stop_time",
                format!(
                    "run.stop_time = {} s must be finite and after start_time = {} s",
                    r.stop_time, r.start_time
                ),
            ));
        }
        let ticks = (r.stop_time - r.start_time) / r.step;
        if ticks > 1e8 {
            return Err(bad(
                "stop_time",
                format!("{ticks:.0} communication steps exceed the limit of 1e8"),
            ));
        }
        if r.threads == 0 || r.threads > 256 {
            return Err(bad(
                "threads",
                format!("run.threads = {} outside [1, 256]", r.threads),
            ));
        }
        for inst in &self.scenario.instance {
            if inst.decimation == 0 || inst.decimation > 1_000_000 {
                return Err(self.error_at(
                    inst.name.span().start,
                    format!(
                        "instance '{}': decimation = {} outside [1, 1e6]",
                        inst.name.get_ref(),
                        inst.decimation
                    ),
                ));
            }
        }
        if let Some(rec) = &self.scenario.record
            && let Some(iv) = rec.interval
        {
            let k = iv / r.step;
            if !(iv > 0.0 && (k - k.round()).abs() < 1e-9 && k.round() >= 1.0) {
                return Err(bad(
                    "interval",
                    format!(
                        "record.interval = {iv} s must be a positive multiple of run.step = {} s",
                        r.step
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The .fmu path of an `[[fmu]]` entry, relative to the scenario file.
    pub fn fmu_path(&self, f: &FmuSection) -> PathBuf {
        self.relative(f.path.get_ref())
    }

    /// The path of an `[[input]]` file (relative to this file's folder unless absolute).
    pub fn input_path(&self, i: &InputSection) -> PathBuf {
        self.relative(i.file.get_ref())
    }

    fn relative(&self, path: &str) -> PathBuf {
        let p = Path::new(path);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.path.parent().unwrap_or(Path::new(".")).join(p)
        }
    }
}

/// A value made in code rather than read from a file (it has no position).
pub fn spanned<T>(value: T) -> Spanned<T> {
    Spanned::new(0..0, value)
}

/// 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

/// Expands `{i}` over `for_each` (or returns the name once when empty).
pub fn expand(name: &str, for_each: &[i64]) -> Vec<String> {
    if for_each.is_empty() || !name.contains("{i}") {
        return vec![name.to_string()];
    }
    for_each
        .iter()
        .map(|i| name.replace("{i}", &i.to_string()))
        .collect()
}

/// Splits `instance.variable` at the first dot.
pub fn split_name(full: &str) -> Option<(&str, &str)> {
    let (i, v) = full.split_once('.')?;
    if i.is_empty() || v.is_empty() {
        None
    } else {
        Some((i, v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str =
        "[run]\nstop_time = 10.0\nstep = 1.0\n[[fmu]]\nname = \"a\"\npath = \"a.fmu\"\n";

    #[test]
    fn parses_and_reports_lines() {
        let f = ScenarioFile::parse(Path::new("s.toml"), OK.to_string()).unwrap();
        assert_eq!(f.scenario.run.algorithm, Algorithm::Jacobi);
        let e = ScenarioFile::parse(Path::new("s.toml"), format!("{OK}colour = 3\n")).unwrap_err();
        assert!(
            e.to_string().contains("s.toml:7") && e.message.contains("colour"),
            "{e}"
        );
        let e = ScenarioFile::parse(
            Path::new("s.toml"),
            "[run]\nstop_time = 10.0\nstep = -1.0\n".into(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("s.toml:3") && e.message.contains("run.step = -1"),
            "{e}"
        );
        let e = ScenarioFile::parse(
            Path::new("s.toml"),
            "[run]\nstop_time = 10.0\nstep = 1.0\n[record]\ninterval = 1.5\n".into(),
        )
        .unwrap_err();
        assert!(e.message.contains("multiple of run.step"), "{e}");
    }

    #[test]
    fn expands_templates() {
        assert_eq!(
            expand("p.turbine[{i}].x", &[1, 2]),
            vec!["p.turbine[1].x", "p.turbine[2].x"]
        );
        assert_eq!(expand("p.farm.power", &[1, 2]), vec!["p.farm.power"]);
        assert_eq!(
            split_name("plant.turbine[1].x"),
            Some(("plant", "turbine[1].x"))
        );
        assert_eq!(split_name("plant"), None);
    }
}
