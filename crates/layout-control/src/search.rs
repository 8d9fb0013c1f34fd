//! Generalised pattern search (MATLAB `patternsearch` style, GPS positive basis 2N).
//!
//! From the current point `x` with mesh size `d`, poll `x +- d e_i` (clipped to the bounds) for
//! every coordinate; if the best polled point is better than `x`, move there and expand the mesh
//! (`d *= expansion`), else contract it (`d *= contraction`). Stop when `d < tolerance` or the
//! episode budget is spent. Every poll is complete (all 2N points), its points are evaluated in
//! parallel, and ties are broken by direction order, so the result is the same for any number of
//! threads. Episodes already evaluated are looked up, not rerun.

use crate::LayoutError;
use crate::episode::{Episode, EpisodeResult};
use crate::objective::Objective;
use rayon::prelude::*;
use std::collections::HashMap;

/// Settings (defaults: docs/farm-controller.md §4, angles in radians).
#[derive(Debug, Clone, PartialEq)]
pub struct PatternSearch {
    /// Initial mesh size \[rad] (4 deg).
    pub initial_mesh: f64,
    /// Mesh expansion after a successful poll (2).
    pub expansion: f64,
    /// Mesh contraction after a failed poll (0.5).
    pub contraction: f64,
    /// Stop below this mesh size \[rad] (0.05 deg).
    pub tolerance: f64,
    /// Episode budget (200).
    pub max_episodes: usize,
    /// Yaw bounds \[rad] (+-30 deg).
    pub bound: f64,
    /// Worker threads (0: rayon's default).
    pub threads: usize,
    /// Complete polls (MATLAB's default: all 2N points, then the best) or opportunistic sweeps
    /// (each coordinate in turn, upstream first, taking an improvement at once): a sweep costs
    /// the same 2N evaluations as a poll but can move every yaw, so large farms converge in
    /// tens of sweeps instead of hundreds of polls.
    pub complete_poll: bool,
}

impl Default for PatternSearch {
    fn default() -> Self {
        Self {
            initial_mesh: 4f64.to_radians(),
            expansion: 2.0,
            contraction: 0.5,
            tolerance: 0.05f64.to_radians(),
            max_episodes: 200,
            bound: 30f64.to_radians(),
            threads: 0,
            complete_poll: true,
        }
    }
}

/// The outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// The best episode.
    pub best: EpisodeResult,
    /// Its cost.
    pub cost: f64,
    /// Episodes run.
    pub episodes: usize,
    /// Polls made.
    pub iterations: usize,
    /// Final mesh size \[rad].
    pub mesh: f64,
    /// Cost after each poll.
    pub history: Vec<f64>,
    /// The episode budget ran out before the mesh reached the tolerance.
    pub budget_hit: bool,
}

impl PatternSearch {
    /// Checks the settings.
    ///
    /// # Errors
    /// Out-of-range values.
    pub fn validate(&self) -> Result<(), LayoutError> {
        let bad = |n: &str, v: f64, r: &str| {
            Err(LayoutError::Parameter(format!(
                "pattern search {n} = {v} (need {r})"
            )))
        };
        if !(self.initial_mesh > 0.0 && self.initial_mesh <= 1.0) {
            return bad("initial_mesh", self.initial_mesh, "0 < mesh <= 1 rad");
        }
        if !(self.expansion >= 1.0 && self.expansion <= 10.0) {
            return bad("expansion", self.expansion, "1 <= expansion <= 10");
        }
        if !(self.contraction > 0.0 && self.contraction < 1.0) {
            return bad("contraction", self.contraction, "0 < contraction < 1");
        }
        if !(self.tolerance > 0.0 && self.tolerance < self.initial_mesh) {
            return bad("tolerance", self.tolerance, "0 < tolerance < initial_mesh");
        }
        if self.max_episodes < 1 || self.max_episodes > 100_000 {
            return bad("max_episodes", self.max_episodes as f64, "1..100000");
        }
        if !(self.bound > 0.0 && self.bound < std::f64::consts::FRAC_PI_2) {
            return bad("bound", self.bound, "0 < bound < pi/2");
        }
        Ok(())
    }

    /// Minimises `objective` over the yaws of `episode`, starting from `start` \[rad].
    ///
    /// # Errors
    /// Invalid settings, a start outside the bounds, or an episode failure.
    pub fn run(
        &self,
        episode: &Episode,
        objective: &Objective,
        start: &[f64],
    ) -> Result<SearchResult, LayoutError> {
        self.validate()?;
        episode.validate()?;
        let n = episode.layout.len();
        if start.len() != n {
            return Err(LayoutError::Parameter(format!(
                "start point {start:?} must have {n} yaws within +-{} rad",
                self.bound
            )));
        }
        let identity: Vec<usize> = (0..n).collect();
        self.run_tied(episode, objective, start, &identity)
    }

    /// As [`PatternSearch::run`] over tied yaws: turbine `i` takes the yaw of variable
    /// `tie[i]`, and `start` holds one yaw per variable (identical rows of a grid share their
    /// columns' yaws).
    ///
    /// # Errors
    /// As [`PatternSearch::run`], and a tie that does not map every turbine to a variable.
    pub fn run_tied(
        &self,
        episode: &Episode,
        objective: &Objective,
        start: &[f64],
        tie: &[usize],
    ) -> Result<SearchResult, LayoutError> {
        self.validate()?;
        episode.validate()?;
        let turbines = episode.layout.len();
        if tie.len() != turbines || tie.iter().any(|v| *v >= start.len()) {
            return Err(LayoutError::Parameter(format!(
                "tie of {} entries over {} variables for {turbines} turbines",
                tie.len(),
                start.len()
            )));
        }
        let expand = |x: &[f64]| -> Vec<f64> { tie.iter().map(|v| x[*v]).collect() };
        let n = start.len();
        if let Objective::PowerTracking { demand, power } = objective {
            // The farm's turbines, not the (tied) variables.
            let n = turbines;
            let most = power.rated * n as f64 / (1.0 + power.headroom);
            if !(demand.is_finite() && *demand > 0.0 && *demand <= most) {
                return Err(LayoutError::Parameter(format!(
                    "power demand {:.3} MW is impossible for {n} turbines of {:.3} MW with {:.0} % headroom (limit {:.3} MW)",
                    demand / 1e6,
                    power.rated / 1e6,
                    100.0 * power.headroom,
                    most / 1e6
                )));
            }
        }
        if start.is_empty() || start.iter().any(|g| !g.is_finite() || g.abs() > self.bound) {
            return Err(LayoutError::Parameter(format!(
                "start point {start:?} must have {turbines} yaws within +-{} rad",
                self.bound
            )));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .map_err(|e| LayoutError::Parameter(format!("thread pool: {e}")))?;
        // Keys on the mesh lattice (integer multiples of the tolerance/8) so revisits are exact.
        let key = |x: &[f64]| -> Vec<i64> {
            x.iter()
                .map(|v| (v / (self.tolerance / 8.0)).round() as i64)
                .collect()
        };
        let mut cache: HashMap<Vec<i64>, (f64, EpisodeResult)> = HashMap::new();
        let evaluate = |points: Vec<Vec<f64>>,
                        cache: &mut HashMap<Vec<i64>, (f64, EpisodeResult)>|
         -> Result<Vec<(f64, EpisodeResult)>, LayoutError> {
            let todo: Vec<Vec<f64>> = {
                let mut seen = std::collections::HashSet::new();
                points
                    .iter()
                    .filter(|p| !cache.contains_key(&key(p)) && seen.insert(key(p)))
                    .cloned()
                    .collect()
            };
            let results: Vec<Result<EpisodeResult, LayoutError>> =
                pool.install(|| todo.par_iter().map(|p| episode.run(&expand(p))).collect());
            for (p, r) in todo.iter().zip(results) {
                let r = r?;
                cache.insert(key(p), (objective.cost(&r), r));
            }
            Ok(points.iter().map(|p| cache[&key(p)].clone()).collect())
        };
        let mut x = start.to_vec();
        let mut cur = evaluate(vec![x.clone()], &mut cache)?.remove(0);
        let mut mesh = self.initial_mesh;
        let mut history = vec![cur.0];
        let mut iterations = 0;
        // Sweeps visit the variables upstream first (their most upstream turbine).
        let mut order: Vec<usize> = (0..n).collect();
        let upstream = |v: usize| -> f64 {
            tie.iter()
                .enumerate()
                .filter(|(_, t)| **t == v)
                .map(|(i, _)| episode.layout.sites[i].neutral[0])
                .fold(f64::INFINITY, f64::min)
        };
        order.sort_by(|a, b| upstream(*a).total_cmp(&upstream(*b)).then(a.cmp(b)));
        while !self.complete_poll && mesh >= self.tolerance && cache.len() < self.max_episodes {
            iterations += 1;
            let mut improved = false;
            for &i in &order {
                let left = self.max_episodes.saturating_sub(cache.len());
                if left == 0 {
                    break;
                }
                let pair: Vec<Vec<f64>> = [1.0, -1.0]
                    .iter()
                    .map(|s| {
                        let mut p = x.clone();
                        p[i] = (p[i] + s * mesh).clamp(-self.bound, self.bound);
                        p
                    })
                    .filter(|p| *p != x)
                    .collect();
                let fresh = pair.iter().filter(|p| !cache.contains_key(&key(p))).count();
                let pair: Vec<Vec<f64>> = if fresh > left {
                    pair.into_iter().take(left).collect()
                } else {
                    pair
                };
                let results = evaluate(pair.clone(), &mut cache)?;
                let mut best: Option<usize> = None;
                for (k, r) in results.iter().enumerate() {
                    if r.0 < cur.0 - 1e-12 * cur.0.abs().max(1.0)
                        && best.is_none_or(|b| r.0 < results[b].0)
                    {
                        best = Some(k);
                    }
                }
                if let Some(b) = best {
                    x = pair[b].clone();
                    cur = results[b].clone();
                    improved = true;
                }
            }
            mesh *= if improved {
                self.expansion
            } else {
                self.contraction
            };
            history.push(cur.0);
        }
        while self.complete_poll && mesh >= self.tolerance && cache.len() < self.max_episodes {
            iterations += 1;
            let mut polls = Vec::with_capacity(2 * n);
            for i in 0..n {
                for s in [1.0, -1.0] {
                    let mut p = x.clone();
                    p[i] = (p[i] + s * mesh).clamp(-self.bound, self.bound);
                    polls.push(p);
                }
            }
            // Respect the budget: evaluate at most what is left.
            let left = self.max_episodes.saturating_sub(cache.len());
            let fresh: Vec<Vec<f64>> = polls
                .iter()
                .filter(|p| !cache.contains_key(&key(p)))
                .take(left)
                .cloned()
                .collect();
            let usable: Vec<Vec<f64>> = polls
                .into_iter()
                .filter(|p| cache.contains_key(&key(p)) || fresh.contains(p))
                .collect();
            let results = evaluate(usable.clone(), &mut cache)?;
            let mut best: Option<usize> = None;
            for (k, r) in results.iter().enumerate() {
                if r.0 < cur.0 - 1e-12 * cur.0.abs().max(1.0)
                    && best.is_none_or(|b| r.0 < results[b].0)
                {
                    best = Some(k);
                }
            }
            match best {
                Some(b) => {
                    x = usable[b].clone();
                    cur = results[b].clone();
                    mesh *= self.expansion;
                }
                None => mesh *= self.contraction,
            }
            history.push(cur.0);
        }
        Ok(SearchResult {
            best: cur.1,
            cost: cur.0,
            episodes: cache.len(),
            iterations,
            mesh,
            history,
            budget_hit: mesh >= self.tolerance,
        })
    }
}

/// The rows of a farm that are copies of each other, as a tie for
/// [`PatternSearch::run_tied`]: turbines in rows (equal neutral y) whose neutral x positions are
/// the same in every row share one yaw per column. `None` when the farm has a single row, when
/// the rows differ, or when the free stream is not along the rows (`direction != 0`: the rows then
/// see different wakes). Returns (tie, number of variables).
pub fn identical_rows(layout: &plant_model::Layout, direction: f64) -> Option<(Vec<usize>, usize)> {
    const SAME: f64 = 1e-6;
    if direction != 0.0 || layout.len() < 2 {
        return None;
    }
    let mut rows: Vec<(f64, Vec<usize>)> = Vec::new();
    for (i, s) in layout.sites.iter().enumerate() {
        match rows
            .iter_mut()
            .find(|(y, _)| (y - s.neutral[1]).abs() <= SAME)
        {
            Some((_, members)) => members.push(i),
            None => rows.push((s.neutral[1], vec![i])),
        }
    }
    if rows.len() < 2 {
        return None;
    }
    let xs = |members: &[usize]| -> Vec<f64> {
        let mut x: Vec<f64> = members
            .iter()
            .map(|i| layout.sites[*i].neutral[0])
            .collect();
        x.sort_by(f64::total_cmp);
        x
    };
    let first = xs(&rows[0].1);
    if first.windows(2).any(|w| w[1] - w[0] <= SAME) {
        return None;
    }
    for (_, members) in &rows[1..] {
        let x = xs(members);
        if x.len() != first.len() || x.iter().zip(&first).any(|(a, b)| (a - b).abs() > SAME) {
            return None;
        }
    }
    let tie = layout
        .sites
        .iter()
        .map(|s| {
            first
                .iter()
                .position(|x| (x - s.neutral[0]).abs() <= SAME)
                .expect("every row has the first row's columns")
        })
        .collect();
    Some((tie, first.len()))
}

/// Start points of a multi-start search over `variables` yaws: zero, and the two alternating
/// patterns `+-g, -+g, ...` of magnitude `g` \[rad] (neighbours on opposite sides: the shape of the
/// best layouts of a row).
pub fn alternating_starts(variables: usize, g: f64) -> Vec<Vec<f64>> {
    let alt = |s: f64| -> Vec<f64> {
        (0..variables)
            .map(|k| if k % 2 == 0 { s * g } else { -s * g })
            .collect()
    };
    vec![vec![0.0; variables], alt(1.0), alt(-1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use plant_model::Layout;
    use plant_model::farm::FarmParams;

    fn episode() -> Episode {
        Episode {
            duration: 1200.0,
            average: 100.0,
            step: 4.0,
            ..Episode::paper(Layout::paper_1x3(), FarmParams::default())
        }
    }

    #[test]
    fn scenario_1_spreads_the_row_in_an_alternating_pattern() {
        let gps = PatternSearch {
            max_episodes: 120,
            ..PatternSearch::default()
        };
        let r = gps
            .run(&episode(), &Objective::MaxWind, &[0.0, 0.0, 0.0])
            .unwrap();
        let y: Vec<f64> = r.best.position.iter().map(|p| p[1]).collect();
        println!(
            "yaw {:?} deg, y {y:?} m, sum V_perp {}, episodes {}",
            r.best
                .yaw
                .iter()
                .map(|g| g.to_degrees())
                .collect::<Vec<_>>(),
            -r.cost,
            r.episodes
        );
        // The static row's sum is 14 + 11.3 + 10.6 = 35.9 m/s; spreading wins several m/s.
        let base = episode()
            .run(&[0.0; 3])
            .unwrap()
            .wind_normal
            .iter()
            .sum::<f64>();
        assert!(-r.cost > base + 3.0, "{} vs static {base}", -r.cost);
        // Neighbours move apart: the middle turbine on the other side of its neighbours.
        assert!(
            y[1].signum() != y[0].signum() || y[1].signum() != y[2].signum(),
            "{y:?}"
        );
        assert!(r.episodes <= 120);
    }

    #[test]
    fn scenario_2_meets_the_demand_with_less_yaw() {
        // The stock FOWFSim-Dyn wake is too shallow for the paper's premise (its static row
        // already makes 14 MW available); a deeper wake (Gaussian width intercept 0.246,
        // docs/deviations.md D14) gives the paper's situation of a static row short of 13 MW.
        let mut params = FarmParams::default();
        params.wake.sigma_intercept = 0.246;
        let deep = Episode {
            params,
            ..episode()
        };
        let episode = || deep.clone();
        let obj = Objective::PowerTracking {
            demand: 13.0e6,
            power: crate::objective::PowerModel::default(),
        };
        let gps = PatternSearch {
            max_episodes: 120,
            ..PatternSearch::default()
        };
        let static_row = episode().run(&[0.0; 3]).unwrap();
        assert!(
            obj.supplied(&static_row) < 13.0e6,
            "the static row cannot make 13 MW: {}",
            obj.supplied(&static_row)
        );
        let r = gps.run(&episode(), &obj, &[0.0, 0.0, 0.0]).unwrap();
        let supplied = obj.supplied(&r.best);
        let yaw: Vec<f64> = r.best.yaw.iter().map(|g| g.to_degrees()).collect();
        println!(
            "yaw {yaw:?} deg, y {:?} m, supplied {:.3} MW",
            r.best.position.iter().map(|p| p[1]).collect::<Vec<_>>(),
            supplied / 1e6
        );
        assert!(supplied >= 13.0e6 - 1.0, "{supplied}");
        let max_wind = gps.run(&episode(), &Objective::MaxWind, &[0.0; 3]).unwrap();
        let sq = |v: &[f64]| v.iter().map(|g| g * g).sum::<f64>();
        assert!(
            sq(&r.best.yaw) < sq(&max_wind.best.yaw),
            "tracking needs less yaw than maximisation"
        );
    }

    #[test]
    fn an_impossible_demand_is_refused() {
        let obj = Objective::PowerTracking {
            demand: 16.0e6,
            power: crate::objective::PowerModel::default(),
        };
        let e = PatternSearch::default()
            .run(&episode(), &obj, &[0.0; 3])
            .unwrap_err();
        assert!(
            e.to_string().contains("16.000 MW is impossible")
                && e.to_string().contains("10 % headroom (limit 13.636 MW)"),
            "{e}"
        );
    }

    #[test]
    fn the_result_does_not_depend_on_the_thread_count() {
        let e = Episode {
            duration: 600.0,
            average: 100.0,
            step: 10.0,
            ..episode()
        };
        let a = PatternSearch {
            max_episodes: 30,
            threads: 1,
            ..PatternSearch::default()
        }
        .run(&e, &Objective::MaxWind, &[0.0; 3])
        .unwrap();
        let b = PatternSearch {
            max_episodes: 30,
            threads: 2,
            ..PatternSearch::default()
        }
        .run(&e, &Objective::MaxWind, &[0.0; 3])
        .unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn bad_settings_are_named() {
        let e = PatternSearch {
            contraction: 1.5,
            ..PatternSearch::default()
        }
        .run(&episode(), &Objective::MaxWind, &[0.0; 3])
        .unwrap_err();
        assert!(e.to_string().contains("contraction = 1.5"), "{e}");
        let e = PatternSearch::default()
            .run(&episode(), &Objective::MaxWind, &[0.0; 2])
            .unwrap_err();
        assert!(e.to_string().contains("3 yaws"), "{e}");
        let empty = Episode {
            layout: Layout { sites: vec![] },
            ..episode()
        };
        assert!(
            PatternSearch::default()
                .run(&empty, &Objective::MaxWind, &[])
                .unwrap_err()
                .to_string()
                .contains("N = 0")
        );
    }
}
