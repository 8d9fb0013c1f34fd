//! Unit tests of the controller in the loop: the transition geometry, the trigger, the layout
//! choice, the model correction and the dispatch.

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
    let e = plan_transition(&from, &to, 100.0).unwrap_err().to_string();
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
