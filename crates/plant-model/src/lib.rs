//! FOWFSim-Dyn: a dynamic parametric model of a floating offshore wind farm, as used by
//! Jard & Snaiki, *Real-Time Dynamic Layout Optimization for Floating Offshore Wind Farm
//! Control*, with no FMI in it.
//!
//! The farm state holds, per turbine, the platform surge/sway position and velocity (and the
//! rotor speed in rotor mode), and per turbine a dynamic 1-D wake. Each right-hand-side
//! evaluation walks the turbines: incident wind from the upstream wakes ([`wake`], eq 4), rotor
//! aerodynamics ([`aero`]), platform dynamics under thrust, drag, a linear damper and the
//! catenary mooring ([`mooring`], eqs 5-8), and the wake transport ([`wake`], eqs 1-3). Time is
//! integrated with classical RK4 at a fixed internal step ([`farm`]).
//!
//! Modules:
//! * [`wind`]: constant, Von Karman or stored free-stream series;
//! * [`aero`]: Cp/Ct tables and actuator-disc models;
//! * [`mooring`]: the three-regime elastic catenary and eq (8);
//! * [`wake`]: the wake PDEs, boundary conditions, Gaussian profile and superposition;
//! * [`farm`]: the assembled model, its parameters and outputs;
//! * [`layout`]: farm layouts (grid or explicit list);
//! * [`trim`]: steady operating points (rotor-mode trim, platform equilibria).
#![forbid(unsafe_code)]

pub mod aero;
pub mod farm;
pub mod layout;
pub mod mean_wind;
pub mod mooring;
pub mod reference;
pub mod trim;
pub mod turbine_type;
pub mod wake;
pub mod wind;

pub use farm::{
    ActuationMode, Controls, FarmModel, FarmParams, PlatformParams, RotorParams, TurbineOutputs,
};
pub use layout::{GridLayout, Layout, Site};
pub use turbine_type::TurbineType;

/// Errors of the plant model. Outcomes of a simulation (e.g. a diverged state) are errors too,
/// because the model cannot continue from them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter outside its physical range; the message names it, its value and the limit.
    #[error("{0}")]
    Parameter(String),
    /// Malformed data (tables, series, layout files).
    #[error("{0}")]
    Data(String),
    /// An input outside its range or not finite.
    #[error("{0}")]
    Input(String),
    /// The state became non-finite; the previous state is kept.
    #[error("{0}")]
    Diverged(String),
}

/// A named closed range with its unit: the limits a validator checks and an FMU table declares
/// (the name is the parameter's name there too).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Parameter name, e.g. `wake.expansion_constant`.
    pub name: &'static str,
    /// Lower limit.
    pub min: f64,
    /// Upper limit.
    pub max: f64,
    /// Unit of the limits, for messages (`-` for none).
    pub unit: &'static str,
}

impl Bounds {
    /// A range.
    pub const fn new(name: &'static str, min: f64, max: f64, unit: &'static str) -> Self {
        Self {
            name,
            min,
            max,
            unit,
        }
    }

    /// Checks `value` against the range.
    ///
    /// # Errors
    /// [`ModelError::Parameter`] naming the parameter, the value, the range and the unit.
    pub fn check(&self, value: f64) -> Result<(), ModelError> {
        check_range(self.name, value, self.min, self.max, self.unit)
    }
}

/// Checks `lo <= value <= hi` (and finiteness), naming the parameter in the error.
///
/// # Errors
/// [`ModelError::Parameter`] naming `name`, the value, the range and the unit.
pub fn check_range(name: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), ModelError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(ModelError::Parameter(format!(
            "{name} = {value} {unit} outside [{lo}, {hi}] {unit}"
        )));
    }
    Ok(())
}
