//! A single floating turbine of the plant model driven by this crate's controller, sample by
//! sample and without FMI: the harness of the closed-loop tests and of the MPC benchmark.
//!
//! The turbine starts at the paper's initial position (84 m downwind of neutral) on the
//! stall-side rated trim, in rotor mode; the wind is a constant 14 m/s or the paper's turbulence
//! (Von Karman, TI 0.036, L = 170 m, seed 1). Measurements are taken at the sample instant and
//! the commands act from it (no communication delay).

use crate::ControlError;
use crate::controller::{Commands, Measurements, Targets, TurbineController};
use crate::params::ControllerParams;
use plant_model::aero::CpCtTable;
use plant_model::farm::{ActuationMode, Controls, FarmModel, FarmParams, TurbineOutputs};
use plant_model::wind::{VonKarmanParams, WindField};
use plant_model::{GridLayout, Layout};
use std::sync::Arc;

impl Measurements {
    /// What the controller measures of a plant turbine.
    pub fn from_plant(o: &TurbineOutputs) -> Self {
        Self {
            x: o.position[0],
            y: o.position[1],
            vx: o.velocity[0],
            vy: o.velocity[1],
            rotor_speed: o.rotor_speed,
            generator_speed: o.generator_speed,
            wind_speed: o.inflow[0].hypot(o.inflow[1]),
            wind_direction: o.inflow[1].atan2(o.inflow[0]),
        }
    }
}

impl From<Controls> for Commands {
    fn from(c: Controls) -> Self {
        Self {
            pitch: c.pitch,
            generator_torque: c.generator_torque,
            yaw: c.yaw,
        }
    }
}

/// The closed loop.
#[derive(Clone)]
pub struct SingleTurbine {
    /// The plant (one turbine, rotor mode).
    pub plant: FarmModel,
    /// The controller.
    pub controller: TurbineController,
    samples: u64,
}

impl SingleTurbine {
    /// Builds the loop.
    ///
    /// # Errors
    /// Invalid controller parameters.
    pub fn new(params: ControllerParams, turbulent: bool) -> Result<Self, ControlError> {
        let wind = if turbulent {
            WindField::Series(Arc::new(
                VonKarmanParams::default()
                    .synthesise(true)
                    .map_err(|e| ControlError::Parameter(e.to_string()))?,
            ))
        } else {
            WindField::Constant { u: 14.0, v: 0.0 }
        };
        Self::with_wind(params, wind)
    }

    /// Builds the loop in the wind `wind` (change it later through `plant.set_wind`).
    ///
    /// # Errors
    /// Invalid controller parameters.
    pub fn with_wind(params: ControllerParams, wind: WindField) -> Result<Self, ControlError> {
        let table = Arc::new(CpCtTable::fowfsim());
        let grid = GridLayout {
            rows: 1,
            columns: 1,
            spacing_x: 882.0,
            spacing_y: 882.0,
            initial_offset_x: 84.0,
            initial_offset_y: 0.0,
        };
        let layout = Layout::grid(&grid).map_err(|e| ControlError::Parameter(e.to_string()))?;
        let plant_params = FarmParams {
            actuation: ActuationMode::Rotor,
            ..FarmParams::default()
        };
        let mut plant = FarmModel::new(&layout, plant_params.clone(), wind, table.clone())
            .map_err(|e| ControlError::Parameter(e.to_string()))?;
        plant
            .initialize(0.0)
            .map_err(|e| ControlError::Parameter(e.to_string()))?;
        let initial = Commands::from(plant.controls(0));
        let controller = TurbineController::new(params, plant_params, table, [0.0, 0.0], initial)?;
        Ok(Self {
            plant,
            controller,
            samples: 0,
        })
    }

    /// Time of the next sample \[s].
    pub fn time(&self) -> f64 {
        self.samples as f64 * self.controller.params().sample_time
    }

    /// The plant turbine's outputs now.
    pub fn outputs(&self) -> &TurbineOutputs {
        self.plant.outputs(0)
    }

    /// One sample: measure, control, apply, advance the plant by `T_s`.
    ///
    /// # Errors
    /// A controller error, or a plant error (reported as numerical).
    pub fn step(&mut self, targets: &Targets) -> Result<Commands, ControlError> {
        let t = self.time();
        let m = Measurements::from_plant(self.outputs());
        let c = self.controller.step(t, &m, targets)?;
        let controls = Controls {
            axial_induction: 0.3,
            pitch: c.pitch,
            generator_torque: c.generator_torque,
            yaw: c.yaw,
        };
        self.plant
            .set_controls(0, controls)
            .map_err(|e| ControlError::Numerical(e.to_string()))?;
        self.plant
            .step(t, self.controller.params().sample_time)
            .map_err(|e| ControlError::Numerical(e.to_string()))?;
        self.samples += 1;
        Ok(c)
    }
}
