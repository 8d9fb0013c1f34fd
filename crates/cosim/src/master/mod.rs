//! The master: a scenario resolved to indices (a [`Plan`]), then a fixed-step co-simulation.
//!
//! Time is an integer tick `k`, `t = t0 + k h` (never summed). Per tick: the manipulators
//! (the scenario events due at `k`, [`ScenarioEvents`]); then the [`Algorithm`] steps every
//! slave due (`k % decimation == 0`): one batched `fmi2SetReal` of its connected inputs from
//! the flat signal bus, `fmi2DoStep(t, decimation h)`, one batched `fmi2GetReal` (and
//! `fmi2GetInteger`/`fmi2GetBoolean` for Integer, Enumeration and Boolean outputs) into the bus, by index ([`Jacobi`] or
//! [`GaussSeidel`]); then the observers. Nothing is allocated per step.
//!
//! The seams: a [`Slave`] is what is stepped ([`fmi2_host::Instance`], or a mock), made by a
//! [`Model`] ([`fmi2_host::Fmu`]); [`Plan::resolve_with`] resolves a scenario against any
//! models and [`run_with`] runs it on any slaves.

mod algorithm;
mod events;
pub mod inputs;
mod plan;
mod slave;
pub mod values;

pub use algorithm::{Algorithm, GaussSeidel, Jacobi, algorithm_for, stages};
pub use events::{FileInputs, Manipulator, ScenarioEvents};
pub use plan::{Column, Events, InstancePlan, Kind, Link, Loader, Models, Plan, PlanError, VarRef};
pub use slave::{Model, Slave, set_value};

use fmi2_host::{LogSink, Stop};

/// The values an observer sees: the number bus (Real, Integer, Enumeration, Boolean) and the
/// text bus (the recorded String outputs).
#[derive(Debug, Clone, Copy)]
pub struct Bus<'a> {
    /// By bus slot.
    pub values: &'a [f64],
    /// By text slot.
    pub texts: &'a [String],
}

/// Sees the bus after initialisation and after every tick.
pub trait Observer {
    /// Called with the tick (0 after initialisation), its time and the bus.
    ///
    /// # Errors
    /// An I/O error of a recorder (the run stops).
    fn observe(&mut self, tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()>;
    /// The last row of a run that a slave ended early (at `t`, its last successful time, which
    /// may lie between ticks): recorders write it whatever their interval.
    ///
    /// # Errors
    /// I/O.
    fn observe_last(&mut self, tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        self.observe(tick, t, bus)
    }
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
    /// A slave returned Discard from `fmi2DoStep` without asking to terminate.
    #[error(
        "at t = {t} s: {stop}; the FMU did not ask to terminate (fmi2GetBooleanStatus(fmi2Terminated) is false), and this master does not retry a step"
    )]
    Discarded {
        /// Start of the discarded step.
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

/// A slave with its exchange buffers (one per instance of the plan, in the same order).
pub struct Live {
    /// The slave.
    pub slave: Box<dyn Slave>,
    in_buf: Vec<f64>,
    int_in_buf: Vec<i32>,
    bool_in_buf: Vec<bool>,
    str_in_buf: Vec<String>,
    out_buf: Vec<f64>,
    int_buf: Vec<i32>,
    bool_buf: Vec<bool>,
    text_buf: Vec<String>,
}

impl Live {
    /// Buffers sized for the instance `ip`.
    pub fn new(slave: Box<dyn Slave>, ip: &InstancePlan) -> Self {
        Self {
            slave,
            in_buf: vec![0.0; ip.input_vrs.len()],
            int_in_buf: vec![0; ip.int_input_vrs.len()],
            bool_in_buf: vec![false; ip.bool_input_vrs.len()],
            str_in_buf: vec![String::new(); ip.string_input_vrs.len()],
            out_buf: vec![0.0; ip.output_vrs.len()],
            int_buf: vec![0; ip.int_vrs.len()],
            bool_buf: vec![false; ip.bool_vrs.len()],
            text_buf: vec![String::new(); ip.string_vrs.len()],
        }
    }

    /// Copies the connected inputs from the buses into the input buffers (Integer and Boolean
    /// values are exact on the f64 bus; Strings come from the text bus).
    fn gather(&mut self, ip: &InstancePlan, bus: &[f64], texts: &[String]) {
        for (b, s) in self.str_in_buf.iter_mut().zip(&ip.string_input_slots) {
            b.clone_from(&texts[*s]);
        }
        for (b, s) in self.in_buf.iter_mut().zip(&ip.input_slots) {
            *b = bus[*s];
        }
        for (b, s) in self.int_in_buf.iter_mut().zip(&ip.int_input_slots) {
            *b = bus[*s] as i32;
        }
        for (b, s) in self.bool_in_buf.iter_mut().zip(&ip.bool_input_slots) {
            *b = bus[*s] != 0.0;
        }
    }

    /// Sets, in initialization mode, the connected inputs whose bus slot `ready` says holds a
    /// value already (the rest keep their start values).
    fn set_initial_inputs(
        &mut self,
        ip: &InstancePlan,
        bus: &[f64],
        texts: &[String],
        ready: impl Fn(usize) -> bool,
        text_ready: impl Fn(usize) -> bool,
    ) -> Result<(), Stop> {
        for (vr, s) in ip.string_input_vrs.iter().zip(&ip.string_input_slots) {
            if text_ready(*s) {
                self.slave.set_string(&[*vr], &[texts[*s].as_str()])?;
            }
        }
        for (vr, s) in ip.input_vrs.iter().zip(&ip.input_slots) {
            if ready(*s) {
                self.slave.set_real(&[*vr], &[bus[*s]])?;
            }
        }
        for (vr, s) in ip.int_input_vrs.iter().zip(&ip.int_input_slots) {
            if ready(*s) {
                self.slave.set_integer(&[*vr], &[bus[*s] as i32])?;
            }
        }
        for (vr, s) in ip.bool_input_vrs.iter().zip(&ip.bool_input_slots) {
            if ready(*s) {
                self.slave.set_boolean(&[*vr], &[bus[*s] != 0.0])?;
            }
        }
        Ok(())
    }

    /// Sets the buffered inputs, steps from `t` over `h` and reads the outputs into the buffers.
    fn exchange_step(&mut self, ip: &InstancePlan, t: f64, h: f64) -> Result<(), Stop> {
        if !ip.input_vrs.is_empty() {
            self.slave.set_real(&ip.input_vrs, &self.in_buf)?;
        }
        if !ip.int_input_vrs.is_empty() {
            self.slave
                .set_integer(&ip.int_input_vrs, &self.int_in_buf)?;
        }
        if !ip.bool_input_vrs.is_empty() {
            self.slave
                .set_boolean(&ip.bool_input_vrs, &self.bool_in_buf)?;
        }
        if !ip.string_input_vrs.is_empty() {
            let values: Vec<&str> = self.str_in_buf.iter().map(String::as_str).collect();
            self.slave.set_string(&ip.string_input_vrs, &values)?;
        }
        self.slave.do_step(t, h)?;
        self.get_outputs(ip)
    }

    /// Reads the outputs into the buffers, each type with its own getter.
    fn get_outputs(&mut self, ip: &InstancePlan) -> Result<(), Stop> {
        if !ip.output_vrs.is_empty() {
            self.slave.get_real(&ip.output_vrs, &mut self.out_buf)?;
        }
        if !ip.int_vrs.is_empty() {
            self.slave.get_integer(&ip.int_vrs, &mut self.int_buf)?;
        }
        if !ip.bool_vrs.is_empty() {
            self.slave.get_boolean(&ip.bool_vrs, &mut self.bool_buf)?;
        }
        if !ip.string_vrs.is_empty() {
            self.slave.get_string(&ip.string_vrs, &mut self.text_buf)?;
        }
        Ok(())
    }

    /// Copies the buffered String outputs onto the text bus.
    fn scatter_texts(&self, ip: &InstancePlan, texts: &mut [String]) {
        for (v, s) in self.text_buf.iter().zip(&ip.string_slots) {
            texts[*s].clone_from(v);
        }
    }

    /// Copies the buffered outputs onto the buses.
    fn scatter(&self, ip: &InstancePlan, bus: &mut [f64], texts: &mut [String]) {
        self.scatter_texts(ip, texts);
        for (v, s) in self.out_buf.iter().zip(&ip.output_slots) {
            bus[*s] = *v;
        }
        for (v, s) in self.int_buf.iter().zip(&ip.int_slots) {
            bus[*s] = f64::from(*v);
        }
        for (v, s) in self.bool_buf.iter().zip(&ip.bool_slots) {
            bus[*s] = f64::from(u8::from(*v));
        }
    }
}

/// Instantiates every instance of the plan from its model.
///
/// # Errors
/// The first model that refuses.
pub fn instantiate(plan: &Plan, log: LogSink) -> Result<Vec<Box<dyn Slave>>, RunError> {
    plan.instances
        .iter()
        .map(|ip| Ok(plan.fmus[ip.fmu].1.instantiate(&ip.name, log.clone())?))
        .collect()
}

/// How a run that did not fail ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished {
    /// Ticks completed.
    pub ticks: u64,
    /// Wall time of the stepping loop alone (after initialisation) \[s].
    pub loop_time: f64,
    /// Simulated time at the end \[s]: the stop time, or where a slave ended the run.
    pub end_time: f64,
    /// The instance that ended the run early (FMI 2.0 §4.2.3: `fmi2Discard` from `fmi2DoStep`
    /// and `fmi2Terminated` true), with its message.
    pub terminated_by: Option<(String, String)>,
}

/// One co-simulation run of a plan, put together by the caller as libcosim's execution is: the
/// slaves (instantiated from the plan's models, or given), the [`Algorithm`] (by default the one
/// the scenario's `[run]` asks for), the [`Manipulator`]s (applied before every step, after the
/// scenario's own events and file inputs) and the [`Observer`]s (after initialisation and every
/// step). A user adds a recorder or a probe by implementing [`Observer`] and passing it here;
/// the engine does not change.
///
/// ```no_run
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use cosim::master::{Bus, Execution, Observer, Plan};
/// use cosim::scenario::ScenarioFile;
///
/// struct Count(u64);
/// impl Observer for Count {
///     fn observe(&mut self, _tick: u64, _t: f64, _bus: Bus<'_>) -> std::io::Result<()> {
///         self.0 += 1;
///         Ok(())
///     }
///     fn finish(&mut self, _t: f64, _completed: bool) -> std::io::Result<()> {
///         Ok(())
///     }
/// }
///
/// let plan = Plan::resolve(ScenarioFile::load("scenario.toml".as_ref())?)?;
/// let mut rows = Count(0);
/// let finished = Execution::new(&plan, fmi2_host::stderr_sink())?
///     .observer(&mut rows)
///     .run()?;
/// println!("{} ticks, {} rows", finished.ticks, rows.0);
/// # Ok(())
/// # }
/// ```
pub struct Execution<'a> {
    plan: &'a Plan,
    slaves: Vec<Box<dyn Slave>>,
    algorithm: Option<Box<dyn Algorithm + 'a>>,
    manipulators: Vec<&'a mut dyn Manipulator>,
    observers: Vec<&'a mut dyn Observer>,
}

impl<'a> Execution<'a> {
    /// A run of `plan` on new instances of its models, logging to `log`.
    ///
    /// # Errors
    /// The first model that refuses to instantiate.
    pub fn new(plan: &'a Plan, log: LogSink) -> Result<Self, RunError> {
        Ok(Self::with_slaves(plan, instantiate(plan, log)?))
    }

    /// A run of `plan` on given slaves (one per instance of the plan, in its order).
    ///
    /// # Panics
    /// When the number of slaves is not the plan's number of instances.
    pub fn with_slaves(plan: &'a Plan, slaves: Vec<Box<dyn Slave>>) -> Self {
        assert_eq!(slaves.len(), plan.instances.len(), "one slave per instance");
        Self {
            plan,
            slaves,
            algorithm: None,
            manipulators: Vec::new(),
            observers: Vec::new(),
        }
    }

    /// Steps with `algorithm` instead of the one of the scenario's `[run]`.
    #[must_use]
    pub fn algorithm(mut self, algorithm: Box<dyn Algorithm + 'a>) -> Self {
        self.algorithm = Some(algorithm);
        self
    }

    /// Adds a manipulator, applied before every step after those added before it.
    #[must_use]
    pub fn manipulator(mut self, manipulator: &'a mut dyn Manipulator) -> Self {
        self.manipulators.push(manipulator);
        self
    }

    /// Adds an observer, called after those added before it.
    #[must_use]
    pub fn observer(mut self, observer: &'a mut dyn Observer) -> Self {
        self.observers.push(observer);
        self
    }

    /// Runs the plan to its stop time, or until a slave asks to terminate. Observers see every
    /// tick; on failure they are finished (files flushed, last row complete) before the error
    /// returns.
    ///
    /// # Errors
    /// The first FMU failure, named with the instance, the function and its message; a thread
    /// pool that cannot be built; an observer's I/O error.
    pub fn run(mut self) -> Result<Finished, RunError> {
        let algorithm = match self.algorithm.take() {
            Some(a) => a,
            None => algorithm_for(self.plan)?,
        };
        execute(
            self.plan,
            self.slaves,
            algorithm,
            &mut self.manipulators,
            &mut self.observers,
        )
    }
}

/// Runs a plan with its scenario's algorithm and `observers` ([`Execution`] with no
/// manipulators of the caller's).
///
/// # Errors
/// As [`Execution::run`].
pub fn run(
    plan: &Plan,
    log: LogSink,
    observers: &mut [&mut dyn Observer],
) -> Result<Finished, RunError> {
    let slaves = instantiate(plan, log)?;
    run_with(plan, slaves, observers)
}

/// As [`run`], on given slaves (one per instance of the plan, in its order).
///
/// # Errors
/// As [`run`].
///
/// # Panics
/// When the number of slaves is not the plan's number of instances.
pub fn run_with(
    plan: &Plan,
    slaves: Vec<Box<dyn Slave>>,
    observers: &mut [&mut dyn Observer],
) -> Result<Finished, RunError> {
    assert_eq!(slaves.len(), plan.instances.len(), "one slave per instance");
    let algorithm = algorithm_for(plan)?;
    execute(plan, slaves, algorithm, &mut [], observers)
}

/// The run of an [`Execution`]: the slaves' buffers, the stepping, then every observer
/// finished whatever happened.
fn execute(
    plan: &Plan,
    slaves: Vec<Box<dyn Slave>>,
    algorithm: Box<dyn Algorithm + '_>,
    extra: &mut [&mut dyn Manipulator],
    observers: &mut [&mut dyn Observer],
) -> Result<Finished, RunError> {
    let mut live: Vec<Live> = slaves
        .into_iter()
        .zip(&plan.instances)
        .map(|(s, ip)| Live::new(s, ip))
        .collect();
    let result = simulate(plan, &mut live, algorithm, extra, observers);
    let t_end = match &result {
        Ok(f) => f.end_time,
        Err(RunError::Fmu { t, .. } | RunError::Discarded { t, .. }) => *t,
        Err(_) => plan.t0,
    };
    for o in observers.iter_mut() {
        o.finish(t_end, result.is_ok())?;
    }
    result
}

/// Initialisation, the stepping loop and termination.
fn simulate(
    plan: &Plan,
    live: &mut [Live],
    mut algorithm: Box<dyn Algorithm + '_>,
    extra: &mut [&mut dyn Manipulator],
    observers: &mut [&mut dyn Observer],
) -> Result<Finished, RunError> {
    let mut bus = vec![0.0; plan.signals];
    let mut texts = vec![String::new(); plan.text_signals];
    let applied = initialize(plan, live, &mut bus, &mut texts)?;
    observe(observers, 0, plan.t0, &bus, &texts)?;
    let mut events = ScenarioEvents::after(&plan.events, applied);
    let mut files = FileInputs::new(&plan.inputs);
    let started = std::time::Instant::now();
    for k in 0..plan.ticks {
        let t = plan.time(k);
        events.before_step(k, t, live)?;
        files.before_step(k, t, live)?;
        for m in extra.iter_mut() {
            m.before_step(k, t, live)?;
        }
        match algorithm.step(plan, live, &mut bus, &mut texts, k, t) {
            Ok(()) => {
                observe(observers, k + 1, plan.time(k + 1), &bus, &texts)?;
            }
            Err(RunError::Fmu { t, stop })
                if stop.status == fmi2_host::Status::Discard && stop.function == "fmi2DoStep" =>
            {
                // Only the discarding instance's values change: the row shows the others as the
                // algorithm left them, whatever the thread count.
                let (end, i, message) = ended_by(plan, live, &mut bus, &mut texts, t, stop)?;
                let view = Bus {
                    values: &bus,
                    texts: &texts,
                };
                // A slave that made no progress in the step adds no row (the tick's start row is
                // already written).
                if end > t {
                    for o in observers.iter_mut() {
                        o.observe_last(k + 1, end, view)?;
                    }
                }
                let by = (plan.instances[i].name.clone(), message);
                return Ok(finish(live, started, k, end, Some(by)));
            }
            Err(e) => return Err(e),
        }
    }
    Ok(finish(live, started, plan.ticks, plan.stop_time(), None))
}

/// The end of a run that did not fail: every slave terminated after `ticks` ticks at `end_time`.
fn finish(
    live: &mut [Live],
    started: std::time::Instant,
    ticks: u64,
    end_time: f64,
    terminated_by: Option<(String, String)>,
) -> Finished {
    let loop_time = started.elapsed().as_secs_f64();
    for l in live.iter_mut() {
        let _ = l.slave.terminate();
    }
    Finished {
        ticks,
        loop_time,
        end_time,
        terminated_by,
    }
}

/// A Discard from `fmi2DoStep` of the step from `t` (FMI 2.0 §4.2.3): when the slave asks to
/// terminate, its outputs after its last successful step go onto the bus and the run ends at
/// that time (within the step; the step's start when the slave cannot say): returns that time,
/// the instance and its message. Otherwise the run fails.
fn ended_by(
    plan: &Plan,
    live: &mut [Live],
    bus: &mut [f64],
    texts: &mut [String],
    t: f64,
    stop: Stop,
) -> Result<(f64, usize, String), RunError> {
    let Some(i) = plan
        .instances
        .iter()
        .position(|ip| ip.name == stop.instance)
    else {
        return Err(RunError::Discarded { t, stop });
    };
    let Some(last) = live[i].slave.terminated() else {
        return Err(RunError::Discarded { t, stop });
    };
    let ip = &plan.instances[i];
    let h = plan.step_size(ip, t);
    let end = if last.is_finite() {
        last.clamp(t, t + h)
    } else {
        t
    };
    // fmi2GetXXX is allowed after a discarded step; a slave that refuses leaves its last values.
    if live[i].get_outputs(ip).is_ok() {
        live[i].scatter(ip, bus, texts);
    }
    let message = stop
        .last_message
        .unwrap_or_else(|| "fmi2DoStep returned fmi2Discard".to_string());
    Ok((end, i, message))
}

/// Initialisation, in this order (FMI 2.0 §4.2.4; the t = start row sees all of it):
/// 1. every slave: `fmi2SetupExperiment`, its parameters and start values (not of inputs);
/// 2. every slave: `fmi2EnterInitializationMode`, then the start values of its inputs;
/// 3. the events at the start time and the file inputs at the start time;
/// 4. in file order, every slave: its connected inputs whose source comes earlier in the file
///    (already initialised: its outputs are on the bus), then `fmi2ExitInitializationMode`,
///    then its outputs onto the bus. Inputs from later slaves keep their start values until
///    the first step.
///
/// Returns the number of start-time events applied (the run skips them).
fn initialize(
    plan: &Plan,
    live: &mut [Live],
    bus: &mut [f64],
    texts: &mut [String],
) -> Result<usize, RunError> {
    let fail = |stop| RunError::Fmu { t: plan.t0, stop };
    let is_input = |v: &VarRef| v.causality == fmi2_host::Causality::Input;
    for (l, ip) in live.iter_mut().zip(&plan.instances) {
        l.slave
            .setup_experiment(plan.t0, Some(plan.stop_time()))
            .map_err(fail)?;
        for (v, val) in ip.parameters.iter().filter(|(v, _)| !is_input(v)) {
            set_value(l.slave.as_mut(), v, val).map_err(fail)?;
        }
    }
    // Inputs may be set from initialization mode on (FMI 2.0 §4.2.4), not when instantiated.
    for (l, ip) in live.iter_mut().zip(&plan.instances) {
        l.slave.enter_initialization_mode().map_err(fail)?;
        for (v, val) in ip.parameters.iter().filter(|(v, _)| is_input(v)) {
            set_value(l.slave.as_mut(), v, val).map_err(fail)?;
        }
    }
    let mut start_events = 0;
    for (_, sets) in plan.events.iter().take_while(|(tick, _)| *tick == 0) {
        for (v, val) in sets {
            set_value(live[v.instance].slave.as_mut(), v, val).map_err(fail)?;
        }
        start_events += 1;
    }
    for s in &plan.inputs {
        set_value(live[s.var.instance].slave.as_mut(), &s.var, &s.at(plan.t0)).map_err(fail)?;
    }
    // The instance whose output fills each bus slot.
    let mut owner = vec![usize::MAX; plan.signals];
    let mut text_owner = vec![usize::MAX; plan.text_signals];
    for (i, ip) in plan.instances.iter().enumerate() {
        for s in ip.written_slots() {
            owner[*s] = i;
        }
        for s in ip.written_text_slots() {
            text_owner[*s] = i;
        }
    }
    for (i, (l, ip)) in live.iter_mut().zip(&plan.instances).enumerate() {
        l.set_initial_inputs(
            ip,
            bus,
            texts,
            |slot| owner[slot] < i,
            |slot| text_owner[slot] < i,
        )
        .map_err(fail)?;
        l.slave.exit_initialization_mode().map_err(fail)?;
        l.get_outputs(ip).map_err(fail)?;
        l.scatter(ip, bus, texts);
    }
    Ok(start_events)
}

fn observe(
    observers: &mut [&mut dyn Observer],
    tick: u64,
    t: f64,
    values: &[f64],
    texts: &[String],
) -> Result<(), RunError> {
    for o in observers.iter_mut() {
        o.observe(tick, t, Bus { values, texts })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
