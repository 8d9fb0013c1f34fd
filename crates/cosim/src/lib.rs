//! The FMI 2.0 co-simulation engine of the floating-wind-farm toolkit: it co-simulates any FMI
//! 2.0 Co-Simulation FMUs, reaching them only through the C ABI ([`fmi2_host`]), and knows
//! nothing of wind farms.
//!
//! * [`scenario`]: TOML scenario files (FMUs, instances, parameters, connections, events, file
//!   inputs, recording), checked with file and line; applications add sections of their own
//!   ([`scenario::Expander`]);
//! * [`master`]: the resolved plan (names to value references and bus slots, value checks, file
//!   inputs), the [`Slave`] and [`Model`] traits with the FMI implementation, and the
//!   [`Execution`]: a fixed-step run with the caller's [`Algorithm`] (Jacobi, Gauss-Seidel),
//!   [`Manipulator`]s and [`Observer`]s;
//! * [`record`]: the CSV recorder and a progress bar (observers);
//! * [`ssp`]: SSP 1.0 and OSP system files, written from a plan and read into a scenario;
//! * [`inspect`]: what an FMU's modelDescription declares, as a table or JSON.
//!
//! A run built in code, with an observer of one's own:
//! `cargo run -p cosim --example two_fmus` (the source is `crates/cosim/examples/two_fmus.rs`).
#![forbid(unsafe_code)]

pub mod inspect;
pub mod master;
pub mod record;
pub mod scenario;
pub mod ssp;

pub use master::{
    Algorithm, Bus, Execution, Finished, GaussSeidel, Jacobi, Manipulator, Model, Observer, Plan,
    PlanError, RunError, Slave,
};
pub use scenario::{Scenario, ScenarioError, ScenarioFile};

/// Why `run.threads > 1` cannot speed a plan up, if it cannot: under Gauss-Seidel only
/// neighbours that do not read each other's outputs step together.
pub fn threads_warning(plan: &master::Plan) -> Option<String> {
    let run = &plan.file.scenario.run;
    if run.threads <= 1 {
        return None;
    }
    let widest = match run.algorithm {
        scenario::Algorithm::Jacobi => plan.instances.len(),
        scenario::Algorithm::GaussSeidel => master::stages(&plan.instances)
            .iter()
            .map(|s| s.len())
            .max()
            .unwrap_or(0),
    };
    (widest <= 1).then(|| {
        format!(
            "{} threads have nothing to do in parallel: under gauss_seidel each instance of {} reads the outputs of the one before it (order independent instances, e.g. every controller, next to each other, or use jacobi)",
            run.threads,
            plan.file.path.display()
        )
    })
}
