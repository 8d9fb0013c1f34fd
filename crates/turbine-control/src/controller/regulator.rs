//! The regulator: every command clipped to Table 1 (saturation and rate), the generator torque of
//! eq (12), `tau_g = P / (eta_g w_g)`, and the speed guard (docs/controller.md §8).
//!
//! * Demand: `P = min(P_target, (1 - 0.004 (1 + 2 delay)) P_rated, s 0.97 P_avail(V),
//!   0.97 P_avail(V cos(gamma - phi)) (1 + 10 overspeed)) f(w_g)`, recomputed every sample from
//!   the low-passed wind (no plateau held between schedule rebuilds); `s` the thrust reserve the
//!   schedule keeps for the position; `f` falls with the speed squared below 97 % of the speed
//!   reference and is 0 below the speed range (generator off line).
//! * Torque: `tau_g = P / (eta_g w_g(t + T_s))` with the highest generator speed predicted at the
//!   end of the interval the torque is held over (not below the speed now), so the electrical
//!   power sampled there is at most the demand.
//! * Speed guard: the rotor speed is predicted over the interval(s) until the new command has
//!   acted (`J dw/dt = Q_aero(V_rel, w, beta, gamma) - N tau_g`, the plant's own rotor equation,
//!   the measured wind held and spread by +-3 RMS one-sample changes, the high side from the
//!   highest of the last three measurements); if it leaves the band the
//!   MPC plans in (`[1 + m, 1 - m]` x the speed range) or, in the worst wind, the range less
//!   0.5 %, the pitch is moved, within its rate limit, just far enough to stay inside. The MPC's
//!   linearisation cannot do this near 0 deg, where `dCp/dbeta` is a tenth of its value at the
//!   trim pitch.

use crate::prediction::TurbineData;
use crate::trim::available_power;

use super::{Commands, Measurements, TurbineController};

/// Share of the available power the regulator asks for: the 3 % left over keeps the rotor on the
/// stable side of its power curve when the wind dips between samples (the turbine type's
/// `operation.available_power_share`, which the farm controller's power model uses too).
pub fn available_power_share() -> f64 {
    plant_model::TurbineType::nrel_5mw_oc4()
        .operation
        .available_power_share
}

/// Smallest power target the regulator plans for \[W]: below it the rotor has no trim worth
/// tracking.
pub const MIN_POWER_TARGET: f64 = 0.05e6;

/// Relative rise of the below-rated demand per relative generator speed above the reference (10:
/// 1 % over the reference asks for 10 % more power).
pub const SPEED_POWER_GAIN: f64 = 10.0;

/// Share of the speed reference below which the power demand falls with the speed squared.
pub const SPEED_DROOP_START: f64 = 0.97;

/// Gain of the speed prediction's bias filter per sample (a 5-sample time constant: slower
/// than a gust, faster than the wake and the schedule drift).
const SPEED_BIAS_GAIN: f64 = 0.02;
/// Wind uncertainty the guard covers, in RMS one-sample wind changes.
const GUARD_WIND_SIGMAS: f64 = 3.0;
/// Wind uncertainty the torque covers, so that the power sampled at the end of the interval is
/// at most the demand.
const POWER_WIND_SIGMAS: f64 = 2.0;
/// Share of rated power the demand stays below under Gauss-Seidel (three times it with
/// `command_delay = 1`, where the wind has two samples to change before the torque acts, and
/// twice the spread showed 0.2 % overshoots at TI 0.10): the wind changes the torque cannot
/// foresee stay under rated.
pub const POWER_HEADROOM: f64 = 0.004;
/// Relative margin inside the speed range the guard's worst case keeps (0.5 %: 6 rpm).
const GUARD_HARD_MARGIN: f64 = 0.005;
/// Share of a rate limit's step the applied inputs may move per sample.
pub(super) const RATE_INSIDE: f64 = 1.0 - 1e-9;
/// Gain of the RMS filter of the one-sample wind change (a one-minute window).
const WIND_STEP_GAIN: f64 = 1.0 / 60.0;
/// Fixed-point iterations of the torque that gives the demand at the predicted end speed.
const TORQUE_ITERATIONS: usize = 3;
/// The RMS one-sample wind change assumed before any is measured, as a share of the wind (that
/// of TI 0.10 at L = 170 m, 14 m/s, over 1 s; the filter replaces it within a minute).
const WIND_STEP_PRIOR: f64 = 0.04;
/// Measured winds whose highest the guard's high worst case starts from (the last three): a single sample
/// far off the others (waked inflow under high turbulence jumps by 7 m/s for one sample) must not
/// set a pitch that overspeeds the rotor when the wind returns.
pub(super) const GUARD_WIND_HISTORY: usize = 3;
/// Winds, evenly spaced over the guard's worst-case range, its prediction is checked at.
const GUARD_WIND_POINTS: usize = 7;
/// Samples of recovery (pitch back at its rate limit) the guard's low-side check looks ahead.
const GUARD_RECOVERY: usize = 3;
/// Euler sub-steps per sample of the guard's rotor-speed prediction.
const GUARD_SUBSTEPS: usize = 4;
/// Bisections of the guard's pitch interval (2^-20 of at most 16 deg: far below a millidegree).
const GUARD_BISECTIONS: usize = 20;

/// The rotor the guard predicts: measured wind and platform velocity, held over the prediction.
#[derive(Debug, Clone, Copy)]
pub(super) struct RotorState {
    /// Generator speed now [rad/s].
    pub(super) generator_speed: f64,
    /// Wind relative to the platform, platform frame [m/s].
    pub(super) relative_wind: [f64; 2],
}

impl RotorState {
    pub(super) fn from_measurements(m: &Measurements) -> Self {
        Self {
            generator_speed: m.generator_speed,
            relative_wind: [
                m.wind_speed * m.wind_direction.cos() - m.vx,
                m.wind_speed * m.wind_direction.sin() - m.vy,
            ],
        }
    }
}

impl TurbineController {
    /// Generator speed [rad/s] after holding each `(pitch, yaw, torque)` for one sample, from
    /// `rotor`.
    fn predict_generator_speed(&self, rotor: &RotorState, segments: &[[f64; 3]]) -> f64 {
        self.predict_speeds(rotor, segments, segments.len()).0
    }

    /// As [`Self::predict_generator_speed`], with the lowest speed at the ends of the segments
    /// from `first` on: (speed at the end of segment `first`, that lowest speed) [rad/s].
    fn predict_speeds(
        &self,
        rotor: &RotorState,
        segments: &[[f64; 3]],
        first: usize,
    ) -> (f64, f64) {
        let r = &self.data.params.rotor;
        let n = r.gearbox_ratio;
        let dt = self.params.sample_time / GUARD_SUBSTEPS as f64;
        let bias = self.speed_bias / n;
        let mut w = rotor.generator_speed / n;
        let (mut at_first, mut lowest) = (f64::NAN, f64::INFINITY);
        for (k, &[pitch, yaw, torque]) in segments.iter().enumerate() {
            let v_perp = TurbineData::normal_wind(rotor.relative_wind, yaw);
            let cell = self.data.table.pitch_cell(pitch);
            for _ in 0..GUARD_SUBSTEPS {
                let q = self.data.aero_torque(v_perp, w, cell);
                w = (w + dt * ((q - n * torque) / r.drivetrain_inertia + bias)).max(1e-3);
            }
            if k + 1 == first.max(1) {
                at_first = w * n;
            }
            if k + 1 >= first.max(1) {
                lowest = lowest.min(w * n);
            }
        }
        if at_first.is_nan() {
            at_first = w * n;
            lowest = lowest.min(at_first);
        }
        (at_first, lowest)
    }

    /// Learns the prediction's acceleration bias from the speed measured now and the one
    /// predicted for now at the last sample (wake, cross-wind and model errors the rotor
    /// equation does not see).
    pub(super) fn update_speed_bias(&mut self, measured: f64, wind: f64) {
        match self.recent_winds.back().copied() {
            Some(previous) => {
                let step2 = (wind - previous).powi(2);
                let ms = self.wind_step_rms.powi(2);
                self.wind_step_rms = (ms + WIND_STEP_GAIN * (step2 - ms)).sqrt();
            }
            None => self.wind_step_rms = WIND_STEP_PRIOR * wind.abs(),
        }
        self.recent_winds.push_back(wind);
        while self.recent_winds.len() > GUARD_WIND_HISTORY {
            self.recent_winds.pop_front();
        }
        if let Some(predicted) = self.predicted_speed.take() {
            let error = (measured - predicted) / self.params.sample_time;
            self.speed_bias += SPEED_BIAS_GAIN * (error - self.speed_bias);
        }
    }

    /// Clips to Table 1 (saturation and rate), computes the generator torque (eq 12) and, with
    /// valid measurements, applies the speed guard.
    pub(super) fn apply(
        &mut self,
        cmd: [f64; 2],
        power: f64,
        generator_speed: f64,
        rotor: Option<RotorState>,
    ) -> Commands {
        let p = &self.params;
        let ts = p.sample_time;
        // Steps are clipped a billionth inside the rate limits: a plan on a limit (the QP's
        // exact minimiser often is) then never shows a rate above it when a master divides the
        // difference of two rounded samples by the step.
        let step = |rate_max: f64| rate_max * ts * RATE_INSIDE;
        let (pitch_lo, pitch_hi) = window(
            self.last.pitch,
            step(p.pitch_rate_max),
            p.pitch_min,
            p.pitch_max,
        );
        let mut pitch = cmd[0].clamp(pitch_lo, pitch_hi);
        let (yaw_lo, yaw_hi) = window(self.last.yaw, step(p.yaw_rate_max), -p.yaw_max, p.yaw_max);
        let yaw = cmd[1].clamp(yaw_lo, yaw_hi);
        let eta = self.data.params.rotor.generator_efficiency;
        let wg = generator_speed.max(p.generator_speed_min * 0.5);
        // The power the rotor can give at the current yaw (rotor-normal wind ~ wind cos(yaw),
        // docs/controller.md §8): demanding more under constant power would pull the rotor
        // into stall.
        let direction = self.direction_filtered.unwrap_or(0.0);
        let wind = self.wind_filtered.unwrap_or(0.0) * (yaw - direction).cos();
        let available =
            available_power_share() * available_power(&self.data, wind.max(0.1), self.rotor_ref());
        // Below the speed range the generator is off line (a rotor starting from standstill
        // on the stall-side pitch has a starting torque of a few kN m only).
        let speed_factor = if generator_speed < p.generator_speed_min {
            0.0
        } else {
            (wg / (SPEED_DROOP_START * p.generator_speed_ref))
                .min(1.0)
                .powi(2)
        };
        // Below rated the demand rises with the speed above the reference, so that the torque,
        // not the pitch, takes up a gust: the rotor stays on its trim pitch instead of
        // chattering between 0 deg and stall to shed the share it was not asked for.
        let overspeed = (wg / p.generator_speed_ref - 1.0).max(0.0);
        // Where the schedule had to plan for less than the target (a yawed rotor that must keep
        // its thrust to hold the position), the demand keeps that share of the available power
        // as the wind changes.
        let reserve = match self.schedule_share {
            Some(share) => {
                share
                    * available_power_share()
                    * available_power(
                        &self.data,
                        self.wind_filtered.unwrap_or(0.0).max(0.1),
                        self.rotor_ref(),
                    )
            }
            None => f64::INFINITY,
        };
        // The overspeed term acts on what the wind gives, so that it also lifts a demand held
        // at the thrust reserve; the power target and rated power still cap it.
        let demand = (available.min(reserve) * (1.0 + SPEED_POWER_GAIN * overspeed))
            .min(power)
            .min(p.rated_power * (1.0 - POWER_HEADROOM * (1 + 2 * p.command_delay) as f64))
            * speed_factor;
        self.power_demand = demand;
        let (torque_lo, torque_hi) = window(
            self.last.generator_torque,
            step(p.torque_rate_max),
            0.0,
            p.torque_max,
        );
        let torque_at = |speed: f64| {
            if demand.is_finite() {
                (demand / (eta * speed.max(p.generator_speed_min * 0.5)))
                    .clamp(torque_lo, torque_hi)
            } else {
                self.last.generator_torque.clamp(torque_lo, torque_hi)
            }
        };
        let mut tau = torque_at(wg);
        let mut moved = false;
        if let Some(rotor) = rotor.filter(|_| p.speed_guard) {
            // Over [t, t + T_s] the plant applies the previous command when it arrives one
            // sample late (`command_delay`), then the new one.
            let held = [self.last.pitch, self.last.yaw, self.last.generator_torque];
            let delayed = p.command_delay > 0;
            // The wind may move by `spread` before the command has acted: `GUARD_WIND_SIGMAS`
            // RMS one-sample changes, times sqrt(samples of prediction).
            let samples: f64 = if delayed { 2.0 } else { 1.0 };
            let sigma = self.wind_step_rms * samples.sqrt();
            let (spread, power_spread) = (GUARD_WIND_SIGMAS * sigma, POWER_WIND_SIGMAS * sigma);
            let at_wind = |dv: f64| RotorState {
                relative_wind: [rotor.relative_wind[0] + dv, rotor.relative_wind[1]],
                ..rotor
            };
            // The worst cases span the wind from the measurement less the spread to the highest
            // of the recent measurements plus the spread (after a one-sample dip the wind
            // returns). On the stall side the aerodynamic torque at a fixed pitch peaks inside
            // that range (Cp falls steeply with the tip-speed ratio), so it is sampled through,
            // not only at its ends.
            let now = self.recent_winds.back().copied().unwrap_or(0.0);
            let recent_hi = self.recent_winds.iter().fold(now, |hi, &v| hi.max(v));
            let (lo, hi) = (-spread, recent_hi - now + spread);
            let worst: Vec<RotorState> = (0..GUARD_WIND_POINTS)
                .map(|i| at_wind(lo + (hi - lo) * i as f64 / (GUARD_WIND_POINTS - 1) as f64))
                .collect();
            let nominal = at_wind(0.0);
            let power_winds = [at_wind(-power_spread), at_wind(power_spread)];
            // (nominal lowest, lowest, highest, highest for the torque, nominal) generator speed
            // when the new command has acted. The lowest is that of the new command followed by
            // the fastest recovery (the pitch back toward `pitch_max` at its rate limit for
            // `GUARD_RECOVERY` samples): a pitch deep in stall that only brakes the rotor after
            // the interval it was checked over must not be allowed.
            let end_speeds = |pitch: f64, tau: f64| {
                let new = [pitch, yaw, tau];
                let mut segments = Vec::with_capacity(2 + GUARD_RECOVERY);
                if delayed {
                    segments.push(held);
                }
                segments.push(new);
                let first = segments.len();
                for k in 1..=GUARD_RECOVERY {
                    let recovering = (pitch + k as f64 * p.pitch_rate_max * ts).min(p.pitch_max);
                    segments.push([recovering, yaw, tau]);
                }
                let (end_nominal, low_nominal) = self.predict_speeds(&nominal, &segments, first);
                let (mut high, mut low) = (end_nominal, low_nominal);
                for r in &worst {
                    let (end, lowest) = self.predict_speeds(r, &segments, first);
                    high = high.max(end);
                    low = low.min(lowest);
                }
                let power_high = power_winds.iter().fold(high, |h, r| {
                    h.max(self.predict_generator_speed(r, &segments[..first]))
                });
                (low_nominal, low, high, power_high, end_nominal)
            };
            type Speeds = (f64, f64, f64, f64, f64);
            // The nominal speed stays in the band the MPC plans in, the worst case inside the
            // range less a small margin.
            let band = [
                p.generator_speed_min * (1.0 + p.speed_margin),
                p.generator_speed_max * (1.0 - p.speed_margin),
            ];
            let hard = [
                p.generator_speed_min * (1.0 + GUARD_HARD_MARGIN),
                p.generator_speed_max * (1.0 - GUARD_HARD_MARGIN),
            ];
            let too_fast = |(_, _, high, _, nominal): Speeds| nominal > band[1] || high > hard[1];
            let too_slow = |(nominal, low, _, _, _): Speeds| nominal < band[0] || low < hard[0];
            // Power sampled when the torque has acted is at most the demand in the worst case.
            let torque_for = |pitch: f64, mut tau: f64| {
                // `tau w_end(tau) = P / eta_g`: a fixed point (w_end changes by under 0.1 %
                // of the torque's change), three iterations reach it to 1e-9.
                for _ in 0..TORQUE_ITERATIONS {
                    // Not above the torque for the speed now: a decelerating rotor must not
                    // be braked harder by the generator than the power needs.
                    tau = torque_at(end_speeds(pitch, tau).3.max(wg));
                }
                tau
            };
            tau = torque_for(pitch, tau);
            let predicted = end_speeds(pitch, tau);
            // Aerodynamic torque rises with pitch on [-30, 0] deg (from stall toward feather),
            // so the end speeds are monotone in the pitch: bisect for the boundary.
            let bisect = |mut ok: f64, mut bad: f64, fails: &dyn Fn(Speeds) -> bool| {
                for _ in 0..GUARD_BISECTIONS {
                    let mid = 0.5 * (ok + bad);
                    if fails(end_speeds(mid, tau)) {
                        bad = mid
                    } else {
                        ok = mid
                    }
                }
                ok
            };
            let guarded = if too_fast(predicted) {
                if too_fast(end_speeds(pitch_lo, tau)) {
                    pitch_lo
                } else {
                    bisect(pitch_lo, pitch, &too_fast)
                }
            } else if too_slow(predicted) {
                let raised = if too_slow(end_speeds(pitch_hi, tau)) {
                    pitch_hi
                } else {
                    bisect(pitch_hi, pitch, &too_slow)
                };
                // An overspeed is the worse of the two: the pitch is raised only as far as the
                // high side allows.
                if too_fast(end_speeds(raised, tau)) {
                    bisect(pitch, raised, &too_fast)
                } else {
                    raised
                }
            } else {
                pitch
            };
            if guarded != pitch {
                moved = true;
                pitch = guarded;
                tau = torque_for(pitch, tau);
            }
        }
        if moved {
            self.guard_samples += 1;
        }
        // What the plant holds over the coming interval, for the bias filter at the next sample.
        let first = if p.command_delay > 0 {
            [self.last.pitch, self.last.yaw, self.last.generator_torque]
        } else {
            [pitch, yaw, tau]
        };
        self.predicted_speed = rotor.map(|r| self.predict_generator_speed(&r, &[first]));
        self.last = Commands {
            pitch,
            generator_torque: tau,
            yaw,
        };
        self.last
    }
}

/// The commands reachable in one sample from `last` at rate `step` within `[min, max]`. A `last`
/// outside the limits (the new controller refuses such initial commands) moves toward them at
/// the rate limit and is then held at the nearer bound: the window is never empty.
fn window(last: f64, step: f64, min: f64, max: f64) -> (f64, f64) {
    let lo = (last - step).max(min);
    let hi = (last + step).min(max);
    if lo <= hi {
        (lo, hi)
    } else if last > max {
        (lo.min(max).max(min), lo.min(max).max(min))
    } else {
        (hi.max(min).min(max), hi.max(min).min(max))
    }
}

#[cfg(test)]
mod window_tests {
    use super::window;

    #[test]
    fn the_window_is_never_empty_and_stays_within_the_limits() {
        assert_eq!(window(0.5, 0.1, 0.0, 1.0), (0.4, 0.6));
        assert_eq!(window(0.95, 0.1, 0.0, 1.0), (0.85, 1.0));
        // From above the range (the fuzzer's torque 28093 N m against torque_max = 1 N m).
        assert_eq!(window(28_093.5, 10.0, 0.0, 1.0), (1.0, 1.0));
        assert_eq!(window(-5.0, 1.0, 0.0, 1.0), (0.0, 0.0));
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..10_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let f = |k: u64| ((x >> k) & 0xffff) as f64 / 100.0 - 300.0;
            let (last, step, a, b) = (f(0), f(16).abs(), f(32), f(48));
            let (min, max) = (a.min(b), a.max(b));
            let (lo, hi) = window(last, step, min, max);
            assert!(
                min <= lo && lo <= hi && hi <= max,
                "{last} {step} {min} {max}: {lo} {hi}"
            );
        }
    }
}
