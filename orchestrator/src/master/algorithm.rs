//! The master algorithms: how the slaves due at a tick exchange values through the bus.
//!
//! * [`Jacobi`]: every slave reads the bus of the previous communication point, then all step
//!   (in parallel on a thread pool when the scenario asks for more than one thread, which
//!   changes no number since each slave only touches its own buffers), then all outputs are
//!   written to the bus;
//! * [`GaussSeidel`]: in file order, each slave reads what its predecessors just wrote.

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
        k: u64,
        t: f64,
    ) -> Result<(), RunError>;
}

/// The algorithm a scenario's `[run]` asks for.
///
/// # Errors
/// A thread pool that cannot be built.
pub fn algorithm_for(run: &RunSection) -> Result<Box<dyn Algorithm>, RunError> {
    Ok(match run.algorithm {
        scenario::Algorithm::Jacobi => Box::new(Jacobi::new(run.threads)?),
        scenario::Algorithm::GaussSeidel => Box::new(GaussSeidel),
    })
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
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| std::io::Error::other(e.to_string()))?,
            )
        } else {
            None
        };
        Ok(Self { pool })
    }
}

impl Algorithm for Jacobi {
    fn step(
        &mut self,
        plan: &Plan,
        live: &mut [Live],
        bus: &mut [f64],
        k: u64,
        t: f64,
    ) -> Result<(), RunError> {
        for (l, ip) in live.iter_mut().zip(&plan.instances) {
            l.gather(ip, bus);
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
                p.install(|| {
                    live.par_iter_mut()
                        .zip(plan.instances.par_iter())
                        .try_for_each(|(l, ip)| step(l, ip))
                })
                .map_err(fail)?;
            }
            None => {
                for (l, ip) in live.iter_mut().zip(&plan.instances) {
                    step(l, ip).map_err(fail)?;
                }
            }
        }
        for (l, ip) in live.iter().zip(&plan.instances) {
            if ip.due(k) {
                l.scatter(ip, bus);
            }
        }
        Ok(())
    }
}

/// Slaves in file order; each sees the outputs its predecessors just produced.
pub struct GaussSeidel;

impl Algorithm for GaussSeidel {
    fn step(
        &mut self,
        plan: &Plan,
        live: &mut [Live],
        bus: &mut [f64],
        k: u64,
        t: f64,
    ) -> Result<(), RunError> {
        for (l, ip) in live.iter_mut().zip(&plan.instances) {
            if !ip.due(k) {
                continue;
            }
            l.gather(ip, bus);
            l.exchange_step(ip, t, plan.step_size(ip, t))
                .map_err(|stop| RunError::Fmu { t, stop })?;
            l.scatter(ip, bus);
        }
        Ok(())
    }
}
