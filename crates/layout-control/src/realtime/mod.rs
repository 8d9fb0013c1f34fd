//! The wind farm controller in the loop: it estimates the free stream from what the turbines
//! measure, re-optimises the layout when the wind has changed, and moves the targets without
//! letting platforms cross.
//!
//! * Estimate, at every sample: the free-stream speed is the mean incident speed of the
//!   turbines within `free_share` of the fastest, which are the unwaked ones. The direction is the
//!   mean of their nacelle directions. The controller does not read the plant's parameters.
//! * Trigger: the mean of the estimates over the last `window` (10 min) has moved from the wind
//!   of the last optimisation by more than `direction_trigger` (2 deg) or `speed_trigger`
//!   (1 m/s), and the last optimisation is at least `min_interval` (5 min) old. The layout is
//!   then optimised for the mean of the last `optimise_window` (2 min), the wind now, once
//!   that mean is within half the triggers of the 2 min before it (the wind has stopped
//!   turning; at most `window` after the trigger fired, for a turn that goes on). The
//!   first optimisation comes once the estimates span `optimise_window`, on their mean: one
//!   sample's nacelle directions scatter by degrees in turbulence. Until then the layout is
//!   the unyawed one, with the power targets dispatched for the first sample's estimate.
//! * Re-optimisation: the pattern search of [`crate::search`] over the yaws. It uses the
//!   estimated wind, by default with the steady method, and starts warm from the current yaws.
//!   The new targets are the equilibrium positions of the best yaws. The power targets are
//!   the objective's dispatch.
//! * The least move wins ties ([`LayoutChoice`]). Each layout is scored by the power the
//!   turbine controllers could deliver with it ([`Objective::deliverable`]), expected over the
//!   spread of the measured free-stream speed (three-point quadrature). A yawed layout must
//!   beat the unyawed one by `min_gain` (1 %), the size of the steady model's error in the
//!   closed loop, and a new layout must beat the one held now by as much. So the farm returns
//!   to the unyawed layout where the turned wakes miss the rotors, and keeps its layout when
//!   another predicts no more than the model's error. In scenario 2 the unyawed layout is
//!   taken if it meets the demand with its headroom, else the held one if it does, else the
//!   search's if it does and predicts `min_gain` more than the held one; otherwise the farm
//!   makes what it can, chosen as in scenario 1.
//! * Calibration: at each re-optimisation after a window in which every platform stood at its
//!   target, turbine `i`'s predicted rotor winds are scaled by `c_i`, its measured mean
//!   incident speed over the model's for the held layout in the window's mean wind (in
//!   [0.8, 1.2]). The scores, the demand's check and the dispatch use the corrected winds; the
//!   search does not. Between optimisations the corrections are renewed once per window with
//!   the platforms still.
//! * Dispatch: scenario 1 asks every turbine for rated power. Scenario 2 splits the demand in
//!   proportion to the capacities: at an optimisation the corrected model's, and between
//!   optimisations, every minute with the platforms at their targets, the capacities the
//!   rotors show (their measured winds). The steady model and the closed loop disagree most on the waked rotors
//!   (curtailed rotors upstream, turned wakes): by 0.6-1.4 m/s at 11 m/s after an 8-deg turn.
//! * Transition: each platform travels about a straight line from its current target to its
//!   new one, at its own pace. Two platforms whose paths, or a path and a standing platform,
//!   come closer than `min_spacing` do not move together: the moves are put in stages, and a
//!   stage starts when the previous one has arrived (every moving platform within
//!   `arrival_tolerance` of its target). A layout that no order of stages can reach is
//!   refused, and the old targets are kept.
//!
//! Deterministic: the estimates, the trigger and the search depend only on the inputs (the
//! search's result does not depend on its thread count).
//!
//! Files: `estimator.rs` (the measurements, the free-stream estimate and its spread),
//! `trigger.rs` (when an optimisation is due), `choice.rs` (the re-optimisation and the layout
//! choice), `correction.rs` (the model correction by the measured rotor winds), `dispatch.rs`
//! (the power targets), `transition.rs` (the staged moves that keep the platforms apart).

mod choice;
mod correction;
mod dispatch;
mod estimator;
#[cfg(test)]
mod tests;
mod transition;
mod trigger;

pub use choice::{LayoutChoice, Reoptimisation};
pub use correction::CORRECTION_BOUNDS;
pub use dispatch::DISPATCH_INTERVAL;
pub use estimator::{Measurement, free_stream};
pub use transition::{TransitionError, plan_transition, segment_distance};

use crate::{Episode, LayoutError, Objective, PatternSearch};
use std::collections::VecDeque;

/// Settings (defaults in [`Default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RealtimeSettings {
    /// Averaging window of the estimates the trigger compares \[s] (600).
    pub window: f64,
    /// Averaging window of the wind a re-optimisation is made for \[s] (120): shorter than
    /// `window`, so that the new layout is for the wind now rather than the 10-min mean,
    /// which lags a turn by half its length.
    pub optimise_window: f64,
    /// Direction change that triggers a re-optimisation \[rad] (2 deg).
    pub direction_trigger: f64,
    /// Speed change that triggers a re-optimisation [m/s] (1).
    pub speed_trigger: f64,
    /// Least time between optimisations \[s] (300).
    pub min_interval: f64,
    /// Turbines within this share of the fastest incident speed count as unwaked (0.98).
    pub free_share: f64,
    /// Least distance between two platforms during a transition \[m] (2 D = 252).
    pub min_spacing: f64,
    /// A moving platform has arrived within this distance of its target \[m] (10).
    pub arrival_tolerance: f64,
    /// Re-optimise at all (false: one optimisation at the start, the one-shot layout).
    pub reoptimise: bool,
    /// Move the platforms at all (false: the static farm; every optimisation keeps the
    /// unyawed layout and only dispatches the power targets for the wind).
    pub reposition: bool,
    /// Least predicted gain of a yawed layout over the unyawed one, as a share of the
    /// unyawed farm's power (0.01): below it the unyawed layout is kept, because the steady
    /// model's error in the closed loop is of that size (scenario 1). In scenario 2 the
    /// unyawed layout is kept whenever it meets the demand with its headroom.
    pub min_gain: f64,
    /// Correct the model by the measured rotor winds (true): at each re-optimisation after a
    /// window in which every platform stood at its target, turbine `i`'s predicted winds are
    /// scaled by `c_i` = its measured mean incident speed over the model's for the held layout
    /// in the window's mean wind (clamped to [0.8, 1.2]), in the layouts' scores, the
    /// demand's check and the dispatch.
    pub calibrate: bool,
}

impl Default for RealtimeSettings {
    fn default() -> Self {
        Self {
            window: 600.0,
            optimise_window: 120.0,
            direction_trigger: 2f64.to_radians(),
            speed_trigger: 1.0,
            min_interval: 300.0,
            free_share: 0.98,
            min_spacing: 2.0 * plant_model::RotorParams::default().diameter,
            arrival_tolerance: 10.0,
            reoptimise: true,
            reposition: true,
            min_gain: 0.01,
            calibrate: true,
        }
    }
}

impl RealtimeSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// The first value out of range, with its limits.
    pub fn validate(&self) -> Result<(), LayoutError> {
        let chk = |n: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(LayoutError::Parameter(format!(
                    "farm controller {n} = {v} outside [{lo}, {hi}]"
                )))
            }
        };
        chk("window", self.window, 1.0, 86_400.0)?;
        chk("optimise_window", self.optimise_window, 0.0, self.window)?;
        chk("direction_trigger", self.direction_trigger, 0.0, 0.5)?;
        chk("speed_trigger", self.speed_trigger, 0.0, 20.0)?;
        chk("min_interval", self.min_interval, 0.0, 86_400.0)?;
        chk("free_share", self.free_share, 0.5, 1.0)?;
        chk("min_spacing", self.min_spacing, 0.0, 1e4)?;
        chk("arrival_tolerance", self.arrival_tolerance, 0.01, 1e3)?;
        chk("min_gain", self.min_gain, 0.0, 1.0)?;
        Ok(())
    }
}

/// The farm controller's state.
#[derive(Debug, Clone)]
pub struct RealtimeFarmController {
    episode: Episode,
    search: PatternSearch,
    objective: Objective,
    settings: RealtimeSettings,
    window: VecDeque<(f64, f64, f64)>,
    /// Beside each sample of `window`: the rotors' incident speeds, and whether every platform
    /// stood at its final target.
    rotors: VecDeque<(Vec<f64>, bool)>,
    /// Model corrections per turbine (see [`RealtimeSettings::calibrate`]).
    correction: Vec<f64>,
    /// The wind of the last optimisation (speed, direction).
    basis: Option<(f64, f64)>,
    last_time: f64,
    yaw: Vec<f64>,
    /// Targets handed to the turbines now.
    targets: Vec<[f64; 2]>,
    power_targets: Vec<f64>,
    /// The transition: the final targets and the stages still to start.
    pending: VecDeque<Vec<usize>>,
    goal: Vec<[f64; 2]>,
    moving: Vec<usize>,
    history: Vec<Reoptimisation>,
    /// Time of the first sample.
    first_time: Option<f64>,
    /// When the trigger fired, while it waits for the wind to settle.
    fired_at: Option<f64>,
    /// Time of the last calibration.
    calibrated_at: f64,
    /// Time of the last dispatch from the measured capacities.
    dispatched_at: f64,
}

impl RealtimeFarmController {
    /// A controller for `episode`'s layout (its wind and direction are replaced by the
    /// estimates), searching with `search` for `objective`. The targets start at the neutral
    /// positions, with zero yaw.
    ///
    /// # Errors
    /// Invalid settings.
    pub fn new(
        episode: Episode,
        search: PatternSearch,
        objective: Objective,
        settings: RealtimeSettings,
    ) -> Result<Self, LayoutError> {
        settings.validate()?;
        search.validate()?;
        episode.validate()?;
        let n = episode.layout.len();
        let targets: Vec<[f64; 2]> = episode.layout.sites.iter().map(|s| s.neutral).collect();
        Ok(Self {
            episode,
            search,
            objective,
            settings,
            window: VecDeque::new(),
            rotors: VecDeque::new(),
            correction: vec![1.0; n],
            basis: None,
            last_time: f64::NEG_INFINITY,
            yaw: vec![0.0; n],
            goal: targets.clone(),
            targets,
            power_targets: vec![0.0; n],
            pending: VecDeque::new(),
            moving: Vec::new(),
            history: Vec::new(),
            first_time: None,
            fired_at: None,
            calibrated_at: f64::NEG_INFINITY,
            dispatched_at: f64::NEG_INFINITY,
        })
    }

    /// The targets the turbines should hold now \[m].
    pub fn targets(&self) -> &[[f64; 2]] {
        &self.targets
    }

    /// The power targets \[W].
    pub fn power_targets(&self) -> &[f64] {
        &self.power_targets
    }

    /// The yaws of the current layout \[rad].
    pub fn yaw(&self) -> &[f64] {
        &self.yaw
    }

    /// Transition stages not started yet (0 once every platform has its final target).
    pub fn pending_stages(&self) -> usize {
        self.pending.len()
    }

    /// Every optimisation so far.
    pub fn history(&self) -> &[Reoptimisation] {
        &self.history
    }

    /// Takes the measurements at time `t` \[s]; re-optimises when the trigger fires and
    /// advances the transition. Returns the re-optimisation made at this sample, if any.
    ///
    /// # Errors
    /// A measurement count that is not the layout's, non-finite or impossible values (named),
    /// or a search failure.
    pub fn step(
        &mut self,
        t: f64,
        measurements: &[Measurement],
    ) -> Result<Option<Reoptimisation>, LayoutError> {
        let n = self.episode.layout.len();
        if measurements.len() != n {
            return Err(LayoutError::Parameter(format!(
                "{} measurements for {n} turbines",
                measurements.len()
            )));
        }
        for (i, m) in measurements.iter().enumerate() {
            let ok = m.position.iter().all(|x| x.is_finite())
                && m.wind_speed.is_finite()
                && m.wind_speed >= 0.0
                && m.wind_direction.is_finite();
            if !ok {
                return Err(LayoutError::Parameter(format!(
                    "turbine {}: measurement {m:?} not finite (speed must be >= 0)",
                    i + 1
                )));
            }
        }
        if !t.is_finite() {
            return Err(LayoutError::Parameter(format!("time {t} s not finite")));
        }
        let (speed, direction) = free_stream(measurements, self.settings.free_share);
        self.advance_transition(measurements);
        let settled = self.pending.is_empty()
            && measurements.iter().zip(&self.goal).all(|(m, g)| {
                (m.position[0] - g[0]).hypot(m.position[1] - g[1])
                    <= self.settings.arrival_tolerance
            });
        self.window.push_back((t, speed, direction));
        self.rotors
            .push_back((measurements.iter().map(|m| m.wind_speed).collect(), settled));
        while let Some(&(t0, _, _)) = self.window.front() {
            if t0 < t - self.settings.window {
                self.window.pop_front();
                self.rotors.pop_front();
            } else {
                break;
            }
        }
        let Some((mean_speed, mean_direction)) = self.estimate(self.settings.window) else {
            return Ok(None);
        };
        let first_time = *self.first_time.get_or_insert(t);
        if t == first_time {
            self.provisional_dispatch(speed, direction)?;
        }
        let due = self.due(t, first_time, mean_speed, mean_direction);
        let Some((s, d)) = due else {
            // Between optimisations the corrections are renewed once per window in which the
            // platforms stood still, and the power targets dispatched again with them (not by
            // the one-shot controller, which holds what it started with).
            if self.settings.calibrate
                && self.settings.reoptimise
                && self.basis.is_some()
                && t - self.calibrated_at >= self.settings.window
            {
                self.calibrate()?;
            }
            if self.settings.reoptimise
                && self.basis.is_some()
                && t - self.dispatched_at >= DISPATCH_INTERVAL
            {
                self.measured_dispatch(t)?;
            }
            return Ok(None);
        };
        let r = self.reoptimise(t, s, d)?;
        self.history.push(r.clone());
        Ok(Some(r))
    }

    /// The controller's farm in an estimated wind (clamped to the model's range).
    fn episode_in(&self, speed: f64, direction: f64) -> Episode {
        let mut episode = self.episode.clone();
        episode.wind = speed.clamp(3.0, 40.0);
        episode.direction = direction.clamp(-0.5, 0.5);
        episode
    }
}
