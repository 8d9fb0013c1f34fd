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

use crate::{Episode, LayoutError, Objective, PatternSearch};
use std::collections::VecDeque;

/// What the farm controller reads from turbine `i` at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Platform position \[m].
    pub position: [f64; 2],
    /// Incident wind speed at the rotor [m/s].
    pub wind_speed: f64,
    /// Nacelle wind direction from the x axis, toward +y \[rad].
    pub wind_direction: f64,
}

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

/// Seconds between two dispatches of the demand from the measured capacities (scenario 2).
pub const DISPATCH_INTERVAL: f64 = 60.0;

/// Bounds of a model correction factor.
pub const CORRECTION_BOUNDS: [f64; 2] = [0.8, 1.2];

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

/// The layout an optimisation chose (see the module docs for the rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutChoice {
    /// The pattern search's layout: it predicts `min_gain` more than the others.
    Searched,
    /// The layout held now (its targets kept): the search's does not predict `min_gain` more,
    /// and the held one predicts `min_gain` more than the unyawed one (scenario 2: it still
    /// meets the demand and the unyawed one does not, or none meets it).
    Held,
    /// Every yaw zero: no yawed layout predicts `min_gain` more (scenario 2: the unyawed
    /// layout meets the demand), or the farm does not reposition.
    Unyawed,
}

impl LayoutChoice {
    /// Code of the farm controller FMU's `layout_choice` output.
    pub fn code(self) -> i32 {
        match self {
            LayoutChoice::Searched => 0,
            LayoutChoice::Held => 1,
            LayoutChoice::Unyawed => 2,
        }
    }
}

/// One re-optimisation, for logs and studies.
#[derive(Debug, Clone, PartialEq)]
pub struct Reoptimisation {
    /// Time of the decision \[s].
    pub time: f64,
    /// Estimated free-stream speed it optimised for [m/s].
    pub speed: f64,
    /// Estimated direction \[rad].
    pub direction: f64,
    /// The best yaws \[rad].
    pub yaw: Vec<f64>,
    /// The new targets \[m].
    pub targets: Vec<[f64; 2]>,
    /// Power targets \[W].
    pub power_targets: Vec<f64>,
    /// Episodes the search ran.
    pub episodes: usize,
    /// The search budget ran out before the mesh reached its tolerance.
    pub budget_hit: bool,
    /// The objective's value of the new layout (for scenario 1 the sum of rotor-normal winds
    /// \[m/s] or the power \[MW], positive; for scenario 2 its cost).
    pub cost: f64,
    /// Predicted power of the chosen layout over the unyawed one, as a share of the unyawed
    /// farm's: [`Objective::deliverable`] expected over the measured speed spread.
    pub predicted_gain: f64,
    /// Which layout the optimisation chose.
    pub choice: LayoutChoice,
    /// The model corrections `c_i` the choice and the dispatch used (1: none yet).
    pub correction: Vec<f64>,
    /// Transition stages (1: every platform moves at once; 0: no move, the layout held or
    /// refused).
    pub stages: usize,
    /// Why the layout was refused, if it was.
    pub refused: Option<String>,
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

    /// The mean estimate over the last `span` seconds of the window: speed and direction, or
    /// none before the first sample.
    pub fn estimate(&self, span: f64) -> Option<(f64, f64)> {
        let &(t_last, _, _) = self.window.back()?;
        let (mut s, mut d, mut n) = (0.0, 0.0, 0.0);
        for w in self
            .window
            .iter()
            .rev()
            .take_while(|w| w.0 >= t_last - span)
        {
            s += w.1;
            d += w.2;
            n += 1.0;
        }
        Some((s / n, d / n))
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
        let due = match self.basis {
            None => (t - first_time >= self.settings.optimise_window)
                .then(|| self.estimate(self.settings.optimise_window))
                .flatten(),
            Some((s0, d0)) => {
                let moved = (mean_direction - d0).abs() > self.settings.direction_trigger
                    || (mean_speed - s0).abs() > self.settings.speed_trigger;
                let rested = t - self.last_time >= self.settings.min_interval;
                let fired = self.settings.reoptimise && moved && rested;
                if !fired {
                    self.fired_at = None;
                }
                let waited = t - *self.fired_at.get_or_insert(t) >= self.settings.window;
                (fired && (self.steady() || waited))
                    .then(|| self.estimate(self.settings.optimise_window))
                    .flatten()
            }
        };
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

    fn reoptimise(
        &mut self,
        t: f64,
        speed: f64,
        direction: f64,
    ) -> Result<Reoptimisation, LayoutError> {
        let episode = self.episode_in(speed, direction);
        let n = self.yaw.len();
        let unyawed = episode.run(&vec![0.0; n])?;
        let (searched, episodes, budget_hit) = if self.settings.reposition {
            let bound = self.search.bound;
            let start: Vec<f64> = self.yaw.iter().map(|g| g.clamp(-bound, bound)).collect();
            let r = self.search.run(&episode, &self.objective, &start)?;
            (r.best, r.episodes, r.budget_hit)
        } else {
            (unyawed.clone(), 1, false)
        };
        if self.settings.calibrate {
            self.calibrate()?;
        }
        // The layout held now, in the new wind (none while unyawed).
        let held = if self.yaw.iter().any(|g| *g != 0.0) {
            Some(episode.run(&self.yaw)?)
        } else {
            None
        };
        // Each layout's expected deliverable power, scored once.
        let spread = self.speed_spread();
        let expected =
            |r: &crate::EpisodeResult| self.expected_deliverable(&episode, &r.yaw, spread);
        let base = expected(&unyawed)?;
        let e_searched = expected(&searched)?;
        let e_held = held.as_ref().map(&expected).transpose()?;
        let margin = 1.0 + self.settings.min_gain;
        // Scenario 1, and scenario 2 when no layout meets the demand: the most power, the least
        // move winning ties.
        let by_power = match e_held {
            Some(e_held) if e_held >= margin * base && e_searched < margin * e_held => {
                LayoutChoice::Held
            }
            _ if e_searched >= margin * base => LayoutChoice::Searched,
            _ => LayoutChoice::Unyawed,
        };
        let choice = if !self.settings.reposition {
            LayoutChoice::Unyawed
        } else if let Objective::PowerTracking { .. } = self.objective {
            let meets = |r: &crate::EpisodeResult| self.objective.meets_demand(&self.corrected(r));
            if meets(&unyawed) {
                LayoutChoice::Unyawed
            } else if held.as_ref().is_some_and(meets) {
                LayoutChoice::Held
            } else if meets(&searched)
                // A held layout falling short is left only for one predicting min_gain more:
                // the model that says one meets the demand and the other does not errs by more
                // than that.
                && e_held.is_none_or(|e_held| e_searched >= margin * e_held)
            {
                LayoutChoice::Searched
            } else {
                by_power
            }
        } else {
            by_power
        };
        let (best, e_best) = match choice {
            LayoutChoice::Searched => (searched, e_searched),
            LayoutChoice::Held => (
                held.expect("a held layout is yawed"),
                e_held.expect("a held layout is scored"),
            ),
            LayoutChoice::Unyawed => (unyawed, base),
        };
        let predicted_gain = if base > 0.0 { e_best / base - 1.0 } else { 0.0 };
        let cost = self.objective.cost(&best);
        self.basis = Some((speed, direction));
        self.last_time = t;
        let power_targets = self.objective.dispatch(&self.corrected(&best));
        let (targets, stages, refused) = if choice == LayoutChoice::Held {
            // The targets stay (an unfinished transition goes on); the power targets follow
            // the wind.
            self.power_targets = power_targets.clone();
            (self.goal.clone(), 0, None)
        } else {
            let targets = best.position.clone();
            match plan_transition(&self.goal, &targets, self.settings.min_spacing) {
                Ok(stages) => {
                    let count = stages.len();
                    self.yaw = best.yaw.clone();
                    self.power_targets = power_targets.clone();
                    self.goal = targets.clone();
                    self.pending = stages.into();
                    self.moving.clear();
                    self.start_next_stage();
                    (targets, count, None)
                }
                Err(why) => (targets, 0, Some(why)),
            }
        };
        Ok(Reoptimisation {
            time: t,
            speed,
            direction,
            yaw: best.yaw,
            targets,
            power_targets,
            episodes,
            budget_hit,
            cost: match self.objective {
                Objective::PowerTracking { .. } => cost,
                _ => -cost,
            },
            predicted_gain,
            choice,
            correction: self.correction.clone(),
            stages,
            refused,
        })
    }

    /// The wind has stopped changing: the mean estimate of the last `optimise_window` is within
    /// half the triggers of the one of the `optimise_window` before it (true while the window
    /// holds less than both).
    fn steady(&self) -> bool {
        let span = self.settings.optimise_window;
        let Some(&(t_last, _, _)) = self.window.back() else {
            return true;
        };
        let mean = |a: f64, b: f64| {
            let (mut s, mut d, mut n) = (0.0, 0.0, 0.0);
            for w in self.window.iter().filter(|w| w.0 > a && w.0 <= b) {
                s += w.1;
                d += w.2;
                n += 1.0;
            }
            (n > 0.0).then(|| (s / n, d / n))
        };
        if span <= 0.0
            || self
                .window
                .front()
                .is_none_or(|w| w.0 > t_last - 2.0 * span)
        {
            return true;
        }
        match (
            mean(t_last - span, t_last),
            mean(t_last - 2.0 * span, t_last - span),
        ) {
            (Some((s1, d1)), Some((s0, d0))) => {
                (d1 - d0).abs() <= 0.5 * self.settings.direction_trigger
                    && (s1 - s0).abs() <= 0.5 * self.settings.speed_trigger
            }
            _ => true,
        }
    }

    /// Standard deviation of the free-stream speed estimates over the trigger window [m/s]:
    /// the turbulence and the gusts a layout must hold through.
    fn speed_spread(&self) -> f64 {
        let n = self.window.len() as f64;
        if n < 2.0 {
            return 0.0;
        }
        let mean = self.window.iter().map(|w| w.1).sum::<f64>() / n;
        (self
            .window
            .iter()
            .map(|w| (w.1 - mean).powi(2))
            .sum::<f64>()
            / (n - 1.0))
            .sqrt()
    }

    /// The power the turbine controllers could deliver with `yaw` [W], expected over free-stream
    /// speeds spread by `spread` about the estimate: three-point Gauss-Hermite quadrature
    /// (`V +- sqrt(3) sigma`, weights 1/6, 2/3, 1/6). Near rated the capped power is not a
    /// smooth function of the mean wind: a waked rotor just above rated at the mean spends
    /// the lulls below it.
    fn expected_deliverable(
        &self,
        episode: &Episode,
        yaw: &[f64],
        spread: f64,
    ) -> Result<f64, LayoutError> {
        if spread <= 0.0 {
            return Ok(self
                .objective
                .deliverable(&self.corrected(&episode.run(yaw)?)));
        }
        let mut total = 0.0;
        for (offset, weight) in [
            (-3f64.sqrt(), 1.0 / 6.0),
            (0.0, 2.0 / 3.0),
            (3f64.sqrt(), 1.0 / 6.0),
        ] {
            let mut e = episode.clone();
            e.wind = (episode.wind + offset * spread).clamp(3.0, 40.0);
            total += weight * self.objective.deliverable(&self.corrected(&e.run(yaw)?));
        }
        Ok(total)
    }

    /// The controller's farm in an estimated wind (clamped to the model's range).
    fn episode_in(&self, speed: f64, direction: f64) -> Episode {
        let mut episode = self.episode.clone();
        episode.wind = speed.clamp(3.0, 40.0);
        episode.direction = direction.clamp(-0.5, 0.5);
        episode
    }

    /// An episode's result with the model corrections applied to its rotor winds.
    fn corrected(&self, r: &crate::EpisodeResult) -> crate::EpisodeResult {
        let mut r = r.clone();
        for (i, c) in self.correction.iter().enumerate() {
            r.wind_normal[i] *= c;
            r.wind_speed[i] *= c;
        }
        r
    }

    /// Updates the model corrections from the trigger window, if every platform stood at its
    /// target throughout it and it spans at least `optimise_window`: the measured mean incident
    /// speed of each rotor over the model's, for the held yaws in the window's mean wind.
    fn calibrate(&mut self) -> Result<bool, LayoutError> {
        let (Some(&first), Some(&last)) = (self.window.front(), self.window.back()) else {
            return Ok(false);
        };
        if last.0 - first.0 < self.settings.optimise_window.max(1.0)
            || !self.rotors.iter().all(|r| r.1)
        {
            return Ok(false);
        }
        let Some((speed, direction)) = self.estimate(self.settings.window) else {
            return Ok(false);
        };
        let episode = self.episode_in(speed, direction);
        let model = episode.run(&self.yaw)?;
        let k = self.rotors.len() as f64;
        for (i, c) in self.correction.iter_mut().enumerate() {
            let measured = self.rotors.iter().map(|r| r.0[i]).sum::<f64>() / k;
            if model.wind_speed[i] > 0.0 {
                *c = (measured / model.wind_speed[i])
                    .clamp(CORRECTION_BOUNDS[0], CORRECTION_BOUNDS[1]);
            }
        }
        self.calibrated_at = last.0;
        Ok(true)
    }

    /// Scenario 2, between optimisations: the demand split in proportion to the capacities the
    /// rotors show, once every platform has stood at its target for `optimise_window`. A
    /// rotor's capacity is [`crate::objective::PowerModel::available`] at its measured mean
    /// incident speed of that span times the model's rotor-normal share for the held layout.
    /// Capacities from the model alone leave a rotor it overrates short of its share while
    /// the others hold back.
    fn measured_dispatch(&mut self, t: f64) -> Result<(), LayoutError> {
        let Objective::PowerTracking { demand, power } = self.objective else {
            return Ok(());
        };
        let span = self.settings.optimise_window.max(1.0);
        let Some(&(t_last, _, _)) = self.window.back() else {
            return Ok(());
        };
        if self.window.front().is_none_or(|w| w.0 > t_last - span) {
            return Ok(());
        }
        let recent: Vec<&(Vec<f64>, bool)> = self
            .window
            .iter()
            .zip(&self.rotors)
            .filter(|(w, _)| w.0 > t_last - span)
            .map(|(_, r)| r)
            .collect();
        if recent.is_empty() || !recent.iter().all(|r| r.1) {
            return Ok(());
        }
        let Some((speed, direction)) = self.estimate(span) else {
            return Ok(());
        };
        let episode = self.episode_in(speed, direction);
        let held = episode.run(&self.yaw)?;
        let k = recent.len() as f64;
        let capacity: Vec<f64> = (0..self.yaw.len())
            .map(|i| {
                let measured = recent.iter().map(|r| r.0[i]).sum::<f64>() / k;
                let normal = if held.wind_speed[i] > 0.0 {
                    held.wind_normal[i] / held.wind_speed[i]
                } else {
                    1.0
                };
                power.available(measured * normal)
            })
            .collect();
        let total: f64 = capacity.iter().sum();
        if total > 0.0 {
            self.power_targets = capacity.iter().map(|c| c * demand / total).collect();
        }
        self.dispatched_at = t;
        Ok(())
    }

    /// The model corrections now (1 until the first calibration).
    pub fn correction(&self) -> &[f64] {
        &self.correction
    }

    /// Power targets of the unyawed layout for a first estimate, until the first optimisation.
    fn provisional_dispatch(&mut self, speed: f64, direction: f64) -> Result<(), LayoutError> {
        let episode = self.episode_in(speed, direction);
        let unyawed = episode.run(&vec![0.0; self.yaw.len()])?;
        self.power_targets = self.objective.dispatch(&unyawed);
        Ok(())
    }

    fn start_next_stage(&mut self) {
        if let Some(stage) = self.pending.pop_front() {
            for &i in &stage {
                self.targets[i] = self.goal[i];
            }
            self.moving = stage;
        }
    }

    fn advance_transition(&mut self, measurements: &[Measurement]) {
        if self.pending.is_empty() {
            return;
        }
        let arrived = self.moving.iter().all(|&i| {
            let p = measurements[i].position;
            let g = self.goal[i];
            (p[0] - g[0]).hypot(p[1] - g[1]) <= self.settings.arrival_tolerance
        });
        if arrived {
            self.start_next_stage();
        }
    }
}

/// Free-stream speed and direction from one sample of measurements (see the module docs).
pub fn free_stream(measurements: &[Measurement], free_share: f64) -> (f64, f64) {
    let fastest = measurements
        .iter()
        .map(|m| m.wind_speed)
        .fold(0.0, f64::max);
    let (mut s, mut d, mut k) = (0.0, 0.0, 0.0);
    for m in measurements {
        if m.wind_speed >= free_share * fastest {
            s += m.wind_speed;
            d += m.wind_direction;
            k += 1.0;
        }
    }
    (s / k, d / k)
}

/// Least distance between segments `a0-a1` and `b0-b1` \[m].
pub fn segment_distance(a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]) -> f64 {
    let sub = |p: [f64; 2], q: [f64; 2]| [p[0] - q[0], p[1] - q[1]];
    let cross = |p: [f64; 2], q: [f64; 2]| p[0] * q[1] - p[1] * q[0];
    let (da, db) = (sub(a1, a0), sub(b1, b0));
    // Proper intersection: the endpoints of each lie on opposite sides of the other.
    let side = |o: [f64; 2], d: [f64; 2], p: [f64; 2]| cross(d, sub(p, o));
    let (s1, s2) = (side(a0, da, b0), side(a0, da, b1));
    let (s3, s4) = (side(b0, db, a0), side(b0, db, a1));
    if s1 * s2 < 0.0 && s3 * s4 < 0.0 {
        return 0.0;
    }
    let point = |p: [f64; 2], o: [f64; 2], d: [f64; 2]| {
        let l2 = d[0] * d[0] + d[1] * d[1];
        let f = if l2 > 0.0 {
            ((p[0] - o[0]) * d[0] + (p[1] - o[1]) * d[1]) / l2
        } else {
            0.0
        }
        .clamp(0.0, 1.0);
        let c = [o[0] + f * d[0], o[1] + f * d[1]];
        (p[0] - c[0]).hypot(p[1] - c[1])
    };
    point(a0, b0, db)
        .min(point(a1, b0, db))
        .min(point(b0, a0, da))
        .min(point(b1, a0, da))
}

/// Stages that move every platform from `from` to `to` keeping `min_spacing`: platforms in one
/// stage move together (their straight paths keep the spacing whatever their pace), and the
/// others stand at their start (later stages) or their end (earlier stages).
///
/// # Errors
/// A platform that no stage can take: the error names it and the one in its way.
pub fn plan_transition(
    from: &[[f64; 2]],
    to: &[[f64; 2]],
    min_spacing: f64,
) -> Result<Vec<Vec<usize>>, String> {
    let n = from.len();
    let moves: Vec<usize> = (0..n).filter(|&i| from[i] != to[i]).collect();
    // Path i against platform j standing at p.
    let clear_of_point =
        |i: usize, p: [f64; 2]| segment_distance(from[i], to[i], p, p) >= min_spacing;
    let mut stages: Vec<Vec<usize>> = Vec::new();
    // Stage index of each platform (None: not moving or not placed yet).
    let mut stage_of: Vec<Option<usize>> = vec![None; n];
    for &i in &moves {
        let mut placed = false;
        'stages: for k in 0..=stages.len() {
            for j in 0..n {
                if j == i {
                    continue;
                }
                let ok = match stage_of[j] {
                    Some(sj) if sj == k => {
                        segment_distance(from[i], to[i], from[j], to[j]) >= min_spacing
                    }
                    // j moves earlier: it stands at its end while i moves.
                    Some(sj) if sj < k => clear_of_point(i, to[j]),
                    // j moves later: it stands at its start.
                    Some(_) => clear_of_point(i, from[j]),
                    // j moves but is not placed yet: checked against i when it is.
                    None if moves.contains(&j) => true,
                    // j does not move.
                    None => clear_of_point(i, from[j]),
                };
                if !ok {
                    continue 'stages;
                }
            }
            // i fits in stage k; the already placed platforms must stay clear of i too.
            let fits = (0..n).all(|j| match stage_of[j] {
                Some(sj) if sj < k => clear_of_point(j, from[i]),
                Some(sj) if sj > k => clear_of_point(j, to[i]),
                _ => true,
            });
            if !fits {
                continue;
            }
            if k == stages.len() {
                stages.push(Vec::new());
            }
            stages[k].push(i);
            stage_of[i] = Some(k);
            placed = true;
            break;
        }
        if !placed {
            let blocker = (0..n)
                .filter(|&j| j != i)
                .min_by(|&a, &b| {
                    let da = segment_distance(from[i], to[i], from[a], to[a]);
                    let db = segment_distance(from[i], to[i], from[b], to[b]);
                    da.total_cmp(&db)
                })
                .map_or(0, |j| j + 1);
            return Err(format!(
                "turbine {}'s move from ({:.1}, {:.1}) to ({:.1}, {:.1}) m passes within {min_spacing} m of turbine {blocker} in every order; the old targets are kept",
                i + 1,
                from[i][0],
                from[i][1],
                to[i][0],
                to[i][1]
            ));
        }
    }
    if stages.is_empty() {
        stages.push(Vec::new());
    }
    Ok(stages)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Method;
    use plant_model::{FarmParams, Layout};

    /// A scenario-2 controller of the 1x3 (steady method, one thread) for `demand` \[W].
    fn tracking_controller(demand: f64, settings: RealtimeSettings) -> RealtimeFarmController {
        let mut episode = Episode::paper(Layout::paper_1x3(), FarmParams::default());
        episode.method = Method::Steady;
        let search = PatternSearch {
            threads: 1,
            ..PatternSearch::default()
        };
        let objective = Objective::PowerTracking {
            demand,
            power: crate::objective::PowerModel::default(),
        };
        RealtimeFarmController::new(episode, search, objective, settings).unwrap()
    }

    fn controller(reoptimise: bool) -> RealtimeFarmController {
        let mut episode = Episode::paper(Layout::paper_1x3(), FarmParams::default());
        episode.method = Method::Steady;
        let search = PatternSearch {
            threads: 1,
            ..PatternSearch::default()
        };
        let settings = RealtimeSettings {
            reoptimise,
            ..RealtimeSettings::default()
        };
        RealtimeFarmController::new(episode, search, Objective::MaxWind, settings).unwrap()
    }

    /// Measurements of a 1x3 row in a free stream of `speed` from `direction`: the first
    /// turbine unwaked, the others slower.
    fn row(speed: f64, direction: f64, targets: &[[f64; 2]]) -> Vec<Measurement> {
        targets
            .iter()
            .enumerate()
            .map(|(i, p)| Measurement {
                position: *p,
                wind_speed: speed * if i == 0 { 1.0 } else { 0.85 },
                wind_direction: direction,
            })
            .collect()
    }

    #[test]
    fn segments() {
        let d = segment_distance([0.0, 0.0], [10.0, 0.0], [5.0, 3.0], [5.0, 8.0]);
        assert!((d - 3.0).abs() < 1e-12);
        assert_eq!(
            segment_distance([0.0, 0.0], [10.0, 0.0], [5.0, -1.0], [5.0, 1.0]),
            0.0
        );
        let d = segment_distance([0.0, 0.0], [0.0, 0.0], [3.0, 4.0], [3.0, 4.0]);
        assert!((d - 5.0).abs() < 1e-12);
        // Parallel, overlapping in x.
        let d = segment_distance([0.0, 0.0], [10.0, 0.0], [2.0, 2.0], [12.0, 2.0]);
        assert!((d - 2.0).abs() < 1e-12);
    }

    #[test]
    fn crossing_paths_are_staged_and_impossible_ones_refused() {
        // Two platforms swapping sides 300 m apart would cross: staged one after the other
        // cannot help either (each would pass through the other's spot), so refused.
        let from = [[0.0, -150.0], [0.0, 150.0]];
        let to = [[0.0, 150.0], [0.0, -150.0]];
        let e = plan_transition(&from, &to, 100.0).unwrap_err();
        assert!(e.contains("turbine 1") && e.contains("turbine 2"), "{e}");
        // Platform 2 moving into where platform 1 was, while 1 moves away: 1 first.
        let from = [[0.0, 0.0], [0.0, 200.0]];
        let to = [[0.0, -200.0], [0.0, 20.0]];
        let stages = plan_transition(&from, &to, 100.0).unwrap();
        assert_eq!(stages, vec![vec![0], vec![1]]);
        // Far apart: one stage.
        let from = [[0.0, 0.0], [882.0, 0.0], [1764.0, 0.0]];
        let to = [[10.0, 40.0], [890.0, -60.0], [1770.0, 30.0]];
        assert_eq!(
            plan_transition(&from, &to, 252.0).unwrap(),
            vec![vec![0, 1, 2]]
        );
    }

    proptest::proptest! {
        /// Every stage of a plan keeps the spacing, whatever the pace of each platform.
        #[test]
        fn plans_keep_the_spacing(
            moves in proptest::collection::vec((-300.0f64..300.0, -300.0f64..300.0), 4),
        ) {
            let from = [[0.0, 0.0], [400.0, 0.0], [0.0, 400.0], [400.0, 400.0]];
            let to: Vec<[f64; 2]> =
                from.iter().zip(&moves).map(|(f, m)| [f[0] + m.0, f[1] + m.1]).collect();
            let spacing = 150.0;
            if let Ok(stages) = plan_transition(&from, &to, spacing) {
                let mut stage_of = [usize::MAX; 4];
                for (k, s) in stages.iter().enumerate() {
                    for &i in s { stage_of[i] = k; }
                }
                for k in 0..stages.len() {
                    for i in 0..4 {
                        for j in 0..4 {
                            if i == j { continue; }
                            // Where each is during stage k: a path, its start or its end.
                            let seg = |p: usize| -> ([f64; 2], [f64; 2]) {
                                if stage_of[p] == usize::MAX { (from[p], from[p]) }
                                else if stage_of[p] == k { (from[p], to[p]) }
                                else if stage_of[p] < k { (to[p], to[p]) }
                                else { (from[p], from[p]) }
                            };
                            let (a0, a1) = seg(i);
                            let (b0, b1) = seg(j);
                            // Both standing: only the final/initial spacing, which is the
                            // layout's own; check pairs where one moves.
                            if a0 == a1 && b0 == b1 { continue; }
                            proptest::prop_assert!(segment_distance(a0, a1, b0, b1) >= spacing - 1e-9,
                                "stage {k}: {i} and {j}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_direction_step_moves_the_targets_and_noise_does_not() {
        // Below rated (10 m/s), where moving out of the wakes pays.
        let v = 10.0;
        let mut c = controller(true);
        // Start-up: the power targets are dispatched at the first sample, and the layout is
        // optimised once the estimates span the 2-min window, on their mean.
        assert!(c.step(0.0, &row(v, 0.0, c.targets())).unwrap().is_none());
        assert!(
            c.power_targets().iter().all(|p| *p > 1e6),
            "{:?}",
            c.power_targets()
        );
        let mut r0 = None;
        for k in 1..=120 {
            let noise: f64 = if k % 2 == 0 { 1.0 } else { -1.0 };
            let m = row(v, noise.to_radians(), c.targets());
            r0 = c.step(k as f64, &m).unwrap();
            assert_eq!(r0.is_some(), k == 120, "t = {k} s");
        }
        let r0 = r0.unwrap();
        assert_eq!(r0.stages, 1);
        assert_eq!(
            r0.choice,
            LayoutChoice::Searched,
            "predicted gain {}",
            r0.predicted_gain
        );
        assert!(
            r0.direction.abs() < 0.02f64.to_radians(),
            "{}",
            r0.direction
        );
        let first = c.targets().to_vec();
        let mut t;
        // 20 minutes of noise below the trigger (+-1 deg, +-0.5 m/s): no re-optimisation.
        for k in 121..=1320 {
            t = k as f64;
            let noise = ((k * 7919) % 200) as f64 / 100.0 - 1.0;
            let m = row(v + 0.5 * noise, noise.to_radians(), c.targets());
            assert!(c.step(t, &m).unwrap().is_none(), "t = {t}");
        }
        assert_eq!(c.targets(), &first[..]);
        // The wind turns to 8 deg: once the 10-min mean has moved by 2 deg, the layout is
        // re-optimised for the window's mean.
        let mut fired = None;
        for k in 1321..=2520 {
            t = k as f64;
            if let Some(r) = c.step(t, &row(v, 8f64.to_radians(), c.targets())).unwrap() {
                fired = Some(r);
                break;
            }
        }
        let r = fired.expect("a re-optimisation after the turn");
        // The trigger fires about 150 s after the step; the layout comes once the last 2 min
        // agree with the 2 min before (the wind has stopped turning): 4 min after the step.
        assert!(
            r.time >= 1320.0 + 240.0 - 15.0 && r.time < 1600.0,
            "{}",
            r.time
        );
        // It optimised for the wind of the last 2 minutes, 8 deg, not the lagging 10-min mean.
        assert!(
            (r.direction - 8f64.to_radians()).abs() < 1e-12,
            "{}",
            r.direction
        );
        assert!(r.refused.is_none() && r.stages == 1);
        let moved = (0..3)
            .map(|i| (c.targets()[i][0] - first[i][0]).hypot(c.targets()[i][1] - first[i][1]))
            .fold(0.0, f64::max);
        assert!(moved > 5.0, "{moved} m");
        // The right way: in the turned wind the new layout beats the old one (steady farm, the
        // objective the controller optimises).
        let mut turned = c.episode.clone();
        turned.direction = 8f64.to_radians();
        turned.wind = v;
        let cost = |yaw: &[f64]| Objective::MaxWind.cost(&turned.run(yaw).unwrap());
        let (old, new) = (cost(&r0.yaw), cost(&r.yaw));
        assert!(
            new < old - 0.05,
            "sum of rotor-normal winds {} -> {}",
            -old,
            -new
        );
        // Within the next 5 minutes no second optimisation, even though the mean moves on.
        for k in 1..300 {
            let tk = r.time + k as f64;
            assert!(
                c.step(tk, &row(v, 8f64.to_radians(), c.targets()))
                    .unwrap()
                    .is_none()
            );
        }
    }

    /// Runs `c` for `seconds` of a steady wind after `t0`; returns the optimisations made.
    fn hold(
        c: &mut RealtimeFarmController,
        t0: f64,
        seconds: usize,
        speed: f64,
        direction: f64,
    ) -> Vec<Reoptimisation> {
        (0..seconds)
            .filter_map(|k| {
                let m = row(speed, direction, c.targets());
                c.step(t0 + k as f64, &m).unwrap()
            })
            .collect()
    }

    #[test]
    fn the_unyawed_layout_is_kept_where_the_predicted_gain_is_below_the_margin() {
        // At 14 m/s from 8 deg the turned wakes mostly miss the rotors and every rotor is
        // above rated: no layout predicts 1 % more power, so the targets return to the
        // unyawed equilibrium. (The rows' made-up downstream winds, 85 % of the free stream,
        // would correct the model, so calibration is off: this is the margin's test.)
        let mut c = controller(true);
        c.settings.calibrate = false;
        let r = hold(&mut c, 0.0, 121, 10.0, 0.0);
        assert!(r[0].choice == LayoutChoice::Searched && r[0].yaw.iter().any(|g| g.abs() > 0.05));
        let r = hold(&mut c, 121.0, 1500, 14.0, 8f64.to_radians());
        let last = r.last().expect("re-optimised after the turn");
        assert_eq!(
            last.choice,
            LayoutChoice::Unyawed,
            "predicted gain {}",
            last.predicted_gain
        );
        assert!(last.predicted_gain < 0.01);
        assert!(c.yaw().iter().all(|g| *g == 0.0));
        let unyawed = {
            let mut e = c.episode.clone();
            e.wind = last.speed;
            e.direction = last.direction;
            e.run(&[0.0; 3]).unwrap().position
        };
        assert_eq!(c.targets(), &unyawed[..]);
        // With no margin the search's layout is taken even for a gain below 1 %.
        let mut eager = controller(true);
        eager.settings.min_gain = 0.0;
        let r = hold(&mut eager, 0.0, 121, 14.0, 8f64.to_radians());
        assert!(
            r[0].choice == LayoutChoice::Searched || r[0].predicted_gain <= 0.0,
            "{:?}",
            r[0]
        );
    }

    #[test]
    fn demand_met_unyawed_keeps_the_unyawed_layout_and_the_static_farm_never_yaws() {
        let tracking = |demand: f64, reposition: bool| {
            tracking_controller(
                demand,
                RealtimeSettings {
                    reposition,
                    ..RealtimeSettings::default()
                },
            )
        };
        // 6 MW from a 1x3 row in 14 m/s: met unyawed.
        let mut c = tracking(6e6, true);
        let r = hold(&mut c, 0.0, 121, 14.0, 0.0);
        assert!(r[0].choice == LayoutChoice::Unyawed && c.yaw().iter().all(|g| *g == 0.0));
        let sum: f64 = c.power_targets().iter().sum();
        assert!((sum - 6e6).abs() < 1.0, "{sum}");
        // 13 MW at 11 m/s needs the platforms out of the wakes ...
        let mut c = tracking(13e6, true);
        let r = hold(&mut c, 0.0, 121, 11.0, 0.0);
        assert_eq!(r[0].choice, LayoutChoice::Searched, "{:?}", r[0]);
        // ... which the static farm does not do: it stays unyawed at every optimisation.
        let mut c = tracking(13e6, false);
        let mut r = hold(&mut c, 0.0, 121, 11.0, 0.0);
        r.extend(hold(&mut c, 121.0, 1500, 10.0, 8f64.to_radians()));
        assert!(
            r.len() >= 2
                && r.iter()
                    .all(|x| x.choice == LayoutChoice::Unyawed && x.episodes == 1)
        );
        assert!(c.yaw().iter().all(|g| *g == 0.0));
    }

    #[test]
    fn a_layout_that_predicts_no_more_than_the_margin_over_the_held_one_is_not_taken() {
        // Optimised at 10 m/s, then the wind slows to 8.5 m/s: the held layout still beats
        // the unyawed one, and a new search's layout must beat the held one by min_gain.
        let run = |min_gain: f64| {
            let mut c = controller(true);
            c.settings.min_gain = min_gain;
            let first = hold(&mut c, 0.0, 121, 10.0, 0.0);
            let before = c.targets().to_vec();
            let r = hold(&mut c, 121.0, 1500, 8.5, 0.0);
            (
                c,
                first,
                before,
                r.last().cloned().expect("re-optimised after the slow-down"),
            )
        };
        let (c, first, before, last) = run(0.01);
        assert_eq!(last.choice, LayoutChoice::Held, "{last:?}");
        // The held targets stay put, no transition; the layout is the first optimisation's.
        assert_eq!(c.targets(), &before[..]);
        assert_eq!(last.stages, 0);
        assert_eq!(c.yaw(), &first[0].yaw[..]);
        // It still predicts more than min_gain over the unyawed layout at 8.5 m/s.
        assert!(last.predicted_gain > 0.01, "{}", last.predicted_gain);
        // With a 50 % margin no yawed layout is ever taken.
        let (c, first, _, last) = run(0.5);
        assert_eq!(first[0].choice, LayoutChoice::Unyawed);
        assert_eq!(last.choice, LayoutChoice::Unyawed);
        assert!(c.yaw().iter().all(|g| *g == 0.0));
    }

    /// Measurements of the 1x3 with every platform at its target (offset by `dx` in x), the
    /// first rotor at 10 m/s and rotor `i` at `downstream(i)`.
    fn at_targets(
        c: &RealtimeFarmController,
        dx: f64,
        downstream: impl Fn(usize) -> f64,
    ) -> Vec<Measurement> {
        (0..3)
            .map(|i| Measurement {
                position: [c.targets()[i][0] + dx, c.targets()[i][1]],
                wind_speed: if i == 0 { 10.0 } else { downstream(i) },
                wind_direction: 0.0,
            })
            .collect()
    }

    #[test]
    fn the_model_is_corrected_by_the_measured_rotor_winds() {
        // The rotors downstream measure 20 % less than the steady model says, the free one what
        // it says: the corrections are those ratios, and without calibration they stay 1.
        let mut e = Episode::paper(Layout::paper_1x3(), FarmParams::default());
        e.method = Method::Steady;
        e.wind = 10.0;
        let model = e.run(&[0.0; 3]).unwrap().wind_speed;
        for calibrate in [true, false] {
            let mut c = controller(true);
            c.settings.calibrate = calibrate;
            let mut last = None;
            for k in 0..=120 {
                let m = at_targets(&c, 0.0, |i| 0.8 * model[i]);
                last = c.step(k as f64, &m).unwrap().or(last);
            }
            let r = last.expect("the start-up optimisation");
            if calibrate {
                assert!((r.correction[0] - 1.0).abs() < 1e-9, "{:?}", r.correction);
                for i in 1..3 {
                    assert!((r.correction[i] - 0.8).abs() < 1e-9, "{:?}", r.correction);
                }
            } else {
                assert_eq!(r.correction, vec![1.0; 3]);
            }
        }
        // Between optimisations the corrections are renewed once per window: the rotors now
        // measure 90 % of the model for the layout held.
        let mut c = controller(true);
        let mut first = None;
        for k in 0..=120 {
            let m = at_targets(&c, 0.0, |i| 0.8 * model[i]);
            first = c.step(k as f64, &m).unwrap().or(first);
        }
        let held = e.run(c.yaw()).unwrap().wind_speed;
        for k in 121..=800 {
            let m = at_targets(&c, 0.0, |i| 0.9 * held[i]);
            assert!(c.step(k as f64, &m).unwrap().is_none());
        }
        assert_eq!(c.history().len(), 1);
        // (The window's first sample is still the old 80 %.)
        for i in 1..3 {
            assert!(
                (c.correction()[i] - 0.9).abs() < 1e-3,
                "{:?}",
                c.correction()
            );
        }
        // Platforms that have not reached their targets do not calibrate.
        let mut c = controller(true);
        let mut last = None;
        for k in 0..=120 {
            let m = at_targets(&c, 50.0, |i| 0.8 * model[i]);
            last = c.step(k as f64, &m).unwrap().or(last);
        }
        assert_eq!(last.unwrap().correction, vec![1.0; 3]);
    }

    #[test]
    fn between_optimisations_the_demand_follows_the_measured_capacities() {
        let power = crate::objective::PowerModel::default();
        // Without calibration the optimisation's dispatch is the model's own.
        let settings = RealtimeSettings {
            calibrate: false,
            ..RealtimeSettings::default()
        };
        let mut c = tracking_controller(8e6, settings);
        let speeds = [11.0, 9.5, 8.0];
        let mut first = None;
        for k in 0..=300 {
            let m: Vec<Measurement> = (0..3)
                .map(|i| Measurement {
                    position: c.targets()[i],
                    wind_speed: speeds[i],
                    wind_direction: 0.0,
                })
                .collect();
            first = c.step(k as f64, &m).unwrap().or(first);
        }
        let first = first.expect("the start-up optimisation");
        assert_eq!(c.history().len(), 1);
        let p = c.power_targets();
        assert!((p.iter().sum::<f64>() - 8e6).abs() < 1.0, "{p:?}");
        // Each share follows its rotor's measured capacity (the unyawed ones: the winds'
        // cubes below rated), not the model's first dispatch.
        assert_ne!(p, &first.power_targets[..]);
        let cap = |v: f64| power.available(v);
        if c.yaw().iter().all(|g| *g == 0.0) {
            for i in 1..3 {
                let want = p[0] * cap(speeds[i]) / cap(speeds[0]);
                assert!((p[i] - want).abs() < 1.0, "{p:?}");
            }
        }
        assert!(p[0] > p[1] && p[1] > p[2], "{p:?}");
    }

    #[test]
    fn the_one_shot_controller_optimises_once() {
        let mut c = controller(false);
        assert_eq!(hold(&mut c, 0.0, 121, 10.0, 0.0).len(), 1);
        for k in 121..1500 {
            let m = row(12.0, 8f64.to_radians(), c.targets());
            assert!(c.step(k as f64, &m).unwrap().is_none());
        }
        assert_eq!(c.history().len(), 1);
    }

    #[test]
    fn bad_measurements_are_named() {
        let mut c = controller(true);
        let mut m = row(14.0, 0.0, c.targets());
        m[1].wind_speed = f64::NAN;
        let e = c.step(0.0, &m).unwrap_err().to_string();
        assert!(e.contains("turbine 2"), "{e}");
        let e = c.step(0.0, &m[..2]).unwrap_err().to_string();
        assert!(e.contains("2 measurements for 3 turbines"), "{e}");
    }
}
