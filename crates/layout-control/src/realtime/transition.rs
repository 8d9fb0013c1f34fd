//! The transition geometry: the staged moves that keep the platforms `min_spacing` apart
//! ([`plan_transition`]), and the controller's advance through the stages.

use super::{Measurement, RealtimeFarmController};

impl RealtimeFarmController {
    pub(super) fn start_next_stage(&mut self) {
        if let Some(stage) = self.pending.pop_front() {
            for &i in &stage {
                self.targets[i] = self.goal[i];
            }
            self.moving = stage;
        }
    }

    pub(super) fn advance_transition(&mut self, measurements: &[Measurement]) {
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

/// A move that no staging can make: turbine `turbine`'s straight path passes within the
/// spacing of turbine `blocker` in every order (turbines numbered from 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "turbine {turbine}'s move from ({:.1}, {:.1}) to ({:.1}, {:.1}) m passes within {min_spacing} m of turbine {blocker} in every order; the old targets are kept",
    from[0], from[1], to[0], to[1]
)]
pub struct TransitionError {
    /// The turbine that cannot move (1-based).
    pub turbine: usize,
    /// The turbine in its way (1-based).
    pub blocker: usize,
    /// Its start \[m].
    pub from: [f64; 2],
    /// Its target \[m].
    pub to: [f64; 2],
    /// The spacing to keep \[m].
    pub min_spacing: f64,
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
) -> Result<Vec<Vec<usize>>, TransitionError> {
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
            return Err(TransitionError {
                turbine: i + 1,
                blocker,
                from: from[i],
                to: to[i],
                min_spacing,
            });
        }
    }
    if stages.is_empty() {
        stages.push(Vec::new());
    }
    Ok(stages)
}
