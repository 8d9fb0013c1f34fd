//! The schedule: the power target limited to what the wind gives, the sway target clipped to
//! the range a moderately yawed rotor can hold, and the linearisation points from the start to
//! the target (trim, linearisation, estimator and QP at each).

use crate::ControlError;
use crate::estimator::{DISTURBANCES, Estimator};
use crate::linear::{dare, discretise, linearise};
use crate::mpc::Mpc;
use crate::trim::{OperatingPoint, available_power, trim};
use nalgebra::{DMatrix, DVector};

use super::regulator::{AVAILABLE_POWER_SHARE, MIN_POWER_TARGET};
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
/// Bisections of the reachable sway range (2^-30 of the span: far below a millimetre).
const REACH_BISECTIONS: usize = 30;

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
    pub(super) fn reschedule(
        &mut self,
        y_from: f64,
        target: &Targets,
        wind: f64,
    ) -> Result<(), ControlError> {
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
        let direction = data.wind_direction;
        let feasible_power = |y: f64| -> Option<(f64, f64)> {
            let mut p = power;
            for _ in 0..POWER_REDUCTIONS {
                match trim(model, y, w_ref, wind, p) {
                    Ok(op) if (op.inputs[1] - direction).abs() <= yaw_lim => {
                        let yaw =
                            (op.inputs[1] - direction).abs() + TRIM_YAW_MARGIN_DEG.to_radians();
                        let at_yaw =
                            AVAILABLE_POWER_SHARE * available_power(data, wind * yaw.cos(), w_ref);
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
        };
        let reachable = |y: f64| feasible_power(y).is_some();
        let mut events = Vec::new();
        if !reachable(y_t) {
            let (mut lo, mut hi) = (y_from, y_t);
            if !reachable(lo) {
                lo = 0.0;
            }
            for _ in 0..REACH_BISECTIONS {
                let mid = 0.5 * (lo + hi);
                if reachable(mid) { lo = mid } else { hi = mid }
            }
            events.push(format!(
                "target y offset {y_t:.2} m is not reachable at {wind:.2} m/s: clipped to {lo:.2} m"
            ));
            y_t = lo;
        }
        self.diag.events.extend(events);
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
            self.diag.events.push(format!(
                    "power target {:.3} MW above what the rotor gives on the way to the target ({:.1} deg yaw): using {:.3} MW",
                    power / 1e6,
                    yaw.to_degrees(),
                    p / 1e6
                ));
            power = p;
        }
        // Largest yaw at which the rotor still gives this power (bounds the planned yaw).
        let ratio = (power / (AVAILABLE_POWER_SHARE * avail)).clamp(0.0, 1.0);
        self.yaw_power_limit = ratio.cbrt().acos();
        let share = power / (AVAILABLE_POWER_SHARE * avail);
        self.schedule_share = (power < target.power.min(AVAILABLE_POWER_SHARE * avail)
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
