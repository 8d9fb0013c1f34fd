//! The master: a scenario resolved to indices (a [`Plan`]), then a fixed-step co-simulation.
//!
//! Time is an integer tick `k`, `t = t0 + k h` (never summed). Per tick: scenario events due at
//! `k`; for every instance due (`k % decimation == 0`) one batched `fmi2SetReal` of its
//! connected inputs from the flat signal bus, `fmi2DoStep(t, decimation h)`, one batched
//! `fmi2GetReal` (and `fmi2GetInteger` for integer outputs) into the bus, by index; then the
//! observers. Jacobi: all instances read the bus of the previous communication point (stepped
//! in parallel when `threads > 1`, which changes no number since each instance only touches its
//! own buffers); Gauss-Seidel: in file order, each reading what its predecessors just wrote.
//! Nothing is allocated per step.

use crate::scenario::{Algorithm, ScenarioError, ScenarioFile, Value, expand, split_name};
use fmi2_host::{Causality, Fmu, Instance, LogSink, Stop, VariableType};
use std::collections::HashMap;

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
    /// Connected inputs: value references and bus slots (same order).
    pub input_vrs: Vec<u32>,
    /// Bus slots of the connected inputs.
    pub input_slots: Vec<usize>,
    /// Real outputs read after each step.
    pub output_vrs: Vec<u32>,
    /// Bus slots of the Real outputs.
    pub output_slots: Vec<usize>,
    /// Integer outputs read after each step.
    pub int_vrs: Vec<u32>,
    /// Bus slots of the Integer outputs.
    pub int_slots: Vec<usize>,
}

/// A resolved scenario.
pub struct Plan {
    /// The scenario.
    pub file: ScenarioFile,
    /// Opened FMUs (name, FMU).
    pub fmus: Vec<(String, Fmu)>,
    /// Instances.
    pub instances: Vec<InstancePlan>,
    /// Bus size.
    pub signals: usize,
    /// Bus slot of every variable read into the bus, by full name.
    pub slot_of: HashMap<String, usize>,
    /// Resolved variables by full name (for observers).
    pub vars: HashMap<String, VarRef>,
    /// Events: tick -> assignments.
    pub events: Vec<(u64, Vec<(VarRef, Value)>)>,
    /// Recorded columns: (name with unit, bus slot).
    pub record: Vec<(String, usize)>,
    /// Record every this many ticks.
    pub record_every: u64,
    /// Start time, step, ticks.
    pub t0: f64,
    /// Communication step [s].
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
    /// Opens the FMUs and resolves every name of the scenario.
    ///
    /// # Errors
    /// The first unknown FMU, instance or variable, a type or causality mismatch, an input
    /// connected twice, with the file and line.
    pub fn resolve(file: ScenarioFile) -> Result<Plan, PlanError> {
        let sc = &file.scenario;
        let mut fmus: Vec<(String, Fmu)> = Vec::new();
        for f in &sc.fmu {
            if fmus.iter().any(|(n, _)| n == f.name.get_ref()) {
                return Err(file
                    .error_at(
                        f.name.span().start,
                        format!("FMU name '{}' defined twice", f.name.get_ref()),
                    )
                    .into());
            }
            let path = file.fmu_path(f);
            let fmu = Fmu::open(&path).map_err(|e| PlanError::Fmu {
                file: file.path.display().to_string(),
                name: f.name.get_ref().clone(),
                source: Box::new(e),
            })?;
            fmus.push((f.name.get_ref().clone(), fmu));
        }
        let mut instances: Vec<InstancePlan> = Vec::new();
        let mut index: HashMap<String, usize> = HashMap::new();
        for inst in &sc.instance {
            let name = inst.name.get_ref().clone();
            if index.contains_key(&name) {
                return Err(file
                    .error_at(
                        inst.name.span().start,
                        format!("instance name '{name}' defined twice"),
                    )
                    .into());
            }
            if !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(file
                    .error_at(
                        inst.name.span().start,
                        format!("instance name '{name}': use letters, digits, '_' or '-'"),
                    )
                    .into());
            }
            let Some(fi) = fmus.iter().position(|(n, _)| n == inst.fmu.get_ref()) else {
                let known: Vec<&str> = fmus.iter().map(|(n, _)| n.as_str()).collect();
                return Err(file
                    .error_at(
                        inst.fmu.span().start,
                        format!(
                            "instance '{name}': unknown FMU '{}' (defined: {})",
                            inst.fmu.get_ref(),
                            known.join(", ")
                        ),
                    )
                    .into());
            };
            index.insert(name.clone(), instances.len());
            instances.push(InstancePlan {
                name,
                fmu: fi,
                decimation: inst.decimation as u64,
                parameters: Vec::new(),
                input_vrs: Vec::new(),
                input_slots: Vec::new(),
                output_vrs: Vec::new(),
                output_slots: Vec::new(),
                int_vrs: Vec::new(),
                int_slots: Vec::new(),
            });
        }
        let inst_fmu: Vec<usize> = instances.iter().map(|i| i.fmu).collect();
        let lookup = |full: &str, offset: usize| -> Result<VarRef, PlanError> {
            let Some((iname, vname)) = split_name(full) else {
                return Err(file
                    .error_at(offset, format!("'{full}': expected instance.variable"))
                    .into());
            };
            let Some(&ii) = index.get(iname) else {
                let mut known: Vec<&String> = index.keys().collect();
                known.sort();
                return Err(file
                    .error_at(
                        offset,
                        format!(
                            "'{full}': unknown instance '{iname}' (instances: {})",
                            known
                                .iter()
                                .map(|s| s.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                    .into());
            };
            let md = fmus[inst_fmu[ii]].1.model_description();
            let Some(v) = md.variable(vname) else {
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
                return Err(file
                    .error_at(
                        offset,
                        format!(
                            "'{full}': instance '{iname}' ({}) has no variable '{vname}'{hint}",
                            md.model_name
                        ),
                    )
                    .into());
            };
            Ok(VarRef {
                instance: ii,
                vr: v.value_reference,
                kind: kind_of(&v.ty),
                name: full.to_string(),
                unit: v.unit().map(str::to_string),
                causality: v.causality,
            })
        };
        let mut vars: HashMap<String, VarRef> = HashMap::new();
        // Parameters and start values.
        for (k, inst) in sc.instance.iter().enumerate() {
            for (vname, val) in &inst.parameters {
                let full = format!("{}.{vname}", inst.name.get_ref());
                let v = lookup(&full, val.span().start)?;
                if matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Independent
                ) {
                    return Err(file
                        .error_at(
                            val.span().start,
                            format!(
                                "'{full}' is {:?}: only parameters and inputs can be set",
                                v.causality
                            ),
                        )
                        .into());
                }
                instances[k].parameters.push((v, val.get_ref().clone()));
            }
        }
        // Connections and the bus.
        let mut signals = 0usize;
        let mut slot_of: HashMap<String, usize> = HashMap::new();
        let mut connected: HashMap<String, String> = HashMap::new();
        let add_read = register_read;
        for c in &sc.connection {
            let froms = expand(c.from.get_ref(), &c.for_each);
            let tos = expand(c.to.get_ref(), &c.for_each);
            if froms.len() != tos.len() {
                return Err(file
                    .error_at(
                        c.from.span().start,
                        "connection: 'from' and 'to' must both use {i} with for_each".to_string(),
                    )
                    .into());
            }
            for (f, t) in froms.iter().zip(&tos) {
                let src = lookup(f, c.from.span().start)?;
                let dst = lookup(t, c.to.span().start)?;
                if src.causality != Causality::Output {
                    return Err(file
                        .error_at(
                            c.from.span().start,
                            format!(
                                "connection from '{f}': it is {:?}, not an output",
                                src.causality
                            ),
                        )
                        .into());
                }
                if dst.causality != Causality::Input {
                    return Err(file
                        .error_at(
                            c.to.span().start,
                            format!(
                                "connection to '{t}': it is {:?}, not an input",
                                dst.causality
                            ),
                        )
                        .into());
                }
                if src.kind != Kind::Real || dst.kind != Kind::Real {
                    return Err(file
                        .error_at(
                            c.from.span().start,
                            format!(
                                "connection '{f}' -> '{t}': only Real variables can be connected"
                            ),
                        )
                        .into());
                }
                if src.instance == dst.instance {
                    return Err(file
                        .error_at(
                            c.from.span().start,
                            format!("connection '{f}' -> '{t}' connects an instance to itself"),
                        )
                        .into());
                }
                if let Some(prev) = connected.insert(t.clone(), f.clone()) {
                    return Err(file
                        .error_at(
                            c.to.span().start,
                            format!("input '{t}' is connected twice (from '{prev}' and '{f}')"),
                        )
                        .into());
                }
                let s = add_read(&src, &mut instances, &mut slot_of, &mut signals);
                instances[dst.instance].input_vrs.push(dst.vr);
                instances[dst.instance].input_slots.push(s);
                vars.insert(src.name.clone(), src);
                vars.insert(dst.name.clone(), dst);
            }
        }
        // Events.
        let (t0, h) = (sc.run.start_time, sc.run.step);
        let ticks = ((sc.run.stop_time - t0) / h - 1e-9).ceil() as u64;
        let mut events: Vec<(u64, Vec<(VarRef, Value)>)> = Vec::new();
        for e in &sc.event {
            let t = *e.time.get_ref();
            let k = ((t - t0) / h).round();
            if !(t.is_finite() && k >= 0.0 && (k as u64) < ticks) {
                return Err(file
                    .error_at(
                        e.time.span().start,
                        format!("event time {t} s outside [{t0}, {}) s", sc.run.stop_time),
                    )
                    .into());
            }
            let mut sets = Vec::new();
            for (name, val) in &e.set {
                let v = lookup(name, val.span().start)?;
                if v.causality != Causality::Input && v.causality != Causality::Parameter {
                    return Err(file.error_at(val.span().start, format!("event sets '{name}', which is {:?} (need an input or a tunable parameter)", v.causality)).into());
                }
                if connected.contains_key(name) {
                    return Err(file.error_at(val.span().start, format!("event sets '{name}', which is connected (the connection would overwrite it)")).into());
                }
                sets.push((v, val.get_ref().clone()));
            }
            events.push((k as u64, sets));
        }
        events.sort_by_key(|e| e.0);
        // Recording.
        let mut record = Vec::new();
        let rec = sc.record.clone();
        let names: Vec<(String, usize)> = match &rec {
            Some(r) if !r.variables.is_empty() => r
                .variables
                .iter()
                .flat_map(|v| {
                    expand(v.get_ref(), &r.for_each)
                        .into_iter()
                        .map(move |n| (n, v.span().start))
                })
                .collect(),
            _ => {
                // Every output of every instance.
                let mut all = Vec::new();
                for inst in &instances {
                    let md = fmus[inst.fmu].1.model_description();
                    for v in md.model_variables.iter().filter(|v| {
                        v.causality == Causality::Output && kind_of(&v.ty) != Kind::String
                    }) {
                        all.push((format!("{}.{}", inst.name, v.name), 0));
                    }
                }
                all
            }
        };
        for (n, off) in names {
            let v = lookup(&n, off)?;
            if v.kind == Kind::String {
                return Err(file
                    .error_at(
                        off,
                        format!("'{n}' is a String variable: only numbers can be recorded"),
                    )
                    .into());
            }
            let s = add_read(&v, &mut instances, &mut slot_of, &mut signals);
            let head = match &v.unit {
                Some(u) => format!("{n} [{u}]"),
                None => n.clone(),
            };
            record.push((head, s));
            vars.insert(v.name.clone(), v);
        }
        let record_every = rec
            .and_then(|r| r.interval)
            .map_or(1, |iv| (iv / h).round() as u64)
            .max(1);
        let mut plan = Plan {
            file,
            fmus,
            instances,
            signals,
            slot_of,
            vars,
            events,
            record,
            record_every,
            t0,
            h,
            ticks,
        };
        plan.signals = signals;
        Ok(plan)
    }

    /// Makes sure `full` (an output) is read into the bus every step, and returns its slot.
    ///
    /// # Errors
    /// Unknown name.
    pub fn read(&mut self, full: &str) -> Option<usize> {
        if let Some(s) = self.slot_of.get(full) {
            return Some(*s);
        }
        let (iname, vname) = split_name(full)?;
        let ii = self.instances.iter().position(|i| i.name == iname)?;
        let md = self.fmus[self.instances[ii].fmu].1.model_description();
        let v = md.variable(vname)?;
        if v.causality != Causality::Output || kind_of(&v.ty) == Kind::String {
            return None;
        }
        let var = VarRef {
            instance: ii,
            vr: v.value_reference,
            kind: kind_of(&v.ty),
            name: full.to_string(),
            unit: v.unit().map(str::to_string),
            causality: v.causality,
        };
        let s = register_read(
            &var,
            &mut self.instances,
            &mut self.slot_of,
            &mut self.signals,
        );
        Some(s)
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
    let ip = &mut instances[v.instance];
    match v.kind {
        Kind::Real => {
            ip.output_vrs.push(v.vr);
            ip.output_slots.push(s);
        }
        _ => {
            ip.int_vrs.push(v.vr);
            ip.int_slots.push(s);
        }
    }
    s
}

/// Sees the bus after initialisation and after every tick.
pub trait Observer {
    /// Called with the tick (0 after initialisation), its time and the bus.
    ///
    /// # Errors
    /// An I/O error of a recorder (the run stops).
    fn observe(&mut self, tick: u64, t: f64, bus: &[f64]) -> std::io::Result<()>;
    /// Called once at the end, also after a failure (flush files).
    ///
    /// # Errors
    /// I/O.
    fn finish(&mut self, t: f64, completed: bool) -> std::io::Result<()>;
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// An FMU returned Discard, Error or Fatal.
    #[error("at t = {t} s: {stop}")]
    Fmu {
        /// Time of the failing call.
        t: f64,
        /// The status.
        stop: Stop,
    },
    /// Instantiation failed.
    #[error("{0}")]
    Host(#[from] fmi2_host::HostError),
    /// A recorder failed.
    #[error("recorder: {0}")]
    Io(#[from] std::io::Error),
}

struct Live {
    inst: Instance,
    in_buf: Vec<f64>,
    out_buf: Vec<f64>,
    int_buf: Vec<i32>,
}

fn set_value(inst: &mut Instance, v: &VarRef, val: &Value) -> Result<(), Stop> {
    match v.kind {
        Kind::Real => inst.set_real(&[v.vr], &[val.as_f64()]).map(|_| ()),
        Kind::Integer => inst
            .set_integer(&[v.vr], &[val.as_f64() as i32])
            .map(|_| ()),
        Kind::Boolean => inst
            .set_boolean(&[v.vr], &[val.as_f64() != 0.0])
            .map(|_| ()),
        Kind::String => match val {
            Value::Str(s) => inst.set_string(&[v.vr], &[s.as_str()]).map(|_| ()),
            other => inst
                .set_string(&[v.vr], &[format!("{}", other.as_f64()).as_str()])
                .map(|_| ()),
        },
    }
}

/// Runs a plan to its stop time and returns the ticks done and the wall time of the stepping
/// loop alone (after initialisation) [s]. Observers see every tick; on failure they are finished
/// (files flushed, last row complete) before the error returns.
///
/// # Errors
/// The first FMU failure, named with the instance, the function and its message.
pub fn run(
    plan: &Plan,
    log: LogSink,
    observers: &mut [&mut dyn Observer],
) -> Result<(u64, f64), RunError> {
    let sc = &plan.file.scenario;
    let stop_time = sc.run.stop_time;
    let mut live: Vec<Live> = Vec::with_capacity(plan.instances.len());
    for ip in &plan.instances {
        let inst = plan.fmus[ip.fmu]
            .1
            .instantiate(&ip.name, false, log.clone())?;
        live.push(Live {
            inst,
            in_buf: vec![0.0; ip.input_vrs.len()],
            out_buf: vec![0.0; ip.output_vrs.len()],
            int_buf: vec![0; ip.int_vrs.len()],
        });
    }
    let mut bus = vec![0.0; plan.signals];
    let fail = |t: f64, stop: Stop| RunError::Fmu { t, stop };
    let mut loop_time = 0.0;
    let result = (|| -> Result<u64, RunError> {
        for (l, ip) in live.iter_mut().zip(&plan.instances) {
            l.inst
                .setup_experiment(None, plan.t0, Some(stop_time))
                .map_err(|s| fail(plan.t0, s))?;
            for (v, val) in &ip.parameters {
                set_value(&mut l.inst, v, val).map_err(|s| fail(plan.t0, s))?;
            }
            l.inst
                .enter_initialization_mode()
                .map_err(|s| fail(plan.t0, s))?;
        }
        for (l, ip) in live.iter_mut().zip(&plan.instances) {
            l.inst
                .exit_initialization_mode()
                .map_err(|s| fail(plan.t0, s))?;
            read_outputs(l, ip, &mut bus).map_err(|s| fail(plan.t0, s))?;
        }
        for o in observers.iter_mut() {
            o.observe(0, plan.t0, &bus)?;
        }
        let pool = if sc.run.threads > 1 && sc.run.algorithm == Algorithm::Jacobi {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(sc.run.threads)
                    .build()
                    .map_err(|e| std::io::Error::other(e.to_string()))?,
            )
        } else {
            None
        };
        let mut next_event = 0;
        let loop_started = std::time::Instant::now();
        for k in 0..plan.ticks {
            let t = plan.t0 + k as f64 * plan.h;
            while next_event < plan.events.len() && plan.events[next_event].0 == k {
                for (v, val) in &plan.events[next_event].1 {
                    set_value(&mut live[v.instance].inst, v, val).map_err(|s| fail(t, s))?;
                }
                next_event += 1;
            }
            match sc.run.algorithm {
                Algorithm::Jacobi => {
                    for (l, ip) in live.iter_mut().zip(&plan.instances) {
                        for (b, s) in l.in_buf.iter_mut().zip(&ip.input_slots) {
                            *b = bus[*s];
                        }
                    }
                    let step = |l: &mut Live, ip: &InstancePlan| -> Result<(), Stop> {
                        if k % ip.decimation != 0 {
                            return Ok(());
                        }
                        if !ip.input_vrs.is_empty() {
                            l.inst.set_real(&ip.input_vrs, &l.in_buf)?;
                        }
                        // A decimated instance's last step ends at the stop time.
                        l.inst
                            .do_step(t, (plan.h * ip.decimation as f64).min(stop_time - t))?;
                        if !ip.output_vrs.is_empty() {
                            l.inst.get_real(&ip.output_vrs, &mut l.out_buf)?;
                        }
                        if !ip.int_vrs.is_empty() {
                            l.inst.get_integer(&ip.int_vrs, &mut l.int_buf)?;
                        }
                        Ok(())
                    };
                    match &pool {
                        Some(p) => {
                            use rayon::prelude::*;
                            p.install(|| {
                                live.par_iter_mut()
                                    .zip(plan.instances.par_iter())
                                    .try_for_each(|(l, ip)| step(l, ip))
                            })
                            .map_err(|s| fail(t, s))?;
                        }
                        None => {
                            for (l, ip) in live.iter_mut().zip(&plan.instances) {
                                step(l, ip).map_err(|s| fail(t, s))?;
                            }
                        }
                    }
                    for (l, ip) in live.iter().zip(&plan.instances) {
                        if k % ip.decimation == 0 {
                            for (v, s) in l.out_buf.iter().zip(&ip.output_slots) {
                                bus[*s] = *v;
                            }
                            for (v, s) in l.int_buf.iter().zip(&ip.int_slots) {
                                bus[*s] = f64::from(*v);
                            }
                        }
                    }
                }
                Algorithm::GaussSeidel => {
                    for (l, ip) in live.iter_mut().zip(&plan.instances) {
                        if k % ip.decimation != 0 {
                            continue;
                        }
                        for (b, s) in l.in_buf.iter_mut().zip(&ip.input_slots) {
                            *b = bus[*s];
                        }
                        if !ip.input_vrs.is_empty() {
                            l.inst
                                .set_real(&ip.input_vrs, &l.in_buf)
                                .map_err(|s| fail(t, s))?;
                        }
                        l.inst
                            .do_step(t, (plan.h * ip.decimation as f64).min(stop_time - t))
                            .map_err(|s| fail(t, s))?;
                        read_outputs(l, ip, &mut bus).map_err(|s| fail(t, s))?;
                    }
                }
            }
            let tn = plan.t0 + (k + 1) as f64 * plan.h;
            for o in observers.iter_mut() {
                o.observe(k + 1, tn, &bus)?;
            }
        }
        loop_time = loop_started.elapsed().as_secs_f64();
        for l in live.iter_mut() {
            let _ = l.inst.terminate();
        }
        Ok(plan.ticks)
    })();
    let t_end = match &result {
        Ok(_) => stop_time,
        Err(RunError::Fmu { t, .. }) => *t,
        Err(_) => plan.t0,
    };
    for o in observers.iter_mut() {
        o.finish(t_end, result.is_ok())?;
    }
    result.map(|ticks| (ticks, loop_time))
}

fn read_outputs(l: &mut Live, ip: &InstancePlan, bus: &mut [f64]) -> Result<(), Stop> {
    if !ip.output_vrs.is_empty() {
        l.inst.get_real(&ip.output_vrs, &mut l.out_buf)?;
        for (v, s) in l.out_buf.iter().zip(&ip.output_slots) {
            bus[*s] = *v;
        }
    }
    if !ip.int_vrs.is_empty() {
        l.inst.get_integer(&ip.int_vrs, &mut l.int_buf)?;
        for (v, s) in l.int_buf.iter().zip(&ip.int_slots) {
            bus[*s] = f64::from(*v);
        }
    }
    Ok(())
}
