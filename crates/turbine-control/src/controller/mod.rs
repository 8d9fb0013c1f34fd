//! One turbine's controller: gain-scheduled MPC for pitch and yaw (position control, section
//! 3.2.2), the constant-power regulator for the generator torque (eq 12, section 3.2.1), a start
//! delay, and a fallback when a QP is not solved.
//!
//! Scheduling: the prediction model is trimmed and linearised at `schedule_points` sway
//! positions from the start (or current) position to the target; the active point is the one
//! nearest the estimated sway. The schedule is rebuilt when a new target or power target arrives,
//! and when the low-passed wind drifts from the one it was built for.
//!
//! Power: `tau_g = P / (eta_g w_g)` with `P = min(P_target, P_available)`, saturated and
//! rate-limited as in Table 1. Every applied input is clipped to Table 1 (saturation and rate),
//! whatever the QP returned.
//!
//! Files: `schedule.rs` (target clipping, reachability, the schedule of linearisation points),
//! `regulator.rs` (Table 1 clipping and the eq-12 torque law with available-power tracking),
//! `fallback.rs` (what acts when a QP is not solved).

mod cut_out;
mod fallback;
mod park;
mod regulator;
mod schedule;
#[cfg(test)]
mod tests;

pub use regulator::{MIN_POWER_TARGET, POWER_HEADROOM, SPEED_DROOP_START, available_power_share};

/// Rebuild the schedule when the low-passed wind direction drifts by more than this \[deg].
pub const RESCHEDULE_DIRECTION_DEG: f64 = 2.0;

/// Integral time of the sway reference's correction [s] (slower than the platform's sway
/// response, so that it does not ring with it).
const SWAY_BIAS_TIME: f64 = 200.0;
/// Sway error [m] within which the correction integrates (near the target, not in transit).
const SWAY_BIAS_BAND: f64 = 5.0;
/// Largest correction of the sway reference [m].
const SWAY_BIAS_MAX: f64 = 5.0;

use schedule::SchedulePoint;

use crate::ControlError;
use crate::estimator::{DISTURBANCES, measured_states};
use crate::floating15::Floating15;
use crate::mpc::{Mpc, MpcInputs};
use crate::params::{ControllerParams, PredictionModelKind};
use crate::prediction::{PredictionModel, ReducedModel, TurbineData};
use crate::trim::available_power;
use clarabel::solver::SolverStatus;
use nalgebra::DVector;
use plant_model::aero::CpCtTable;
use plant_model::farm::FarmParams;
use std::sync::Arc;
use std::time::Instant;

/// Plant measurements at a sample (SI; positions absolute, as the plant reports them).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurements {
    /// Platform x \[m].
    pub x: f64,
    /// Platform y \[m].
    pub y: f64,
    /// Platform velocity x [m/s].
    pub vx: f64,
    /// Platform velocity y [m/s].
    pub vy: f64,
    /// Rotor speed [rad/s].
    pub rotor_speed: f64,
    /// Generator speed [rad/s].
    pub generator_speed: f64,
    /// Incident wind speed at the rotor [m/s].
    pub wind_speed: f64,
    /// Direction of the incident wind from the x axis \[rad] (0: along x).
    pub wind_direction: f64,
}

impl Measurements {
    /// The first field a controller cannot use, if any: not finite, or outside its physical
    /// range (a negative speed, a wind beyond [`plant_model::wind::MAX_WIND_SPEED`], a platform
    /// faster than 100 m/s, a direction beyond a full turn: a sensor fault, not a wind).
    pub fn invalid_field(&self) -> Option<&'static str> {
        let speed_limit = plant_model::wind::MAX_WIND_SPEED;
        let f = [
            ("x", self.x, f64::NEG_INFINITY, f64::INFINITY),
            ("y", self.y, f64::NEG_INFINITY, f64::INFINITY),
            ("vx", self.vx, -100.0, 100.0),
            ("vy", self.vy, -100.0, 100.0),
            ("rotor_speed", self.rotor_speed, 0.0, f64::INFINITY),
            ("generator_speed", self.generator_speed, 0.0, f64::INFINITY),
            ("wind_speed", self.wind_speed, 0.0, speed_limit),
            (
                "wind_direction",
                self.wind_direction,
                -std::f64::consts::TAU,
                std::f64::consts::TAU,
            ),
        ];
        f.iter()
            .find(|(_, v, lo, hi)| !v.is_finite() || v < lo || v > hi)
            .map(|(n, ..)| *n)
    }
}

/// Targets from the wind farm controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Targets {
    /// Target x \[m] (constrained, not tracked: the paper controls the sway only).
    pub x: f64,
    /// Target y \[m].
    pub y: f64,
    /// Electrical power target \[W].
    pub power: f64,
}

/// Commands to the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Commands {
    /// Collective pitch \[rad].
    pub pitch: f64,
    /// Generator torque (HSS) [N m].
    pub generator_torque: f64,
    /// Nacelle yaw \[rad].
    pub yaw: f64,
}

/// What the controller did at the last sample (the FMU's `solver_status` is its code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Status {
    /// The QP was solved.
    #[default]
    Solved,
    /// Solved to reduced accuracy (move used).
    AlmostSolved,
    /// Not solved: the fallback acted.
    Fallback,
    /// Holding (start delay not yet over, or before the first sample).
    Hold,
    /// Invalid measurements: the last plan is followed.
    InvalidInput,
    /// Cut out: the mean wind is above `cut_out_speed` (no repositioning, rotor slowing).
    CutOut,
    /// Parked: the low-passed wind is below `idle_wind_speed`, or no operating point exists yet
    /// for the wind (no repositioning, rotor idling on the stalled pitch, no torque).
    Parked,
}

impl Status {
    /// The integer code: 0 solved, 1 almost solved, 2 fallback, 3 holding, 4 invalid input,
    /// 5 cut out, 6 parked.
    pub fn code(self) -> i32 {
        match self {
            Status::Solved => 0,
            Status::AlmostSolved => 1,
            Status::Fallback => 2,
            Status::Hold => 3,
            Status::InvalidInput => 4,
            Status::CutOut => 5,
            Status::Parked => 6,
        }
    }
}

/// What the turbine is doing (the FMU's `operating_state` is its code); entry and exit
/// conditions in docs/controller.md §11 and §11.3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OperatingState {
    /// Producing power under the MPC and the regulator (repositioning as asked).
    #[default]
    Operating,
    /// Holding the start commands: before the start delay, or before the first measurement
    /// (every measurement still zero).
    Holding,
    /// Parked below cut-in (or without an operating point for the wind): rotor idling.
    Parked,
    /// Cut out in a storm.
    CutOut,
    /// A measurement has been unusable for more than `max_invalid_samples`: parked until it
    /// returns.
    SensorFault,
    /// Starting up after a park or a sensor fault: under the MPC and the regulator, the rotor
    /// spinning up into the generator-speed range (the range does not hold yet).
    StartUp,
}

impl OperatingState {
    /// The integer code: 0 operating, 1 holding, 2 parked, 3 cut out, 4 sensor fault, 5 start-up.
    pub fn code(self) -> i32 {
        match self {
            OperatingState::Operating => 0,
            OperatingState::Holding => 1,
            OperatingState::Parked => 2,
            OperatingState::CutOut => 3,
            OperatingState::SensorFault => 4,
            OperatingState::StartUp => 5,
        }
    }
}

/// Per-sample diagnostics.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Diagnostics {
    /// What the last sample did.
    pub solver_status: Status,
    /// Interior-point iterations of the last solve.
    pub iterations: u32,
    /// Wall time of the whole sample (estimator, scheduling, QP) \[s].
    pub solve_time: f64,
    /// Wall time of the QP alone (free response, data update, Clarabel) \[s].
    pub qp_time: f64,
    /// QPs not solved so far.
    pub fallback_count: u64,
    /// Slack of the soft constraints in the last solve.
    pub slack: f64,
    /// Active schedule point (0 = start position).
    pub schedule_index: usize,
    /// Target sway used: the request clipped to the range reachable in the design wind (in a
    /// lull the schedule plans for a closer point meanwhile) \[m].
    pub target_y: f64,
    /// Target sway the controller works toward before clipping: the `target_y` input, or the
    /// start position while it holds it before the start delay \[m].
    pub target_y_requested: f64,
    /// Power target actually used \[W].
    pub power_target: f64,
    /// Samples so far at which the speed guard overrode the MPC's pitch.
    pub guard_samples: u64,
    /// Whether the turbine is cut out.
    pub cut_out: bool,
    /// What the turbine is doing.
    pub operating_state: OperatingState,
    /// Samples so far with an unusable measurement (not finite or outside its physical range).
    pub invalid_samples: u64,
    /// Messages for the log since the last sample (clipped targets, fallbacks, reschedules).
    pub events: Vec<String>,
}

/// The controller of one turbine. A clone carries its whole state (schedule, estimators, the
/// QPs' last solutions, filters, statistics) and continues exactly as the original would.
#[derive(Clone)]
pub struct TurbineController {
    params: ControllerParams,
    model: Box<dyn PredictionModel>,
    data: TurbineData,
    neutral: [f64; 2],
    schedule: Vec<SchedulePoint>,
    active: usize,
    schedule_wind: f64,
    schedule_direction: f64,
    /// The share of the available power the schedule planned for when the positioning needed
    /// less than the target (`None`: the target, or all the wind gives).
    schedule_share: Option<f64>,
    /// The schedule plans below rated power.
    below_rated: bool,
    target_y: f64,
    /// The target the controller reports as used [m offset]: the requested one clipped to the
    /// range reachable at the design wind (`schedule::REACH_WIND_TIME` mean less one standard
    /// deviation), with the requested offset it was clipped from.
    reported_target: Option<schedule::ReportedTarget>,
    /// Integral correction of the MPC's sway reference [m] and the requested target offset it
    /// was learnt for (see [`Self::update_sway_bias`]).
    sway_bias: (f64, f64),
    /// Slow mean and variance of the low-passed wind speed and direction, for the
    /// reachability's design wind.
    reach_wind: Option<[f64; 4]>,
    requested: Option<Targets>,
    start_y: Option<f64>,
    wind_filtered: Option<f64>,
    /// Low-passed wind direction \[rad] (as the wind speed).
    direction_filtered: Option<f64>,
    last: Commands,
    plan: Vec<[f64; 2]>,
    plan_index: usize,
    invalid_run: usize,
    /// Parked below cut-in or for want of an operating point (with the reason logged).
    parked: bool,
    /// Samples since the turbine parked.
    park_samples: u64,
    /// The last attempt to build a schedule failed (logged once until one succeeds).
    schedule_failing: bool,
    /// Consecutive samples at which a new schedule could not be built.
    schedule_fail_samples: u64,
    /// Spinning up after a park or a sensor fault, until the generator speed is in range.
    starting: bool,
    /// The first valid measurement has come (before it, all-zero inputs are no measurement).
    measured: bool,
    posterior: Option<DVector<f64>>,
    diag: Diagnostics,
    power_demand: f64,
    yaw_power_limit: f64,
    /// The power target above rated last reported as clipped \[W].
    rated_clip_reported: Option<f64>,
    /// Samples at which the speed guard moved the pitch.
    guard_samples: u64,
    /// The guard's prediction of the generator speed at the next sample [rad/s].
    predicted_speed: Option<f64>,
    /// Learnt bias of the guard's generator acceleration [rad/s^2].
    speed_bias: f64,
    /// RMS of the one-sample change of the measured wind [m/s].
    wind_step_rms: f64,
    /// The last valid wind measurements, oldest first (at most
    /// `regulator::GUARD_WIND_HISTORY`) [m/s].
    recent_winds: std::collections::VecDeque<f64>,
    /// The last valid generator speed measurement [rad/s].
    last_generator_speed: Option<f64>,
    /// The winds of the cut-out window, oldest first, and their sum.
    wind_window: std::collections::VecDeque<f64>,
    wind_window_sum: f64,
}

impl std::fmt::Debug for TurbineController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TurbineController")
            .field("model", &self.model.name())
            .field("target_y", &self.target_y)
            .finish()
    }
}

impl TurbineController {
    /// A controller for a turbine whose anchor pattern is centred at `neutral`, starting from the
    /// commands `initial` (what the plant holds before the first sample).
    ///
    /// # Errors
    /// Invalid parameters.
    pub fn new(
        params: ControllerParams,
        plant: FarmParams,
        table: Arc<CpCtTable>,
        neutral: [f64; 2],
        initial: Commands,
    ) -> Result<Self, ControlError> {
        params.validate()?;
        for (n, v) in [("neutral_x", neutral[0]), ("neutral_y", neutral[1])] {
            crate::check_range(n, v, -1e6, 1e6, "m")?;
        }
        // The first sample moves from these at the rate limits, so they must lie within the
        // saturation limits (found by the FMI fuzzer: a torque above torque_max made the rate
        // window empty).
        crate::check_range(
            "initial_pitch",
            initial.pitch,
            params.pitch_min,
            params.pitch_max,
            "rad",
        )?;
        crate::check_range(
            "initial_yaw",
            initial.yaw,
            -params.yaw_max,
            params.yaw_max,
            "rad",
        )?;
        crate::check_range(
            "initial_generator_torque",
            initial.generator_torque,
            0.0,
            params.torque_max,
            "N m",
        )?;
        let data = TurbineData::new(plant, table)?;
        let model: Box<dyn PredictionModel> = match params.model {
            PredictionModelKind::Reduced => Box::new(ReducedModel { data: data.clone() }),
            PredictionModelKind::Floating15 => Box::new(Floating15::new(data.clone())),
        };
        Ok(Self {
            params,
            model,
            data,
            neutral,
            schedule: Vec::new(),
            active: 0,
            schedule_wind: f64::NAN,
            schedule_direction: f64::NAN,
            direction_filtered: None,
            schedule_share: None,
            target_y: f64::NAN,
            reported_target: None,
            sway_bias: (0.0, f64::NAN),
            below_rated: false,
            reach_wind: None,
            requested: None,
            rated_clip_reported: None,
            guard_samples: 0,
            last_generator_speed: None,
            wind_window: std::collections::VecDeque::new(),
            wind_window_sum: 0.0,
            predicted_speed: None,
            speed_bias: 0.0,
            wind_step_rms: 0.0,
            recent_winds: std::collections::VecDeque::new(),
            start_y: None,
            wind_filtered: None,
            last: initial,
            plan: Vec::new(),
            plan_index: 0,
            invalid_run: 0,
            parked: false,
            park_samples: 0,
            schedule_failing: false,
            schedule_fail_samples: 0,
            starting: false,
            measured: false,
            posterior: None,
            // Before the first step the FMU reports the targets it was given.
            diag: Diagnostics {
                target_y: f64::NAN,
                target_y_requested: f64::NAN,
                ..Diagnostics::default()
            },
            power_demand: f64::NAN,
            yaw_power_limit: f64::INFINITY,
        })
    }

    /// Parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Diagnostics of the last sample.
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diag
    }

    /// The MPC of the active schedule point (for benchmarks and offline replay).
    pub fn active_mpc(&self) -> Option<&Mpc> {
        self.schedule.get(self.active).map(|p| &p.mpc)
    }

    /// The commands currently applied.
    pub fn commands(&self) -> Commands {
        self.last
    }

    /// The sway reference's integral correction: the MPC's prediction misses part of what holds
    /// the platform in a turbulent, yawed or waked inflow (the trim is taken in the low-passed
    /// wind; thrust and power act through nonlinear means), which left it 2-4 m short of
    /// targets near the edge of the reachable range. A slow integral of the sway error near the
    /// target shifts the reference until the mean error is gone. It restarts with a new
    /// request and holds while a lull clips the target.
    fn update_sway_bias(&mut self, y_off: f64, holding: bool) -> f64 {
        let used = self.reported_target.map_or(self.target_y, |r| r.used);
        let requested = self.reported_target.map_or(self.target_y, |r| r.requested);
        let (bias, learnt_for) = self.sway_bias;
        let mut bias = if learnt_for == requested { bias } else { 0.0 };
        let error = self.target_y - y_off;
        let lull = used != self.target_y;
        if !holding && !lull && error.abs() < SWAY_BIAS_BAND {
            bias = (bias + error * self.params.sample_time / SWAY_BIAS_TIME)
                .clamp(-SWAY_BIAS_MAX, SWAY_BIAS_MAX);
        }
        self.sway_bias = (bias, requested);
        bias
    }

    fn rotor_ref(&self) -> f64 {
        self.params.generator_speed_ref / self.model.gearbox_ratio()
    }

    /// The targets with the power target clipped to rated; a newly requested power above rated
    /// is reported once, with the available power at the current wind capped at rated.
    fn limit_to_rated(&mut self, targets: &Targets) -> Targets {
        let rated = self.params.rated_power;
        if targets.power <= rated {
            self.rated_clip_reported = None;
            return *targets;
        }
        if self.rated_clip_reported != Some(targets.power) {
            self.rated_clip_reported = Some(targets.power);
            let wind = self.wind_filtered.unwrap_or(0.0);
            let avail = if wind > 0.0 {
                available_power(&self.data, wind, self.rotor_ref()).min(rated)
            } else {
                f64::NAN
            };
            self.diag.events.push(format!(
                "power target {:.3} MW above the rated {:.3} MW: clipped to {:.3} MW (available at {wind:.2} m/s, capped at rated: {:.3} MW)",
                targets.power / 1e6,
                rated / 1e6,
                rated / 1e6,
                avail / 1e6
            ));
        }
        Targets {
            power: rated,
            ..*targets
        }
    }

    /// One controller sample at time `t` \[s].
    ///
    /// # Errors
    /// More than `max_invalid_samples` consecutive invalid measurements, or no schedule can be
    /// built (the error names the reason).
    pub fn step(
        &mut self,
        t: f64,
        m: &Measurements,
        targets: &Targets,
    ) -> Result<Commands, ControlError> {
        let started = Instant::now();
        self.diag.events.clear();
        let ts = self.params.sample_time;
        if let Some(field) = m.invalid_field() {
            self.invalid_run += 1;
            self.diag.invalid_samples += 1;
            self.diag.solver_status = Status::InvalidInput;
            if self.invalid_run == 1 {
                self.diag.events.push(format!(
                    "t = {t} s: measurement {field} unusable (not finite or outside its physical range): following the last plan for up to {} samples",
                    self.params.max_invalid_samples
                ));
            }
            if self.invalid_run > self.params.max_invalid_samples {
                if self.invalid_run == self.params.max_invalid_samples + 1 {
                    self.diag.events.push(format!(
                        "t = {t} s: measurement {field} unusable for {} samples: parking until it returns",
                        self.invalid_run
                    ));
                }
                self.diag.operating_state = OperatingState::SensorFault;
                let c = self.parking_commands();
                self.diag.solve_time = started.elapsed().as_secs_f64();
                return Ok(c);
            }
            let c = self.follow_plan();
            let power = targets.power.min(self.params.rated_power);
            let speed = self
                .last_generator_speed
                .unwrap_or(self.params.generator_speed_ref);
            return Ok(self.apply(c, power, speed, None));
        }
        if self.invalid_run > self.params.max_invalid_samples {
            self.diag.events.push(format!(
                "t = {t} s: the measurements are usable again after {} samples: restarting",
                self.invalid_run
            ));
            self.restart();
            self.starting = true;
        }
        self.invalid_run = 0;
        if !self.measured {
            if m.wind_speed == 0.0 && m.generator_speed == 0.0 && m.rotor_speed == 0.0 {
                // A master that starts every connector at zero before the first exchange: no
                // measurement yet. Hold the start commands.
                self.diag.solver_status = Status::Hold;
                self.diag.operating_state = OperatingState::Holding;
                self.diag.solve_time = started.elapsed().as_secs_f64();
                return Ok(self.last);
            }
            self.measured = true;
        }
        for (n, v) in [
            ("target_x", targets.x),
            ("target_y", targets.y),
            ("power_target", targets.power),
        ] {
            if !v.is_finite() {
                return Err(ControlError::Parameter(format!("{n} = {v} is not finite")));
            }
        }
        let targets = &self.limit_to_rated(targets);
        let alpha = if self.params.wind_filter_time > 0.0 {
            (ts / self.params.wind_filter_time).min(1.0)
        } else {
            1.0
        };
        let wf = match self.wind_filtered {
            Some(w) => w + alpha * (m.wind_speed - w),
            None => m.wind_speed,
        };
        self.wind_filtered = Some(wf);
        let direction = match self.direction_filtered {
            Some(d) => d + alpha * (m.wind_direction - d),
            None => m.wind_direction,
        };
        self.direction_filtered = Some(direction);
        let design = self.update_design_wind(wf, direction);
        if let Some(c) = self.cut_out_sample(t, m) {
            self.diag.operating_state = OperatingState::CutOut;
            self.diag.solve_time = started.elapsed().as_secs_f64();
            return Ok(c);
        }
        if let Some(c) = self.park_below_cut_in(t, wf) {
            self.diag.solve_time = started.elapsed().as_secs_f64();
            return Ok(c);
        }
        let y_off = m.y - self.neutral[1];
        let start_y = *self.start_y.get_or_insert(y_off);
        // Before the start delay the turbine holds its start position.
        let holding = t + 1e-9 < self.params.start_delay;
        let effective = if holding {
            Targets {
                x: targets.x,
                y: start_y + self.neutral[1],
                power: targets.power,
            }
        } else {
            *targets
        };
        let need = self.schedule.is_empty()
            || self.requested.is_none_or(|r| r != effective)
            || (wf - self.schedule_wind).abs() > self.params.reschedule_wind
            || (direction - self.schedule_direction).abs() > RESCHEDULE_DIRECTION_DEG.to_radians();
        let design = schedule::DesignWind {
            speed: design.speed.max(3.0),
            ..design
        };
        // A design wind that has moved is judged again; only a new target used rebuilds the
        // schedule.
        let need = need
            || match self.reported_target {
                Some(r) if r.design_moved(&design) => {
                    let from = self.schedule[self.active].op.state[self.model.layout().y];
                    let y_t = (effective.y - self.neutral[1])
                        .clamp(-self.params.sway_max, self.params.sway_max);
                    let mut events = Vec::new();
                    let used = self.judge_target(from, y_t, effective.power, design, &mut events);
                    self.diag.events.extend(events);
                    used != r.used
                }
                _ => false,
            };
        if need {
            let from = if self.schedule.is_empty() {
                y_off
            } else {
                self.schedule[self.active].op.state[self.model.layout().y]
                    .min(y_off.max(-1e9))
                    .max(y_off.min(1e9))
            };
            self.schedule_direction = direction;
            self.set_wind_direction(direction);
            let kept = (self.below_rated, self.yaw_power_limit, self.schedule_share);
            if let Err(e) = self.reschedule(from, &effective, wf.max(3.0), design) {
                (self.below_rated, self.yaw_power_limit, self.schedule_share) = kept;
                self.schedule_fail_samples += 1;
                if self.schedule.is_empty() || self.schedule_fail_samples >= park::RETRY_SAMPLES {
                    // No operating point for this wind (a lull, a deep wake), now or for
                    // `RETRY_SAMPLES` samples: park and try again later.
                    let c = self.park_without_operating_point(t, &e);
                    self.diag.solve_time = started.elapsed().as_secs_f64();
                    return Ok(c);
                }
                // Keep flying the schedule there is; the next sample tries again.
                if !self.schedule_failing {
                    self.diag.events.push(format!(
                        "t = {t} s: no new schedule ({e}); the previous one is kept until one can be built"
                    ));
                }
                self.schedule_failing = true;
            } else {
                self.schedule_failing = false;
                self.schedule_fail_samples = 0;
                self.requested = Some(effective);
            }
        }
        self.diag.operating_state = if holding {
            OperatingState::Holding
        } else if self.starting {
            if m.generator_speed >= self.params.generator_speed_min {
                self.starting = false;
                self.diag.events.push(format!(
                    "t = {t} s: started: the generator speed is in its range"
                ));
                OperatingState::Operating
            } else {
                OperatingState::StartUp
            }
        } else {
            OperatingState::Operating
        };
        self.diag.target_y =
            self.reported_target.map_or(self.target_y, |r| r.used) + self.neutral[1];
        self.diag.target_y_requested = effective.y;
        // Measured deviations of the active point.
        let l = self.model.layout();
        let new_active = self.nearest(y_off);
        if new_active != self.active {
            if let Some(p) = self.posterior.take() {
                let nx = self.model.nx();
                let mut x = p;
                for i in 0..nx {
                    x[i] += self.schedule[self.active].op.state[i]
                        - self.schedule[new_active].op.state[i];
                }
                self.schedule[new_active].estimator.set_prior(x);
            }
            self.active = new_active;
        }
        let target_op = self.schedule.last().expect("non-empty").op.clone();
        let sway_bias = self.update_sway_bias(y_off, holding);
        let pt = &mut self.schedule[self.active];
        let op = &pt.op;
        let meas_abs = [m.x - self.neutral[0], y_off, m.vx, m.vy, m.rotor_speed];
        let idx = measured_states(&l);
        let mut ydev = DVector::zeros(idx.len());
        for (k, i) in idx.iter().enumerate() {
            ydev[k] = meas_abs[k] - op.state[*i];
        }
        if self.posterior.is_none() {
            // First sample: start the filter at the measurement, other states at the trim.
            let nx = self.model.nx();
            let mut x0 = DVector::zeros(nx + DISTURBANCES);
            for (k, i) in idx.iter().enumerate() {
                x0[*i] = ydev[k];
            }
            pt.estimator.set_prior(x0);
        }
        let post = pt.estimator.correct(&ydev);
        let nx = self.model.nx();
        let p = &self.params;
        // With a command delay the plant applies the previous command over the coming
        // interval: plan from the state it leads to.
        let wind_dev = m.wind_speed - op.wind;
        let previous = [self.last.pitch - op.inputs[0], self.last.yaw - op.inputs[1]];
        let ahead;
        let start = if p.command_delay > 0 {
            ahead = pt.estimator.propagate(&post, previous, wind_dev);
            &ahead
        } else {
            &post
        };
        let speed_ahead = if p.command_delay > 0 {
            let (now, ahead): (Vec<f64>, Vec<f64>) = (0..nx)
                .map(|i| (post[i] + op.state[i], start[i] + op.state[i]))
                .unzip();
            m.generator_speed + self.model.generator_speed(&ahead)
                - self.model.generator_speed(&now)
        } else {
            m.generator_speed
        };
        let inputs = MpcInputs {
            x0: start.rows(0, nx).into_owned(),
            disturbance: start.rows(nx, DISTURBANCES).into_owned(),
            // The wind held over the horizon: the low-passed one is the better forecast of the
            // next 150 s than the last sample (a waked rotor's inflow jumps from sample to
            // sample; fed forward, it moved the pitch by 35 % more for nothing). The estimator
            // still sees every sample's wind.
            wind: wf - op.wind,
            pitch_prev: self.last.pitch - op.inputs[0],
            yaw_prev: self.last.yaw - op.inputs[1],
            y_ref: self.target_y + sway_bias - op.state[l.y],
            speed_ref: p.generator_speed_ref - self.model.generator_speed(&op.state),
            input_ref: [
                target_op.inputs[0] - op.inputs[0],
                target_op.inputs[1] - op.inputs[1],
            ],
            pitch_limits: [p.pitch_min - op.inputs[0], p.pitch_max - op.inputs[0]],
            yaw_limits: {
                // Within the excursion around the target trim yaw and the power limit, but always
                // containing the current and the target yaw (so the bounds are feasible).
                // (The power limit is on the yaw relative to the wind.)
                let phi = self.schedule_direction;
                let lo = (target_op.inputs[1] - p.yaw_excursion_max)
                    .max(-p.yaw_max)
                    .max(phi - self.yaw_power_limit)
                    .min(target_op.inputs[1])
                    .min(self.last.yaw);
                let hi = (target_op.inputs[1] + p.yaw_excursion_max)
                    .min(p.yaw_max)
                    .min(phi + self.yaw_power_limit)
                    .max(target_op.inputs[1])
                    .max(self.last.yaw);
                [lo - op.inputs[1], hi - op.inputs[1]]
            },
            // The QP keeps a margin inside the speed range (`speed_margin`), so that turbulence
            // between samples and the soft constraint's residual slack stay inside the range.
            speed_limits: [
                p.generator_speed_min * (1.0 + p.speed_margin)
                    - self.model.generator_speed(&op.state),
                p.generator_speed_max * (1.0 - p.speed_margin)
                    - self.model.generator_speed(&op.state),
            ],
            surge_limits: [p.surge_min - op.state[l.x], p.surge_max - op.state[l.x]],
            pitch_rate_max: p.pitch_rate_max,
            yaw_rate: p.yaw_rate_max,
        };
        let qp_started = Instant::now();
        let sol = pt.mpc.solve(&inputs);
        self.diag.qp_time = qp_started.elapsed().as_secs_f64();
        let usable = matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) && sol.pitch.is_finite()
            && sol.yaw.is_finite();
        let cmd = if usable {
            self.diag.solver_status = if sol.status == SolverStatus::Solved {
                Status::Solved
            } else {
                Status::AlmostSolved
            };
            pt.mpc.plan_into(&inputs, &mut self.plan);
            for d in self.plan.iter_mut() {
                d[0] += op.inputs[0];
                d[1] += op.inputs[1];
            }
            self.plan_index = 1;
            self.diag.slack = sol.slack;
            [sol.pitch + op.inputs[0], sol.yaw + op.inputs[1]]
        } else {
            self.diag.fallback_count += 1;
            self.diag.solver_status = Status::Fallback;
            self.diag.events.push(format!(
                "t = {t} s: QP not solved ({:?}); fallback {}",
                sol.status, self.diag.fallback_count
            ));
            self.follow_plan_or_trim(&post, nx)
        };
        self.diag.iterations = sol.iterations;
        self.diag.schedule_index = self.active;
        // The demand follows the power target and the available power every sample; the
        // schedule's power is only where the linearisation is taken.
        self.update_speed_bias(m.generator_speed, m.wind_speed);
        let out = self.apply(
            cmd,
            targets.power,
            speed_ahead,
            Some(regulator::RotorState::from_measurements(m)),
        );
        self.last_generator_speed = Some(m.generator_speed);
        self.diag.guard_samples = self.guard_samples;
        // Time update with the input the plant applies over the coming interval.
        let pt = &mut self.schedule[self.active];
        let op = &pt.op;
        let applied = if self.params.command_delay > 0 {
            previous
        } else {
            [out.pitch - op.inputs[0], out.yaw - op.inputs[1]]
        };
        pt.estimator.predict(&post, applied, m.wind_speed - op.wind);
        self.posterior = Some(post);
        self.diag.power_target = self.power_demand;
        self.diag.solve_time = started.elapsed().as_secs_f64();
        Ok(out)
    }
}
