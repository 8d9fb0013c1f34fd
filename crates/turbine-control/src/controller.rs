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

use crate::ControlError;
use crate::estimator::{DISTURBANCES, Estimator, measured_states};
use crate::floating15::Floating15;
use crate::linear::{dare, discretise, linearise};
use crate::mpc::{Mpc, MpcInputs};
use crate::params::{ControllerParams, PredictionModelKind};
use crate::prediction::{PredictionModel, ReducedModel, TurbineData};
use crate::trim::{OperatingPoint, available_power, trim};
use clarabel::solver::SolverStatus;
use nalgebra::{DMatrix, DVector};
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
}

impl Measurements {
    /// The first non-finite field, if any.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let f = [
            ("x", self.x),
            ("y", self.y),
            ("vx", self.vx),
            ("vy", self.vy),
            ("rotor_speed", self.rotor_speed),
            ("generator_speed", self.generator_speed),
            ("wind_speed", self.wind_speed),
        ];
        f.iter().find(|(_, v)| !v.is_finite()).map(|(n, _)| *n)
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

/// Share of the available power the regulator asks for: the 3 % left over keeps the rotor on the
/// stable side of its power curve when the wind dips between samples.
pub const AVAILABLE_POWER_SHARE: f64 = 0.97;

/// Smallest power target the regulator plans for \[W]: below it the rotor has no trim worth
/// tracking.
pub const MIN_POWER_TARGET: f64 = 0.05e6;

/// Share of the speed reference below which the power demand falls with the speed squared.
pub const SPEED_DROOP_START: f64 = 0.97;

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

/// Solver status codes reported by the controller.
pub mod status {
    /// The QP was solved.
    pub const SOLVED: i32 = 0;
    /// Solved to reduced accuracy (move used).
    pub const ALMOST_SOLVED: i32 = 1;
    /// Not solved: the fallback acted.
    pub const FALLBACK: i32 = 2;
    /// Holding (start delay not yet over, or before the first sample).
    pub const HOLD: i32 = 3;
    /// Invalid measurements: the last plan is followed.
    pub const INVALID_INPUT: i32 = 4;
}

/// Per-sample diagnostics.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Diagnostics {
    /// One of [`status`].
    pub solver_status: i32,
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
    /// Target sway actually used (after clipping to the reachable range) \[m].
    pub target_y: f64,
    /// Power target actually used \[W].
    pub power_target: f64,
    /// Messages for the log since the last sample (clipped targets, fallbacks, reschedules).
    pub events: Vec<String>,
}

struct SchedulePoint {
    op: OperatingPoint,
    mpc: Mpc,
    estimator: Estimator,
}

/// The controller of one turbine.
pub struct TurbineController {
    params: ControllerParams,
    model: Box<dyn PredictionModel>,
    data: TurbineData,
    neutral: [f64; 2],
    schedule: Vec<SchedulePoint>,
    active: usize,
    schedule_wind: f64,
    schedule_power: f64,
    target_y: f64,
    requested: Option<Targets>,
    start_y: Option<f64>,
    wind_filtered: Option<f64>,
    last: Commands,
    plan: Vec<[f64; 2]>,
    plan_index: usize,
    invalid_run: usize,
    posterior: Option<DVector<f64>>,
    diag: Diagnostics,
    power_demand: f64,
    yaw_power_limit: f64,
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
            schedule_power: f64::NAN,
            target_y: f64::NAN,
            requested: None,
            start_y: None,
            wind_filtered: None,
            last: initial,
            plan: Vec::new(),
            plan_index: 0,
            invalid_run: 0,
            posterior: None,
            diag: Diagnostics::default(),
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

    fn rotor_ref(&self) -> f64 {
        self.params.generator_speed_ref / self.model.gearbox_ratio()
    }

    /// Trims, linearises and builds the QP at sway offset `y` [m from neutral].
    fn build_point(&self, y: f64, wind: f64, power: f64) -> Result<SchedulePoint, ControlError> {
        let op = trim(self.model.as_ref(), y, self.rotor_ref(), wind, power)?;
        let lin = linearise(self.model.as_ref(), &op);
        let d = discretise(&lin, self.params.sample_time);
        let nx = self.model.nx();
        let l = self.model.layout();
        // Pre-stabilising pitch feedback: LQR on pitch only, weighted on the rotor speed.
        let mut q = DMatrix::<f64>::identity(nx, nx) * 1e-6;
        q[(l.rotor_speed, l.rotor_speed)] = 100.0;
        if let Some(g) = l.generator_speed {
            q[(g, g)] = 100.0 / (self.model.gearbox_ratio().powi(2));
        }
        let b_pitch = d.b.column(0).into_owned();
        let (_, k) = dare(
            &d.a,
            &DMatrix::from_column_slice(nx, 1, b_pitch.as_slice()),
            &q,
            &DMatrix::from_element(1, 1, 1.0),
        )?;
        let k_pitch = -k.row(0).transpose();
        let mut bd = DMatrix::zeros(nx, DISTURBANCES);
        for (i, row) in [l.vx, l.vy, l.rotor_speed].into_iter().enumerate() {
            bd[(row, i)] = self.params.sample_time;
        }
        let unit = |i: usize| {
            let mut v = DVector::zeros(nx);
            v[i] = 1.0;
            v
        };
        let c_speed = match l.generator_speed {
            Some(g) => unit(g),
            None => unit(l.rotor_speed) * self.model.gearbox_ratio(),
        };
        let mpc = Mpc::new(
            &d,
            &k_pitch,
            &bd,
            unit(l.y),
            c_speed,
            unit(l.x),
            &self.params,
        )?;
        let estimator = Estimator::new(&d, &l, self.params.sample_time)?;
        Ok(SchedulePoint { op, mpc, estimator })
    }

    /// Clips the target to the reachable range and builds the schedule from `y_from` to it.
    fn reschedule(&mut self, y_from: f64, target: &Targets, wind: f64) -> Result<(), ControlError> {
        let avail = available_power(&self.data, wind, self.rotor_ref());
        let power = target
            .power
            .min(AVAILABLE_POWER_SHARE * avail)
            .max(MIN_POWER_TARGET);
        if power < target.power {
            self.diag.events.push(format!(
                "power target {:.3} MW above the {:.3} MW available at {wind:.2} m/s: using {:.3} MW",
                target.power / 1e6,
                avail / 1e6,
                power / 1e6
            ));
        }
        let mut y_t = target.y - self.neutral[1];
        if y_t.abs() > self.params.sway_max {
            let c = y_t.signum() * self.params.sway_max;
            self.diag.events.push(format!(
                "target y offset {y_t:.2} m outside +-{} m: clipped to {c:.2} m",
                self.params.sway_max
            ));
            y_t = c;
        }
        // The target must have a trim with moderate yaw at a power the yawed rotor can still
        // give (yawing costs rotor-normal wind: a waked turbine moving far may not make its
        // power target); bisect toward the start otherwise.
        let model = self.model.as_ref();
        let (w_ref, yaw_lim) = (self.rotor_ref(), self.params.trim_yaw_max);
        let data = &self.data;
        let feasible_power = |y: f64| -> Option<(f64, f64)> {
            let mut p = power;
            for _ in 0..12 {
                match trim(model, y, w_ref, wind, p) {
                    Ok(op) if op.inputs[1].abs() <= yaw_lim => {
                        // A 2 deg margin of available power at the trim yaw.
                        let yaw = op.inputs[1].abs() + 2f64.to_radians();
                        let at_yaw =
                            AVAILABLE_POWER_SHARE * available_power(data, wind * yaw.cos(), w_ref);
                        if at_yaw >= p {
                            return Some((p, op.inputs[1]));
                        }
                        p = at_yaw.min(0.98 * p);
                    }
                    Ok(_) => return None,
                    Err(_) => p *= 0.85,
                }
                if p < MIN_POWER_TARGET {
                    return None;
                }
            }
            None
        };
        let reachable = |y: f64| feasible_power(y).is_some();
        let mut events = Vec::new();
        if !reachable(y_t) {
            let (mut lo, mut hi) = (y_from, y_t);
            if !reachable(lo) {
                lo = 0.0;
            }
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if reachable(mid) { lo = mid } else { hi = mid }
            }
            events.push(format!(
                "target y offset {y_t:.2} m is not reachable at {wind:.2} m/s: clipped to {lo:.2} m"
            ));
            y_t = lo;
        }
        self.diag.events.extend(events);
        let mut power = power;
        if let Some((p, yaw)) = feasible_power(y_t)
            && p < power
        {
            self.diag.events.push(format!(
                    "power target {:.3} MW above what the rotor gives at the target's {:.1} deg yaw: using {:.3} MW",
                    power / 1e6,
                    yaw.to_degrees(),
                    p / 1e6
                ));
            power = p;
        }
        // Largest yaw at which the rotor still gives this power (bounds the planned yaw).
        let ratio = (power / (AVAILABLE_POWER_SHARE * avail)).clamp(0.0, 1.0);
        self.yaw_power_limit = ratio.cbrt().acos();
        let n = self.params.schedule_points;
        let mut points = Vec::with_capacity(n);
        for i in 0..n {
            let y = y_from + (y_t - y_from) * i as f64 / (n - 1) as f64;
            let y = if reachable(y) { y } else { y_t };
            points.push(self.build_point(y, wind, power)?);
        }
        // Carry the estimate over in absolute terms.
        let absolute = self.posterior.as_ref().map(|p| {
            let old = &self.schedule[self.active];
            let nx = self.model.nx();
            let mut x = p.clone();
            for i in 0..nx {
                x[i] += old.op.state[i];
            }
            x
        });
        self.schedule = points;
        self.active = self.nearest(y_from);
        if let Some(abs) = absolute {
            for pt in &mut self.schedule {
                let mut x = abs.clone();
                for i in 0..self.model.nx() {
                    x[i] -= pt.op.state[i];
                }
                pt.estimator.set_prior(x);
            }
        }
        self.schedule_wind = wind;
        self.schedule_power = power;
        self.target_y = y_t;
        self.diag.events.push(format!(
            "schedule: {} points from y = {:.2} to {:.2} m (offsets), wind {wind:.2} m/s, power {:.3} MW",
            n,
            y_from,
            y_t,
            power / 1e6
        ));
        Ok(())
    }

    fn nearest(&self, y: f64) -> usize {
        let l = self.model.layout();
        let mut best = 0;
        for (i, p) in self.schedule.iter().enumerate() {
            if (p.op.state[l.y] - y).abs() < (self.schedule[best].op.state[l.y] - y).abs() {
                best = i;
            }
        }
        best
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
            self.diag.solver_status = status::INVALID_INPUT;
            self.diag.events.push(format!(
                "measurement {field} is not finite at t = {t} s: holding the last plan ({} of {})",
                self.invalid_run, self.params.max_invalid_samples
            ));
            if self.invalid_run > self.params.max_invalid_samples {
                return Err(ControlError::Parameter(format!(
                    "measurement {field} not finite for {} consecutive samples (limit {})",
                    self.invalid_run, self.params.max_invalid_samples
                )));
            }
            let c = self.follow_plan();
            return Ok(self.apply(c, targets.power, m.generator_speed, false));
        }
        self.invalid_run = 0;
        for (n, v) in [
            ("target_x", targets.x),
            ("target_y", targets.y),
            ("power_target", targets.power),
        ] {
            if !v.is_finite() {
                return Err(ControlError::Parameter(format!("{n} = {v} is not finite")));
            }
        }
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
            || (wf - self.schedule_wind).abs() > self.params.reschedule_wind;
        if need {
            let from = if self.schedule.is_empty() {
                y_off
            } else {
                self.schedule[self.active].op.state[self.model.layout().y]
                    .min(y_off.max(-1e9))
                    .max(y_off.min(1e9))
            };
            self.reschedule(from, &effective, wf.max(3.0))?;
            self.requested = Some(effective);
        }
        self.diag.target_y = self.target_y + self.neutral[1];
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
        let inputs = MpcInputs {
            x0: post.rows(0, nx).into_owned(),
            disturbance: post.rows(nx, DISTURBANCES).into_owned(),
            wind: m.wind_speed - op.wind,
            pitch_prev: self.last.pitch - op.inputs[0],
            yaw_prev: self.last.yaw - op.inputs[1],
            y_ref: self.target_y - op.state[l.y],
            speed_ref: p.generator_speed_ref - self.model.generator_speed(&op.state),
            input_ref: [
                target_op.inputs[0] - op.inputs[0],
                target_op.inputs[1] - op.inputs[1],
            ],
            pitch_limits: [p.pitch_min - op.inputs[0], p.pitch_max - op.inputs[0]],
            yaw_limits: {
                // Within the excursion around the target trim yaw and the power limit, but always
                // containing the current and the target yaw (so the bounds are feasible).
                let lim = p.yaw_max.min(self.yaw_power_limit);
                let lo = (target_op.inputs[1] - p.yaw_excursion_max)
                    .max(-lim)
                    .min(target_op.inputs[1])
                    .min(self.last.yaw);
                let hi = (target_op.inputs[1] + p.yaw_excursion_max)
                    .min(lim)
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
                status::SOLVED
            } else {
                status::ALMOST_SOLVED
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
            self.diag.solver_status = status::FALLBACK;
            self.diag.events.push(format!(
                "t = {t} s: QP not solved ({:?}); fallback {}",
                sol.status, self.diag.fallback_count
            ));
            self.follow_plan_or_trim(&post, nx)
        };
        self.diag.iterations = sol.iterations;
        self.diag.schedule_index = self.active;
        let out = self.apply(cmd, self.schedule_power, m.generator_speed, true);
        // Time update with the input actually applied.
        let pt = &mut self.schedule[self.active];
        let op = &pt.op;
        pt.estimator.predict(
            &post,
            [out.pitch - op.inputs[0], out.yaw - op.inputs[1]],
            m.wind_speed - op.wind,
        );
        self.posterior = Some(post);
        self.diag.power_target = self.power_demand;
        self.diag.solve_time = started.elapsed().as_secs_f64();
        Ok(out)
    }

    fn follow_plan(&mut self) -> [f64; 2] {
        if self.plan_index < self.plan.len().min(self.params.fallback_hold.max(1) + 1) {
            let c = self.plan[self.plan_index];
            self.plan_index += 1;
            c
        } else {
            [self.last.pitch, self.last.yaw]
        }
    }

    fn follow_plan_or_trim(&mut self, post: &DVector<f64>, nx: usize) -> [f64; 2] {
        if self.plan_index < self.plan.len().min(self.params.fallback_hold + 1) {
            let c = self.plan[self.plan_index];
            self.plan_index += 1;
            return c;
        }
        // Safe trim input: the target trim's pitch with rotor-speed feedback, yaw held.
        let op = &self.schedule[self.active].op;
        let l = self.model.layout();
        let dw = post[l.rotor_speed.min(nx - 1)];
        [op.inputs[0] - 0.5 * dw, self.last.yaw]
    }

    /// Clips to Table 1 (saturation and rate) and computes the generator torque (eq 12).
    fn apply(&mut self, cmd: [f64; 2], power: f64, generator_speed: f64, _fresh: bool) -> Commands {
        let p = &self.params;
        let ts = p.sample_time;
        let pitch = cmd[0]
            .clamp(
                self.last.pitch - p.pitch_rate_max * ts,
                self.last.pitch + p.pitch_rate_max * ts,
            )
            .clamp(p.pitch_min, p.pitch_max);
        let yaw = cmd[1]
            .clamp(
                self.last.yaw - p.yaw_rate_max * ts,
                self.last.yaw + p.yaw_rate_max * ts,
            )
            .clamp(-p.yaw_max, p.yaw_max);
        let eta = self.data.params.rotor.generator_efficiency;
        let wg = generator_speed.max(p.generator_speed_min * 0.5);
        // The power the rotor can give at the current yaw (rotor-normal wind ~ wind cos(yaw),
        // docs/controller.md §8): demanding more under constant power would pull the rotor
        // into stall. Below 97 % of the speed reference the demand falls with the speed
        // squared, which makes the torque law stabilising instead of destabilising.
        let wind = self.wind_filtered.unwrap_or(0.0) * yaw.cos();
        let available =
            AVAILABLE_POWER_SHARE * available_power(&self.data, wind.max(0.1), self.rotor_ref());
        let speed_factor = (wg / (SPEED_DROOP_START * p.generator_speed_ref))
            .min(1.0)
            .powi(2);
        let demand = power.min(available) * speed_factor;
        self.power_demand = demand;
        let tau = if demand.is_finite() {
            demand / (eta * wg)
        } else {
            self.last.generator_torque
        };
        let tau = tau
            .clamp(
                self.last.generator_torque - p.torque_rate_max * ts,
                self.last.generator_torque + p.torque_rate_max * ts,
            )
            .clamp(0.0, p.torque_max);
        self.last = Commands {
            pitch,
            generator_torque: tau,
            yaw,
        };
        self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller(p: ControllerParams) -> TurbineController {
        let init = plant_model::Controls::default();
        TurbineController::new(
            p,
            FarmParams::default(),
            Arc::new(CpCtTable::fowfsim()),
            [0.0, 0.0],
            Commands {
                pitch: init.pitch,
                generator_torque: init.generator_torque,
                yaw: init.yaw,
            },
        )
        .unwrap()
    }

    fn rated() -> Measurements {
        let wg = 1173.7 * std::f64::consts::TAU / 60.0;
        Measurements {
            x: 84.0,
            y: 0.0,
            vx: 0.0,
            vy: 0.0,
            rotor_speed: wg / 97.0,
            generator_speed: wg,
            wind_speed: 14.0,
        }
    }

    #[test]
    fn unreachable_targets_are_clipped_and_logged() {
        let mut c = controller(ControllerParams::default());
        c.step(
            0.0,
            &rated(),
            &Targets {
                x: 84.0,
                y: 400.0,
                power: 5e6,
            },
        )
        .unwrap();
        let d = c.diagnostics();
        assert!(
            d.events.iter().any(|e| e.contains("clipped")),
            "{:?}",
            d.events
        );
        assert!(d.target_y < 150.0 + 1e-9, "{}", d.target_y);
    }

    #[test]
    fn impossible_power_is_limited_to_the_available_power() {
        let mut c = controller(ControllerParams::default());
        let mut m = rated();
        m.wind_speed = 9.0;
        c.step(
            0.0,
            &m,
            &Targets {
                x: 84.0,
                y: 0.0,
                power: 5e6,
            },
        )
        .unwrap();
        let d = c.diagnostics();
        assert!(
            d.power_target < 5e6 && d.events.iter().any(|e| e.contains("available")),
            "{:?}",
            d.events
        );
    }

    #[test]
    fn an_unsolved_qp_falls_back_and_is_counted() {
        let mut c = controller(ControllerParams {
            max_iterations: 5,
            ..ControllerParams::default()
        });
        let t = Targets {
            x: 84.0,
            y: 60.0,
            power: 5e6,
        };
        for k in 0..20 {
            let cmd = c.step(k as f64, &rated(), &t).unwrap();
            assert!(
                cmd.pitch.is_finite() && cmd.yaw.is_finite() && cmd.generator_torque.is_finite()
            );
            assert!(cmd.pitch <= 0.0);
        }
        assert!(
            c.diagnostics().fallback_count > 0,
            "5 iterations never solve this QP"
        );
    }

    #[test]
    fn non_finite_measurements_hold_then_fail() {
        let mut c = controller(ControllerParams::default());
        let t = Targets {
            x: 84.0,
            y: 0.0,
            power: 5e6,
        };
        c.step(0.0, &rated(), &t).unwrap();
        let bad = Measurements {
            y: f64::NAN,
            ..rated()
        };
        for k in 1..=3 {
            let cmd = c.step(k as f64, &bad, &t).unwrap();
            assert!(cmd.pitch.is_finite());
            assert_eq!(c.diagnostics().solver_status, status::INVALID_INPUT);
        }
        let e = c.step(4.0, &bad, &t).unwrap_err();
        assert!(
            e.to_string()
                .contains("measurement y not finite for 4 consecutive samples"),
            "{e}"
        );
    }

    #[test]
    fn the_start_delay_holds_the_start_position() {
        let mut c = controller(ControllerParams {
            start_delay: 500.0,
            ..ControllerParams::default()
        });
        let t = Targets {
            x: 84.0,
            y: 70.0,
            power: 5e6,
        };
        c.step(0.0, &rated(), &t).unwrap();
        assert!(c.diagnostics().target_y.abs() < 1e-9);
        c.step(500.0, &rated(), &t).unwrap();
        assert!((c.diagnostics().target_y - 70.0).abs() < 1e-9);
    }
}
