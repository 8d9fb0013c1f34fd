//! The scenario that runs a system: built as a [`Scenario`] and written through `toml`, so every
//! name, path and value is escaped as TOML wants it.

use super::{SspError, System};
use crate::scenario::{
    Algorithm, ConnectionSection, FmuSection, InstanceSection, RunSection, Scenario, spanned,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// `s` fit for a `#` comment: control characters (a newline would end the comment) as spaces.
fn comment_text(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// A scenario of a system, with the SSD line of each instance and of each connection.
pub(crate) struct Translation {
    /// The scenario.
    pub(crate) scenario: Scenario,
    /// The SSD line of each `[[instance]]`.
    pub(crate) instance_lines: Vec<usize>,
    /// The SSD line of each `[[connection]]`.
    pub(crate) connection_lines: Vec<usize>,
}

impl System {
    /// The scenario that runs this system (written into folder `out`, so the FMU paths are
    /// relative to it). `step` and `stop_time` override the file's.
    ///
    /// # Errors
    /// No step or stop time, a step-size hint that is not a whole multiple of the step, a
    /// component source outside the system's folder, a connection naming an unknown component.
    pub fn to_scenario(
        &self,
        out: &Path,
        step: Option<f64>,
        stop_time: Option<f64>,
    ) -> Result<String, SspError> {
        let Translation {
            scenario,
            instance_lines,
            connection_lines,
        } = self.translation(out, step, stop_time)?;
        let mut t = format!(
            "# Translated by `orchestrator run` from {} (SSP system '{}').\n# Each section's comment gives its line in the SSD.\n\n",
            comment_text(&self.file),
            comment_text(&self.name)
        );
        // Section by section, so that each `[[instance]]` and `[[connection]]` header can carry
        // its SSD line as a comment; every piece is written by `toml`.
        t.push_str(&self.section("run", &scenario.run, None)?);
        for f in &scenario.fmu {
            t.push_str(&self.section("fmu", &[f], None)?);
        }
        for (i, line) in scenario.instance.iter().zip(instance_lines) {
            t.push_str(&self.section("instance", &[i], Some(line))?);
        }
        for (c, line) in scenario.connection.iter().zip(connection_lines) {
            t.push_str(&self.section("connection", &[c], Some(line))?);
        }
        Ok(t)
    }

    /// The TOML of one top-level `key` holding `value` (a table or a one-element array of
    /// tables), its header followed by `# line {line}` when given, and an empty line.
    fn section<T: Serialize + ?Sized>(
        &self,
        key: &str,
        value: &T,
        line: Option<usize>,
    ) -> Result<String, SspError> {
        let text = toml::to_string(&BTreeMap::from([(key, value)])).map_err(|e| SspError {
            file: self.file.clone(),
            line: None,
            message: format!("cannot write the scenario's [{key}]: {e}"),
        })?;
        let text = match line {
            None => text,
            Some(line) => {
                let header = format!("[[{key}]]\n");
                match text.strip_prefix(&header) {
                    Some(rest) => format!("[[{key}]]  # line {line}\n{rest}"),
                    None => format!("# line {line}\n{text}"),
                }
            }
        };
        Ok(format!("{}\n\n", text.trim_end()))
    }

    /// The scenario of [`System::to_scenario`], as a struct.
    ///
    /// # Errors
    /// As [`System::to_scenario`].
    pub(crate) fn translation(
        &self,
        out: &Path,
        step: Option<f64>,
        stop_time: Option<f64>,
    ) -> Result<Translation, SspError> {
        let err = |line: usize, m: String| SspError::at(&self.file, line, m);
        let h = step.or(self.step).ok_or_else(|| {
            err(1, "no communication step: the SSD has no osp:FixedStepAlgorithm baseStepSize annotation in its DefaultExperiment; give --step".into())
        })?;
        let stop = stop_time.or(self.stop_time).ok_or_else(|| {
            err(
                1,
                "no stop time: the SSD's DefaultExperiment has no stopTime; give --stop-time"
                    .into(),
            )
        })?;
        if !(h.is_finite() && h > 0.0) {
            return Err(err(
                1,
                format!("communication step {h} s: need a finite step > 0"),
            ));
        }
        if !(stop.is_finite() && stop > self.start_time) {
            return Err(err(
                1,
                format!(
                    "stop time {stop} s: need a finite time after the start time {} s",
                    self.start_time
                ),
            ));
        }
        let run = RunSection {
            start_time: self.start_time,
            stop_time: stop,
            step: h,
            algorithm: Algorithm::Jacobi,
            threads: 1,
            round_events: false,
        };
        let mut fmu = Vec::new();
        let mut sources: Vec<(String, String)> = Vec::new();
        for c in &self.components {
            if sources.iter().any(|(s, _)| s == &c.source) {
                continue;
            }
            let decoded = fmi2_host::archive::percent_decode(&c.source);
            let Some(rel) =
                fmi2_host::safe_entry_path(&decoded).filter(|r| !r.as_os_str().is_empty())
            else {
                return Err(err(
                    c.line,
                    format!(
                        "component '{}': source '{}' is not a path inside the system's folder",
                        c.name, c.source
                    ),
                ));
            };
            let stem = rel
                .file_stem()
                .map_or_else(|| "fmu".to_string(), |s| s.to_string_lossy().into_owned());
            let mut name = stem.clone();
            let mut k = 2;
            while sources.iter().any(|(_, n)| n == &name) {
                name = format!("{stem}_{k}");
                k += 1;
            }
            let path = self.base.join(&rel);
            let shown = path
                .strip_prefix(out)
                .map_or_else(|_| path.display().to_string(), |p| p.display().to_string());
            fmu.push(FmuSection {
                name: spanned(name.clone()),
                path: spanned(shown),
            });
            sources.push((c.source.clone(), name));
        }
        let mut instance = Vec::new();
        let mut instance_lines = Vec::new();
        for c in &self.components {
            let fmu = sources
                .iter()
                .find(|(s, _)| s == &c.source)
                .map(|(_, n)| n.clone())
                .unwrap_or_default();
            let decimation = match c.step_hint {
                None => 1,
                Some(hint) => {
                    let k = hint / h;
                    if !(k.round() >= 1.0 && (k - k.round()).abs() < 1e-9 && k <= 1e6) {
                        return Err(err(
                            c.line,
                            format!(
                                "component '{}': osp:StepSizeHint {hint} s is not a whole multiple of the step {h} s",
                                c.name
                            ),
                        ));
                    }
                    k.round() as usize
                }
            };
            instance.push(InstanceSection {
                name: spanned(c.name.clone()),
                fmu: spanned(fmu),
                decimation,
                parameters: c
                    .parameters
                    .iter()
                    .map(|(k, v)| (k.clone(), spanned(v.clone())))
                    .collect(),
            });
            instance_lines.push(c.line);
        }
        let mut connection = Vec::new();
        let mut connection_lines = Vec::new();
        for c in &self.connections {
            for e in [&c.start_element, &c.end_element] {
                if !self.components.iter().any(|k| &k.name == e) {
                    return Err(err(
                        c.line,
                        format!("connection names component '{e}', which the system does not have"),
                    ));
                }
            }
            connection.push(ConnectionSection {
                from: spanned(format!("{}.{}", c.start_element, c.start_connector)),
                to: spanned(format!("{}.{}", c.end_element, c.end_connector)),
                for_each: Vec::new(),
                convert: None,
            });
            connection_lines.push(c.line);
        }
        Ok(Translation {
            scenario: Scenario {
                run,
                fmu,
                instance,
                connection,
                event: Vec::new(),
                input: Vec::new(),
                record: None,
            },
            instance_lines,
            connection_lines,
        })
    }
}
