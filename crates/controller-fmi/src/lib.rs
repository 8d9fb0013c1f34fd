//! The floating wind turbine controller as an FMI 2.0 Co-Simulation model: a thin adapter over
//! [`turbine_control`]. One instance per turbine; any number of instances per process (all state
//! lives in the instance).
//! This crate has no C exports: `fmu-controller` exports the model through the FMI C ABI, and hosts
//! (the orchestrator, the tests) use the variable table without linking an FMU's C symbols.
//!
//! Sampling ([`SampleClock`]): the controller samples at `t_start + k T_s`. `fmi2DoStep(t, h)`
//! runs every sample instant in `[t, t + h)` with the inputs set before the call; the outputs
//! are discrete and hold between samples, so they are right for any communication step
//! (smaller, equal to or larger than `T_s`).
//!
//! Measurements may be NaN (a sensor dropout): the controller follows its last plan, logs a
//! warning, and returns fmi2Error only after `max_invalid_samples` consecutive bad samples.
#![forbid(unsafe_code)]

pub mod variables;

use fmi2::VarTable;
use fmi2_export::{CoSimModel, Log, ModelError, SampleClock};
use plant_model::TurbineType;
use plant_model::aero::CpCtTable;
use plant_model::farm::FarmParams;
use plant_model::reference::{INITIAL_SURGE_OFFSET, PAPER_MEAN_WIND};
use std::path::Path;
use std::sync::Arc;
use turbine_control::{Commands, ControllerParams, Measurements, Targets, TurbineController};

/// The controller instance: every parameter and input in its library type, mapped to the FMU's
/// variables by [`variables`].
#[derive(Clone)]
pub struct Controller {
    params: ControllerParams,
    /// The plant parameters of the prediction model (mooring line, linear damper).
    plant: FarmParams,
    neutral: [f64; 2],
    /// Commands before the first sample.
    initial: Commands,
    measured: Measurements,
    targets: Targets,
    controller: Option<TurbineController>,
    commands: Commands,
    start_time: f64,
    clock: SampleClock,
}

impl Default for Controller {
    fn default() -> Self {
        Self::new()
    }
}

impl Controller {
    /// A controller with the library defaults, at the paper's initial condition: the platform
    /// at its initial surge offset from a neutral position at the origin, the rotor at rated
    /// speed in the paper's mean wind, the stall-side trim as initial commands.
    pub fn new() -> Self {
        let turbine = TurbineType::nrel_5mw_oc4();
        let rated_speed = turbine.operation.generator_speed_max_rpm * std::f64::consts::TAU / 60.0;
        let trim = plant_model::Controls::default();
        let initial = Commands {
            pitch: trim.pitch,
            generator_torque: trim.generator_torque,
            yaw: 0.0,
        };
        Self {
            params: ControllerParams::default(),
            plant: FarmParams::default(),
            neutral: [0.0, 0.0],
            initial,
            measured: Measurements {
                x: INITIAL_SURGE_OFFSET,
                y: 0.0,
                vx: 0.0,
                vy: 0.0,
                rotor_speed: rated_speed / turbine.drivetrain.gear_ratio,
                generator_speed: rated_speed,
                wind_speed: PAPER_MEAN_WIND,
                wind_direction: 0.0,
            },
            targets: Targets {
                x: INITIAL_SURGE_OFFSET,
                y: 0.0,
                power: turbine.operation.rated_power,
            },
            controller: None,
            commands: initial,
            start_time: 0.0,
            clock: SampleClock::new(0.0, ControllerParams::default().sample_time),
        }
    }

    fn diagnostics(&self) -> Option<&turbine_control::Diagnostics> {
        self.controller.as_ref().map(|c| c.diagnostics())
    }
}

impl CoSimModel for Controller {
    fn variables(_resources: Option<&Path>) -> Result<VarTable, ModelError> {
        Ok(variables::variables())
    }

    fn instantiate(_resources: Option<&Path>, _table: &VarTable) -> Result<Self, ModelError> {
        Ok(Self::new())
    }

    fn accepts_non_finite(vr: u32) -> bool {
        variables::MEASUREMENTS.contains(&vr)
    }

    fmi2_export::table_access!();

    fn enter_initialization(
        &mut self,
        start_time: f64,
        _stop_time: Option<f64>,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        self.start_time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        self.commands = self.initial;
        let c = TurbineController::new(
            self.params.clone(),
            self.plant.clone(),
            Arc::new(CpCtTable::fowfsim()),
            self.neutral,
            self.commands,
        )
        .map_err(|e| ModelError::error(e.to_string()))?;
        log.info("logEvents", format!("controller initialised: {:?}", c));
        self.controller = Some(c);
        self.clock = SampleClock::new(self.start_time, self.params.sample_time);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        let mut samples = self.clock.step(t, h, MAX_SAMPLES_PER_STEP)?;
        while let Some(s) = samples.next_sample()? {
            let m = self.measured;
            let targets = self.targets;
            let c = self
                .controller
                .as_mut()
                .ok_or_else(|| ModelError::error("do_step before initialisation"))?;
            match c.step(s, &m, &targets) {
                Ok(cmd) => self.commands = cmd,
                Err(e) => return Err(ModelError::error(format!("t = {s} s: {e}"))),
            }
            for e in &c.diagnostics().events {
                if e.contains("unusable")
                    || e.contains("parked:")
                    || e.contains("no new schedule")
                    || e.contains("fallback")
                    || e.contains("clipped")
                    || e.contains("above the")
                {
                    log.warning(e.clone());
                } else {
                    log.info("logEvents", e.clone());
                }
            }
        }
        Ok(())
    }
}

/// Most controller samples one `fmi2DoStep` runs (an hour of the paper's 1 s samples): a longer
/// communication step leaves the platform without feedback for longer than any study needs.
pub const MAX_SAMPLES_PER_STEP: f64 = 3600.0;
