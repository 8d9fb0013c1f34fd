//! The wind turbine controller of Jard & Snaiki (section 3.2), with no FMI in it: a constant-power
//! regulator (eq 12) and a model predictive position controller (eqs 13-17) that moves a floating
//! platform to a target position by shaping the thrust with collective pitch and nacelle yaw.
//!
//! Layers, bottom up:
//! * [`prediction`]: control-oriented models `dX/dt = f(X, u, v)` ([`prediction::ReducedModel`],
//!   the plant-consistent 5-state model; [`floating15::Floating15`], the 15-state
//!   Homer-Nagamune-type model of the paper), with the constant-power torque law folded in;
//! * [`trim`]: equilibria `f(X0, u0, v0) = 0` for a target position (eq 14);
//! * [`linear`]: Jacobians (eqs 15-16), zero-order-hold discretisation, Riccati solutions;
//! * [`estimator`]: a Kalman filter with disturbance states (offset-free tracking);
//! * [`mpc`]: the condensed, move-blocked QP of eq 17 on Clarabel, with a fixed sparsity pattern
//!   updated in place;
//! * [`controller`]: gain scheduling, power regulator, start delay, fallback — one turbine.
#![forbid(unsafe_code)]

pub mod controller;
pub mod estimator;
pub mod floating15;
pub mod linear;
pub mod mpc;
pub mod params;
pub mod prediction;
pub mod testbed;
pub mod trim;

pub use controller::{Commands, Diagnostics, Measurements, Targets, TurbineController};
pub use params::{ControllerParams, PredictionModelKind};

/// Errors of the controller library: bad parameters or an impossible operating point. A QP that
/// is not solved is an outcome (fallback), not an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A parameter outside its range; the message names it, its value and the limit.
    #[error("{0}")]
    Parameter(String),
    /// No equilibrium for the requested target.
    #[error("{0}")]
    Trim(String),
    /// A numerical failure building the linear models.
    #[error("{0}")]
    Numerical(String),
}

/// Checks `lo <= value <= hi` and finiteness, naming the parameter.
///
/// # Errors
/// [`ControlError::Parameter`].
pub fn check_range(
    name: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), ControlError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(ControlError::Parameter(format!(
            "{name} = {value} {unit} outside [{lo}, {hi}] {unit}"
        )));
    }
    Ok(())
}
