//! The wind farm controller in the loop as an FMI 2.0 Co-Simulation model: a thin adapter over
//! [`layout_control::realtime`], one instance per farm. The crate `fmu-farm-controller` exports
//! it through the FMI C ABI; this one has no exports (the pattern of every FMU of the
//! workspace: `crates/<name>-fmi` the adapter and its table, `fmu-<name>` only the exports), so
//! that a host can use its variable table without linking an FMU's C symbols.
//!
//! * The layout comes from `resources/farm.toml` (the paper's 1x3 row when absent), and the
//!   per-turbine `neutral_x/y` parameters can move its sites.
//! * Inputs are what a farm controller can measure: each turbine's position, incident wind
//!   speed and nacelle wind direction. The controller estimates the free stream from them and
//!   never reads the plant's parameters.
//! * Outputs: each turbine's target position and power target (wire them to the turbine
//!   controllers' `target_x`, `target_y`, `power_target`), the estimate, and counters of the
//!   re-optimisations.
//! * Sampling ([`SampleClock`]) at `t_start + k sample_time`. The first sample, the start-up
//!   optimisation, runs in the first `fmi2DoStep`, on measurements of the initialised plant:
//!   during initialisation a master may hand over the plant's values from before its own
//!   initialisation (libcosim passes zeros), or none. Until then the targets are the neutral
//!   positions.
//! * Deterministic: the search runs on one thread inside `fmi2DoStep`.
#![forbid(unsafe_code)]

pub mod variables;

use fmi2::VarTable;
use fmi2_export::{CoSimModel, Log, ModelError, SampleClock};
use layout_control::objective::PowerModel;
use layout_control::realtime::{
    Measurement, RealtimeFarmController, RealtimeSettings, Reoptimisation,
};
use layout_control::{Episode, Method, Objective, PatternSearch};
use plant_model::{FarmParams, Layout};
use std::path::Path;

/// Objectives selectable by `objective`.
pub mod objective {
    /// Scenario 1 as the paper states it: the sum of rotor-normal winds.
    pub const MAX_WIND: i32 = 0;
    /// Scenario 1 as power the turbine controllers can deliver.
    pub const MAX_POWER: i32 = 1;
    /// Scenario 2: meet `demand` with the least yaw.
    pub const DEMAND: i32 = 2;
}

/// Most samples one `fmi2DoStep` runs (a day of 1 s samples: each is cheap unless it
/// re-optimises, and the trigger's `min_interval` spaces those).
pub const MAX_SAMPLES_PER_STEP: f64 = 86_400.0;

/// The farm controller instance: every parameter and input in its library type, mapped to the
/// FMU's variables by [`variables`].
#[derive(Clone)]
pub struct FarmController {
    neutral: Vec<[f64; 2]>,
    params: FarmParams,
    settings: RealtimeSettings,
    search: PatternSearch,
    objective: i32,
    demand: f64,
    method: i32,
    regulated: bool,
    sample_time: f64,
    measured: Vec<Measurement>,
    controller: Option<RealtimeFarmController>,
    start_time: f64,
    clock: SampleClock,
    last: Option<Reoptimisation>,
    reoptimisations: u64,
    refused: u64,
    episodes: u64,
}

impl FarmController {
    /// A controller for `layout` with the library defaults; the inputs start at the neutral
    /// positions in the paper's wind (14 m/s along x).
    pub fn new(layout: &Layout) -> Self {
        let neutral: Vec<[f64; 2]> = layout.sites.iter().map(|s| s.neutral).collect();
        let measured = neutral
            .iter()
            .map(|p| Measurement {
                position: *p,
                wind_speed: plant_model::reference::PAPER_MEAN_WIND,
                wind_direction: 0.0,
            })
            .collect();
        let search = PatternSearch {
            threads: 1,
            ..PatternSearch::default()
        };
        Self {
            neutral,
            params: FarmParams::default(),
            settings: RealtimeSettings::default(),
            search,
            objective: objective::MAX_WIND,
            demand: plant_model::reference::DEMAND,
            method: 0,
            regulated: false,
            sample_time: 1.0,
            measured,
            controller: None,
            start_time: 0.0,
            clock: SampleClock::new(0.0, 1.0),
            last: None,
            reoptimisations: 0,
            refused: 0,
            episodes: 0,
        }
    }

    fn target(&self, i: usize) -> [f64; 2] {
        self.controller
            .as_ref()
            .map_or(self.neutral[i], |c| c.targets()[i])
    }

    fn power_target(&self, i: usize) -> f64 {
        self.controller
            .as_ref()
            .map_or(0.0, |c| c.power_targets()[i])
    }

    fn correction(&self, i: usize) -> f64 {
        self.controller.as_ref().map_or(1.0, |c| c.correction()[i])
    }

    fn yaw_plan(&self, i: usize) -> f64 {
        self.controller.as_ref().map_or(0.0, |c| c.yaw()[i])
    }

    fn estimate(&self) -> [f64; 2] {
        self.controller
            .as_ref()
            .and_then(|c| c.estimate(self.settings.window))
            .map_or([0.0, 0.0], |(s, d)| [s, d])
    }

    fn stages_pending(&self) -> usize {
        self.controller.as_ref().map_or(0, |c| c.pending_stages())
    }

    fn objective(&self) -> Result<Objective, ModelError> {
        let power = PowerModel::default();
        match self.objective {
            objective::MAX_WIND => Ok(Objective::MaxWind),
            objective::MAX_POWER => Ok(Objective::MaxPower { power }),
            objective::DEMAND => Ok(Objective::PowerTracking {
                demand: self.demand,
                power,
            }),
            other => Err(ModelError::error(format!(
                "objective = {other} outside [0, 2]"
            ))),
        }
    }

    /// One sample at `t`: the library step, with its re-optimisation logged and counted.
    fn sample(&mut self, t: f64, log: &mut Log) -> Result<(), ModelError> {
        let c = self
            .controller
            .as_mut()
            .ok_or_else(|| ModelError::error("do_step before initialisation"))?;
        let r = c
            .step(t, &self.measured)
            .map_err(|e| ModelError::error(format!("t = {t} s: {e}")))?;
        if let Some(r) = r {
            self.reoptimisations += 1;
            self.episodes += r.episodes as u64;
            let what = format!(
                "t = {t} s: layout optimised for {:.2} m/s from {:.2} deg ({} episodes{}), objective {:.4}, {:?} layout chosen ({:+.2} % predicted over unyawed)",
                r.speed,
                r.direction.to_degrees(),
                r.episodes,
                if r.budget_hit { ", budget hit" } else { "" },
                r.cost,
                r.choice,
                100.0 * r.predicted_gain
            );
            match &r.refused {
                Some(why) => {
                    self.refused += 1;
                    log.warning(format!("{what}; refused: {why}"));
                }
                None => log.info(
                    "logEvents",
                    format!("{what}; targets {:?} in {} stage(s)", r.targets, r.stages),
                ),
            }
            self.last = Some(r);
        }
        Ok(())
    }
}

impl CoSimModel for FarmController {
    fn variables(resources: Option<&Path>) -> Result<VarTable, ModelError> {
        let layout =
            Layout::from_resources(resources).map_err(|e| ModelError::error(e.to_string()))?;
        Ok(variables::variables(&layout))
    }

    fn instantiate(resources: Option<&Path>, _table: &VarTable) -> Result<Self, ModelError> {
        let layout =
            Layout::from_resources(resources).map_err(|e| ModelError::error(e.to_string()))?;
        Ok(Self::new(&layout))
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
        let sites = self
            .neutral
            .iter()
            .map(|p| plant_model::Site {
                neutral: *p,
                initial: None,
            })
            .collect();
        let layout = Layout { sites };
        layout
            .validate(self.params.rotor.diameter)
            .map_err(|e| ModelError::error(e.to_string()))?;
        let mut episode = Episode::paper(layout, self.params.clone());
        episode.method = match self.method {
            0 => Method::Steady,
            1 => Method::Episodes,
            other => {
                return Err(ModelError::error(format!(
                    "method = {other} outside [0, 1]"
                )));
            }
        };
        if self.regulated {
            let table = plant_model::aero::CpCtTable::fowfsim();
            let induction = layout_control::calibrate::regulated_induction(
                &self.params,
                &table,
                &layout_control::calibrate::SteadyRegulator::default(),
            )
            .map_err(|e| ModelError::error(format!("regulated_episodes: {e}")))?;
            episode.regulated = Some(std::sync::Arc::new(induction));
        }
        let controller = RealtimeFarmController::new(
            episode,
            self.search.clone(),
            self.objective()?,
            self.settings.clone(),
        )
        .map_err(|e| ModelError::error(e.to_string()))?;
        self.controller = Some(controller);
        self.clock = SampleClock::new(self.start_time, self.sample_time);
        log.info(
            "logEvents",
            format!(
                "farm controller initialised: {} turbines, first optimisation at t = {} s",
                self.neutral.len(),
                self.start_time
            ),
        );
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        let mut clock = self.clock;
        let mut samples = clock.step(t, h, MAX_SAMPLES_PER_STEP)?;
        while let Some(s) = samples.next_sample()? {
            self.sample(s, log)?;
        }
        self.clock = clock;
        Ok(())
    }
}
