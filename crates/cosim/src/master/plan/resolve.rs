//! Resolving a scenario: every name of the scenario checked against the model descriptions
//! and turned into the indices of a [`Plan`].

use super::{
    Column, Events, InstancePlan, Kind, Link, Loader, Models, Plan, PlanError, VarRef, kind_of,
    register_read,
};
use crate::master::inputs::{self, InputSeries, LookupError};
use crate::master::slave::Model;
use crate::master::values::{self, Moment};
use crate::scenario::{ConnectionSection, EventSection, ScenarioFile, Value, expand, split_name};
use fmi2_host::{Causality, Fmu, ModelDescription, ScalarVariable};
use std::collections::HashMap;

impl Plan {
    /// Opens the FMUs and resolves every name of the scenario.
    ///
    /// # Errors
    /// The first unknown FMU, instance or variable, a type or causality mismatch, an input
    /// connected twice, with the file and line.
    pub fn resolve(file: ScenarioFile) -> Result<Plan, PlanError> {
        Self::resolve_with(file, |_, path| {
            Ok(Box::new(Fmu::open(path)?) as Box<dyn Model>)
        })
    }

    /// As [`Plan::resolve`], with the models made by `load` from each `[[fmu]]`'s name and
    /// path (relative paths resolved against the scenario file) instead of opened FMUs.
    ///
    /// # Errors
    /// As [`Plan::resolve`], and the errors of `load`.
    pub fn resolve_with(file: ScenarioFile, mut load: impl Loader) -> Result<Plan, PlanError> {
        let fmus = open_models(&file, &mut load)?;
        let mut r = Resolver::new(&file, fmus);
        r.declare_instances()?;
        r.parameters()?;
        r.connections()?;
        let run = &file.scenario.run;
        let (t0, h) = (run.start_time, run.step);
        let ticks = r.ticks()?;
        let mut warnings = Vec::new();
        let events = r.events(ticks, &mut warnings)?;
        let inputs = r.inputs(&events)?;
        let (record, record_every) = r.recording()?;
        let Resolver {
            fmus,
            instances,
            signals,
            text_signals,
            slot_of,
            vars,
            links,
            ..
        } = r;
        Ok(Plan {
            file,
            fmus,
            instances,
            signals,
            slot_of,
            vars,
            links,
            events,
            inputs,
            warnings,
            record,
            text_signals,
            record_every,
            t0,
            h,
            ticks,
        })
    }
}

/// A time for a message, without the rounding noise of a product (`0.9`, not `0.8999999999999999`).
fn tidy(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

/// Loads the model of every `[[fmu]]` (names unique).
fn open_models(file: &ScenarioFile, load: &mut impl Loader) -> Result<Models, PlanError> {
    let mut fmus: Models = Vec::new();
    for f in &file.scenario.fmu {
        let name = f.name.get_ref();
        if fmus.iter().any(|(n, _)| n == name) {
            return Err(file
                .error_at(
                    f.name.span().start,
                    format!("FMU name '{name}' defined twice"),
                )
                .into());
        }
        let model = load(name, &file.fmu_path(f)).map_err(|e| PlanError::Fmu {
            file: file.path.display().to_string(),
            name: name.clone(),
            source: Box::new(e),
        })?;
        fmus.push((name.clone(), model));
    }
    Ok(fmus)
}

/// The plan under construction.
struct Resolver<'f> {
    file: &'f ScenarioFile,
    fmus: Models,
    /// Instance index by name.
    index: HashMap<String, usize>,
    instances: Vec<InstancePlan>,
    signals: usize,
    text_signals: usize,
    slot_of: HashMap<String, usize>,
    vars: HashMap<String, VarRef>,
    /// Connected input -> the output it comes from.
    connected: HashMap<String, String>,
    links: Vec<Link>,
    /// Text-bus slot of every String output read, by full name.
    text_slot_of: HashMap<String, usize>,
}

impl<'f> Resolver<'f> {
    fn new(file: &'f ScenarioFile, fmus: Models) -> Self {
        Self {
            file,
            fmus,
            index: HashMap::new(),
            instances: Vec::new(),
            signals: 0,
            text_signals: 0,
            slot_of: HashMap::new(),
            vars: HashMap::new(),
            connected: HashMap::new(),
            links: Vec::new(),
            text_slot_of: HashMap::new(),
        }
    }

    fn error(&self, offset: usize, message: String) -> PlanError {
        self.file.error_at(offset, message).into()
    }

    /// The number of ticks: the run's span in steps, the last one shorter when the stop time is
    /// not a whole number of steps (only for FMUs that can take a variable step; a decimated
    /// instance whose last macro step would be cut short needs the same).
    fn ticks(&self) -> Result<u64, PlanError> {
        let run = &self.file.scenario.run;
        let line = self.file.line_of_key("stop_time");
        let bad = |message: String| -> PlanError {
            crate::scenario::ScenarioError {
                file: self.file.path.display().to_string(),
                line,
                message,
            }
            .into()
        };
        let span = run.stop_time - run.start_time;
        let steps = span / run.step;
        if steps < 1.0 - 1e-9 {
            return Err(bad(format!(
                "run.stop_time - run.start_time = {span} s is shorter than one step (run.step = {} s)",
                run.step
            )));
        }
        // A millionth of a step absorbs the rounding of the division for any run length
        // (1e8 steps at most) without passing a real remainder.
        let whole = (steps - steps.round()).abs() <= 1e-6;
        let ticks = if whole {
            steps.round() as u64
        } else {
            steps.ceil() as u64
        };
        for ip in &self.instances {
            let md = self.fmus[ip.fmu].1.model_description();
            let variable = md
                .co_simulation
                .as_ref()
                .is_some_and(|cs| cs.can_handle_variable_communication_step_size);
            let cut = !whole || !ticks.is_multiple_of(ip.decimation);
            if cut && !variable {
                let macro_step = run.step * ip.decimation as f64;
                let n = (span / macro_step).floor();
                return Err(bad(format!(
                    "run.stop_time = {} s ends instance '{}' with a step shorter than its {macro_step} s, but FMU '{}' cannot take a variable communication step (canHandleVariableCommunicationStepSize is false): use stop_time = {} or {} s",
                    run.stop_time,
                    ip.name,
                    self.fmus[ip.fmu].0,
                    tidy(run.start_time + n * macro_step),
                    tidy(run.start_time + (n + 1.0) * macro_step)
                )));
            }
        }
        Ok(ticks)
    }

    /// The `[[instance]]` entries: unique names of letters, digits, '_' and '-', known FMUs.
    fn declare_instances(&mut self) -> Result<(), PlanError> {
        for inst in &self.file.scenario.instance {
            let name = inst.name.get_ref().clone();
            let at = inst.name.span().start;
            if self.index.contains_key(&name) {
                return Err(self.error(at, format!("instance name '{name}' defined twice")));
            }
            if !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(self.error(
                    at,
                    format!("instance name '{name}': use letters, digits, '_' or '-'"),
                ));
            }
            let Some(fi) = self.fmus.iter().position(|(n, _)| n == inst.fmu.get_ref()) else {
                let known: Vec<&str> = self.fmus.iter().map(|(n, _)| n.as_str()).collect();
                return Err(self.error(
                    inst.fmu.span().start,
                    format!(
                        "instance '{name}': unknown FMU '{}' (defined: {})",
                        inst.fmu.get_ref(),
                        known.join(", ")
                    ),
                ));
            };
            self.index.insert(name.clone(), self.instances.len());
            self.instances
                .push(InstancePlan::new(name, fi, inst.decimation as u64));
        }
        Ok(())
    }

    /// `instance.variable` resolved, or an error at `offset` naming what is unknown.
    fn lookup(&self, full: &str, offset: usize) -> Result<VarRef, PlanError> {
        let Some((iname, vname)) = split_name(full) else {
            return Err(self.error(offset, format!("'{full}': expected instance.variable")));
        };
        let Some(&ii) = self.index.get(iname) else {
            let mut known: Vec<&str> = self.index.keys().map(String::as_str).collect();
            known.sort_unstable();
            return Err(self.error(
                offset,
                format!(
                    "'{full}': unknown instance '{iname}' (instances: {})",
                    known.join(", ")
                ),
            ));
        };
        let md = self.fmus[self.instances[ii].fmu].1.model_description();
        let Some(v) = md.variable(vname) else {
            return Err(self.error(offset, no_variable(md, full, iname, vname)));
        };
        Ok(VarRef {
            instance: ii,
            vr: v.value_reference,
            kind: kind_of(&v.ty),
            name: full.to_string(),
            // The variable's unit, else its declared type's.
            unit: md.unit_of(v).map(str::to_string),
            causality: v.causality,
        })
    }

    /// `value` checked for the resolved variable `v` at `moment` ([`values::check`]) and
    /// converted to its type; an error at `offset` otherwise.
    fn checked(
        &self,
        v: &VarRef,
        value: &Value,
        moment: Moment,
        offset: usize,
    ) -> Result<Value, PlanError> {
        let (md, scalar) = self.scalar_of(v);
        values::check(md, scalar, &v.name, value, moment).map_err(|e| self.error(offset, e.message))
    }

    /// The model description of a resolved variable's instance, and the variable in it.
    fn scalar_of(&self, v: &VarRef) -> (&ModelDescription, &ScalarVariable) {
        let md = self.fmus[self.instances[v.instance].fmu]
            .1
            .model_description();
        let scalar = split_name(&v.name)
            .and_then(|(_, vname)| md.variable(vname))
            .expect("a resolved variable is in its model description");
        (md, scalar)
    }

    /// Parameters and start values of every instance, checked and in their variables' types.
    fn parameters(&mut self) -> Result<(), PlanError> {
        for (k, inst) in self.file.scenario.instance.iter().enumerate() {
            for (vname, val) in &inst.parameters {
                let full = format!("{}.{vname}", inst.name.get_ref());
                let v = self.lookup(&full, val.span().start)?;
                let typed = self.checked(&v, val.get_ref(), Moment::Start, val.span().start)?;
                self.instances[k].parameters.push((v, typed));
            }
        }
        Ok(())
    }

    /// The connections (each `{i}` template expanded) and the bus slots they read.
    fn connections(&mut self) -> Result<(), PlanError> {
        for c in &self.file.scenario.connection {
            let froms = expand(c.from.get_ref(), &c.for_each);
            let tos = expand(c.to.get_ref(), &c.for_each);
            if froms.len() != tos.len() {
                return Err(self.error(
                    c.from.span().start,
                    "connection: 'from' and 'to' must both use {i} with for_each".to_string(),
                ));
            }
            for (f, t) in froms.iter().zip(&tos) {
                self.connect(c, f, t)?;
            }
        }
        Ok(())
    }

    /// One connection `f` -> `t`: an output to an input of another instance, of the same type
    /// (Integer and Enumeration alike), or an Integer, Enumeration or Boolean output to a Real
    /// input with `convert = "to_real"`; the input connected once.
    fn connect(&mut self, c: &ConnectionSection, f: &str, t: &str) -> Result<(), PlanError> {
        let (at_from, at_to) = (c.from.span().start, c.to.span().start);
        let src = self.lookup(f, at_from)?;
        let dst = self.lookup(t, at_to)?;
        if src.causality != Causality::Output {
            return Err(self.error(
                at_from,
                format!(
                    "connection from '{f}': it is {:?}, not an output",
                    src.causality
                ),
            ));
        }
        if dst.causality != Causality::Input {
            return Err(self.error(
                at_to,
                format!(
                    "connection to '{t}': it is {:?}, not an input",
                    dst.causality
                ),
            ));
        }
        let to_real = c
            .convert
            .as_ref()
            .map(|v| (v.get_ref().as_str(), v.span().start));
        match (src.kind, dst.kind, to_real) {
            (a, b, None) if a == b => {}
            (Kind::Integer | Kind::Boolean, Kind::Real, Some(("to_real", _))) => {}
            (a, b, Some((word, at))) if word != "to_real" || a == b || b != Kind::Real => {
                return Err(self.error(
                    at,
                    format!(
                        "connection '{f}' -> '{t}': convert = \"{word}\" does not apply to {a:?} -> {b:?} (the only conversion is \"to_real\", from an Integer, Enumeration or Boolean output to a Real input)"
                    ),
                ));
            }
            (a, b, _) => {
                let hint = if matches!(a, Kind::Integer | Kind::Boolean) && b == Kind::Real {
                    " (add convert = \"to_real\" to feed it to a Real input)"
                } else {
                    ""
                };
                return Err(self.error(
                    at_from,
                    format!("connection '{f}' -> '{t}': {a:?} output to {b:?} input{hint}"),
                ));
            }
        }
        if src.instance == dst.instance {
            return Err(self.error(
                at_from,
                format!("connection '{f}' -> '{t}' connects an instance to itself"),
            ));
        }
        if let Some(prev) = self.connected.insert(t.to_string(), f.to_string()) {
            return Err(self.error(
                at_to,
                format!("input '{t}' is connected twice (from '{prev}' and '{f}')"),
            ));
        }
        let s = if src.kind == Kind::String {
            self.read_text(&src)
        } else {
            self.read(&src)
        };
        self.instances[dst.instance].add_input(dst.kind, dst.vr, s);
        self.links.push(Link {
            from: src.clone(),
            to: dst.clone(),
            to_real: to_real.is_some(),
        });
        self.vars.insert(src.name.clone(), src);
        self.vars.insert(dst.name.clone(), dst);
        Ok(())
    }

    /// The text-bus slot of a String output (registered once).
    fn read_text(&mut self, v: &VarRef) -> usize {
        if let Some(s) = self.text_slot_of.get(&v.name) {
            return *s;
        }
        let slot = self.text_signals;
        self.text_signals += 1;
        self.text_slot_of.insert(v.name.clone(), slot);
        self.instances[v.instance].add_output(Kind::String, v.vr, slot);
        slot
    }

    /// The bus slot of an output (registered once).
    fn read(&mut self, v: &VarRef) -> usize {
        register_read(v, &mut self.instances, &mut self.slot_of, &mut self.signals)
    }

    /// The events, each at its tick (of `ticks`), sorted.
    fn events(&self, ticks: u64, warnings: &mut Vec<String>) -> Result<Events, PlanError> {
        let mut events = Vec::new();
        for e in &self.file.scenario.event {
            events.push(self.event(e, ticks, warnings)?);
        }
        events.sort_by_key(|e| e.0);
        Ok(events)
    }

    /// One event: its tick and assignments to unconnected inputs or tunable parameters.
    fn event(
        &self,
        e: &EventSection,
        ticks: u64,
        warnings: &mut Vec<String>,
    ) -> Result<(u64, Vec<(VarRef, Value)>), PlanError> {
        let run = &self.file.scenario.run;
        let (t0, h) = (run.start_time, run.step);
        let t = *e.time.get_ref();
        let k = ((t - t0) / h).round();
        if !(t.is_finite() && k >= 0.0 && (k as u64) < ticks) {
            return Err(self.error(
                e.time.span().start,
                format!("event time {t} s outside [{t0}, {}) s", run.stop_time),
            ));
        }
        let on_grid = t0 + k * h;
        if (t - on_grid).abs() > 1e-9 * h.max(1.0) {
            let below = t0 + ((t - t0) / h).floor() * h;
            if !run.round_events {
                return Err(self.error(
                    e.time.span().start,
                    format!(
                        "event time {t} s is not a communication point (step {h} s): use {} or {} s, or set run.round_events = true",
                        tidy(below),
                        tidy(below + h)
                    ),
                ));
            }
            warnings.push(format!(
                "event at {t} s applied at {} s, the nearest communication point (run.round_events)",
                tidy(on_grid)
            ));
        }
        let mut sets = Vec::new();
        for (name, val) in &e.set {
            let at = val.span().start;
            let v = self.lookup(name, at)?;
            let typed = self.checked(&v, val.get_ref(), Moment::Event, at)?;
            if self.connected.contains_key(name) {
                return Err(self.error(
                    at,
                    format!(
                        "event sets '{name}', which is connected (the connection would overwrite it)"
                    ),
                ));
            }
            let d = self.instances[v.instance].decimation;
            if !(k as u64).is_multiple_of(d) {
                let ip = &self.instances[v.instance];
                let next = t0 + ((k / d as f64).ceil() * d as f64) * h;
                let message = format!(
                    "event at {} s sets '{name}' of instance '{}', which steps every {d} communication steps: the value acts only from its next step at {} s",
                    tidy(on_grid),
                    ip.name,
                    tidy(next)
                );
                if !run.round_events {
                    return Err(self.error(
                        at,
                        format!("{message}; move the event there, or set run.round_events = true"),
                    ));
                }
                warnings.push(format!("{message} (run.round_events)"));
            }
            sets.push((v, typed));
        }
        Ok((k as u64, sets))
    }

    /// The `[[input]]` files read into series: each column an input of an instance, not
    /// connected, not set by an event, in one file only.
    fn inputs(&self, events: &Events) -> Result<Vec<InputSeries>, PlanError> {
        let mut all: Vec<InputSeries> = Vec::new();
        for section in &self.file.scenario.input {
            let at = section.file.span().start;
            let path = self.file.input_path(section);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| self.error(at, format!("input file {}: {e}", path.display())))?;
            let evented = |name: &str| {
                events
                    .iter()
                    .any(|(_, sets)| sets.iter().any(|(v, _)| v.name == name))
            };
            let mut lookup = |full: &str| -> Result<_, LookupError> {
                let v = self.lookup(full, at).map_err(|e| {
                    LookupError::new(match e {
                        PlanError::Scenario(e) => e.message,
                        other => other.to_string(),
                    })
                })?;
                let (md, scalar) = self.scalar_of(&v);
                if v.causality != Causality::Input {
                    return Err(LookupError::new(format!(
                        "column '{full}': it is a {} variable, not an input",
                        scalar.causality.xml_name()
                    )));
                }
                if let Some(from) = self.connected.get(full) {
                    return Err(LookupError::new(format!(
                        "column '{full}': the input is connected (from '{from}')"
                    )));
                }
                if evented(full) {
                    return Err(LookupError::new(format!(
                        "column '{full}': an [[event]] sets it too"
                    )));
                }
                Ok((v, md, scalar))
            };
            let series = inputs::parse(&text, &mut lookup).map_err(|e| {
                PlanError::Scenario(crate::scenario::ScenarioError {
                    file: path.display().to_string(),
                    line: e.line,
                    message: e.message,
                })
            })?;
            for s in series {
                if all.iter().any(|o| o.var.name == s.var.name) {
                    return Err(self.error(
                        at,
                        format!(
                            "input '{}' has two columns in the [[input]] files",
                            s.var.name
                        ),
                    ));
                }
                all.push(s);
            }
        }
        Ok(all)
    }

    /// The recorded columns (name with unit, bus slot) and the recording interval in ticks.
    fn recording(&mut self) -> Result<(Vec<(String, Column)>, u64), PlanError> {
        let rec = self.file.scenario.record.as_ref();
        let names: Vec<(String, usize)> = match rec {
            Some(r) if !r.variables.is_empty() => r
                .variables
                .iter()
                .flat_map(|v| {
                    expand(v.get_ref(), &r.for_each)
                        .into_iter()
                        .map(move |n| (n, v.span().start))
                })
                .collect(),
            _ => self.every_output(),
        };
        let mut record = Vec::new();
        for (n, off) in names {
            let v = self.lookup(&n, off)?;
            let column = if v.kind == Kind::String {
                if v.causality != Causality::Output {
                    return Err(self.error(
                        off,
                        format!("'{n}' is not an output: only outputs are recorded"),
                    ));
                }
                Column::Text(self.read_text(&v))
            } else {
                Column::Number(self.read(&v))
            };
            let head = match &v.unit {
                Some(u) => format!("{n} [{u}]"),
                None => n.clone(),
            };
            record.push((head, column));
            self.vars.insert(v.name.clone(), v);
        }
        let h = self.file.scenario.run.step;
        let every = rec
            .and_then(|r| r.interval)
            .map_or(1, |iv| (iv / h).round() as u64)
            .max(1);
        Ok((record, every))
    }

    /// Every numeric output of every instance (the default recording; String outputs are
    /// recorded when named, so that the default file stays all numbers for plotting).
    fn every_output(&self) -> Vec<(String, usize)> {
        let mut all = Vec::new();
        for inst in &self.instances {
            let md = self.fmus[inst.fmu].1.model_description();
            for v in md
                .model_variables
                .iter()
                .filter(|v| v.causality == Causality::Output && kind_of(&v.ty) != Kind::String)
            {
                all.push((format!("{}.{}", inst.name, v.name), 0));
            }
        }
        all
    }
}

/// "has no variable" with up to three variables of the same last name component as hints.
fn no_variable(md: &ModelDescription, full: &str, iname: &str, vname: &str) -> String {
    let near: Vec<&str> = md
        .model_variables
        .iter()
        .map(|v| v.name.as_str())
        .filter(|n| n.split('.').next_back() == vname.split('.').next_back())
        .take(3)
        .collect();
    let hint = if near.is_empty() {
        String::new()
    } else {
        format!(" (did you mean {}?)", near.join(", "))
    };
    format!(
        "'{full}': instance '{iname}' ({}) has no variable '{vname}'{hint}",
        md.model_name
    )
}
