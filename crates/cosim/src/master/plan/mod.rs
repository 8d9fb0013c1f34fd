//! A scenario resolved to indices: every name checked against the model descriptions and
//! turned into a value reference and a bus slot, before anything runs.

use super::inputs::InputSeries;
use super::slave::Model;
use crate::scenario::{ScenarioError, ScenarioFile, Value, split_name};
use fmi2_host::{Causality, ModelDescription, VariableType};
use std::collections::HashMap;
use std::path::Path;

/// Base type of a resolved variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Real.
    Real,
    /// Integer (or Enumeration).
    Integer,
    /// Boolean.
    Boolean,
    /// String.
    String,
}

/// Where a recorded value is: a slot of the number bus or of the text bus.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// Real, Integer, Enumeration or Boolean: the f64 bus.
    Number(usize),
    /// String: the text bus.
    Text(usize),
}

/// A resolved variable of an instance.
#[derive(Debug, Clone, PartialEq)]
pub struct VarRef {
    /// Instance index.
    pub instance: usize,
    /// Value reference.
    pub vr: u32,
    /// Type.
    pub kind: Kind,
    /// `instance.variable`.
    pub name: String,
    /// Unit (for CSV headers).
    pub unit: Option<String>,
    /// Causality.
    pub causality: Causality,
}

/// One resolved connection: an output feeding an input of another instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The output.
    pub from: VarRef,
    /// The input.
    pub to: VarRef,
    /// `convert = "to_real"`: an Integer, Enumeration or Boolean output feeds a Real input.
    pub to_real: bool,
}

/// One instance of the plan.
#[derive(Debug, Clone)]
pub struct InstancePlan {
    /// Name.
    pub name: String,
    /// Index into [`Plan::fmus`].
    pub fmu: usize,
    /// Decimation.
    pub decimation: u64,
    /// Parameters and start values.
    pub parameters: Vec<(VarRef, Value)>,
    /// Connected Real inputs: value references and bus slots (same order).
    pub input_vrs: Vec<u32>,
    /// Value references of the connected String inputs.
    pub string_input_vrs: Vec<u32>,
    /// Text-bus slots of the connected String inputs.
    pub string_input_slots: Vec<usize>,
    /// Bus slots of the connected Real inputs.
    pub input_slots: Vec<usize>,
    /// Connected Integer and Enumeration inputs (set with `fmi2SetInteger`).
    pub int_input_vrs: Vec<u32>,
    /// Their bus slots.
    pub int_input_slots: Vec<usize>,
    /// Connected Boolean inputs (set with `fmi2SetBoolean`).
    pub bool_input_vrs: Vec<u32>,
    /// Their bus slots.
    pub bool_input_slots: Vec<usize>,
    /// Real outputs read after each step.
    pub output_vrs: Vec<u32>,
    /// Bus slots of the Real outputs.
    pub output_slots: Vec<usize>,
    /// Integer and Enumeration outputs read after each step (`fmi2GetInteger`).
    pub int_vrs: Vec<u32>,
    /// Bus slots of the Integer outputs.
    pub int_slots: Vec<usize>,
    /// Boolean outputs read after each step (`fmi2GetBoolean`; 0 or 1 on the bus).
    pub bool_vrs: Vec<u32>,
    /// Bus slots of the Boolean outputs.
    pub bool_slots: Vec<usize>,
    /// String outputs read after each step (`fmi2GetString`), recorded only.
    pub string_vrs: Vec<u32>,
    /// Their slots on the text bus.
    pub string_slots: Vec<usize>,
}

impl InstancePlan {
    /// An instance of FMU `fmu` with nothing connected or read yet.
    pub fn new(name: String, fmu: usize, decimation: u64) -> Self {
        Self {
            name,
            fmu,
            decimation,
            parameters: Vec::new(),
            input_vrs: Vec::new(),
            input_slots: Vec::new(),
            int_input_vrs: Vec::new(),
            int_input_slots: Vec::new(),
            bool_input_vrs: Vec::new(),
            bool_input_slots: Vec::new(),
            string_input_vrs: Vec::new(),
            string_input_slots: Vec::new(),
            output_vrs: Vec::new(),
            output_slots: Vec::new(),
            int_vrs: Vec::new(),
            int_slots: Vec::new(),
            bool_vrs: Vec::new(),
            bool_slots: Vec::new(),
            string_vrs: Vec::new(),
            string_slots: Vec::new(),
        }
    }

    /// Adds a connected input of `kind` fed from bus slot `slot`.
    fn add_input(&mut self, kind: Kind, vr: u32, slot: usize) {
        let (vrs, slots) = match kind {
            Kind::Real => (&mut self.input_vrs, &mut self.input_slots),
            Kind::Integer => (&mut self.int_input_vrs, &mut self.int_input_slots),
            Kind::Boolean => (&mut self.bool_input_vrs, &mut self.bool_input_slots),
            Kind::String => (&mut self.string_input_vrs, &mut self.string_input_slots),
        };
        vrs.push(vr);
        slots.push(slot);
    }

    /// Adds an output of `kind` read into bus slot `slot` after each step.
    fn add_output(&mut self, kind: Kind, vr: u32, slot: usize) {
        let (vrs, slots) = match kind {
            Kind::Real => (&mut self.output_vrs, &mut self.output_slots),
            Kind::Integer => (&mut self.int_vrs, &mut self.int_slots),
            Kind::Boolean => (&mut self.bool_vrs, &mut self.bool_slots),
            Kind::String => (&mut self.string_vrs, &mut self.string_slots),
        };
        vrs.push(vr);
        slots.push(slot);
    }

    /// Whether the instance steps at tick `k`.
    pub fn due(&self, k: u64) -> bool {
        k.is_multiple_of(self.decimation)
    }

    /// Whether the outputs of its last step become valid at the end of tick `k` of `ticks`: a
    /// decimated instance's macro step from tick `k - decimation + 1` ends there (or the run
    /// does), so its outputs reach the bus then, not at the start of the macro step.
    pub fn publishes(&self, k: u64, ticks: u64) -> bool {
        (k + 1).is_multiple_of(self.decimation) || k + 1 == ticks
    }

    /// The bus slots its connected inputs read, of every type.
    pub fn read_slots(&self) -> impl Iterator<Item = &usize> + Clone {
        self.input_slots
            .iter()
            .chain(&self.int_input_slots)
            .chain(&self.bool_input_slots)
    }

    /// The bus slots its outputs write, of every type.
    pub fn written_slots(&self) -> impl Iterator<Item = &usize> + Clone {
        self.output_slots
            .iter()
            .chain(&self.int_slots)
            .chain(&self.bool_slots)
    }

    /// The text-bus slots its connected String inputs read.
    pub fn read_text_slots(&self) -> impl Iterator<Item = &usize> + Clone {
        self.string_input_slots.iter()
    }

    /// The text-bus slots its String outputs write.
    pub fn written_text_slots(&self) -> impl Iterator<Item = &usize> + Clone {
        self.string_slots.iter()
    }
}

/// The models of a scenario's `[[fmu]]` entries: (name, model).
pub type Models = Vec<(String, Box<dyn Model>)>;

/// What makes a [`Model`] from an `[[fmu]]`'s name and path.
pub trait Loader: FnMut(&str, &Path) -> Result<Box<dyn Model>, fmi2_host::HostError> {}
impl<F: FnMut(&str, &Path) -> Result<Box<dyn Model>, fmi2_host::HostError>> Loader for F {}

/// Scenario events: tick -> assignments, in tick order.
pub type Events = Vec<(u64, Vec<(VarRef, Value)>)>;

/// A resolved scenario.
pub struct Plan {
    /// The scenario.
    pub file: ScenarioFile,
    /// The models of the `[[fmu]]` entries (name, model).
    pub fmus: Models,
    /// Instances.
    pub instances: Vec<InstancePlan>,
    /// Bus size.
    pub signals: usize,
    /// Bus slot of every variable read into the bus, by full name.
    pub slot_of: HashMap<String, usize>,
    /// Resolved variables by full name (for observers).
    pub vars: HashMap<String, VarRef>,
    /// Every connection, `{i}` templates expanded, in file order.
    pub links: Vec<Link>,
    /// Events: tick -> assignments.
    pub events: Events,
    /// Inputs driven by `[[input]]` files.
    pub inputs: Vec<InputSeries>,
    /// What the resolution changed and the user should know (printed before the run).
    pub warnings: Vec<String>,
    /// Recorded columns: (name with unit, where the value is).
    pub record: Vec<(String, Column)>,
    /// Size of the text bus (String outputs).
    pub text_signals: usize,
    /// Record every this many ticks.
    pub record_every: u64,
    /// Start time \[s].
    pub t0: f64,
    /// Communication step \[s].
    pub h: f64,
    /// Number of ticks.
    pub ticks: u64,
}

impl std::fmt::Debug for Plan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Plan")
            .field("instances", &self.instances.len())
            .field("signals", &self.signals)
            .finish()
    }
}

/// Errors before the run starts.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A scenario mistake.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// An FMU that cannot be opened.
    #[error("{file}: FMU '{name}': {source}")]
    Fmu {
        /// Scenario file.
        file: String,
        /// `[[fmu]]` name.
        name: String,
        /// Why (boxed: host errors carry paths and lists).
        #[source]
        source: Box<fmi2_host::HostError>,
    },
}

fn kind_of(t: &VariableType) -> Kind {
    match t {
        VariableType::Real { .. } => Kind::Real,
        VariableType::Boolean { .. } => Kind::Boolean,
        VariableType::String { .. } => Kind::String,
        _ => Kind::Integer,
    }
}

impl Plan {
    /// Time of tick `k` \[s] (`t0 + k h`, never summed; the last tick is the stop time, after a
    /// shorter last step when the stop time is not a whole number of steps).
    pub fn time(&self, k: u64) -> f64 {
        if k >= self.ticks {
            self.stop_time()
        } else {
            self.t0 + k as f64 * self.h
        }
    }

    /// The scenario's stop time \[s].
    pub fn stop_time(&self) -> f64 {
        self.file.scenario.run.stop_time
    }

    /// The step of an instance from `t`: its decimation times `h`, ending at the stop time.
    pub fn step_size(&self, ip: &InstancePlan, t: f64) -> f64 {
        (self.h * ip.decimation as f64).min(self.stop_time() - t)
    }

    /// The model description of instance `i`.
    pub fn model_description(&self, i: usize) -> &ModelDescription {
        self.fmus[self.instances[i].fmu].1.model_description()
    }

    /// Makes sure `full` (an output) is read into the bus every step, and returns its slot;
    /// `None` for an unknown name or a variable that is not a numeric output.
    pub fn read(&mut self, full: &str) -> Option<usize> {
        if let Some(s) = self.slot_of.get(full) {
            return Some(*s);
        }
        let (iname, vname) = split_name(full)?;
        let ii = self.instances.iter().position(|i| i.name == iname)?;
        let md = self.model_description(ii);
        let v = md.variable(vname)?;
        if v.causality != Causality::Output || kind_of(&v.ty) == Kind::String {
            return None;
        }
        let var = VarRef {
            instance: ii,
            vr: v.value_reference,
            kind: kind_of(&v.ty),
            name: full.to_string(),
            unit: md.unit_of(v).map(str::to_string),
            causality: v.causality,
        };
        Some(register_read(
            &var,
            &mut self.instances,
            &mut self.slot_of,
            &mut self.signals,
        ))
    }
}

/// Gives an output a bus slot and adds it to its instance's read lists (once per name).
fn register_read(
    v: &VarRef,
    instances: &mut [InstancePlan],
    slot_of: &mut HashMap<String, usize>,
    signals: &mut usize,
) -> usize {
    if let Some(s) = slot_of.get(&v.name) {
        return *s;
    }
    let s = *signals;
    *signals += 1;
    slot_of.insert(v.name.clone(), s);
    assert_ne!(v.kind, Kind::String, "String outputs go to the text bus");
    instances[v.instance].add_output(v.kind, v.vr, s);
    s
}

mod resolve;
