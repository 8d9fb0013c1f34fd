//! The master: a scenario resolved to indices (a [`Plan`]), then a fixed-step co-simulation.
//!
//! Time is an integer tick `k`, `t = t0 + k h` (never summed). Per tick: the manipulators
//! (the scenario events due at `k`, [`ScenarioEvents`]); then the [`Algorithm`] steps every
//! slave due (`k % decimation == 0`): one batched `fmi2SetReal` of its connected inputs from
//! the flat signal bus, `fmi2DoStep(t, decimation h)`, one batched `fmi2GetReal` (and
//! `fmi2GetInteger` for integer outputs) into the bus, by index ([`Jacobi`] or
//! [`GaussSeidel`]); then the observers. Nothing is allocated per step.
//!
//! The seams: a [`Slave`] is what is stepped ([`fmi2_host::Instance`], or a mock), made by a
//! [`Model`] ([`fmi2_host::Fmu`]); [`Plan::resolve_with`] resolves a scenario against any
//! models and [`run_with`] runs it on any slaves.

mod algorithm;
mod events;
mod plan;
mod slave;

pub use algorithm::{Algorithm, GaussSeidel, Jacobi, algorithm_for, stages};
pub use events::{Manipulator, ScenarioEvents};
pub use plan::{Events, InstancePlan, Kind, Loader, Models, Plan, PlanError, VarRef};
pub use slave::{Model, Slave, set_value};

use fmi2_host::{LogSink, Stop};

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

/// A slave with its exchange buffers (one per instance of the plan, in the same order).
pub struct Live {
    /// The slave.
    pub slave: Box<dyn Slave>,
    in_buf: Vec<f64>,
    out_buf: Vec<f64>,
    int_buf: Vec<i32>,
}

impl Live {
    /// Buffers sized for the instance `ip`.
    pub fn new(slave: Box<dyn Slave>, ip: &InstancePlan) -> Self {
        Self {
            slave,
            in_buf: vec![0.0; ip.input_vrs.len()],
            out_buf: vec![0.0; ip.output_vrs.len()],
            int_buf: vec![0; ip.int_vrs.len()],
        }
    }

    /// Copies the connected inputs from the bus into the input buffer.
    fn gather(&mut self, ip: &InstancePlan, bus: &[f64]) {
        for (b, s) in self.in_buf.iter_mut().zip(&ip.input_slots) {
            *b = bus[*s];
        }
    }

    /// Sets the buffered inputs, steps from `t` over `h` and reads the outputs into the buffers.
    fn exchange_step(&mut self, ip: &InstancePlan, t: f64, h: f64) -> Result<(), Stop> {
        if !ip.input_vrs.is_empty() {
            self.slave.set_real(&ip.input_vrs, &self.in_buf)?;
        }
        self.slave.do_step(t, h)?;
        self.get_outputs(ip)
    }

    /// Reads the outputs into the buffers.
    fn get_outputs(&mut self, ip: &InstancePlan) -> Result<(), Stop> {
        if !ip.output_vrs.is_empty() {
            self.slave.get_real(&ip.output_vrs, &mut self.out_buf)?;
        }
        if !ip.int_vrs.is_empty() {
            self.slave.get_integer(&ip.int_vrs, &mut self.int_buf)?;
        }
        Ok(())
    }

    /// Copies the buffered outputs onto the bus.
    fn scatter(&self, ip: &InstancePlan, bus: &mut [f64]) {
        for (v, s) in self.out_buf.iter().zip(&ip.output_slots) {
            bus[*s] = *v;
        }
        for (v, s) in self.int_buf.iter().zip(&ip.int_slots) {
            bus[*s] = f64::from(*v);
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

/// Runs a plan to its stop time and returns the ticks done and the wall time of the stepping
/// loop alone (after initialisation) \[s]. Observers see every tick; on failure they are finished
/// (files flushed, last row complete) before the error returns.
///
/// # Errors
/// The first FMU failure, named with the instance, the function and its message.
pub fn run(
    plan: &Plan,
    log: LogSink,
    observers: &mut [&mut dyn Observer],
) -> Result<(u64, f64), RunError> {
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
) -> Result<(u64, f64), RunError> {
    assert_eq!(slaves.len(), plan.instances.len(), "one slave per instance");
    let mut live: Vec<Live> = slaves
        .into_iter()
        .zip(&plan.instances)
        .map(|(s, ip)| Live::new(s, ip))
        .collect();
    let result = simulate(plan, &mut live, observers);
    let t_end = match &result {
        Ok(_) => plan.stop_time(),
        Err(RunError::Fmu { t, .. }) => *t,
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
    observers: &mut [&mut dyn Observer],
) -> Result<(u64, f64), RunError> {
    let mut bus = vec![0.0; plan.signals];
    initialize(plan, live, &mut bus)?;
    observe(observers, 0, plan.t0, &bus)?;
    let mut algorithm = algorithm_for(plan)?;
    let mut events = ScenarioEvents::new(&plan.events);
    let manipulators: &mut [&mut dyn Manipulator] = &mut [&mut events];
    let started = std::time::Instant::now();
    for k in 0..plan.ticks {
        let t = plan.time(k);
        for m in manipulators.iter_mut() {
            m.before_step(k, t, live)?;
        }
        algorithm.step(plan, live, &mut bus, k, t)?;
        observe(observers, k + 1, plan.time(k + 1), &bus)?;
    }
    let loop_time = started.elapsed().as_secs_f64();
    for l in live.iter_mut() {
        let _ = l.slave.terminate();
    }
    Ok((plan.ticks, loop_time))
}

/// Sets up every slave, sets its parameters, initialises it and reads its outputs.
fn initialize(plan: &Plan, live: &mut [Live], bus: &mut [f64]) -> Result<(), RunError> {
    let fail = |stop| RunError::Fmu { t: plan.t0, stop };
    for (l, ip) in live.iter_mut().zip(&plan.instances) {
        l.slave
            .setup_experiment(plan.t0, Some(plan.stop_time()))
            .map_err(fail)?;
        for (v, val) in &ip.parameters {
            set_value(l.slave.as_mut(), v, val).map_err(fail)?;
        }
        l.slave.enter_initialization_mode().map_err(fail)?;
    }
    for (l, ip) in live.iter_mut().zip(&plan.instances) {
        l.slave.exit_initialization_mode().map_err(fail)?;
        l.get_outputs(ip).map_err(fail)?;
        l.scatter(ip, bus);
    }
    Ok(())
}

fn observe(
    observers: &mut [&mut dyn Observer],
    tick: u64,
    t: f64,
    bus: &[f64],
) -> Result<(), RunError> {
    for o in observers.iter_mut() {
        o.observe(tick, t, bus)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
