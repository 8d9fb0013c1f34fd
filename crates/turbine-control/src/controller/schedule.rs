//! The schedule: the power target limited to what the wind gives, the sway target clipped to
//! the range a moderately yawed rotor can hold, and the linearisation points from the start to
//! the target (trim, linearisation, estimator and QP at each).

use crate::ControlError;
use crate::estimator::{DISTURBANCES, Estimator};
use crate::linear::{dare, discretise, linearise};
use crate::mpc::Mpc;
use crate::trim::{OperatingPoint, available_power, trim};
use nalgebra::{DMatrix, DVector};

use super::regulator::{MIN_POWER_TARGET, available_power_share};
use super::{Targets, TurbineController};

/// Power reductions tried before a target position is called unreachable.
const POWER_REDUCTIONS: usize = 12;
/// Yaw margin [deg] beyond the target trim's yaw at which the available power must still cover
/// the power target (the plan overshoots the trim yaw a little while moving).
const TRIM_YAW_MARGIN_DEG: f64 = 2.0;
/// Factor on the power target when the yawed rotor's available power falls just short of it.
const POWER_STEP_FEASIBLE: f64 = 0.98;
/// Factor on the power target when no trim exists at it.
const POWER_STEP_NO_TRIM: f64 = 0.85;
/// Share of the available power from which the planned operating point is kept through lulls
/// (at or above it the rotor has little thrust to spare for the position).
const THRUST_RESERVE_SHARE: f64 = 0.85;
/// Time constant of the wind statistics the reachability is judged at [s], and the number of
/// their standard deviations the design wind lies to the adverse side: a target the rotor can
/// hold only in the wind's better half would be lost in every lull or veer.
pub(super) const REACH_WIND_TIME: f64 = 300.0;
/// Time constant of the design wind's mean when the wind rises [s] (that of the low-passed wind).
const REACH_WIND_RISE_TIME: f64 = 30.0;
const REACH_WIND_SIGMAS: f64 = 1.0;
/// Change of the design wind [m/s] after which the reachability of the target is judged again.
const REACH_WIND_STEP: f64 = 0.5;
/// A clipped target moves back toward the request only by more than this [m] (the 2-m arrival
/// band): a clip that relaxes and tightens with each gust and lull would never be arrived at.
const REACH_RELAX: f64 = 2.0;

/// The target used and what it was judged at.
#[derive(Debug, Clone, Copy)]
pub(super) struct ReportedTarget {
    /// Requested sway offset [m].
    pub(super) requested: f64,
    /// The offset used: the requested one clipped to the range reachable at the design wind [m].
    pub(super) used: f64,
    /// The design wind of the judgement.
    design: DesignWind,
}

impl ReportedTarget {
    /// Whether the design wind has moved from the one of this judgement far enough to judge
    /// again: the speed by `REACH_WIND_STEP`, the mean direction or its spread by
    /// `RESCHEDULE_DIRECTION_DEG`.
    pub(super) fn design_moved(&self, design: &DesignWind) -> bool {
        let step = super::RESCHEDULE_DIRECTION_DEG.to_radians();
        (self.design.speed - design.speed).abs() > REACH_WIND_STEP
            || (self.design.direction - design.direction).abs() > step
            || (self.design.direction_spread - design.direction_spread).abs() > step
    }
}

/// The wind a target's reachability is judged at: the slow mean speed less one standard
/// deviation, and the slow mean direction give or take one standard deviation.
#[derive(Debug, Clone, Copy)]
pub(super) struct DesignWind {
    /// Speed [m/s].
    pub(super) speed: f64,
    /// Mean direction [rad].
    pub(super) direction: f64,
    /// Spread of the direction [rad].
    pub(super) direction_spread: f64,
}
/// Factor on the MPC's pitch-rate weight where the schedule plans below rated power (a power
/// target or the wind limits it; below `BELOW_RATED_SHARE` of rated): near the fine pitch
/// `dCp/dbeta` is almost 0, so a pitch move buys little speed control and the QP, solved again
/// every sample with a fresh estimate of a waked rotor's turbulent inflow, moved the pitch back
/// and forth (1700 deg/h at `paper/s1_static` turbine 2, against 290 deg/h of the free-stream
/// turbine above rated). The overspeed term of the torque takes up the gusts instead.
const BELOW_RATED_PITCH_RATE_FACTOR: f64 = 5.0;
/// Share of rated power below which a schedule counts as below rated.
const BELOW_RATED_SHARE: f64 = 0.98;
/// Bisections of the reachable sway range (2^-30 of the span: far below a millimetre).
const REACH_BISECTIONS: usize = 30;

#[derive(Clone)]
pub(super) struct SchedulePoint {
    pub(super) op: OperatingPoint,
    pub(super) mpc: Mpc,
    pub(super) estimator: Estimator,
}

impl TurbineController {
    /// Trims, linearises and builds the QP at sway offset `y` [m from neutral].
    pub(super) fn build_point(
        &self,
        y: f64,
        wind: f64,
        power: f64,
    ) -> Result<SchedulePoint, ControlError> {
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
        let mut params = self.params.clone();
        if self.below_rated {
            params.weight_pitch_rate *= BELOW_RATED_PITCH_RATE_FACTOR;
        }
        let mpc = Mpc::new(&d, &k_pitch, &bd, unit(l.y), c_speed, unit(l.x), &params)?;
        let estimator = Estimator::new(&d, &l, self.params.sample_time)?;
        Ok(SchedulePoint { op, mpc, estimator })
    }

    /// Updates the slow statistics of the low-passed wind speed and direction (what the
    /// platform, with its minute-long sway response, feels) and returns the design wind the
    /// reachability is judged at.
    pub(super) fn update_design_wind(&mut self, speed: f64, direction: f64) -> DesignWind {
        let ts = self.params.sample_time;
        let slow = (ts / REACH_WIND_TIME).min(1.0);
        let update = |stat: Option<(f64, f64)>, x: f64, rise_time: f64| match stat {
            Some((mean, var)) => {
                let d = x - mean;
                let time = if d > 0.0 { rise_time } else { REACH_WIND_TIME };
                let gain = (ts / time).min(1.0);
                // The variance always with the slow gain: a rising mean is not turbulence.
                (mean + gain * d, (1.0 - slow) * (var + slow * d * d))
            }
            None => (x, 0.0),
        };
        // The mean speed follows a rise within `REACH_WIND_RISE_TIME`: a platform leaving a
        // wake is judged in the wind it moves into, not in the wake's 5-min mean.
        let (speed_mean, speed_var) = update(
            self.reach_wind.map(|w| (w[0], w[1])),
            speed,
            REACH_WIND_RISE_TIME,
        );
        let (dir_mean, dir_var) = update(
            self.reach_wind.map(|w| (w[2], w[3])),
            direction,
            REACH_WIND_TIME,
        );
        self.reach_wind = Some([speed_mean, speed_var, dir_mean, dir_var]);
        DesignWind {
            speed: speed_mean - REACH_WIND_SIGMAS * speed_var.sqrt(),
            direction: dir_mean,
            direction_spread: REACH_WIND_SIGMAS * dir_var.sqrt(),
        }
    }

    /// Points the prediction model's and the turbine data's wind along `direction` [rad].
    pub(super) fn set_wind_direction(&mut self, direction: f64) {
        self.model.set_wind_direction(direction);
        self.data.wind_direction = direction;
    }

    /// The power the rotor can plan for at sway offset `y` [m] in `wind` [m/s] along the
    /// model's wind direction, with the trim's nacelle yaw: the power target limited to what
    /// the wind gives and reduced until the yawed rotor gives it (`None`: no trim with moderate
    /// yaw). Yawing costs rotor-normal wind: a waked turbine moving far may not make its target.
    fn feasible_power(
        &self,
        y: f64,
        wind: f64,
        power_target: f64,
        yaw_lim: f64,
    ) -> Option<(f64, f64)> {
        let model = self.model.as_ref();
        let w_ref = self.rotor_ref();
        let data = &self.data;
        let direction = data.wind_direction;
        let mut p = power_target
            .min(available_power_share() * available_power(data, wind, w_ref))
            .max(MIN_POWER_TARGET);
        for _ in 0..POWER_REDUCTIONS {
            match trim(model, y, w_ref, wind, p) {
                Ok(op) if (op.inputs[1] - direction).abs() <= yaw_lim => {
                    let yaw = (op.inputs[1] - direction).abs() + TRIM_YAW_MARGIN_DEG.to_radians();
                    let at_yaw =
                        available_power_share() * available_power(data, wind * yaw.cos(), w_ref);
                    if at_yaw >= p {
                        return Some((p, op.inputs[1]));
                    }
                    p = at_yaw.min(POWER_STEP_FEASIBLE * p);
                }
                Ok(_) => return None,
                Err(_) => p *= POWER_STEP_NO_TRIM,
            }
            if p < MIN_POWER_TARGET {
                return None;
            }
        }
        None
    }

    /// The offset nearest `y` on the way from `y_from` (or from neutral, when `y_from` is not
    /// reachable either) that is reachable in `wind` [m/s]: the reachable offsets are an
    /// interval around neutral, so bisection finds its end.
    fn clip_offset(&self, y_from: f64, y: f64, wind: f64, power_target: f64, yaw_lim: f64) -> f64 {
        let reachable = |y: f64| {
            self.feasible_power(y, wind, power_target, yaw_lim)
                .is_some()
        };
        if reachable(y) {
            return y;
        }
        let (mut lo, mut hi) = (y_from, y);
        if !reachable(lo) {
            lo = 0.0;
        }
        for _ in 0..REACH_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if reachable(mid) { lo = mid } else { hi = mid }
        }
        lo
    }

    /// The target used for the request `y_t` [m offset]: clipped to the range reachable in the
    /// design wind (docs/controller.md §9), judged again only when the request or the design
    /// wind has moved. Records the judgement in `reported_target`; a new clip is logged.
    pub(super) fn judge_target(
        &mut self,
        y_from: f64,
        y_t: f64,
        power_target: f64,
        design: DesignWind,
        events: &mut Vec<String>,
    ) -> f64 {
        // The target used: reachable at the design wind speed along both design directions.
        // It is judged again when the request or the design wind (speed by `REACH_WIND_STEP`,
        // mean direction by `RESCHEDULE_DIRECTION_DEG`) has moved, and then moves toward the
        // request only by more than `REACH_RELAX` (away from it, as far as needed): the
        // reported target does not wander with the turbulence.
        let previous = self.reported_target.filter(|r| r.requested == y_t);
        let keep = previous.filter(|r| !r.design_moved(&design));
        match keep {
            Some(r) => r.used,
            None => {
                let now = self.data.wind_direction;
                let mut used = y_t;
                for side in [-1.0, 1.0] {
                    self.set_wind_direction(design.direction + side * design.direction_spread);
                    used = self.clip_offset(
                        y_from,
                        used,
                        design.speed,
                        power_target,
                        self.params.trim_yaw_max,
                    );
                }
                self.set_wind_direction(now);
                // Toward the request only by more than the relaxation step.
                if let Some(r) = previous
                    && (used - y_t).abs() < (r.used - y_t).abs()
                    && (used - r.used).abs() <= REACH_RELAX
                {
                    used = r.used;
                }
                if used != y_t && previous.is_none_or(|r| r.used != used) {
                    events.push(format!(
                        "target y offset {y_t:.2} m is not reachable in the design wind ({:.2} m/s \
                         from {:.1} +- {:.1} deg: the {REACH_WIND_TIME:.0}-s statistics of the low-passed \
                         wind, {REACH_WIND_SIGMAS} standard deviation to the adverse side): clipped to {used:.2} m",
                        design.speed,
                        design.direction.to_degrees(),
                        design.direction_spread.to_degrees()
                    ));
                }
                self.reported_target = Some(ReportedTarget {
                    requested: y_t,
                    used,
                    design,
                });
                used
            }
        }
    }

    /// Clips the target to the range reachable at the design wind (reported as the target
    /// used) and at the wind now (what the schedule plans for in a lull), and builds the
    /// schedule from `y_from` to it.
    pub(super) fn reschedule(
        &mut self,
        y_from: f64,
        target: &Targets,
        wind: f64,
        design: DesignWind,
    ) -> Result<(), ControlError> {
        let avail = available_power(&self.data, wind, self.rotor_ref());
        let power = target
            .power
            .min(available_power_share() * avail)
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
        let mut events = Vec::new();
        let used = self.judge_target(y_from, y_t, target.power, design, &mut events);
        let yaw_lim = self.params.trim_yaw_max;
        let feasible_power = |y: f64| self.feasible_power(y, wind, target.power, yaw_lim);
        let reachable = |y: f64| feasible_power(y).is_some();
        // In a lull below the design wind the schedule plans for what the wind now allows.
        let y_t = if reachable(used) {
            used
        } else {
            let lull = self.clip_offset(y_from, used, wind, target.power, yaw_lim);
            events.push(format!(
                "target y offset {used:.2} m is not reachable at {wind:.2} m/s: holding {lull:.2} m until the wind returns"
            ));
            lull
        };
        let n = self.params.schedule_points;
        let ys: Vec<f64> = (0..n)
            .map(|i| {
                let y = y_from + (y_t - y_from) * i as f64 / (n - 1) as f64;
                if reachable(y) { y } else { y_t }
            })
            .collect();
        // One power for every point: the least the rotor gives along the way (in a cross-wind
        // the start, yawed relative to the wind, may give less than the target).
        let mut power = power;
        if let Some((p, yaw)) = ys
            .iter()
            .filter_map(|&y| feasible_power(y))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            && p < power
        {
            events.push(format!(
                "power target {:.3} MW above what the rotor gives on the way to the target ({:.1} deg yaw): using {:.3} MW",
                power / 1e6,
                yaw.to_degrees(),
                p / 1e6
            ));
            power = p;
        }
        self.diag.events.extend(events);
        // Below rated the pitch is held near its trim (see `BELOW_RATED_PITCH_RATE_FACTOR`).
        self.below_rated = power < BELOW_RATED_SHARE * self.params.rated_power;
        // Largest yaw at which the rotor still gives this power (bounds the planned yaw).
        let ratio = (power / (available_power_share() * avail)).clamp(0.0, 1.0);
        self.yaw_power_limit = ratio.cbrt().acos();
        let share = power / (available_power_share() * avail);
        self.schedule_share = (power < target.power.min(available_power_share() * avail)
            || share >= THRUST_RESERVE_SHARE)
            .then_some(share.min(1.0));
        let mut points = Vec::with_capacity(n);
        for y in ys {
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
        // The share of the available power the positioning leaves (when it left less than the
        // target, or when the rotor works near what the wind gives), so that the demand follows
        // the wind at that share: in a lull the rotor keeps its thrust coefficient, and with it
        // the sway force that holds the position, instead of pitching to 0 deg for power.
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

    pub(super) fn nearest(&self, y: f64) -> usize {
        let l = self.model.layout();
        let mut best = 0;
        for (i, p) in self.schedule.iter().enumerate() {
            if (p.op.state[l.y] - y).abs() < (self.schedule[best].op.state[l.y] - y).abs() {
                best = i;
            }
        }
        best
    }
}
