//! The floating wind turbine controller as an FMI 2.0 Co-Simulation FMU: a thin adapter over
//! [`turbine_control`]. One instance per turbine; any number of instances per process (all state
//! lives in the instance).
//!
//! Sampling: the controller samples at `t_start + k T_s`. `fmi2DoStep(t, h)` runs every sample
//! instant in `[t, t + h)` with the inputs set before the call; the outputs are discrete and hold
//! between samples, so they are right for any communication step (smaller, equal to or larger
//! than `T_s`).
//!
//! Measurements may be NaN (a sensor dropout): the controller follows its last plan, logs a
//! warning, and returns fmi2Error only after `max_invalid_samples` consecutive bad samples.
#![forbid(unsafe_code)]

pub mod variables;

use fmi2::VarTable;
use fmi2_export::{CoSimModel, Log, ModelError};
use plant_model::aero::CpCtTable;
use plant_model::farm::FarmParams;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use turbine_control::{
    Commands, ControllerParams, Measurements, PredictionModelKind, Targets, TurbineController,
};
use variables::vr;

/// The controller instance.
pub struct Controller {
    values: HashMap<u32, f64>,
    controller: Option<TurbineController>,
    commands: Commands,
    start_time: f64,
    next_sample: u64,
}

impl Clone for Controller {
    /// The FMU declares `canGetAndSetFMUstate="false"`, so the runtime never clones a running
    /// instance; a clone carries the values but not the controller (it re-initialises).
    fn clone(&self) -> Self {
        Self {
            values: self.values.clone(),
            controller: None,
            commands: self.commands,
            start_time: self.start_time,
            next_sample: 0,
        }
    }
}

impl Controller {
    fn value(&self, vr: u32) -> f64 {
        self.values.get(&vr).copied().unwrap_or(f64::NAN)
    }

    fn params(&self) -> ControllerParams {
        ControllerParams {
            model: if self.value(vr::MODEL) as i32 == 1 {
                PredictionModelKind::Floating15
            } else {
                PredictionModelKind::Reduced
            },
            sample_time: self.value(vr::SAMPLE_TIME),
            prediction_horizon: self.value(vr::NP).max(0.0) as usize,
            control_horizon: self.value(vr::NM).max(0.0) as usize,
            weight_y: self.value(vr::W_Y),
            weight_generator_speed: self.value(vr::W_SPEED),
            weight_pitch_rate: self.value(vr::W_PITCH_RATE),
            weight_yaw_rate: self.value(vr::W_YAW_RATE),
            weight_pitch: self.value(vr::W_PITCH),
            weight_yaw: self.value(vr::W_YAW),
            pitch_min: self.value(vr::PITCH_MIN),
            pitch_max: self.value(vr::PITCH_MAX),
            pitch_rate_max: self.value(vr::PITCH_RATE_MAX),
            yaw_max: self.value(vr::YAW_MAX),
            yaw_rate_max: self.value(vr::YAW_RATE_MAX),
            yaw_excursion_max: self.value(vr::YAW_EXCURSION_MAX),
            torque_max: self.value(vr::TORQUE_MAX),
            torque_rate_max: self.value(vr::TORQUE_RATE_MAX),
            generator_speed_min: self.value(vr::SPEED_MIN),
            generator_speed_max: self.value(vr::SPEED_MAX),
            generator_speed_ref: self.value(vr::SPEED_REF),
            surge_min: self.value(vr::SURGE_MIN),
            surge_max: self.value(vr::SURGE_MAX),
            start_delay: self.value(vr::START_DELAY),
            schedule_points: self.value(vr::SCHEDULE_POINTS).max(0.0) as usize,
            max_invalid_samples: self.value(vr::MAX_INVALID).max(0.0) as usize,
            ..ControllerParams::default()
        }
    }

    fn measurements(&self) -> Measurements {
        Measurements {
            x: self.value(vr::X),
            y: self.value(vr::Y),
            vx: self.value(vr::VX),
            vy: self.value(vr::VY),
            rotor_speed: self.value(vr::ROTOR_SPEED),
            generator_speed: self.value(vr::GENERATOR_SPEED),
            wind_speed: self.value(vr::WIND_SPEED),
        }
    }

    fn targets(&self) -> Targets {
        Targets {
            x: self.value(vr::TARGET_X),
            y: self.value(vr::TARGET_Y),
            power: self.value(vr::POWER_TARGET),
        }
    }
}

impl CoSimModel for Controller {
    fn variables(_resources: Option<&Path>) -> Result<VarTable, String> {
        Ok(variables::variables())
    }

    fn instantiate(_resources: Option<&Path>, table: &VarTable) -> Result<Self, ModelError> {
        let values: HashMap<u32, f64> = table
            .variables
            .iter()
            .filter_map(|v| v.start_as_f64().map(|s| (v.vr, s)))
            .collect();
        let commands = Commands {
            pitch: values[&vr::INITIAL_PITCH],
            generator_torque: values[&vr::INITIAL_TORQUE],
            yaw: values[&vr::INITIAL_YAW],
        };
        Ok(Self {
            values,
            controller: None,
            commands,
            start_time: 0.0,
            next_sample: 0,
        })
    }

    fn accepts_non_finite(vr: u32) -> bool {
        variables::MEASUREMENTS.contains(&vr)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.values.insert(vr, value);
        Ok(())
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        let d = self.controller.as_ref().map(|c| c.diagnostics());
        Ok(match vr {
            vr::PITCH => self.commands.pitch,
            vr::TORQUE => self.commands.generator_torque,
            vr::YAW => self.commands.yaw,
            vr::SOLVE_TIME => d.map_or(0.0, |d| d.solve_time),
            vr::TARGET_Y_USED => d.map_or(self.value(vr::TARGET_Y), |d| {
                if d.target_y.is_finite() {
                    d.target_y
                } else {
                    self.value(vr::TARGET_Y)
                }
            }),
            vr::POWER_TARGET_USED => d.map_or(self.value(vr::POWER_TARGET), |d| {
                if d.power_target > 0.0 {
                    d.power_target
                } else {
                    self.value(vr::POWER_TARGET)
                }
            }),
            vr::SLACK => d.map_or(0.0, |d| d.slack),
            _ => self
                .values
                .get(&vr)
                .copied()
                .ok_or_else(|| ModelError::error(format!("unknown value reference {vr}")))?,
        })
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.values.insert(vr, f64::from(value));
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        let d = self.controller.as_ref().map(|c| c.diagnostics());
        Ok(match vr {
            vr::SOLVER_STATUS => d.map_or(turbine_control::controller::status::HOLD, |d| {
                d.solver_status
            }),
            vr::ITERATIONS => d.map_or(0, |d| d.iterations as i32),
            vr::FALLBACKS => d.map_or(0, |d| d.fallback_count.min(i32::MAX as u64) as i32),
            vr::SCHEDULE_INDEX => d.map_or(0, |d| d.schedule_index as i32),
            _ => self
                .values
                .get(&vr)
                .map(|v| *v as i32)
                .ok_or_else(|| ModelError::error(format!("unknown value reference {vr}")))?,
        })
    }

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
        let params = self.params();
        let mut plant = FarmParams::default();
        plant.mooring.line_length = self.value(vr::LINE_LENGTH);
        plant.platform.linear_damping = self.value(vr::LINEAR_DAMPING);
        let neutral = [self.value(vr::NEUTRAL_X), self.value(vr::NEUTRAL_Y)];
        let c = TurbineController::new(
            params,
            plant,
            Arc::new(CpCtTable::fowfsim()),
            neutral,
            self.commands,
        )
        .map_err(|e| ModelError::error(e.to_string()))?;
        log.info("logEvents", format!("controller initialised: {:?}", c));
        self.controller = Some(c);
        self.next_sample = 0;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        let ts = self.value(vr::SAMPLE_TIME);
        let end = t + h;
        loop {
            let s = self.start_time + self.next_sample as f64 * ts;
            // Sample instants in [t, t + h), with float noise in t and h tolerated.
            if s >= end - 1e-9 * ts.max(1.0) {
                break;
            }
            let m = self.measurements();
            let targets = self.targets();
            let c = self
                .controller
                .as_mut()
                .ok_or_else(|| ModelError::error("do_step before initialisation"))?;
            match c.step(s, &m, &targets) {
                Ok(cmd) => self.commands = cmd,
                Err(e) => return Err(ModelError::error(format!("t = {s} s: {e}"))),
            }
            for e in &c.diagnostics().events {
                if e.contains("not finite")
                    || e.contains("fallback")
                    || e.contains("clipped")
                    || e.contains("above the")
                {
                    log.warning(e.clone());
                } else {
                    log.info("logEvents", e.clone());
                }
            }
            self.next_sample += 1;
        }
        Ok(())
    }
}

fmi2_export::export_fmu!(Controller);
