//! The re-optimisation and the layout choice: the pattern search, the layouts' expected
//! deliverable power, and the rule that picks the searched, the held or the unyawed layout.

use super::{RealtimeFarmController, plan_transition};
use crate::{Episode, LayoutError, Objective};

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

impl RealtimeFarmController {
    pub(super) fn reoptimise(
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
                Err(why) => (targets, 0, Some(why.to_string())),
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

    /// The power the turbine controllers could deliver with `yaw` [W], expected over free-stream
    /// speeds spread by `spread` about the estimate: three-point Gauss-Hermite quadrature
    /// (`V +- sqrt(3) sigma`, weights 1/6, 2/3, 1/6). Near rated the capped power is not a
    /// smooth function of the mean wind: a waked rotor just above rated at the mean spends
    /// the lulls below it.
    pub(super) fn expected_deliverable(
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
}
