//! The master algorithms: how the slaves due at a tick exchange values through the bus.
//!
//! * [`Jacobi`]: every slave reads the bus of the previous communication point, then all step
//!   (in parallel on a thread pool when the scenario asks for more than one thread, which
//!   changes no number since each slave only touches its own buffers), then all outputs are
//!   written to the bus;
//! * [`GaussSeidel`]: in file order, each slave reads what its predecessors just wrote. Runs of
//!   consecutive slaves none of which reads another's outputs (the controllers of a farm, which
//!   read only the plant) form a stage, stepped in parallel when the scenario asks for more than
//!   one thread: every slave of a stage sees the bus as sequential stepping would show it, so the
//!   output is the same bytes for any thread count.

use super::plan::{InstancePlan, Plan};
use super::{Live, RunError};
use crate::scenario::{self, RunSection};
use fmi2_host::Stop;

/// One communication step of the slaves due at a tick.
pub trait Algorithm {
    /// Steps every slave of `live` due at tick `k` (time `t`) from `t`, exchanging values
    /// through `bus`.
    ///
    /// # Errors
    /// The first slave that refuses a call, at `t`.
    fn step(
        &mut self,
        plan: &Plan,
        live: &mut [Live],
        bus: &mut [f64],
        texts: &mut [String],
        k: u64,
        t: f64,
    ) -> Result<(), RunError>;
}

/// The algorithm a plan's `[run]` asks for.
///
/// # Errors
/// The failure a tick reports: the first Error or Fatal in file order, else the first Discard
/// (a Discard of one slave must not hide another's Error), whatever the thread count.
fn first_failure(results: impl IntoIterator<Item = Result<(), Stop>>) -> Option<Stop> {
    let mut discard = None;
    for stop in results.into_iter().filter_map(Result::err) {
        if stop.status != fmi2_host::Status::Discard {
            return Some(stop);
        }
        discard.get_or_insert(stop);
    }
    discard
}

/// A thread pool that cannot be built.
pub fn algorithm_for(plan: &Plan) -> Result<Box<dyn Algorithm>, RunError> {
    let run: &RunSection = &plan.file.scenario.run;
    Ok(match run.algorithm {
        scenario::Algorithm::Jacobi => Box::new(Jacobi::new(run.threads)?),
        scenario::Algorithm::GaussSeidel => Box::new(GaussSeidel::new(plan, run.threads)?),
    })
}

/// A thread pool of `threads` workers, or none for one thread.
fn pool(threads: usize) -> Result<Option<rayon::ThreadPool>, RunError> {
    if threads > 1 {
        Ok(Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| std::io::Error::other(e.to_string()))?,
        ))
    } else {
        Ok(None)
    }
}

/// Every slave sees the outputs of the previous communication point.
pub struct Jacobi {
    pool: Option<rayon::ThreadPool>,
}

impl Jacobi {
    /// With `threads` workers (1: stepped in turn on the calling thread).
    ///
    /// # Errors
    /// A thread pool that cannot be built.
    pub fn new(threads: usize) -> Result<Self, RunError> {
        Ok(Self {
            pool: pool(threads)?,
        })
    }
}

impl Algorithm for Jacobi {
    fn step(
        &mut self,
        plan: &Plan,
        live: &mut [Live],
        bus: &mut [f64],
        texts: &mut [String],
        k: u64,
        t: f64,
    ) -> Result<(), RunError> {
        for (l, ip) in live.iter_mut().zip(&plan.instances) {
            l.gather(ip, bus, texts);
        }
        let step = |l: &mut Live, ip: &InstancePlan| -> Result<(), Stop> {
            if ip.due(k) {
                l.exchange_step(ip, t, plan.step_size(ip, t))?;
            }
            Ok(())
        };
        let fail = |stop| RunError::Fmu { t, stop };
        match &self.pool {
            Some(p) => {
                use rayon::prelude::*;
                let results: Vec<Result<(), Stop>> = p.install(|| {
                    live.par_iter_mut()
                        .zip(plan.instances.par_iter())
                        .map(|(l, ip)| step(l, ip))
                        .collect()
                });
                if let Some(e) = first_failure(results) {
                    return Err(fail(e));
                }
            }
            None => {
                for (l, ip) in live.iter_mut().zip(&plan.instances) {
                    step(l, ip).map_err(fail)?;
                }
            }
        }
        for (l, ip) in live.iter().zip(&plan.instances) {
            if ip.publishes(k, plan.ticks) {
                l.scatter(ip, bus, texts);
            }
        }
        Ok(())
    }
}

/// Slaves in file order; each sees the outputs its predecessors just produced. Independent
/// neighbours ([`stages`]) step in parallel on a pool when there is one.
pub struct GaussSeidel {
    pool: Option<rayon::ThreadPool>,
    stages: Vec<std::ops::Range<usize>>,
}

impl GaussSeidel {
    /// For `plan`, with `threads` workers (1: in turn on the calling thread).
    ///
    /// # Errors
    /// A thread pool that cannot be built.
    pub fn new(plan: &Plan, threads: usize) -> Result<Self, RunError> {
        Ok(Self {
            pool: pool(threads)?,
            stages: stages(&plan.instances),
        })
    }
}

/// The instances in runs of consecutive ones none of which reads a bus slot another of the run
/// writes (stepping them together changes nothing any of them sees).
pub fn stages(instances: &[InstancePlan]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut written: std::collections::HashSet<usize> = std::collections::HashSet::new();
    let mut read: std::collections::HashSet<usize> = std::collections::HashSet::new();
    let mut written_text: std::collections::HashSet<usize> = std::collections::HashSet::new();
    let mut read_text: std::collections::HashSet<usize> = std::collections::HashSet::new();
    for (k, ip) in instances.iter().enumerate() {
        let writes = ip.written_slots();
        let depends = ip.read_slots().any(|s| written.contains(s))
            || writes.clone().any(|s| read.contains(s))
            || ip.read_text_slots().any(|s| written_text.contains(s))
            || ip.written_text_slots().any(|s| read_text.contains(s));
        if depends && k > start {
            out.push(start..k);
            start = k;
            written.clear();
            read.clear();
            written_text.clear();
            read_text.clear();
        }
        written.extend(writes);
        read.extend(ip.read_slots().copied());
        written_text.extend(ip.written_text_slots());
        read_text.extend(ip.read_text_slots().copied());
    }
    if start < instances.len() {
        out.push(start..instances.len());
    }
    out
}

impl Algorithm for GaussSeidel {
    fn step(
        &mut self,
        plan: &Plan,
        live: &mut [Live],
        bus: &mut [f64],
        texts: &mut [String],
        k: u64,
        t: f64,
    ) -> Result<(), RunError> {
        let fail = |stop| RunError::Fmu { t, stop };
        for stage in &self.stages {
            let (live, ips) = (&mut live[stage.clone()], &plan.instances[stage.clone()]);
            match &self.pool {
                Some(p) if stage.len() > 1 => {
                    use rayon::prelude::*;
                    for (l, ip) in live.iter_mut().zip(ips) {
                        if ip.due(k) {
                            l.gather(ip, bus, texts);
                        }
                    }
                    let results: Vec<Result<(), Stop>> = p.install(|| {
                        live.par_iter_mut()
                            .zip(ips.par_iter())
                            .map(|(l, ip)| {
                                if ip.due(k) {
                                    l.exchange_step(ip, t, plan.step_size(ip, t))
                                } else {
                                    Ok(())
                                }
                            })
                            .collect()
                    });
                    // As in turn: the outputs of the slaves before the first failure reach the
                    // bus, and that failure is the one reported, whatever the thread count (an
                    // Error or Fatal of any slave before a Discard of another).
                    let failure = first_failure(results.iter().cloned());
                    for ((l, ip), r) in live.iter().zip(ips).zip(&results) {
                        if r.is_err() {
                            break;
                        }
                        if ip.publishes(k, plan.ticks) {
                            l.scatter(ip, bus, texts);
                        }
                    }
                    if let Some(e) = failure {
                        return Err(fail(e));
                    }
                }
                _ => {
                    for (l, ip) in live.iter_mut().zip(ips) {
                        if ip.due(k) {
                            l.gather(ip, bus, texts);
                            l.exchange_step(ip, t, plan.step_size(ip, t))
                                .map_err(fail)?;
                        }
                        if ip.publishes(k, plan.ticks) {
                            l.scatter(ip, bus, texts);
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
